"""Canvas text without a window: axis and grid labels never overlap, at every
zoom; the readout's digits follow the pixel size; the HUD finds an empty corner."""
import itertools

import numpy as np
import pytest

from kfeditor.core.view import Ortho2D
from kfeditor.render.geometry import grid_steps
from kfeditor.ui import canvas_text as cl
from kfeditor.ui import timebar
from tests.tolerances import COORD_ROUND_OFF

LH = 13.0


def measure(s):
    return 7.0 * len(s)


def _speed_view(zoom, w=600, h=400, centre=(0.45, 0.45)):
    v = Ortho2D(w, h)
    v.fit(-0.35, -0.15, 1.35, 1.15, margin_px=40, uniform=False)
    v.zoom_at(v.world_to_screen(np.array(centre)), zoom)
    return v


def _axes(view, playhead_t=1.0, unit="normalized"):
    xmin, _, xmax, _ = view.world_bounds()
    ticks = timebar.time_ticks(unit, 120, 60.0, view.scale[0], xmin, xmax)
    x = float(view.world_to_screen(np.array([playhead_t, 0.0]))[0])
    return cl.speed_axes((0, 0, view.width, view.height), view, (0, 0), ticks, "time", x, measure, LH)


@pytest.mark.parametrize("zoom", [0.01, 1.0, 1000.0])
@pytest.mark.parametrize("unit", ["normalized", "frames", "seconds"])
def test_speed_axis_labels_never_overlap_and_exist_at_every_zoom(zoom, unit):
    for t in (0.0, 0.45, 1.0):                       # the playhead at the ends and between
        ax = _axes(_speed_view(zoom), t, unit)
        rects = [lab.rect for lab in ax.labels]
        assert rects, (zoom, unit)
        for a, b in itertools.combinations(rects, 2):
            assert not cl.overlaps(a, b), (zoom, unit, a, b)
        assert not any(cl.overlaps(r, ax.handle) for r in rects)
        assert all(0 <= r[0] and r[2] <= 600 and 0 <= r[1] and r[3] <= 400 for r in rects)


def test_playhead_at_one_keeps_the_one_tick_and_the_axis_name():
    ax = _axes(_speed_view(1.0), 1.0)
    texts = [lab.text for lab in ax.labels]
    assert "1.0" in texts and "time" in texts and "0.0" in texts


def test_zoomed_in_labels_stay_on_screen_and_have_enough_digits():
    ax = _axes(_speed_view(1000.0))
    texts = [lab.text for lab in ax.labels]
    on_time_row = [lab.text for lab in ax.labels if lab.y == ax.row_y and lab.text != "time"]
    on_distance = [lab.text for lab in ax.labels if lab.y != ax.row_y and lab.text not in ("time", "distance")]
    assert len(on_time_row) >= 2 and len(on_distance) >= 2
    for axis in (on_time_row, on_distance):          # no two ticks of an axis print the same number
        assert len(set(axis)) == len(axis)
    assert all(len(s.split(".")[-1]) >= 4 for s in texts if "." in s)


def test_readout_digits_follow_the_pixel_size():
    assert cl.readout((12.3456, -7.0), Ortho2D(100, 100, scale=(1.0, 1.0))) == "(12, -7)"
    assert cl.readout((0.123456, 0.5), Ortho2D(100, 100, scale=(400.0, 400.0))) == "(0.123, 0.500)"
    assert cl.readout((0.123456, 0.5), Ortho2D(100, 100, scale=(4e5, 40.0))) == "(0.123456, 0.50)"


def test_grid_labels_sit_on_grid_lines_and_keep_off_points():
    v = Ortho2D(500, 400, center=(0, 0), scale=(1.3, 1.3))
    pts = np.array([[3.0 + 10, 400 - LH], [0.0, 0.0]])      # one point right on a label's spot
    labels = cl.grid_labels((0, 0, 500, 400), v, (0, 0), pts, measure, LH)
    assert labels
    minor, _ = grid_steps(1.3)
    for a, b in itertools.combinations([lab.rect for lab in labels], 2):
        assert not cl.overlaps(a, b)
    for lab in labels:
        assert abs(float(lab.text) / minor - round(float(lab.text) / minor)) < COORD_ROUND_OFF
        x0, y0, x1, y1 = lab.rect
        d = np.hypot(np.clip(pts[:, 0], x0, x1) - pts[:, 0], np.clip(pts[:, 1], y0, y1) - pts[:, 1])
        assert d.min() >= cl.POINT_CLEAR_PX
    for zoom in (1e-3, 1.0, 1e4):                     # labels at every zoom
        v = Ortho2D(500, 400, center=(0, 0), scale=(zoom, zoom))
        assert len(cl.grid_labels((0, 0, 500, 400), v, (0, 0), np.zeros((0, 2)), measure, LH)) >= 2


def test_hud_goes_to_the_emptiest_corner_and_stays_there():
    rect, size = (0, 0, 400, 300), (150, 60)
    pts = np.array([[30.0, 30.0], [380.0, 20.0]])          # under both top corners
    corner, covered = cl.hud_corner(rect, size, pts, "top-left")
    assert corner.startswith("bottom") and covered == 0
    r = cl.corner_rect(rect, size, corner)
    assert cl.points_in(r, pts) == 0
    # once moved it stays, while its corner is empty
    assert cl.hud_corner(rect, size, pts, "top-left", current="bottom-right")[0] == "bottom-right"
