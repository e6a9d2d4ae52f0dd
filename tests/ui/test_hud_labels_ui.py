"""Issue 16 item 3: nothing the user reads is covered.  The Keyframes HUD,
after moving to the emptiest corner, covers no tick label (and stays clear
of them after undo); the Speed Curve HUD covers none of its axis labels;
the keyframe numbers on the Speed Curve's left edge thin out instead of
overlapping (about 35 keyframes wrote "35" over "34")."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene
from kfeditor.ui import canvas_text
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import click, key, needs_display, run_app, screenshot

pytestmark = needs_display


def overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def all_grid_labels(w):
    """Every grid label that would be written with no HUD at all."""
    cv = w.canvas
    return canvas_text.grid_labels(cv.rect, cv.view, cv.origin, cv.to_screen(w.curve().points),
                                     lambda s: imgui.calc_text_size(s).x, imgui.get_text_line_height())


def test_the_keyframes_hud_moves_off_the_points_and_covers_no_tick_label(tmp_path):
    seen = {}

    def body(ctx, app):
        kf = app.keyframes
        x0, y0, x1, y1 = kf.hud_rect
        click(ctx, kf, kf.canvas.to_world(np.array([(x0 + x1) / 2, (y0 + y1) / 2])))   # a keyframe under it
        ctx.yield_(3)
        for when in ("moved", "undone"):
            hud = kf.hud_rect
            drawn = kf.grid_label_rects
            seen[when] = (kf._hud_state.get("corner"), any(overlaps(hud, r) for r in drawn),
                          len(drawn), len(all_grid_labels(kf)))
            screenshot(ctx, f"hud_labels_keyframes_{when}")
            if when == "moved":
                key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
                ctx.yield_(3)

    run_app(body, tmp_path, tool="add")
    for when, (corner, covered, drawn, every) in seen.items():
        assert not covered, when
        assert drawn == every, (when, corner, drawn, every)          # no tick label left out for the HUD
    assert seen["moved"][0] != "top-left"                              # it did move


def test_speed_hud_covers_no_axis_label_and_keyframe_numbers_thin_out(tmp_path):
    k = np.arange(42, dtype=np.float64)
    pts = np.stack([k * 12.0, 40.0 * np.sin(k / 3.0)], axis=1)        # 40 keyframes
    scene = Scene(path=MotionPath(pts))
    seen = {}

    def body(ctx, app):
        sp = app.speed
        ctx.yield_(4)
        lh = imgui.get_text_line_height()
        ys = sorted(y for _, y, _ in sp.painter.guide_numbers)
        seen["numbers"] = len(ys)
        seen["closest"] = float(np.min(np.diff(ys))) if len(ys) > 1 else 1e9
        seen["lh"] = lh
        everything = [lab.rect for lab in sp._axes_layout([]).labels]
        seen["covered"] = [r for r in everything + list(sp.axis_label_rects) if overlaps(sp.hud_rect, r)]
        screenshot(ctx, "hud_labels_speed_40_keyframes")

    run_app(body, tmp_path, scene=scene)
    assert seen["numbers"] >= 5
    assert seen["closest"] >= seen["lh"] + 2 - COORD_ROUND_OFF, seen
    assert seen["covered"] == []
