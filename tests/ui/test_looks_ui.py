"""The editor draws the object in its own look (issue 22): an image next
to the scene file, a red arrow; a missing image opens as a crossed box and
the editor says which file.  Screenshots in test-artifacts/looks_*.png."""
import json

import numpy as np
from PIL import Image

from kfeditor.core.scene.model import load_scene
from tests.ui.harness import needs_display, run_app, screenshot

pytestmark = needs_display

PATH = [[-380, -120], [-300, -150], [-150, 60], [0, -40], [140, 120], [300, 20], [360, -140]]


def _file(tmp_path, sprite, orient=None):
    obj = {"name": "logo", "path": {"points": PATH}, "sprite": sprite}
    if orient:
        obj["orient"] = orient
    p = tmp_path / "scene.json"
    p.write_text(json.dumps({"format": "kfeditor-scene", "version": 2, "objects": [obj]}))
    return p


def _shot(ctx, name):
    """The screenshot ``name`` (taken now) as an ``(H, W, 3)`` array."""
    from tests.ui.harness import ARTIFACTS
    screenshot(ctx, name)
    return np.asarray(Image.open(ARTIFACTS / f"{name}.png").convert("RGB")).astype(int)


def test_the_editor_draws_the_image_sprite(tmp_path):
    (tmp_path / "art").mkdir()
    a = np.zeros((40, 80, 4), np.uint8)
    a[..., 1] = 255
    a[..., 3] = 255
    Image.fromarray(a, "RGBA").save(tmp_path / "art" / "green.png")
    p = _file(tmp_path, {"kind": "image", "image": "art/green.png", "size": 120})
    seen = {}

    def body(ctx, app):
        ctx.yield_(3)
        img = _shot(ctx, "looks_image_sprite")
        seen["green"] = int(((img[..., 1] > 240) & (img[..., 0] < 40) & (img[..., 2] < 40)).sum())
        seen["uploads"] = app.keyframes.painter._renderer.sprite_painter().images.uploads

    run_app(body, tmp_path, scene=load_scene(p), filename=str(p))
    assert seen["green"] > 500 and seen["uploads"] == 1


def test_a_missing_image_is_a_crossed_box_and_said(tmp_path):
    p = _file(tmp_path, {"kind": "image", "image": "art/missing.png"})
    seen = {}

    def body(ctx, app):
        app.session.open_file(str(p))
        ctx.yield_(3)
        img = _shot(ctx, "looks_missing_image")
        seen["red"] = int(((np.abs(img[..., :3] - [199, 41, 41]).max(axis=2)) < 30).sum())
        seen["messages"] = list(app.messages)

    run_app(body, tmp_path)
    assert seen["red"] > 100                           # the box's outline and diagonals
    assert any("art/missing.png: no such image file" in m and "crossed box" in m for m in seen["messages"])


def test_a_red_arrow_follows_the_path(tmp_path):
    p = _file(tmp_path, {"kind": "arrow", "color": "#e02020"}, {"upright": False})
    seen = {}

    def body(ctx, app):
        app.playback.seek_frame(50)                    # between two keyframes, heading down-right
        ctx.yield_(3)
        img = _shot(ctx, "looks_red_arrow")
        seen["red"] = int((np.abs(img[..., :3] - [0xE0, 0x20, 0x20]).max(axis=2) <= 2).sum())

    run_app(body, tmp_path, scene=load_scene(p), filename=str(p))
    assert seen["red"] > 150
