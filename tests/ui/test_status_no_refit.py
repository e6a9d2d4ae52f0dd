"""The canvas does not depend on the status message (issue 15 item 2): a
refusal that wraps onto several lines, or a message that appears or clears,
leaves the canvas's size and the view as they were, during a drag too."""
import numpy as np

from tests.ui.harness import move_to, needs_display, run_app, screenshot

pytestmark = needs_display

LONG = ("move refused: the curve from [0.5, 0.61] to [0.65, 0.7] overshoots: its distance goes down "
        "between the points, and this message goes on long enough to wrap onto a second and a third line "
        "of the status area in a window of this width")


def view_state(w):
    v = w.canvas.view
    return (v.width, v.height, float(v.scale[0]), float(v.scale[1]), float(v.center[0]), float(v.center[1]))


def test_a_wrapped_message_changes_neither_canvas_nor_view(tmp_path):
    seen = {}

    def body(ctx, app):
        for w in (app.speed, app.keyframes):
            before = view_state(w)
            w.say(LONG, error=True)
            ctx.yield_(3)
            seen[w.kind, "lines"] = len(w._status_lines)
            seen[w.kind, "with"] = view_state(w)
            if w is app.speed:
                screenshot(ctx, "status_wrapped_over_canvas")
            w.say("")
            ctx.yield_(3)
            seen[w.kind, "before"], seen[w.kind, "after"] = before, view_state(w)

    app = run_app(body, tmp_path)
    assert not app.exceptions
    for kind in ("speed", "path"):
        assert seen[kind, "lines"] >= 2
        assert seen[kind, "with"] == seen[kind, "before"] == seen[kind, "after"]


def test_nothing_refits_under_a_held_drag(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.speed
        S = np.array(app.scene.speed.points)
        move_to(ctx, w, S[2])
        ctx.mouse_down(0)
        before = view_state(w)
        box = w.canvas.to_screen(np.array([[0.0, 0.0], [1.0, 1.0]]))
        for k in range(1, 5):
            move_to(ctx, w, S[2] + (0.01 * k, 0.0))
            w.say(LONG if k % 2 else "", error=True)      # a refusal comes and goes mid-drag
            ctx.yield_(2)
            seen.setdefault("views", []).append(view_state(w))
            seen.setdefault("boxes", []).append(w.canvas.to_screen(np.array([[0.0, 0.0], [1.0, 1.0]])))
        w.canvas.needs_fit = True            # as a resize of the window would ask
        ctx.yield_(2)
        seen["held"] = view_state(w)
        ctx.mouse_up(0)
        ctx.yield_(2)
        seen["before"], seen["box"] = before, box
        seen["moved"] = app.scene.speed.points[2, 0] - S[2, 0]

    app = run_app(body, tmp_path)
    assert not app.exceptions
    assert seen["moved"] > 0.02
    assert all(v == seen["before"] for v in seen["views"]) and seen["held"] == seen["before"]
    assert all(np.array_equal(b, seen["box"]) for b in seen["boxes"])
