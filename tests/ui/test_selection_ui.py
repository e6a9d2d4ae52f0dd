"""Issue 10 items 1-2: selection (click, Shift+click, box, Ctrl+A, Esc),
group drag and removal as one undo step, arrow nudge; a click on empty
canvas still inserts."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.scene.model import Scene
from kfeditor.ui import imgui_ids as L
from tests.tolerances import COORD_ROUND_OFF, POSITION_TIGHT, ROUND_OFF
from tests.ui.harness import click, context_click, key, move_to, needs_display, run_app, screenshot, world_tolerance

pytestmark = needs_display


def box(ctx, w, a, b, mods=0, steps=4):
    """A left drag from ``a`` to ``b`` (world) that starts on empty canvas."""
    move_to(ctx, w, a)
    if mods:
        ctx.key_down(mods)
    ctx.mouse_down(0)
    a, b = np.asarray(a, float), np.asarray(b, float)
    for k in range(1, steps + 1):
        move_to(ctx, w, a + (b - a) * k / steps)
    ctx.mouse_up(0)
    if mods:
        ctx.key_up(mods)
    ctx.yield_()


def test_click_shift_click_box_ctrl_a_escape(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        n = len(P)
        click(ctx, w, P[2])
        assert w.selection == {2} and w.selected == 2
        click(ctx, w, P[4], mods=imgui.Key.mod_shift)
        assert w.selection == {2, 4} and w.primary == 4
        click(ctx, w, P[2], mods=imgui.Key.mod_shift)           # toggles off
        assert w.selection == {4}
        assert np.array_equal(app.scene.path.points, P)         # selecting edits nothing
        # a box around keyframes 1..3 (their x range), from empty canvas
        lo = P[1:4].min(axis=0) - 30
        hi = P[1:4].max(axis=0) + 30
        box(ctx, w, lo, hi)
        inside = {i for i in range(n) if (lo <= P[i]).all() and (P[i] <= hi).all()}
        assert w.selection == inside and {1, 2, 3} <= inside
        assert np.array_equal(app.scene.path.points, P)         # a box does not insert
        box(ctx, w, P[5] - 25, P[5] + 25, mods=imgui.Key.mod_shift)   # Shift+box adds
        assert w.selection == inside | {5}
        screenshot(ctx, "select_box_shift")
        move_to(ctx, w, P[3] + (5, 5))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.a)
        assert w.selection == set(range(n))
        key(ctx, imgui.Key.escape)
        assert w.selection == set() and w.selected is None
        # a click (no drag) on empty canvas still inserts, at the end by default
        click(ctx, w, (0.0, 250.0))
        assert app.scene.path.n_points == n + 1 and np.allclose(app.scene.path.points[-2], (0.0, 250.0),
                                                                 atol=world_tolerance(w))
        assert w.selection == {n - 1}
    run_app(body, tmp_path, tool="add")


def test_group_drag_is_one_undo_step_and_delete_removes_the_selection(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        click(ctx, w, P[2])
        click(ctx, w, P[3], mods=imgui.Key.mod_shift)
        click(ctx, w, P[4], mods=imgui.Key.mod_shift)
        move_to(ctx, w, P[3])
        ctx.mouse_down(0)
        for k in range(1, 5):
            move_to(ctx, w, P[3] + (10.0 * k, -8.0 * k))
        screenshot(ctx, "select_group_drag")
        ctx.mouse_up(0)
        ctx.yield_()
        Q = app.scene.path.points
        off = Q[3] - P[3]
        assert np.allclose(off, (40.0, -32.0), atol=world_tolerance(w))
        assert np.allclose(Q[[2, 3, 4]] - P[[2, 3, 4]], off)             # all three by the same offset
        assert np.array_equal(Q[[0, 1, 5, 6]], P[[0, 1, 5, 6]])
        assert app.doc.history.position == 1                             # one step for the gesture
        key(ctx, imgui.Key.delete)
        assert app.scene.path.n_points == len(P) - 3 and app.doc.history.position == 2
        assert w.selection == set()
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert app.scene.path.n_points == len(P)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(app.scene.path.points, P)
    run_app(body, tmp_path)


def test_speed_removal_refused_as_a_whole_and_context_menu_removes_the_selection(tmp_path):
    scene = Scene.default()
    assert scene.speed.set_points([[-0.3, 0.0], [0.0, 0.0], [0.2, 0.2], [0.4, 0.4], [0.6, 0.6], [0.8, 0.8],
                                   [1.0, 1.0], [1.3, 1.0]]).ok

    def body(ctx, app):
        w = app.speed
        S = np.array(app.scene.speed.points)
        click(ctx, w, S[3])
        click(ctx, w, S[4], mods=imgui.Key.mod_shift)
        context_click(ctx, w, S[4], L.CTX_REMOVE)
        assert app.scene.speed.n_points == len(S) - 2 and app.doc.history.position == 1
        assert np.array_equal(app.scene.speed.points, np.delete(S, [3, 4], axis=0))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(app.scene.speed.points, S)
    run_app(body, tmp_path, scene=scene)


def test_speed_group_removal_refusal_changes_nothing(tmp_path):
    scene = Scene.default()
    # each point alone could go, the two together leave a curve that overshoots
    pts = [[-0.3, 0.0], [0.0, 0.0], [0.24, 0.15], [0.3, 0.48], [0.63, 0.81], [0.8, 0.96], [1.0, 1.0], [1.3, 1.0]]
    assert scene.speed.set_points(pts).ok
    from kfeditor.core.editing import group_edits as ge
    refused = ge.remove_speed_points(scene.copy(), [2, 4])
    assert not refused.ok                                   # precondition: the core refuses this pair

    def body(ctx, app):
        w = app.speed
        S = np.array(app.scene.speed.points)
        click(ctx, w, S[2])
        click(ctx, w, S[4], mods=imgui.Key.mod_shift)
        key(ctx, imgui.Key.delete)
        assert np.array_equal(app.scene.speed.points, S) and app.doc.history.position == 0
        assert w.status_is_error and "cannot remove the selection" in w.status
        assert refused.reason.split(": ", 1)[-1] in w.status
        screenshot(ctx, "select_speed_remove_refused")
    run_app(body, tmp_path, scene=scene)


def test_arrow_nudge_and_frame_steps_without_a_selection(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        f0 = app.playback.frame
        click(ctx, w, P[3] + (40.0, 40.0))               # nothing hit: an insert; undo it
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        key(ctx, imgui.Key.escape)
        key(ctx, imgui.Key.right_arrow)                  # nothing selected: a frame step
        assert app.playback.frame == f0 + 1
        click(ctx, w, P[3])
        click(ctx, w, P[4], mods=imgui.Key.mod_shift)
        px = 1.0 / float(w.canvas.view.scale[0])
        key(ctx, imgui.Key.right_arrow)
        Q = app.scene.path.points
        assert np.allclose(Q[[3, 4]] - P[[3, 4]], (px, 0.0), atol=COORD_ROUND_OFF)
        assert app.playback.frame == f0 + 1              # the arrows nudged, the frame stayed
        key(ctx, imgui.Key.mod_shift | imgui.Key.up_arrow)
        Q = app.scene.path.points
        assert np.allclose(Q[[3, 4]] - P[[3, 4]], (px, 10 * px), atol=COORD_ROUND_OFF)
        assert app.doc.history.position == 2             # one step per nudge
    run_app(body, tmp_path)


def test_speed_nudge_is_clamped_like_a_drag(tmp_path):
    def body(ctx, app):
        w = app.speed
        S = np.array(app.scene.speed.points)
        click(ctx, w, S[2])
        for _ in range(40):                              # far up: stops where the curve stays valid
            ctx.key_press(imgui.Key.mod_shift | imgui.Key.up_arrow)
        ctx.yield_()
        Q = app.scene.speed.points
        assert Q[2, 1] > S[2, 1] and Q[2, 1] <= S[3, 1] + COORD_ROUND_OFF
        assert abs(Q[2, 0] - S[2, 0]) < ROUND_OFF
        assert "stopped" in w.status or "cannot nudge" in w.status
    run_app(body, tmp_path)


def test_status_message_gives_way_to_the_hint_after_a_while(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        now = [1000.0]
        w.clock = lambda: now[0]
        P = np.array(app.scene.path.points)
        click(ctx, w, P[0])
        key(ctx, imgui.Key.delete)                     # a virtual keyframe: refused
        assert w.status_is_error and w.status
        refusal = w.status
        now[0] += w.MESSAGE_SECONDS + 1                # a refusal outlasts a plain message
        ctx.yield_()
        assert w.status == refusal and w.status_lines(400)[0].startswith(refusal[:10])
        now[0] += w.ERROR_SECONDS
        ctx.yield_()
        assert w.status == "" and w.status_lines(2000) == [w.hint_text()]
        w.say("saved")
        now[0] += w.MESSAGE_SECONDS + 0.5
        ctx.yield_()
        assert w.status == ""
    run_app(body, tmp_path)


def sine_scene(n: int) -> Scene:
    """``n`` keyframes 1.5 units apart along a sine: a group drag of every
    8th one touches more than ``DEFER_MIN`` segments in separate ranges."""
    t = np.linspace(0, 6 * np.pi, n + 2)
    pts = np.stack([np.linspace(-300, 300, n + 2), 80 * np.sin(t)], axis=1)
    return Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": pts.tolist()}})


def test_big_group_drag_defers_arc_rows_and_settles_on_release(tmp_path):
    """A drag of many scattered keyframes fits arc-table rows only where a
    query lands (Path.defer_rows); releasing the mouse completes the table,
    and the result is the drag's, exactly."""
    n = 400
    scene = sine_scene(n)
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        group = list(range(5, n - 3, 8))              # 50 keyframes, separate ranges: over 64 segments
        w.set_selection(group, group[10])
        ctx.yield_()
        P = np.array(app.scene.path.points)
        a = P[group[10]]
        move_to(ctx, w, a)
        ctx.mouse_down(0)
        for k in range(1, 4):
            move_to(ctx, w, a + (0.0, 12.0 * k))
            seen.setdefault("pending", []).append(app.scene.path.arc_table.n_pending)
        ctx.mouse_up(0)
        ctx.yield_()
        Q = np.array(app.scene.path.points)
        assert np.allclose(Q[group] - P[group], Q[group[10]] - P[group[10]]) and Q[group[10], 1] > P[group[10], 1]
        assert app.scene.path.arc_table.n_pending == 0 and not app.scene.path.defer_rows
        fresh = Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": Q.tolist()}})
        assert abs(app.scene.path_length - fresh.path_length) <= POSITION_TIGHT * fresh.path_length
        assert app.doc.history.position == 1
    run_app(body, tmp_path, scene=scene)
    assert max(seen["pending"]) > 0                       # the frames of the drag deferred rows


