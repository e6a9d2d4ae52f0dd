"""Timing in the Speed Curve window (issue 9 items 3-6): the velocity strip
on the canvas's time axis, frames and seconds, frame keys, snapped
scrubbing, the context menu, easing presets."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.presets import PRESETS
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import timebar
from tests.tolerances import COORD_ROUND_OFF, ROUND_OFF
from tests.ui.harness import click, context_click, key, move_to, needs_display, run_app, screenshot

pytestmark = needs_display
SW = f"//{L.SPEED_WINDOW}"


def test_velocity_strip_shares_the_time_axis_and_follows_zoom(tmp_path):
    def body(ctx, app):
        w = app.speed
        strip = w.velocity
        assert w.show_velocity and len(strip.xs) > 100
        # one sample per pixel column, at the canvas's own time of that column
        t_canvas = w.canvas.to_world(np.column_stack([strip.xs, np.zeros_like(strip.xs)]))[:, 0]
        assert np.array_equal(strip.times, t_canvas) and np.all(np.diff(strip.xs) == 1.0)
        assert np.allclose(strip.v, app.scene.velocity_at(strip.times), rtol=ROUND_OFF)
        # the HUD's current velocity is the scene's
        app.playback.seek_frame(30)
        ctx.yield_()
        v_now = float(app.scene.velocity_at([app.time])[0])
        assert f"velocity {v_now:.1f} units/s" in timebar.hud_lines(w)[1]
        screenshot(ctx, "timing_velocity_strip")
        # zoom the canvas: the strip re-samples on the new mapping
        n0 = strip.samples_computed
        move_to(ctx, w, (0.4, 0.5))
        ctx.mouse_wheel(imgui.ImVec2(0, 3))
        ctx.yield_(2)
        assert strip.samples_computed > n0 and w.canvas.navigated
        x = float(w.canvas.to_screen((0.4, 0.0))[0])
        k = int(np.argmin(np.abs(strip.xs - x)))
        assert abs(strip.times[k] - 0.4) <= 1.0 / w.canvas.view.scale[0]
        screenshot(ctx, "timing_velocity_zoomed")
        # idle frames do not re-sample
        n1 = strip.samples_computed
        ctx.yield_(5)
        assert strip.samples_computed == n1
        # F fits again; the toggle hides the strip and gives the canvas its height
        key(ctx, imgui.Key.f)
        assert not w.canvas.navigated
        h = w.canvas.view.height
        ctx.item_click(f"{SW}/{L.VELOCITY_TOGGLE}")
        ctx.yield_(3)
        assert not w.show_velocity and w.canvas.view.height > h + 50

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_frames_fps_and_time_units(tmp_path):
    def body(ctx, app):
        w = app.speed
        scene = app.scene
        pins0 = scene.pins
        times0 = scene.keyframe_times()
        # Frames: typing applies when the field is left (Enter), not per keystroke
        ctx.item_click(f"{SW}/{L.FRAMES_INPUT}")
        ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.a)
        ctx.key_chars("61")
        ctx.yield_(2)
        assert scene.frames == 120
        steps = app.doc.history.position
        ctx.key_press(imgui.Key.enter)
        ctx.yield_(2)
        assert scene.frames == 61 and app.doc.history.position == steps + 1
        # the pin keeps its share of the timeline
        assert scene.pins == pins0 and np.array_equal(scene.keyframe_times(), times0)
        # fps: applied on Enter, one undo step; a bad value is refused with its reason
        ctx.item_input_value(f"{SW}/{L.FPS_INPUT}", 24.0)
        ctx.yield_(2)
        assert scene.fps == 24.0 and app.doc.history.position == steps + 2
        assert "lasts 2.500 s" in w.status                  # (61 - 1) / 24
        ctx.item_input_value(f"{SW}/{L.FPS_INPUT}", 0.0)
        ctx.yield_(2)
        assert scene.fps == 24.0 and w.status_is_error and "fps" in w.status
        assert scene.pins == pins0
        # the axis in frames, then seconds
        ctx.set_ref(SW)
        ctx.combo_click(f"{L.TIME_UNITS_COMBO}/frames")
        ctx.set_ref("")
        assert w.time_units == "frames"
        screenshot(ctx, "timing_axis_frames")
        ctx.set_ref(SW)
        ctx.combo_click(f"{L.TIME_UNITS_COMBO}/seconds")
        ctx.set_ref("")
        assert w.time_units == "seconds"
        screenshot(ctx, "timing_axis_seconds")
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert scene.frames == 120 and scene.fps == 60.0

    scene = Scene.default()
    assert te.pin_at_time(scene, 3, 0.5).ok
    app = run_app(body, tmp_path, scene=scene)
    assert not app.exceptions


def test_frame_keys_and_snapped_scrubbing(tmp_path):
    def body(ctx, app):
        w = app.speed
        pb = app.playback
        last = pb.frames - 1
        move_to(ctx, w, (0.5, 0.5))                  # the keys work over either canvas
        key(ctx, imgui.Key.page_down)
        assert pb.frame == 1
        key(ctx, imgui.Key.mod_shift | imgui.Key.page_down)
        assert pb.frame == 11
        key(ctx, imgui.Key.page_up)
        assert pb.frame == 10
        key(ctx, imgui.Key.right_arrow)
        assert pb.frame == 11
        key(ctx, imgui.Key.left_arrow)
        assert pb.frame == 10
        key(ctx, imgui.Key.end)
        assert pb.frame == last and app.time == 1.0
        key(ctx, imgui.Key.home)
        assert pb.frame == 0 and app.time == 0.0
        # with a selection the arrows do not step frames
        click(ctx, w, app.scene.speed.points[2])
        assert w.selected == 2
        key(ctx, imgui.Key.right_arrow)
        assert pb.frame == 0
        key(ctx, imgui.Key.escape)
        # scrubbing snaps to whole frames: the HUD's time and frame label agree
        t_mid = 40.4 / last
        move_to(ctx, w, (t_mid, -0.06))
        ctx.mouse_down(0)
        ctx.yield_()
        ctx.mouse_up(0)
        ctx.yield_()
        f = app.time * last
        assert abs(f - round(f)) < COORD_ROUND_OFF and abs(f - 40.4) <= 1.0
        assert f"f{round(f)}" in timebar.hud_lines(w)[0]
        # Alt held: free, between frames
        ctx.key_down(imgui.Key.mod_alt)
        move_to(ctx, w, (t_mid, -0.06))
        ctx.mouse_down(0)
        ctx.yield_()
        ctx.mouse_up(0)
        ctx.key_up(imgui.Key.mod_alt)
        ctx.yield_()
        f = app.time * last
        assert abs(f - round(f)) > 1e-6
        assert timebar.frame_label(app.time, app.scene.frames) in timebar.hud_lines(w)[0]

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_presets_from_the_toolbar_and_the_context_menu(tmp_path):
    def body(ctx, app):
        w = app.speed
        scene = app.scene
        s0 = np.array(scene.speed.points)
        steps = app.doc.history.position
        ctx.set_ref(SW)
        ctx.combo_click(f"{L.PRESET_COMBO}/ease in (strong)")
        ctx.set_ref("")
        assert np.array_equal(scene.speed.points, np.array(PRESETS["ease in (strong)"]))
        assert app.doc.history.position == steps + 1
        screenshot(ctx, "timing_preset_ease_in_strong")
        # from the canvas's context menu (Presets submenu)
        click(ctx, w, (0.5, 0.05), button=1)
        ctx.menu_click(f"//$FOCUSED/{L.CTX_PRESETS}/slow in the middle")
        ctx.yield_()
        assert np.array_equal(scene.speed.points, np.array(PRESETS["slow in the middle"]))
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(scene.speed.points, s0)
        # the canvas menu's Insert here puts a point under the right-click
        on_curve = (0.8, scene.speed.distance(0.8))
        n = scene.speed.n_points
        context_click(ctx, w, on_curve, L.CTX_INSERT)
        assert scene.speed.n_points == n + 1
        screenshot(ctx, "timing_context_insert")

    app = run_app(body, tmp_path)
    assert not app.exceptions
