"""Pins in the editor (issue 9 items 1, 2, 4 and the "Done when"): edits
through timed_edits hold them, pin / unpin from the context menu and the P
key, pin a keyframe at the current time, refusals say why, undo brings
removed pins back."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing import pins as pn
from kfeditor.ui import imgui_ids as L
from tests.tolerances import KEYFRAME_TIME, POSITION_TIGHT
from tests.ui.harness import context_click, drag, key, move_to, needs_display, run_app, screenshot

pytestmark = needs_display
SW = f"//{L.SPEED_WINDOW}"


def pinned_scene() -> Scene:
    scene = Scene.default()
    assert te.pin_at_time(scene, 3, 0.5).ok            # keyframe 3 reached at t = 0.5
    return scene


def pin_error(scene: Scene, k: int = 0) -> float:
    """How far (in units of the path length) the object is from the pinned
    keyframe at the pin's time."""
    p = scene.pins[k]
    at = scene.sample([scene.speed.points[p.point, 0]])[0]
    return float(np.hypot(*(at - scene.path.points[p.keyframe])) / scene.path.length)


def test_a_pinned_keyframe_stays_at_its_time_while_the_path_is_dragged(tmp_path):
    """The issue's done-when: drag a keyframe before the pin by >= 100 px."""
    def body(ctx, app):
        w = app.keyframes
        scene = app.scene
        px = 1.0 / float(w.canvas.view.scale[0])          # world units per pixel
        p0, pins0 = np.array(scene.path.points), scene.pins
        a = np.array(scene.path.points[2])                  # keyframe 2, before the pinned 3
        drag(ctx, w, a, a + (0.0, 120 * px), steps=8)
        moved_px = float(np.hypot(*(scene.path.points[2] - a))) / px
        assert moved_px >= 100 or "the pin of keyframe 3" in w.status
        assert scene.pins[0].keyframe == 3 and pin_error(scene) < POSITION_TIGHT
        screenshot(ctx, "pins_drag_held")
        # much further: the curve cannot hold the pin; the drag stops and says which pin
        b = np.array(scene.path.points[2])
        drag(ctx, w, b, b + (0.0, 500 * px), steps=10)
        assert "the pin of keyframe 3" in w.status and w.status_is_error
        assert pin_error(scene) < POSITION_TIGHT and len(scene.pins) == 1
        assert float(np.hypot(*(scene.path.points[2] - b))) / px < 480     # stopped short
        screenshot(ctx, "pins_drag_stopped")
        assert app.doc.history.position >= 1
        while app.doc.history.can_undo:
            key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(scene.path.points, p0) and scene.pins == pins0 and pin_error(scene) < POSITION_TIGHT

    app = run_app(body, tmp_path, scene=pinned_scene())
    assert not app.exceptions


def test_pin_and_unpin_from_the_menu_and_the_p_key(tmp_path):
    def body(ctx, app):
        sw, kw = app.speed, app.keyframes
        scene = app.scene
        assert scene.pins == ()
        d = pn.distances_from_lengths(scene.path.segment_lengths, np.arange(2, scene.path.n_points - 2))
        j = 2
        nearest = 2 + int(np.argmin(np.abs(d - scene.speed.points[j, 1])))
        context_click(ctx, sw, scene.speed.points[j], L.CTX_PIN_TO)
        assert scene.pins == (pn.Pin(nearest, j),)
        assert scene.speed.points[j, 1] == pn.pinned_distances(scene.path, scene.pins)[0]
        assert f"pinned to keyframe {nearest}" in sw.status
        screenshot(ctx, "pins_speed_point_pinned")
        context_click(ctx, sw, scene.speed.points[j], L.CTX_UNPIN)
        assert scene.pins == ()
        # P on the hovered point pins it, P again unpins
        move_to(ctx, sw, scene.speed.points[3])
        ctx.yield_()
        key(ctx, imgui.Key.p)
        assert len(scene.pins) == 1 and scene.pins[0].point == 3
        move_to(ctx, sw, scene.speed.points[3])          # pinning moved the point to its keyframe's distance
        ctx.yield_()
        key(ctx, imgui.Key.p)
        assert scene.pins == ()

        # a keyframe pinned at the current time: the speed point is inserted there
        app.playback.seek_frame(50)
        ctx.yield_()
        t = 50 / (scene.frames - 1)
        n_speed = scene.speed.n_points
        context_click(ctx, kw, scene.path.points[3], L.CTX_PIN_NOW)
        assert len(scene.pins) == 1 and scene.pins[0].keyframe == 3
        assert scene.speed.n_points == n_speed + 1
        assert abs(scene.keyframe_times()[2] - t) < KEYFRAME_TIME and pin_error(scene) < POSITION_TIGHT
        screenshot(ctx, "pins_keyframe_pinned_now")
        # the first keyframe cannot be pinned: the refusal says why
        context_click(ctx, kw, scene.path.points[1], L.CTX_PIN_NOW)
        assert kw.status_is_error and "cannot be pinned" in kw.status and len(scene.pins) == 1
        # P on a pinned keyframe unpins it
        move_to(ctx, kw, scene.path.points[3])
        ctx.yield_()
        key(ctx, imgui.Key.p)
        assert scene.pins == ()

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_edits_that_remove_pins_say_so_and_undo_brings_them_back(tmp_path):
    def body(ctx, app):
        sw, kw = app.speed, app.keyframes
        scene = app.scene
        pins0, speed0 = scene.pins, np.array(scene.speed.points)
        # a preset replaces the points: its pin goes, the status line says so
        ctx.set_ref(SW)
        ctx.combo_click(f"{L.PRESET_COMBO}/ease in-out")
        ctx.set_ref("")
        assert scene.pins == () and "1 pin removed" in sw.status
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert scene.pins == pins0 and np.array_equal(scene.speed.points, speed0)
        # removing the pinned keyframe removes its pin; undo brings both back
        n = scene.path.n_points
        context_click(ctx, kw, scene.path.points[3], L.CTX_REMOVE)
        assert scene.path.n_points == n - 1 and scene.pins == () and "1 pin removed" in kw.status
        screenshot(ctx, "pins_removed_status")
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert scene.path.n_points == n and scene.pins == pins0 and pin_error(scene) < POSITION_TIGHT
        # removing the pinned speed point too
        j = scene.pins[0].point
        context_click(ctx, sw, scene.speed.points[j], L.CTX_REMOVE)
        assert scene.pins == () and "1 pin removed" in sw.status
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert scene.pins == pins0
        # a pinned speed point moves in time only
        p = np.array(scene.speed.points[j])
        drag(ctx, sw, p, p + (0.05, 0.1), steps=4)
        q = scene.speed.points[j]
        assert q[1] == p[1] and abs(q[0] - p[0] - 0.05) < 0.01 and pin_error(scene) < POSITION_TIGHT

    app = run_app(body, tmp_path, scene=pinned_scene())
    assert not app.exceptions
