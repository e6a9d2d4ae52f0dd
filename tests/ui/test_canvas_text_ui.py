"""Canvas text in the running editor: Speed Curve axis labels at far zooms,
the Keyframes grid labels, the HUD never over a point, the empty-path hint,
and usable windows at 900x600."""
import itertools

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.scene.model import load_scene
from kfeditor.ui import canvas_text as cl
from kfeditor.ui.desktop import min_window_width
from tests.render.golden_cases import SCENES
from tests.ui.harness import click, needs_display, run_app, screenshot

pytestmark = needs_display


def _no_overlaps(rects):
    return all(not cl.overlaps(a, b) for a, b in itertools.combinations(rects, 2))


def test_speed_axis_labels_at_far_zooms_and_keyframes_grid_labels(tmp_path):
    seen = {}

    def body(ctx, app):
        sp, kf = app.speed, app.keyframes
        for zoom in (0.01, 1.0, 1000.0):
            sp.fit()
            v = sp.canvas.view
            v.zoom_at(v.world_to_screen(np.array([0.45, 0.45])), zoom)
            ctx.yield_(3)
            seen[zoom] = (list(sp.axis_label_rects), sp.axis_handle_rect, sp.canvas.rect)
            screenshot(ctx, f"canvas_text_speed_zoom_{zoom:g}")
        sp.fit()
        app.playback.seek_frame(app.playback.frames - 1)      # the playhead on t = 1
        ctx.yield_(3)
        seen["at_one"] = (list(sp.axis_label_rects), sp.axis_handle_rect)
        screenshot(ctx, "canvas_text_playhead_at_1")
        seen["grid"] = list(kf.grid_label_rects)

    run_app(body, tmp_path)
    for zoom in (0.01, 1.0, 1000.0):
        rects, handle, (x0, y0, x1, y1) = seen[zoom]
        assert rects and _no_overlaps(rects), zoom
        assert not any(cl.overlaps(r, handle) for r in rects)
        assert all(x0 <= r[0] and r[2] <= x1 and y0 <= r[1] and r[3] <= y1 for r in rects)
    assert len(seen[1000.0][0]) >= 4                  # zoomed in, labels do not vanish
    rects, handle = seen["at_one"]
    assert len(rects) >= len(seen[1.0][0]) - 1 and _no_overlaps(rects + [handle])
    assert len(seen["grid"]) >= 4 and _no_overlaps(seen["grid"])


def _points_under(rect, pts, pad=0.0):
    x0, y0, x1, y1 = rect
    return [p for p in pts if x0 - pad <= p[0] <= x1 + pad and y0 - pad <= p[1] <= y1 + pad]


def test_the_hud_never_covers_a_point(tmp_path):
    seen = {}

    def body(ctx, app):
        kf = app.keyframes
        x0, y0, x1, y1 = kf.hud_rect
        under = kf.canvas.to_world(np.array([(x0 + x1) / 2, (y0 + y1) / 2]))
        click(ctx, kf, under)                          # a keyframe right where the HUD was
        ctx.yield_(3)
        pts = kf.canvas.to_screen(kf.curve().points)
        seen["inserted"] = bool(np.any(np.linalg.norm(kf.curve().points - under, axis=1) < 2.0))
        seen["kf"] = _points_under(kf.hud_rect, pts)
        sp = app.speed
        seen["sp"] = _points_under(sp.hud_rect, sp.canvas.to_screen(sp.curve().points))
        screenshot(ctx, "canvas_text_hud_moved")

    run_app(body, tmp_path, tool="add")
    assert seen["inserted"]
    assert seen["kf"] == [] and seen["sp"] == []


def test_an_empty_path_says_click_to_add_a_keyframe(tmp_path):
    seen = {}

    def body(ctx, app):
        ctx.yield_(2)
        seen["empty"] = app.keyframes.empty_hint_shown
        screenshot(ctx, "canvas_text_empty_path")
        click(ctx, app.keyframes, (0.0, 0.0))
        ctx.yield_(2)
        seen["after"] = app.keyframes.empty_hint_shown

    scene = load_scene(str(SCENES / "empty.json"))
    assert scene.path.n_keyframes == 0
    run_app(body, tmp_path, scene=scene)
    assert seen["empty"] is True and seen["after"] is False


def test_small_window_keeps_both_canvases_usable(tmp_path):
    for size in ((900, 600), (1500, 860)):
        seen = {}

        def body(ctx, app, size=size, seen=seen):
            ctx.yield_(3)
            for w in app.windows():
                seen[w.title] = (w.canvas.rect, w.hud_rect)
            screenshot(ctx, f"canvas_text_window_{size[0]}x{size[1]}")

        run_app(body, tmp_path, window_size=size)
        for title, ((x0, y0, x1, y1), (h0, k0, h1, k1)) in seen.items():
            assert x1 - x0 >= min_window_width(size[0]) - 20, (size, title)
            assert y1 - y0 >= 200, (size, title)
            assert x0 <= h0 and h1 <= x1 and y0 <= k0 and k1 <= y1, (size, title)   # the HUD is not clipped


def test_a_layout_that_leaves_a_sliver_gets_the_default_back(tmp_path):
    seen = {}

    def body(ctx, app):
        ctx.yield_(3)
        # what a layout saved in a wide window does in a small one
        kf, sp = (imgui.internal.find_window_by_name(w.title) for w in app.windows())
        node, other = (imgui.internal.dock_builder_get_node(w.dock_id) for w in (kf, sp))
        width = node.size.x + other.size.x
        imgui.internal.dock_builder_set_node_size(node.id_, imgui.ImVec2(140, node.size.y))
        imgui.internal.dock_builder_set_node_size(other.id_, imgui.ImVec2(width - 140, node.size.y))
        ctx.yield_(3)
        seen["sliver"] = app.keyframes.canvas.rect[2] - app.keyframes.canvas.rect[0]
        app.layout_guard.checked_for = None           # as after the window was resized
        ctx.yield_(6)
        seen["after"] = app.keyframes.canvas.rect[2] - app.keyframes.canvas.rect[0]
        seen["resets"] = app.layout_guard.resets

    run_app(body, tmp_path, window_size=(900, 600))
    assert seen["sliver"] < 200
    assert seen["resets"] == 1 and seen["after"] >= min_window_width(900) - 20
