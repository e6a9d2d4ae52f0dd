"""Issue 16 item 2: a quiet insert preview.  Hovering where a click would
be refused shows a small grey note beside the cursor that covers no point
and no label (or nothing, where there is no such place); red text appears
only after a click."""
import numpy as np

from kfeditor.ui import tools
from kfeditor.ui.insert_preview import note_place
from tests.ui.harness import click, move_to, needs_display, run_app, screenshot
from tests.ui.test_editing_tools_ui import refused_nearest_spot

pytestmark = needs_display


def overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def point_rects(w, r):
    S = w.canvas.to_screen(w.curve().points)
    return [(x - r, y - r, x + r, y + r) for x, y in S]


def test_note_place_avoids_what_it_must_not_cover():
    rect = (0.0, 0.0, 400.0, 300.0)
    at = (200.0, 150.0)
    free = note_place(at, (100.0, 20.0), rect, [])
    assert free == (214.0, 164.0)                               # below-right of the cursor
    blocked = [(210.0, 160.0, 330.0, 190.0)]                    # something there: the next place
    p = note_place(at, (100.0, 20.0), rect, blocked)
    assert p is not None and not overlaps((p[0] - 4, p[1] - 3, p[0] + 104, p[1] + 23), blocked[0])
    assert note_place(at, (100.0, 20.0), rect, [rect]) is None  # everything covered: no note


def test_refusal_is_a_grey_note_that_covers_no_point_and_turns_red_after_a_click(tmp_path):
    def body(ctx, app):
        sw = app.speed
        # at start-up, the place the issue names: the old red box covered the point at (0.35, 0.3)
        move_to(ctx, sw, (0.5, 0.95))
        ctx.yield_(3)
        pv = sw.preview
        assert not pv.ok and pv.reason.startswith("cannot insert")
        assert pv.note_rect is not None and not pv.clicked_here()          # grey: only hovered
        assert not sw.status_is_error and not sw.status                        # nothing red, nothing said
        for r in point_rects(sw, 11.0):
            assert not overlaps(pv.note_rect, r)
        for r in getattr(sw, "axis_label_rects", []):
            assert not overlaps(pv.note_rect, r)
        assert not overlaps(pv.note_rect, sw.hud_rect)
        screenshot(ctx, "quiet_preview_speed_hover")
        click(ctx, sw, (0.5, 0.95))
        ctx.yield_()
        assert sw.status_is_error and sw.status.startswith("cannot insert")    # red after the click
        ctx.yield_(2)
        screenshot(ctx, "quiet_preview_speed_clicked")
        assert pv.clicked_here() and pv.note_rect is not None, (pv.key, pv.reason, pv.ok, sw.hover, sw.pending, sw.box)
        move_to(ctx, sw, (0.52, 0.96))
        ctx.yield_(2)
        assert not pv.clicked_here()                                         # moved on: grey again
        # Keyframes, Nearest mode: beyond every segment is refused
        w = app.keyframes
        w.insert_mode = "Nearest"
        spot = refused_nearest_spot(app.scene, w)
        move_to(ctx, w, spot)
        ctx.yield_(3)
        assert not w.preview.ok and w.preview.note_rect is not None
        for r in point_rects(w, 19.0) + [tuple(w.hud_rect)] + list(w.grid_label_rects):
            assert not overlaps(w.preview.note_rect, r)
        screenshot(ctx, "quiet_preview_path_hover")
    run_app(body, tmp_path, tool="add")


def test_no_preview_in_the_select_tool(tmp_path):
    def body(ctx, app):
        sw = app.speed
        assert sw.tool == tools.SELECT
        move_to(ctx, sw, (0.5, 0.95))
        ctx.yield_(3)
        assert sw.preview.key is None and sw.preview.note_rect is None
        move_to(ctx, app.keyframes, np.array([0.0, 250.0]))
        ctx.yield_(2)
        assert app.keyframes.preview.key is None
    run_app(body, tmp_path)
