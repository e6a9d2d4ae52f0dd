"""Timeline scrubbing, play / pause / stop, loop mode, frames per timeline."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from tests.ui.harness import drag, key, move_to, needs_display, run_app, screenshot

pytestmark = needs_display
SW = f"//{L.SPEED_WINDOW}"


def test_scrub_then_play_pause_stop(tmp_path):
    def body(ctx, app):
        w = app.speed
        tol = 3.0 / w.canvas.view.scale[0]
        # drag in the strip under the time axis: the time follows the mouse while dragging
        move_to(ctx, w, (0.1, -0.06))
        ctx.mouse_down(0)
        move_to(ctx, w, (0.35, -0.06))
        ctx.yield_()
        assert abs(app.time - 0.35) < tol and w.scrubbing
        pos_mid = app.scene.sample([app.time])[0]
        move_to(ctx, w, (0.6, -0.06))
        ctx.mouse_up(0)
        ctx.yield_()
        assert abs(app.time - 0.6) < tol and not w.scrubbing
        assert not np.allclose(app.scene.sample([app.time])[0], pos_mid)   # the teapot moved
        screenshot(ctx, "playback_scrubbed")
        # grab the timeline itself (away from the axis strip) and drag it back
        drag(ctx, w, (app.time, 0.5), (0.25, 0.5))
        assert abs(app.time - 0.25) < tol
        assert not app.doc.dirty                      # scrubbing is not an edit

        # play: whole frames advance, idling is off
        ctx.item_click(f"{SW}/{L.BTN_PLAY}{L.BTN_PLAY_PAUSE}")
        assert app.playback.playing
        f0 = app.playback.frame
        ctx.yield_(20)
        assert app.playback.frame != f0
        assert app.params.fps_idling.enable_idling is False
        assert app.time == app.playback.frame / (app.scene.frames - 1)
        screenshot(ctx, "playback_playing")
        key(ctx, imgui.Key.space)                     # Space pauses
        assert not app.playback.playing and app.params.fps_idling.enable_idling is True
        f1 = app.playback.frame
        ctx.yield_(10)
        assert app.playback.frame == f1
        key(ctx, imgui.Key.space)
        assert app.playback.playing
        ctx.item_click(f"{SW}/{L.BTN_STOP}")
        assert not app.playback.playing and app.playback.frame == 0 and app.time == 0.0

    app = run_app(body, tmp_path)
    assert not app.exceptions


def test_frames_spin_and_loop_mode_are_undoable_edits(tmp_path):
    def body(ctx, app):
        assert app.scene.frames == 120
        ctx.item_click(f"{SW}/{L.FRAMES_INPUT}/+")
        ctx.item_click(f"{SW}/{L.FRAMES_INPUT}/+")
        assert app.scene.frames == 122
        ctx.item_click(f"{SW}/{L.FRAMES_INPUT}/-")
        assert app.scene.frames == 121
        ctx.item_input_value(f"{SW}/{L.FRAMES_INPUT}", 10)
        ctx.yield_(2)
        assert app.scene.frames == 10 and app.playback.frames == 10
        ctx.set_ref(SW)
        ctx.combo_click(f"{L.LOOP_COMBO}/ping-pong")
        ctx.set_ref("")
        assert app.scene.loop == "pingpong" and app.playback.loop == "pingpong"
        # fewer frames, faster: with 10 frames at 60 fps the ping-pong turns around quickly
        ctx.item_click(f"{SW}/{L.BTN_PLAY}{L.BTN_PLAY_PAUSE}")
        seen = set()
        for _ in range(40):
            ctx.yield_()
            seen.add((app.playback.frame, app.playback.direction))
        ctx.item_click(f"{SW}/{L.BTN_PAUSE}{L.BTN_PLAY_PAUSE}")
        assert any(d < 0 for _, d in seen) and all(0 <= f <= 9 for f, _ in seen)
        steps = app.doc.history.position
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert app.scene.loop == "loop"
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert app.scene.frames == 121
        assert steps >= 4

    app = run_app(body, tmp_path)
    assert not app.exceptions
