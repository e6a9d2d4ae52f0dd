"""Issue 10 items 3-7: typed values, snapping, copy / paste, insert preview,
speed-curve insert by time."""
import json

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.scene.model import Scene
from kfeditor.core.timing import pins as pn
from kfeditor.render.geometry import grid_steps
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.clipboard import fragment_text
from kfeditor.ui.numeric_entry import field_id
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import click, key, move_to, needs_display, run_app, screenshot, world_tolerance

pytestmark = needs_display
KW, SW = f"//{L.KEYFRAMES_WINDOW}", f"//{L.SPEED_WINDOW}"


def state(scene):
    return (scene.path.points.tobytes(), scene.speed.points.tobytes(), scene.pins)


def test_typed_x_y_and_frame_pin_the_keyframe(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        click(ctx, w, P[3])
        ctx.item_input_value(f"{KW}/{field_id('path', 'x')}", 12.5)
        ctx.yield_()
        assert app.scene.path.points[3, 0] == 12.5 and app.scene.path.points[3, 1] == P[3, 1]
        ctx.item_input_value(f"{KW}/{field_id('path', 'y')}", -33.25)
        ctx.yield_()
        assert np.array_equal(app.scene.path.points[3], (12.5, -33.25))
        assert app.doc.history.position == 2                       # one step each
        ctx.item_input_value(f"{KW}/{field_id('path', 'frame')}", 60.0)
        ctx.yield_(2)
        k = pn.pin_of_keyframe(app.scene.pins, 3)
        assert k is not None and app.doc.history.position == 3
        N = app.scene.frames
        assert abs(app.scene.keyframe_times()[2] * (N - 1) - 60.0) < 1e-6
        ctx.item_input_value(f"{KW}/{field_id('path', 'frame')}", 70.0)   # moves the pin
        ctx.yield_(2)
        assert len(app.scene.pins) == 1 and abs(app.scene.keyframe_times()[2] * (N - 1) - 70.0) < 1e-6
        screenshot(ctx, "numeric_keyframe_pinned")
        # a frame the first keyframe cannot take: refused with the reason, nothing changes
        click(ctx, w, P[1])
        before = state(app.scene)
        ctx.item_input_value(f"{KW}/{field_id('path', 'frame')}", 10.0)
        ctx.yield_()
        assert w.status_is_error and "cannot pin keyframe 1" in w.status and "fixed" in w.status
        assert state(app.scene) == before
    run_app(body, tmp_path)


def test_typed_speed_time_refused_and_distance_read_only_when_pinned(tmp_path):
    def body(ctx, app):
        w = app.speed
        S = np.array(app.scene.speed.points)
        click(ctx, w, S[2])
        ctx.item_input_value(f"{SW}/{field_id('speed', 'time')}", 0.9)   # past the next point
        ctx.yield_()
        # (issue 15 item 10) set to the nearest valid time instead, and said so
        assert S[2, 0] < app.scene.speed.points[2, 0] < S[3, 0] and w.status_is_error
        assert w.status.startswith("time 0.9 would break the curve") and "nearest valid value" in w.status
        ctx.item_input_value(f"{SW}/{field_id('speed', 'distance')}", 0.25)
        ctx.yield_()
        assert app.scene.speed.points[2, 1] == 0.25 and app.doc.history.position == 2
        assert not w.numeric.read_only(w, 2, "distance", 0.25)
        app.scene.pins = (pn.Pin(3, 2),)        # pinned: its distance is its keyframe's
        assert w.numeric.read_only(w, 2, "distance", 0.25) and not w.numeric.read_only(w, 2, "time", 0.3)
    run_app(body, tmp_path)


def test_typed_value_moves_a_multi_selection_as_one_edit(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        w.set_selection([2, 3, 4], 3)
        ctx.yield_()
        ctx.item_input_value(f"{KW}/{field_id('path', 'x')}", float(P[3, 0]) + 20.0)
        ctx.yield_()
        Q = np.array(app.scene.path.points)
        moved = np.abs(Q - P).max(axis=1) > 0
        assert moved.tolist() == [i in (2, 3, 4) for i in range(len(P))]
        assert np.allclose(Q[[2, 3, 4], 0] - P[[2, 3, 4], 0], 20.0) and np.array_equal(Q[:, 1], P[:, 1])
        assert Q[3, 0] == float(P[3, 0]) + 20.0                          # the typed value, exactly
        assert app.doc.history.position == 1 and "moved 3 keyframes" in w.status
        app.undo()
        ctx.yield_()
        assert np.array_equal(app.scene.path.points, P)                  # one undo step
        # speed curve: a group time move that would break monotonicity is refused as a whole
        s = app.speed
        S = np.array(app.scene.speed.points)
        s.set_selection([2, 3], 2)
        ctx.yield_()
        ctx.item_input_value(f"{SW}/{field_id('speed', 'time')}", float(S[2, 0]) + 0.5)
        ctx.yield_()
        assert np.array_equal(app.scene.speed.points, S) and s.status_is_error
        assert s.status.startswith("cannot move 2 points")
        ctx.item_input_value(f"{SW}/{field_id('speed', 'distance')}", float(S[2, 1]) + 0.05)
        ctx.yield_()
        T = np.array(app.scene.speed.points)
        assert np.allclose(T[[2, 3], 1] - S[[2, 3], 1], 0.05) and np.array_equal(T[:, 0], S[:, 0])
    run_app(body, tmp_path)


def test_snapping_to_another_keyframe_to_the_grid_and_to_frames(tmp_path):
    scene = Scene.default()
    scene.frames = 21

    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        ctx.item_click(f"{KW}/{L.SNAP_TOGGLE.format(kind='path')}")
        assert w.snap_on
        px = 1.0 / float(w.canvas.view.scale[0])
        move_to(ctx, w, P[2])
        ctx.mouse_down(0)
        target = (P[4, 0] + 3 * px, P[2, 1] - 37 * px)          # 3 px beside keyframe 4's x
        move_to(ctx, w, (P[2, 0] + 0.5 * (target[0] - P[2, 0]), P[2, 1]))
        move_to(ctx, w, target)
        assert w.guides and w.guides[0][0] == 0                  # a guide to keyframe 4, on x
        screenshot(ctx, "snap_guide")
        ctx.mouse_up(0)
        ctx.yield_()
        Q = app.scene.path.points[2]
        assert Q[0] == P[4, 0]                                   # exactly keyframe 4's x
        step = grid_steps(float(w.canvas.view.scale[1]))[0]
        assert abs(Q[1] / step - round(Q[1] / step)) < COORD_ROUND_OFF      # y on the drawn grid
        ctx.item_click(f"{KW}/{L.SNAP_TOGGLE.format(kind='path')}")
        assert not w.snap_on
        # speed curve, Ctrl held while dragging: time snaps to a frame time
        sw = app.speed
        S = np.array(app.scene.speed.points)
        move_to(ctx, sw, S[2])
        ctx.mouse_down(0)
        ctx.key_down(imgui.Key.mod_ctrl)
        move_to(ctx, sw, S[2] + (0.031, 0.0))
        move_to(ctx, sw, S[2] + (0.037, 0.01))
        ctx.key_up(imgui.Key.mod_ctrl)
        ctx.mouse_up(0)
        ctx.yield_()
        t = app.scene.speed.points[2, 0]
        assert t != S[2, 0] and abs(t * 20 - round(t * 20)) < COORD_ROUND_OFF
        assert app.scene.path.n_points == len(P)                 # Ctrl+drag on a point inserts nothing
    run_app(body, tmp_path, scene=scene)


def test_copy_paste_keyframes_speed_points_and_other_text(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        click(ctx, w, P[2])
        click(ctx, w, P[3], mods=imgui.Key.mod_shift)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.c)
        doc = json.loads(imgui.get_clipboard_text())
        assert doc["format"] == "kfeditor-scene" and np.array_equal(doc["path"]["points"], P[[2, 3]])
        cursor = np.array([40.0, 230.0])
        move_to(ctx, w, cursor)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        Q = app.scene.path.points
        assert len(Q) == len(P) + 2 and app.doc.history.position == 1
        pasted = Q[4:6]                                          # after the selection (2, 3)
        assert np.allclose(pasted - pasted.mean(axis=0) * 0, P[[2, 3]] + (pasted[0] - P[2]))
        assert np.allclose(0.5 * (pasted.min(axis=0) + pasted.max(axis=0)), cursor, atol=world_tolerance(w))
        assert w.selection == {4, 5}
        screenshot(ctx, "paste_keyframes")
        # a whole scene's text pastes its keyframes (copy into another scene)
        other = Scene.default()
        other.path.set_points([[0, 0], [1, 1], [2, 0], [3, 1]], 0.0)
        imgui.set_clipboard_text(other.to_json())
        key(ctx, imgui.Key.escape)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        assert app.scene.path.n_points == len(P) + 4
        # text that is no scene: said, nothing changes
        before = state(app.scene)
        imgui.set_clipboard_text("hello, not a scene")
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        assert state(app.scene) == before and w.status_is_error and "no kfeditor scene" in w.status
        # speed points paste into the segments their times fall in; a bad set is refused whole
        sw = app.speed
        S = np.array(app.scene.speed.points)
        imgui.set_clipboard_text(fragment_text("speed", [[0.2, 0.15], [0.8, 0.85]]))
        move_to(ctx, sw, (0.5, 0.5))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        assert sw.curve().n_points == len(S) + 2 and sw.selection == {2, 5}
        S2 = np.array(app.scene.speed.points)
        imgui.set_clipboard_text(fragment_text("speed", [[0.5, 0.1], [0.9, 0.95]]))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        assert np.array_equal(app.scene.speed.points, S2) and sw.status.startswith("cannot paste: ")
        assert "the curve from" in sw.status
        imgui.set_clipboard_text(fragment_text("path", [[1.0, 2.0]]))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.v)
        assert "paste them in the Keyframes window" in sw.status
    run_app(body, tmp_path)


def refused_nearest_spot(scene, w):
    """A place in view, away from every point, where Nearest is refused."""
    x0, y0, x1, y1 = w.canvas.view.world_bounds()
    P = scene.path.points
    for x in np.linspace(x0, x1, 15)[1:-1]:
        for y in np.linspace(y0, y1, 11)[1:-1]:
            far = np.min(np.hypot(*(P - (x, y)).T)) * float(w.canvas.view.scale[0]) > 40
            if far and not scene.copy().path.insert_nearest((x, y)).ok:
                return np.array([x, y])
    raise AssertionError("no refused spot in view")


def test_insert_preview_shows_the_click_and_the_refusal_before_it(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        move_to(ctx, w, (30.0, 240.0))
        ctx.yield_(2)
        pv = w.preview
        assert pv.ok and pv.point is not None and pv.polylines
        ghost = np.array(pv.point)
        n = pv.computed
        ctx.yield_(6)                                   # idle frames: nothing worked out again
        assert pv.computed == n
        screenshot(ctx, "insert_preview_path")
        click(ctx, w, (30.0, 240.0))
        assert np.array_equal(app.scene.path.points[-2], ghost)   # the click inserts where the ghost was
        # Nearest mode: a place beyond every segment is refused, said at the cursor before the click
        ctx.item_click(f"{KW}/{L.MODE_NEAREST}##path")
        beyond = refused_nearest_spot(app.scene, w)
        move_to(ctx, w, beyond)
        ctx.yield_(2)
        assert not w.preview.ok and "cannot insert (nearest)" in w.preview.reason
        before = state(app.scene)
        said = w.preview.reason          # (the refusal's status line may wrap and move the canvas's edge)
        screenshot(ctx, "insert_preview_refused")
        click(ctx, w, beyond)
        assert state(app.scene) == before
        assert said.split(": ", 1)[1] in w.status
        # speed curve: refused where time would go back
        sw = app.speed
        move_to(ctx, sw, (0.5, 0.95))
        ctx.yield_(2)
        assert not sw.preview.ok and "cannot insert" in sw.preview.reason
        assert "refused" not in sw.preview.reason                # said once ("cannot insert ...: why")
        screenshot(ctx, "insert_preview_speed_refused")
        click(ctx, sw, (0.5, 0.95))
        # the click says what the preview said (its numbers from the click's own point)
        assert sw.status.split("[")[0] == sw.preview.reason.split("[")[0] and "refused" not in sw.status
    run_app(body, tmp_path, tool="add")


def test_speed_nearest_inserts_by_time(tmp_path):
    def body(ctx, app):
        sw = app.speed
        S = np.array(app.scene.speed.points)
        from kfeditor.core.editing import group_edits as ge
        xy = np.array([0.2, 0.1])
        trial, by_time = app.scene.copy(), app.scene.copy()
        assert sw.insert_operation("nearest", xy)(trial).ok and ge.insert_speed_point_by_time(by_time, xy).ok
        assert np.array_equal(trial.speed.points, by_time.speed.points)    # the window's op is the time rule
        click(ctx, sw, (0.2, 0.1))
        Q = app.scene.speed.points
        assert len(Q) == len(S) + 1 and np.allclose(Q[2], (0.2, 0.1), atol=world_tolerance(sw, 2))
        assert sw.selection == {2}
    run_app(body, tmp_path, tool="add")
