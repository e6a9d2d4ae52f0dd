"""Wide-line triangulation and grid steps (no GL)."""
import math

import numpy as np
import pytest

from kfeditor.render.canvas_kinds import object_rotation as _rotation
from kfeditor.render.geometry import grid_steps, nice_step, stroke_strip
from kfeditor.render.geometry import merge_rects as _merge_rects
from tests.tolerances import COORD_ROUND_OFF, ROUND_OFF


def test_straight_line_has_the_width_in_pixels():
    s = stroke_strip([[0, 0], [10, 0], [20, 0]], (2.0, 2.0), width_px=4.0, feather_px=1.0)
    # 3 vertices -> 3 pairs; offsets are +-(w/2 + feather) across, plus square caps.
    assert s.shape == (6, 5)
    assert np.allclose(np.abs(s[:, 3]), 3.0)
    assert np.allclose(s[0, 2:4], [-2.0, 3.0]) and np.allclose(s[-1, 2:4], [2.0, -3.0])
    assert set(s[:, 4]) == {1.0, -1.0}


def test_world_positions_do_not_depend_on_scale():
    pts = np.array([[0, 0], [5, 3], [9, -2]], float)
    a = stroke_strip(pts, (1, 1), 3.0)
    b = stroke_strip(pts, (7, 7), 3.0)
    assert np.allclose(a[:, :2], b[:, :2])


def test_right_angle_mitre():
    s = stroke_strip([[0, 0], [10, 0], [10, 10]], (1, 1), 4.0, feather_px=0.0)
    assert np.allclose(np.abs(s[2, 2:4]), [2.0, 2.0])          # |mitre| = h * sqrt(2)


def test_cusp_is_bevelled_not_spiked():
    s = stroke_strip([[0, 0], [10, 0], [0, 0.001]], (1, 1), 4.0, feather_px=1.0, miter_limit=3.0)
    assert np.isfinite(s).all()
    assert np.abs(s[:, 2:4]).max() <= 3.0 * 1.0 + 2.0 + 1e-6  # never longer than limit * half width (+cap)
    assert len(s) == 8                                        # the cusp vertex emits two pairs


@pytest.mark.parametrize("pts", [np.zeros((0, 2)), [[1, 1]], [[1, 1], [1, 1]], [[0, 0], [np.nan, 1]]])
def test_degenerate_input_gives_no_strip(pts):
    assert stroke_strip(pts, (1, 1), 3.0).shape == (0, 5)


def test_duplicate_points_are_skipped():
    s = stroke_strip([[0, 0], [0, 0], [5, 0], [5, 0], [9, 0]], (1, 1), 2.0)
    assert len(s) == 6 and np.isfinite(s).all()


def test_closed_loop_repeats_the_first_pair():
    s = stroke_strip([[0, 0], [1, 0], [1, 1], [0, 1]], (10, 10), 2.0, closed=True)
    assert np.allclose(s[:2], s[-2:])


def test_non_uniform_scale_offsets_in_pixels():
    # Horizontal line in a view stretched 100x in x: offsets stay w/2 px in y.
    s = stroke_strip([[0, 0], [1, 0]], (500, 5), 6.0, feather_px=0.0)
    assert np.allclose(np.abs(s[:, 3]), 3.0)


def test_nice_step():
    assert nice_step(0.037) == 0.05
    assert nice_step(24) == 50
    assert nice_step(1.0) == 1.0
    assert nice_step(0) == 1.0 and nice_step(float("nan")) == 1.0
    for x in np.geomspace(1e-5, 1e5, 57):
        s = nice_step(x)
        assert x <= s * (1 + 1e-9) < 2.5 * x


def test_grid_steps_majors_are_nice():
    for scale in (0.01, 0.3, 1.0, 7.0, 600.0):
        step, every = grid_steps(scale)
        assert step * scale >= 24 - COORD_ROUND_OFF
        major = step * every
        mant = major / 10 ** math.floor(math.log10(major) + 1e-12)
        assert min(abs(mant - m) for m in (1, 2, 5, 10)) < COORD_ROUND_OFF


def test_merge_rects():
    assert _merge_rects([(0, 0, 10, 10), (5, 5, 20, 20), (50, 50, 60, 60)], 100, 100) == \
        [(0, 0, 20, 20), (50, 50, 60, 60)]
    assert _merge_rects([(-10, -10, 5, 5), (200, 200, 300, 300)], 100, 100) == [(0, 0, 5, 5)]


@pytest.mark.parametrize("angle", [0.0, 0.7, -1.2, 2.5, -2.9, math.pi])
def test_object_rotation_keeps_spout_along_heading_and_upright(angle):
    r = _rotation(angle)
    assert np.allclose(r @ [1, 0], [math.cos(angle), math.sin(angle)])
    assert (r @ [0, 1])[1] >= -1e-12          # never upside down


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_vertical_heading_is_never_mirrored_whatever_the_rounding(sign):
    # pi/2 as a double is below the true pi/2, so cos(pi/2) > 0 but the next
    # double up has cos < 0: one ulp of heading must not mirror the teapot.
    up = sign * math.pi / 2
    mats = [_rotation(np.nextafter(up, up + k)) for k in (-1.0, 0.0, 1.0)]
    mats += [_rotation(np.nextafter(np.nextafter(up, 9.0), 9.0)), _rotation(np.nextafter(np.nextafter(up, -9.0), -9.0))]
    for m in mats:
        assert np.allclose(m, mats[0], atol=ROUND_OFF)
        assert np.linalg.det(m) > 0           # a rotation, not mirrored
    # Clearly to the left of vertical it is mirrored (upright), as before.
    assert np.linalg.det(_rotation(up + sign * 1e-6)) < 0
