"""Save, reopen, a bad file, unsaved-changes questions, drag and drop."""
import json

import numpy as np

from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import click, needs_display, run_app, screenshot

pytestmark = needs_display
MENU = f"//{L.MAIN_MENU_BAR}/{L.MENU_FILE}"


def test_save_reopen_bad_file_and_drop(tmp_path):
    saved = tmp_path / "walk.json"
    other = tmp_path / "other.json"
    Scene.from_dict({"format": "kfeditor-scene", "version": 1,
                     "path": {"points": [[0, 0], [10, 0], [20, 5], [30, 0]]}}).save(other)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "kfeditor-scene", "version": 1,
                               "speed": {"points": [[-0.2, 0], [0, 0], [0.5, 0.8], [0.6, 0.2], [1, 1], [1.2, 1]]}}))
    out = {}

    def body(ctx, app):
        click(ctx, app.keyframes, (50.0, 180.0))          # an edit: the title shows it
        ctx.yield_(2)
        assert app.doc.dirty and app.title.startswith("untitled *")
        ctx.menu_click(f"{MENU}/{L.MENU_SAVE_AS}")
        ctx.item_input_value(f"//{L.FILE_DIALOG_SAVE}/{L.FD_NAME_INPUT}", str(saved))
        ctx.yield_(2)
        assert saved.exists() and not app.doc.dirty
        assert app.title.startswith("walk.json -")
        out["points"] = np.array(app.scene.path.points)

        click(ctx, app.keyframes, (-50.0, 190.0))         # unsaved again
        ctx.menu_click(f"{MENU}/{L.MENU_OPEN}")
        ctx.yield_(2)
        screenshot(ctx, "files_unsaved_question")
        ctx.item_click(f"//{L.POPUP_UNSAVED}/{L.BTN_DISCARD}")
        ctx.yield_(2)
        ctx.item_input_value(f"//{L.FILE_DIALOG_OPEN}/{L.FD_NAME_INPUT}", str(saved))
        ctx.yield_(2)
        assert np.array_equal(app.scene.path.points, out["points"]) and not app.doc.dirty

        # a bad file: the message from `check`, the scene stays
        ctx.menu_click(f"{MENU}/{L.MENU_OPEN}")
        ctx.item_input_value(f"//{L.FILE_DIALOG_OPEN}/{L.FD_NAME_INPUT}", str(bad))
        ctx.yield_(3)
        screenshot(ctx, "files_bad_file")
        assert "speed.points" in app.session.error_text and "bad.json" in app.session.error_text
        ctx.item_click(f"//{L.POPUP_ERROR}/{L.BTN_OK}")
        assert np.array_equal(app.scene.path.points, out["points"])
        assert app.doc.filename == str(saved)

        # dropping a .json on the window opens it (the glfw drop callback's handler)
        app.drops.on_drop(None, [str(other)])
        ctx.yield_(3)
        assert app.doc.filename == str(other) and app.scene.path.n_keyframes == 2
        out["recent"] = list(app.recent.items)

    app = run_app(body, tmp_path, tool="add")
    assert not app.exceptions
    assert np.array_equal(load_scene(saved).path.points, out["points"])
    assert str(saved) in out["recent"] and str(other) in out["recent"]
