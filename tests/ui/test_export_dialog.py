"""File > Export animation... (issue 19): the command line's choices in the
editor, written through the same code (the same bytes), with a progress bar."""
import os
import subprocess
import sys

import numpy as np
from PIL import Image, ImageSequence

from kfeditor.core.scene.model import load_scene
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import needs_display, run_app, screenshot

pytestmark = needs_display
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO = os.path.join(ROOT, "assets", "scenes", "demo.json")
DIALOG = f"//{L.EXPORT_DIALOG}"


def test_export_a_transparent_gif_of_the_object(tmp_path):
    out = tmp_path / "walk.gif"
    mp4 = tmp_path / "walk.mp4"
    seen = {}

    def body(ctx, app):
        app.scene.frames = 90
        ctx.menu_click(f"//{L.MAIN_MENU_BAR}/{L.MENU_FILE}/{L.MENU_EXPORT}")
        ctx.yield_(2)
        assert app.export_dialog.is_open
        d = app.export_dialog
        d.set_format(1)                                   # MP4 cannot be transparent: refused, as on the CLI
        ctx.item_input_value(f"{DIALOG}/{L.EXPORT_PATH}", str(mp4))
        ctx.item_click(f"{DIALOG}/Transparent{L.EXPORT_BACKGROUND.format(index=2)}")
        ctx.item_click(f"{DIALOG}/{L.BTN_EXPORT}")
        ctx.yield_(2)
        seen["mp4_error"] = d.error
        assert not mp4.exists()
        d.set_format(0)
        ctx.item_input_value(f"{DIALOG}/{L.EXPORT_PATH}", str(out))
        ctx.item_input_value(f"{DIALOG}/{L.EXPORT_WIDTH}", 480)
        ctx.item_input_value(f"{DIALOG}/{L.EXPORT_HEIGHT}", 360)
        for label in (L.EXPORT_SHOW_GRID, L.EXPORT_SHOW_PATH, L.EXPORT_SHOW_KEYFRAMES):
            ctx.item_click(f"{DIALOG}/{label}")      # untick: the object alone
        ctx.yield_()
        assert d.look().show == {"objects"} and d.look().transparent
        ctx.item_click(f"{DIALOG}/{L.BTN_EXPORT}")
        ctx.yield_(2)
        seen["running"] = d.job is not None
        if d.job is not None:
            seen["progress"] = d.job.progress
            screenshot(ctx, "export_dialog_running")    # (it may finish meanwhile: the CPUs are shared)
        for _ in range(400):
            if d.job is None:
                break
            ctx.yield_()
        ctx.yield_(2)
        screenshot(ctx, "export_dialog_done")
        seen["result"] = d.result
        seen["status"] = app.keyframes.status
        ctx.item_click(f"{DIALOG}/{L.BTN_EXPORT_CLOSE}")
        ctx.yield_(2)
        seen["closed"] = not app.export_dialog.is_open

    scene = load_scene(DEMO)
    app = run_app(body, tmp_path, scene=scene, filename=DEMO)
    assert not app.exceptions
    assert seen["mp4_error"].startswith("--background transparent: MP4")
    assert seen["running"] and 0 <= seen.get("progress", 0) < 1
    assert seen["result"].startswith(f"exported 90 frames (480x360) to {out}") and seen["status"] == seen["result"]
    assert seen["closed"]
    # the same bytes as the command line with the same choices
    scene.frames = 90
    scene_file = tmp_path / "scene90.json"
    scene.save(str(scene_file))
    cli = tmp_path / "cli.gif"
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    r = subprocess.run([sys.executable, "-m", "kfeditor", "render", str(scene_file), "-o", str(cli), "--size",
                        "480x360", "--show", "objects", "--background", "transparent", "--quiet"],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert out.read_bytes() == cli.read_bytes()
    with Image.open(out) as im:
        frames = [np.asarray(f.convert("RGBA")) for f in ImageSequence.Iterator(im)]
    assert len(frames) == 90 and frames[0][0, 0, 3] == 0 and (frames[5][..., 3] == 255).sum() > 200


def test_the_file_name_follows_the_format(tmp_path):
    from types import SimpleNamespace

    from kfeditor.ui.export_dialog import FORMATS, ExportDialog
    d = ExportDialog(SimpleNamespace(doc=SimpleNamespace(filename=str(tmp_path / "walk.json"))))
    d.path = d._default_path()
    assert d.path == str(tmp_path / "walk.gif") and FORMATS[d.format][1] == "gif"
    names = []
    for i in (2, 3, 1, 0):
        d.set_format(i)
        names.append(os.path.basename(d.path))
    assert names == ["walk_frames", "walk.png", "walk.mp4", "walk.gif"]
    d.path = str(tmp_path / "clip")                  # a name of the user's own keeps its stem
    d.set_format(3)
    assert d.path == str(tmp_path / "clip.png")
    d.show["grid"] = False
    d.background, d.color = 1, [1.0, 0.5, 0.0]
    look = d.look()
    assert look.show == {"path", "keyframes", "objects"} and look.background == (1.0, 128 / 255, 0.0, 1.0)
