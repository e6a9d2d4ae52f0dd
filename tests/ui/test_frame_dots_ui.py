"""Issue 16 item 6: frame dots people can see.  They grow with the zoom
(within limits) and the ghosts toggle sits beside Dots (over the path and
under the keyframes: tests/render/test_frame_dots_layering.py)."""
from imgui_bundle import imgui

from kfeditor.render import style
from kfeditor.render.timing_marks import frame_dot_size
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import move_to, needs_display, run_app, screenshot

KW = f"//{L.KEYFRAMES_WINDOW}"


def test_frame_dot_size_follows_the_spacing_within_limits():
    assert frame_dot_size(1000.0, 1001) == style.FRAME_DOT_SIZE_PX          # 1 px apart: the smallest
    assert frame_dot_size(1000.0, 101) == style.FRAME_DOT_FILL * 10.0        # 10 px apart: grows
    assert frame_dot_size(1e6, 11) == style.FRAME_DOT_MAX_PX                 # far apart: the largest
    assert frame_dot_size(2000.0, 101, px=2.0) == 2.0 * frame_dot_size(1000.0, 101)   # HiDPI: twice


@needs_display
def test_dots_grow_with_the_zoom_and_ghosts_sit_beside_dots(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        tg = w.painter.renderer.timing_gl
        seen["fit"] = tg.dot_size
        move_to(ctx, w, app.scene.path.points[3])
        for _ in range(3):
            ctx.mouse_wheel(imgui.ImVec2(0, 2))                # zoom in about the cursor
            ctx.yield_()
        ctx.yield_(2)
        seen["in"] = tg.dot_size
        screenshot(ctx, "frame_dots_zoomed_in")
        for _ in range(10):
            ctx.mouse_wheel(imgui.ImVec2(0, -2))
            ctx.yield_()
        ctx.yield_(2)
        seen["out"] = tg.dot_size
        rects = {k: ctx.item_info(f"{KW}/{k}").rect_full for k in (L.CHK_FRAME_DOTS, L.CHK_GHOSTS, L.CHK_ARRIVALS)}
        seen["order"] = [(round(r.min.y), r.min.x) for r in rects.values()]
        ctx.item_click(f"{KW}/{L.CHK_GHOSTS}")
        ctx.yield_(2)
        seen["ghosts"] = w.painter.timing.ghosts

    run_app(body, tmp_path)
    assert style.FRAME_DOT_SIZE_PX <= seen["fit"] < seen["in"] <= style.FRAME_DOT_MAX_PX, seen
    assert seen["out"] == style.FRAME_DOT_SIZE_PX
    dots, ghosts, times = seen["order"]
    assert dots < ghosts < times                   # Dots, Ghosts, Times in reading order
    assert seen["ghosts"]
