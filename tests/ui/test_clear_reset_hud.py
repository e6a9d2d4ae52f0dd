"""Clear and Reset do and say one clear thing each and refit; the HUDs name
what they count and show the keyframe under the pointer; the Speed Curve's
insert modes are named for what they do there."""
import numpy as np

from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import move_to, needs_display, run_app, screenshot

pytestmark = needs_display


def _all_in_view(window, pts) -> bool:
    return window.canvas.shows(pts)


def test_clear_and_reset_each_do_one_thing_and_refit(tmp_path):
    def body(ctx, app):
        w = app.speed
        w.canvas.view.center = np.array([40.0, -30.0])          # panned far away
        ctx.yield_()
        ctx.item_click(f"//{L.SPEED_WINDOW}/{L.BTN_CLEAR}##speed")
        assert np.array_equal(app.scene.speed.points, DEFAULT_SPEED_POINTS)   # linear: nothing left over
        assert "linear timing" in w.status and _all_in_view(w, app.scene.speed.points)
        w.canvas.view.center = np.array([40.0, -30.0])
        ctx.yield_()
        ctx.item_click(f"//{L.SPEED_WINDOW}/{L.BTN_RESET}##speed")
        assert np.array_equal(app.scene.speed.points, DEMO_SPEED_POINTS)
        assert "start-up curve" in w.status and _all_in_view(w, app.scene.speed.points)
        k = app.keyframes
        k.canvas.view.center = np.array([5000.0, 5000.0])
        ctx.yield_()
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_RESET}##path")
        assert "start-up path" in k.status and _all_in_view(k, app.scene.path.points)
        screenshot(ctx, "clear_reset_refit")

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_huds_name_their_counts_and_show_the_hovered_keyframe(tmp_path):
    def body(ctx, app):
        k = app.keyframes
        move_to(ctx, k, app.scene.path.points[2])
        ctx.yield_(2)
        lines = k.hud_lines()
        assert any("curve segments 4" in s and "lines drawn" in s for s in lines)
        x, y = app.scene.path.points[2]
        assert f"keyframe 2: ({x:.1f}, {y:.1f})" in lines
        move_to(ctx, k, app.scene.path.points[0])
        ctx.yield_(2)
        assert any(s.startswith("virtual keyframe: (") for s in k.hud_lines())
        from kfeditor.ui import timebar
        assert any(s.startswith("curve segments") for s in timebar.hud_lines(app.speed))
        for m in L.INSERT_MODES:          # the speed toolbar names its modes for the fixed ends
            assert ctx.item_exists(f"//{L.SPEED_WINDOW}/{L.SPEED_MODE_NAMES[m]}##speed")

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_virtual_keyframes_placed_by_reflection_stay_in_view(tmp_path):
    from tests.ui.harness import click

    def body(ctx, app):
        k = app.keyframes
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_CLEAR}##path")
        x0, y0, x1, y1 = k.canvas.rect
        # two keyframes near opposite edges: their reflections fall outside
        a = k.canvas.to_world(np.array([[x0 + 30.0, (y0 + y1) / 2]]))[0]
        b = k.canvas.to_world(np.array([[x1 - 30.0, (y0 + y1) / 2]]))[0]
        click(ctx, k, a)
        click(ctx, k, b)
        assert app.scene.path.n_points == 4
        assert k.canvas.shows(app.scene.path.points)

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_a_long_refusal_wraps_instead_of_being_cut(tmp_path):
    def body(ctx, app):
        k = app.keyframes
        why = ("move refused: speed.pins[0] (keyframe 3 at point 3) would not hold: the curve from "
               "[0.5, 0.61] to [0.65, 0.7] overshoots: its distance goes down between the points")
        k.say(why, error=True)
        ctx.yield_(2)
        lines = k._status_lines
        assert len(lines) >= 2 and " ".join(lines) == why      # all of it, on more lines
        screenshot(ctx, "status_wrapped")

    app = run_app(body, tmp_path)
    assert not app.exceptions
