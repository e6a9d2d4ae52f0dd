"""Dialogs are opaque: the canvases (blitted behind the whole GUI) must not
show through a pop-up's background, and a long error message wraps inside
the pop-up instead of running across the curves."""
import numpy as np
from imgui_bundle import imgui
from PIL import Image

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.popups import WRAP_PX
from tests.ui.harness import ARTIFACTS, needs_display, run_app, screenshot

pytestmark = needs_display
LONG_ERROR = ("walk.json: speed.points[2]: the curve from [0.5, 1.2] to [1, 1] goes down "
              "(distance must not decrease); speed.points[3]: the curve from [1, 1] to [0.9, 1.4] goes back in time")


def _window_rect(name):
    w = imgui.internal.find_window_by_name(name)
    assert w is not None and w.active, f"{name} is not open"
    return w.pos.x, w.pos.y, w.pos.x + w.size.x, w.pos.y + w.size.y


def _edge_strip(png, rect, title_h):
    """The pixels of a text-free strip just inside the pop-up's right border."""
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    x0, y0, x1, y1 = (int(round(v)) for v in rect)
    return img[y0 + int(title_h) + 3:y1 - 24, x1 - 6:x1 - 2]


def _check_opaque(ctx, name, shot):
    ctx.yield_(20)                           # the backdrop fades in over ~0.2 s
    rect = _window_rect(name)
    alpha = imgui.get_style().color_(imgui.Col_.popup_bg).w
    screenshot(ctx, shot)
    strip = _edge_strip(ARTIFACTS / f"{shot}.png", rect, imgui.get_frame_height())
    return rect, alpha, strip


def test_error_open_and_unsaved_dialogs_are_opaque_and_wrap(tmp_path):
    seen = {}

    def body(ctx, app):
        app.session.error_text = LONG_ERROR
        seen["error"] = _check_opaque(ctx, L.POPUP_ERROR, "dialogs_error_900x600")
        x0, _, _, y1 = app.keyframes.canvas.rect
        seen["canvas_px"] = np.asarray(Image.open(ARTIFACTS / "dialogs_error_900x600.png").convert("RGB"))[
            int(y1) - 6, int(x0) + 6].astype(int)
        ctx.item_click(f"//{L.POPUP_ERROR}/{L.BTN_OK}")
        ctx.yield_(2)
        app.open_dialog()
        seen["open"] = _check_opaque(ctx, L.FILE_DIALOG_OPEN, "dialogs_open_900x600")
        ctx.item_click(f"//{L.FILE_DIALOG_OPEN}/{L.FD_CANCEL}")
        ctx.yield_(2)
        app.scene.path.move(1, (5.0, 5.0))
        app.doc.commit("move")
        app.new()
        seen["unsaved"] = _check_opaque(ctx, L.POPUP_UNSAVED, "dialogs_unsaved_900x600")
        ctx.item_click(f"//{L.POPUP_UNSAVED}/{L.BTN_CANCEL}")
        ctx.yield_(2)

    run_app(body, tmp_path, window_size=(900, 600))
    assert seen.pop("canvas_px").max() < 180          # the paper-white canvas is dimmed behind the modal
    for name, (_rect, alpha, strip) in seen.items():
        assert alpha == 1.0, name
        # one flat colour: nothing of the canvases shows through
        assert strip.size and np.ptp(strip.reshape(-1, 3), axis=0).max() <= 2, name
    x0, _, x1, _ = seen["error"][0]
    assert x1 - x0 <= WRAP_PX + 40           # the long message wrapped
    assert x1 <= 900 and x0 >= 0


def test_dialog_over_the_default_size_window(tmp_path):
    seen = {}

    def body(ctx, app):
        app.session.error_text = LONG_ERROR
        seen["error"] = _check_opaque(ctx, L.POPUP_ERROR, "dialogs_error_default")
        ctx.item_click(f"//{L.POPUP_ERROR}/{L.BTN_OK}")
        ctx.yield_(2)

    run_app(body, tmp_path, window_size=(1500, 860))
    _rect, alpha, strip = seen["error"]
    assert alpha == 1.0 and np.ptp(strip.reshape(-1, 3), axis=0).max() <= 2