def test_an_edit_during_a_group_drag_completes_the_table_and_pins_stop_deferral(tmp_path):
    """A pin set mid-drag (P) is computed on complete lengths, and the rest
    of the drag does not defer while the scene has pins."""
    from kfeditor.core.editing import timed_edits as te
    n = 400
    scene = sine_scene(n)
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        group = list(range(5, n - 3, 8))
        w.set_selection(group, group[10])
        ctx.yield_()
        a = np.array(app.scene.path.points[group[10]])
        move_to(ctx, w, a)
        ctx.mouse_down(0)
        move_to(ctx, w, a + (0.0, 12.0))
        seen["before"] = app.scene.path.arc_table.n_pending
        k = 200                                           # a keyframe outside the selection
        tk = float(app.scene.keyframe_times()[k - 1])
        r = app.edit("pin keyframe", lambda s: te.pin_at_time(s, k, tk))
        seen["pinned"] = (bool(r), app.scene.path.defer_rows, app.scene.path.arc_table.n_pending)
        move_to(ctx, w, a + (0.0, 24.0))
        seen["after"] = (app.scene.path.defer_rows, app.scene.path.arc_table.n_pending)
        ctx.mouse_up(0)
        ctx.yield_()
    run_app(body, tmp_path, scene=scene)
    assert seen["before"] > 0
    assert seen["pinned"] == (True, False, 0)
    assert seen["after"] == (False, 0)
