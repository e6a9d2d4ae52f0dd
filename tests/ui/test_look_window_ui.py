"""The Look window (View > Object Look..., issue 22): kind, size, colour,
image and anchor, orientation; every change one undo step; a locked object
refuses.  Screenshots in test-artifacts/look_window_*.png."""
import numpy as np
from imgui_bundle import imgui
from PIL import Image

from kfeditor.core.scene.look import DEFAULT_ORIENT, DEFAULT_SPRITE, Sprite
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import key, needs_display, run_app, screenshot

pytestmark = needs_display
LW = f"//{L.WINDOW_LOOK}"


def pick_kind(ctx, kind):
    """Open the kind combo and click ``kind`` in its list."""
    ctx.set_ref(LW)
    ctx.combo_click(f"{L.LOOK_KIND}/{kind}")
    ctx.set_ref("")
    ctx.yield_()


def test_kind_orientation_and_undo(tmp_path):
    seen = {}

    def body(ctx, app):
        ctx.menu_click(f"//##MainMenuBar/{L.MENU_VIEW}/{L.MENU_LOOK}")
        ctx.yield_(2)
        assert app.look_window.open
        steps = len(app.doc.history.entries) if hasattr(app.doc.history, "entries") else None
        pick_kind(ctx, "arrow")
        ctx.yield_(2)
        seen["kind"] = app.scene.sprite.kind
        ctx.item_click(f"{LW}/{L.LOOK_UPRIGHT}")
        ctx.yield_(2)
        seen["upright"] = app.scene.orient.upright
        ctx.item_input_value(f"{LW}/{L.LOOK_OFFSET}", 45.0)
        ctx.yield_(2)
        seen["offset"] = app.scene.orient.offset
        ctx.item_click(f"{LW}/{L.LOOK_SCREEN_SIZE}")           # a size in scene units, as big as before
        ctx.yield_(2)
        seen["size"] = app.scene.sprite.size
        seen["px"] = app.scene.sprite.size * app.keyframes.canvas.view.px_per_unit
        app.playback.seek_frame(30)
        ctx.yield_(3)
        screenshot(ctx, "look_window_arrow")
        seen["steps"] = steps
        for _ in range(4):                                      # four changes, four undo steps
            key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
            ctx.yield_()
        seen["undone"] = (app.scene.sprite, app.scene.orient)

    run_app(body, tmp_path)
    assert seen["kind"] == "arrow" and seen["upright"] is False and seen["offset"] == 45.0
    assert seen["size"] is not None and abs(seen["px"] - 50.0) < 1e-6
    assert seen["undone"] == (DEFAULT_SPRITE, DEFAULT_ORIENT)


def test_colour_image_and_anchor(tmp_path):
    a = np.zeros((32, 64, 4), np.uint8)
    a[..., 2] = 255
    a[..., 3] = 255
    a[:, :8, :3] = (255, 255, 0)
    Image.fromarray(a, "RGBA").save(tmp_path / "logo.png")
    seen = {}

    def body(ctx, app):
        app.look_window.open = True
        ctx.yield_(2)
        pick_kind(ctx, "circle")
        ctx.yield_()
        app.look_window.apply(app, "colour", Sprite("circle", color=(1.0, 0.0, 0.0)))
        ctx.yield_()
        seen["color"] = app.scene.sprite.color
        ctx.item_click(f"{LW}/{L.LOOK_DEFAULT_COLOR}")
        ctx.yield_()
        seen["default"] = app.scene.sprite.color
        r = app.look_window.set_image(app, str(tmp_path / "logo.png"))
        ctx.yield_(3)
        seen["image"] = (bool(r), app.scene.sprite.kind, app.scene.sprite.image)
        ctx.item_input_value(f"{LW}/{L.LOOK_ANCHOR}/$$0", 0.0)  # the first of the two numbers
        ctx.yield_(2)
        seen["anchor"] = app.scene.sprite.anchor
        screenshot(ctx, "look_window_image")
        (tmp_path / "bad.png").write_text("not an image")
        seen["bad"] = bool(app.look_window.set_image(app, str(tmp_path / "bad.png")))
        seen["after_bad"] = app.scene.sprite.image

    run_app(body, tmp_path)
    assert seen["color"] == (1.0, 0.0, 0.0) and seen["default"] is None
    assert seen["image"][0] and seen["image"][1] == "image" and seen["image"][2].endswith("logo.png")
    assert seen["anchor"][0] == 0.0
    assert seen["bad"] is False and seen["after_bad"] == seen["image"][2]


def test_a_locked_object_refuses(tmp_path):
    seen = {}

    def body(ctx, app):
        app.scene.locked = True
        app.look_window.open = True
        ctx.yield_(2)
        r = app.look_window.apply(app, "make the object a square", Sprite("square"))
        seen["r"] = (bool(r), r.reason, app.scene.sprite)

    run_app(body, tmp_path)
    ok, reason, sprite = seen["r"]
    assert not ok and "locked" in reason and sprite == DEFAULT_SPRITE


def test_the_object_list_opens_the_look_of_the_active_object(tmp_path):
    from tests.ui.test_objects_ui import in_list
    seen = {}

    def body(ctx, app):
        in_list(ctx, L.OBJ_LOOK)
        ctx.yield_(2)
        seen["open"] = app.look_window.open
        pick_kind(ctx, "square")
        ctx.yield_()
        seen["kind"] = app.scene.sprite.kind
        screenshot(ctx, "look_window_from_object_list")

    run_app(body, tmp_path)
    assert seen == {"open": True, "kind": "square"}
