"""Issue 16 item 5: the split between the two windows keeps its proportion
when the app window is resized (ImGui alone gave the whole change to the
Keyframes window: about 130 px wide at 900 x 600), and after the user moves
the splitter, the proportion they chose."""
import glfw
from imgui_bundle import glfw_utils, imgui

from tests.ui.harness import needs_display, run_app, screenshot

pytestmark = needs_display


def widths(app):
    kf, sp = (imgui.internal.find_window_by_name(w.title) for w in app.windows())
    return kf.size.x, sp.size.x


def resize(ctx, w, h):
    glfw.set_window_size(glfw_utils.glfw_window_hello_imgui(), w, h)
    ctx.yield_(8)


def test_split_keeps_its_proportion_on_resize(tmp_path):
    seen = {}

    def body(ctx, app):
        ctx.yield_(4)
        a, b = widths(app)
        seen["start"] = b / (a + b)
        resize(ctx, 900, 600)
        a, b = widths(app)
        seen["small"] = (a, b)
        seen["canvas"] = app.keyframes.canvas.rect[2] - app.keyframes.canvas.rect[0]
        screenshot(ctx, "split_resized_900x600")
        # the user drags the splitter: a third for the Speed Curve, then the window grows
        kf, sp = (imgui.internal.find_window_by_name(w.title) for w in app.windows())
        total = kf.size.x + sp.size.x
        imgui.internal.dock_builder_set_node_size(kf.dock_id, imgui.ImVec2(round(total * 2 / 3), kf.size.y))
        imgui.internal.dock_builder_set_node_size(sp.dock_id, imgui.ImVec2(total - round(total * 2 / 3), sp.size.y))
        ctx.yield_(6)
        a, b = widths(app)
        seen["dragged"] = b / (a + b)
        resize(ctx, 1400, 800)
        a, b = widths(app)
        seen["grown"] = b / (a + b)
        seen["applied"] = app.split_keeper.applied
        screenshot(ctx, "split_resized_1400x800")

    run_app(body, tmp_path, window_size=(1500, 860))
    assert abs(seen["start"] - 0.5) < 0.02
    a, b = seen["small"]
    assert abs(b / (a + b) - seen["start"]) < 0.02, str(seen)          # not a sliver: the same half
    assert seen["canvas"] > 380
    assert abs(seen["dragged"] - 1 / 3) < 0.02
    assert abs(seen["grown"] - seen["dragged"]) < 0.02, seen       # the user's proportion kept
    assert seen["applied"] >= 2
