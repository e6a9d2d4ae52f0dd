"""Modals and recovery: shortcuts must not act behind a modal, and discarded
or undone work must not come back from the recovery file."""
from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.document import RecoveryStore
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import click, needs_display, run_app

pytestmark = needs_display
MENU = f"//{L.MAIN_MENU_BAR}/{L.MENU_FILE}"


def test_undo_does_nothing_behind_the_unsaved_changes_question(tmp_path):
    out = {}

    def body(ctx, app):
        click(ctx, app.keyframes, (50.0, 180.0))
        ctx.yield_(2)
        n = app.scene.path.n_keyframes
        ctx.menu_click(f"{MENU}/{L.MENU_NEW}")
        ctx.yield_(2)
        out["modal"] = imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)
        ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
        ctx.key_press(imgui.Key.space)
        ctx.yield_(2)
        out["same"] = app.scene.path.n_keyframes == n
        out["playing"] = app.playback.playing
        ctx.item_click(f"//{L.POPUP_UNSAVED}/{L.BTN_CANCEL}")
        ctx.yield_(2)

    run_app(body, tmp_path, tool="add")
    assert out["modal"] and out["same"] and not out["playing"]


def test_undo_back_to_clean_clears_the_recovery_file(tmp_path):
    out = {}

    def body(ctx, app):
        click(ctx, app.keyframes, (50.0, 180.0))
        ctx.yield_(2)
        app.session.write_recovery()
        out["written"] = app.recovery.exists()
        app.undo()
        ctx.yield_(3)
        out["dirty"] = app.doc.dirty
        out["left"] = app.recovery.exists()

    run_app(body, tmp_path)
    assert out["written"] and not out["dirty"] and not out["left"]
    assert RecoveryStore(str(tmp_path / "data")).offers() == []
    assert not list((tmp_path / "data").glob("recovery*.json"))


def test_quit_and_discard_leaves_no_recovery_file(tmp_path):
    # The exit path itself (no window needed): Discard -> _exit_now, then
    # hello_imgui's before_exit.
    from kfeditor.core.scene.model import Scene
    from kfeditor.ui.app import EditorApp
    app = EditorApp(Scene.default(), data_dir=str(tmp_path / "data"), offer_recovery=False)
    app.scene.path.move(1, (5.0, 5.0))
    app.doc.commit("move")
    assert app.doc.dirty
    app.session.write_recovery()
    assert app.recovery.exists()
    app.exit_now()
    app.before_exit()
    assert not app.recovery.exists()


def test_quitting_at_the_recovery_question_keeps_the_recovery_file(tmp_path):
    from kfeditor.core.scene.model import Scene
    from kfeditor.ui.app import EditorApp
    store = RecoveryStore(str(tmp_path / "data"))
    store.write(Scene.default(), None)
    store.close()           # the editor that wrote it is gone
    app = EditorApp(Scene.default(), data_dir=str(tmp_path / "data"), offer_recovery=True)
    assert app.session.recovery_offer is not None
    app.exit_now()          # File > Quit / Ctrl+Q on a clean document
    app.before_exit()
    assert store.exists()    # still offered at the next start


def test_f_fits_the_canvas_under_the_mouse(tmp_path):
    out = {}

    def body(ctx, app):
        ctx.yield_(2)
        fitted = app.keyframes.canvas.view.scale.copy()
        app.keyframes.canvas.view.zoom_at((10.0, 10.0), 4.0)
        ctx.window_focus("//" + L.SPEED_WINDOW)
        x0, y0, x1, y1 = app.keyframes.canvas.rect
        ctx.mouse_move_to_pos(imgui.ImVec2((x0 + x1) / 2, (y0 + y1) / 2))
        ctx.yield_(2)
        ctx.key_press(imgui.Key.f)        # F fits (Home goes to the first frame)
        ctx.yield_(2)
        out["ok"] = bool(abs(app.keyframes.canvas.view.scale[0] - fitted[0]) < COORD_ROUND_OFF * fitted[0])
        out["dbg"] = (fitted.tolist(), app.keyframes.canvas.view.scale.tolist(), app.keyframes.canvas.hovered)
        out["n"] = app.scene.path.n_keyframes

    run_app(body, tmp_path)
    assert out["ok"], out
