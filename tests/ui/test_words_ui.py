"""What the editor says (issue 15 items 6, 7, 10): a click on an empty path
adds a keyframe whatever the mode; a refusal is said once, in the mode's own
name, and not again at the cursor; a typed value that cannot hold is set to
the nearest one that does, and the editor says so."""
import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.core.timing import pins as pn
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.numeric_entry import field_id
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import click, move_to, needs_display, run_app, screenshot

pytestmark = needs_display
KW, SW = f"//{L.KEYFRAMES_WINDOW}", f"//{L.SPEED_WINDOW}"


def empty_scene() -> Scene:
    return Scene.from_dict({"format": "kfeditor-scene", "version": 1})


def test_nearest_mode_adds_to_an_empty_and_a_one_keyframe_path(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        ctx.item_click(f"{KW}/{L.MODE_NEAREST}##path")
        click(ctx, w, (0.0, 0.0))
        seen["one"] = (app.scene.path.n_keyframes, w.status, w.status_is_error)
        click(ctx, w, (120.0, 40.0))
        seen["two"] = (app.scene.path.n_keyframes, w.status, w.status_is_error)

    run_app(body, tmp_path, scene=empty_scene())
    assert seen["one"][0] == 1 and not seen["one"][2] and "(start)" not in seen["one"][1]
    assert seen["one"][1] == "added keyframe 1"
    assert seen["two"][0] == 2 and not seen["two"][2]


def test_speed_by_time_refusal_named_by_its_mode_and_said_once(tmp_path):
    seen = {}

    def body(ctx, app):
        sw = app.speed
        ctx.item_click(f"{SW}/{L.SPEED_MODE_NAMES[L.MODE_NEAREST]}##speed")
        move_to(ctx, sw, (0.5, 0.95))
        ctx.yield_(2)
        seen["preview"] = sw.preview.reason
        seen["hint"] = sw.hint_text()
        click(ctx, sw, (0.5, 0.95))
        ctx.yield_(2)
        seen["status"] = sw.status
        seen["said"] = sw.preview.said(sw)
        screenshot(ctx, "words_refusal_once")

    run_app(body, tmp_path, tool="add")          # click-inserts: the Add tool
    assert "(by time)" in seen["preview"] and "nearest" not in seen["preview"]
    assert seen["status"].startswith("cannot insert (by time): ") and seen["status"].count("cannot") == 1
    assert seen["said"]                                # the box at the cursor gives way to the status line


def test_typed_frame_that_cannot_hold_pins_at_the_nearest_frame_that_does(tmp_path):
    seen = {}
    scene = Scene.default()
    scene.frames = 48

    def body(ctx, app):
        w = app.keyframes
        click(ctx, w, app.scene.path.points[3])
        ctx.item_input_value(f"{KW}/{field_id('path', 'frame')}", 40.0)
        ctx.yield_(2)
        seen["status"] = w.status
        k = pn.pin_of_keyframe(app.scene.pins, 3)
        seen["pinned_at"] = None if k is None else app.scene.speed.points[app.scene.pins[k].point, 0] * 47
        seen["steps"] = app.doc.history.position
        screenshot(ctx, "words_pin_clamped")

    run_app(body, tmp_path, scene=scene)
    from kfeditor.core.editing import timed_edits as te
    lo, hi = te.pin_frame_range(scene, 3)
    assert seen["pinned_at"] is not None and abs(seen["pinned_at"] - hi) < COORD_ROUND_OFF     # the nearest to 40
    assert f"frames {lo} to {hi}" in seen["status"] and f"pinned at frame {hi}" in seen["status"]
    assert seen["status"].count("cannot") <= 1 and seen["steps"] == 1              # the pin: one undo step


def test_typed_speed_time_that_would_break_the_curve_is_clamped(tmp_path):
    seen = {}

    def body(ctx, app):
        sw = app.speed
        S = np.array(app.scene.speed.points)
        click(ctx, sw, S[2])
        ctx.item_input_value(f"{SW}/{field_id('speed', 'time')}", 0.9)      # past the next point (0.65)
        ctx.yield_(2)
        seen["t"] = float(app.scene.speed.points[2, 0])
        seen["status"] = sw.status

    run_app(body, tmp_path)
    assert 0.35 < seen["t"] < 0.65
    assert "nearest valid value" in seen["status"] and "0.9" in seen["status"]


def test_select_all_delete_leaves_an_empty_path_said_so_and_fitted(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        move_to(ctx, w, (0.0, 300.0))
        from imgui_bundle import imgui
        ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.a)
        ctx.yield_()
        w.canvas.view.zoom_at((10.0, 10.0), 5.0)            # somewhere else first
        ctx.key_press(imgui.Key.delete)
        ctx.yield_(2)
        seen["status"] = w.status
        seen["n"] = app.scene.path.n_points
        seen["scale"] = float(w.canvas.view.scale[0])
        w.fit()
        seen["fit"] = float(w.canvas.view.scale[0])

    run_app(body, tmp_path)
    assert seen["n"] == 0 and "virtual" not in seen["status"] and "empty" in seen["status"]
    assert seen["scale"] == seen["fit"]


def test_one_keyframe_hud_speaks_of_the_keyframe_and_no_dots(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        click(ctx, w, (-100.0, -20.0))
        ctx.yield_(3)
        seen["status"] = w.status
        seen["hud"] = w.hud_lines()

    run_app(body, tmp_path, scene=empty_scene())
    hud = " / ".join(seen["hud"])
    assert seen["status"] == "added keyframe 1"
    assert "virtual keyframe" not in hud and "keyframe 1:" in hud
    assert "200th" not in hud and "dots: none" in hud


def test_an_undo_is_logged_once(tmp_path):
    seen = {}

    def body(ctx, app):
        click(ctx, app.keyframes, (30.0, 240.0))
        app.undo()
        ctx.yield_(2)
        seen["undos"] = [e for e in app.log.entries if e.text.startswith("undid")]
        seen["both"] = (app.keyframes.status, app.speed.status)

    run_app(body, tmp_path, tool="add")          # click-inserts: the Add tool
    assert len(seen["undos"]) == 1 and seen["both"][0] == seen["both"][1] == seen["undos"][0].text


def test_reset_returns_to_the_file_as_last_saved(tmp_path):
    from kfeditor.core.scene.model import load_scene
    src = tmp_path / "mine.json"
    s = Scene.default()
    assert s.path.move(3, (10.0, 250.0)) and s.speed.move(2, (0.3, 0.2))
    s.save(str(src))
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        click(ctx, w, (30.0, -240.0))                              # an edit
        ctx.item_click(f"{KW}/{L.BTN_RESET}##path")
        ctx.item_click(f"{SW}/{L.BTN_RESET}##speed")
        ctx.yield_(2)
        seen["path"] = np.array(app.scene.path.points)
        seen["speed"] = np.array(app.scene.speed.points)
        seen["status"] = w.status
        seen["tip"] = w.reset_tip()

    run_app(body, tmp_path, scene=load_scene(str(src)), filename=str(src), tool="add")
    saved = load_scene(str(src))
    assert np.array_equal(seen["path"], saved.path.points) and np.array_equal(seen["speed"], saved.speed.points)
    assert seen["status"] == "reset to mine.json as last saved" and "mine.json as last saved" in seen["tip"]
    assert not np.array_equal(seen["path"], Scene.default().path.points)


def test_esc_closes_the_context_menu_and_it_eats_no_other_key(tmp_path):
    seen = {}

    def body(ctx, app):
        from imgui_bundle import imgui
        w = app.keyframes
        click(ctx, w, (0.0, 320.0), button=1)                   # empty canvas: the menu opens
        ctx.yield_()
        seen["open"] = imgui.is_popup_open(L.CTX_MENU, imgui.PopupFlags_.any_popup_id)
        ctx.key_press(imgui.Key.escape)
        ctx.yield_(2)
        seen["after_esc"] = imgui.is_popup_open(L.CTX_MENU, imgui.PopupFlags_.any_popup_id)
        click(ctx, w, (0.0, 320.0), button=1)
        ctx.yield_()
        ctx.key_press(imgui.Key.end)
        ctx.yield_(2)
        seen["frame_after_end"] = app.playback.frame
        ctx.key_press(imgui.Key.page_up)
        ctx.yield_(2)
        seen["frame_after_pageup"] = app.playback.frame
        seen["frames"] = app.scene.frames
        seen["still_open"] = imgui.is_popup_open(L.CTX_MENU, imgui.PopupFlags_.any_popup_id)

    run_app(body, tmp_path)
    assert seen["open"] and not seen["after_esc"]
    assert seen["frame_after_end"] == seen["frames"] - 1
    assert seen["frame_after_pageup"] == seen["frames"] - 2
    assert seen["still_open"]                                    # the keys acted, the menu stayed


def test_hint_says_each_thing_once_and_the_axes_keep_their_names_and_ends(tmp_path):
    seen = {}
    scene = Scene.default()
    scene.frames = 48

    def body(ctx, app):
        sw, w = app.speed, app.keyframes
        move_to(ctx, w, (0.0, 320.0))
        ctx.yield_(2)
        seen["hint"] = w.hint_text()
        move_to(ctx, sw, (0.5, 0.5))
        ctx.yield_(2)
        seen["speed_hint"] = sw.hint_text()
        ctx.item_click(f"{SW}/{L.BTN_RESET}##speed")
        ctx.yield_(3)
        seen["after_reset"] = list(sw.axis_label_texts)
        sw.time_units = "frames"
        ctx.yield_(3)
        seen["frames"] = list(sw.axis_label_texts)
        sw.time_units = "seconds"
        ctx.yield_(3)
        seen["seconds"] = list(sw.axis_label_texts)
        screenshot(ctx, "words_axes_seconds")

    run_app(body, tmp_path, scene=scene)
    for h in (seen["hint"], seen["speed_hint"]):
        assert h.count("click: insert") == 1, h
    assert "distance" in seen["after_reset"] and "time" in seen["after_reset"]
    assert "47" in seen["frames"] and "distance" in seen["frames"]
    assert f"{47 / 60:.2f}s" in seen["seconds"], seen["seconds"]


def test_pin_now_refusal_names_the_frames_that_hold(tmp_path):
    seen = {}
    scene = Scene.default()
    scene.frames = 48

    def body(ctx, app):
        from kfeditor.ui import context_menu
        w = app.keyframes
        app.playback.seek_frame(40)
        ctx.yield_()
        r = context_menu.pin_keyframe_now(w, 3)
        seen["ok"], seen["status"], seen["pins"] = bool(r), w.status, app.scene.pins

    run_app(body, tmp_path, scene=scene)
    from kfeditor.core.editing import timed_edits as te
    lo, hi = te.pin_frame_range(scene, 3)
    assert not seen["ok"] and seen["pins"] == ()
    assert seen["status"].startswith("cannot pin keyframe 3 at frame 40: the curve from")
    assert seen["status"].count("cannot") == 1 and f"frames {lo} to {hi}" in seen["status"]
