"""Ortho2D: the world <-> screen mapping both canvases and the headless
renderer share (no GL, no window)."""
import numpy as np
import pytest

from kfeditor.core.view import Ortho2D
from tests.tolerances import COORD_ROUND_OFF


def test_center_maps_to_the_middle_and_y_points_up_on_screen_down():
    v = Ortho2D(200, 100, center=(10.0, 20.0), scale=(2.0, 4.0))
    assert np.allclose(v.world_to_screen((10.0, 20.0)), (100.0, 50.0))
    assert np.allclose(v.world_to_screen((11.0, 21.0)), (102.0, 46.0))     # +x right, +y up
    assert np.allclose(v.screen_to_world((0.0, 0.0)), (-40.0, 32.5))


def test_screen_to_world_inverts_world_to_screen_for_arrays():
    v = Ortho2D(640, 480, center=(-3.5, 7.25), scale=(1.7, 0.3))
    p = np.random.default_rng(1).uniform(-500, 500, (50, 2))
    assert v.world_to_screen(p).shape == (50, 2)
    assert np.allclose(v.screen_to_world(v.world_to_screen(p)), p, rtol=0, atol=COORD_ROUND_OFF)


def test_world_bounds_and_projection_agree():
    v = Ortho2D(300, 150, center=(5.0, -5.0), scale=(3.0, 1.5))
    xmin, ymin, xmax, ymax = v.world_bounds()
    assert (xmin, ymin, xmax, ymax) == pytest.approx((-45.0, -55.0, 55.0, 45.0))
    m = v.projection_matrix()
    corners = np.array([[xmin, ymin, 0, 1], [xmax, ymax, 0, 1]], dtype=np.float64)
    clip = corners @ m.T
    assert np.allclose(clip[:, :2], [[-1, -1], [1, 1]])


def test_zoom_keeps_the_point_under_the_cursor_and_is_clamped():
    v = Ortho2D(400, 300, center=(0.0, 0.0), scale=(1.0, 1.0))
    cursor = np.array([310.0, 40.0])
    before = v.screen_to_world(cursor)
    rev = v.revision
    v.zoom_at(cursor, 2.5)
    assert np.allclose(v.scale, (2.5, 2.5))
    assert np.allclose(v.screen_to_world(cursor), before)
    assert v.revision == rev + 1                       # density depends on the scale
    v.zoom_at(cursor, 1e30)
    assert np.all(v.scale == Ortho2D.MAX_SCALE)
    v.zoom_at(cursor, 1e-60)
    assert np.all(v.scale == Ortho2D.MIN_SCALE)


def test_zoom_along_one_axis_only():
    v = Ortho2D(400, 300, scale=(2.0, 3.0))
    v.zoom_at((200.0, 150.0), 2.0, axes=(True, False))
    assert np.allclose(v.scale, (4.0, 3.0))


def test_pan_moves_content_with_the_mouse_and_keeps_the_scale():
    v = Ortho2D(400, 300, scale=(2.0, 4.0))
    p = np.array([12.0, -7.0])
    s0 = v.world_to_screen(p)
    rev = v.revision
    v.pan_pixels(30.0, -10.0)
    assert np.allclose(v.world_to_screen(p), s0 + (30.0, -10.0))
    assert v.revision == rev                           # a pan rebuilds nothing


def test_fit_shows_the_box_inside_the_margin():
    v = Ortho2D(500, 300)
    v.fit(-10.0, -5.0, 30.0, 15.0, margin_px=50.0, uniform=True)
    s = v.world_to_screen(np.array([[-10.0, -5.0], [30.0, 15.0]]))
    assert s[:, 0].min() >= 50.0 - COORD_ROUND_OFF and s[:, 0].max() <= 450.0 + COORD_ROUND_OFF
    assert s[:, 1].min() >= 50.0 - COORD_ROUND_OFF and s[:, 1].max() <= 250.0 + COORD_ROUND_OFF
    assert v.scale[0] == v.scale[1] == pytest.approx(10.0)     # height limits: 200 px / 20 units
    assert np.allclose(v.center, (10.0, 5.0))


def test_fit_non_uniform_fills_both_axes():
    v = Ortho2D(500, 300)
    v.fit(0.0, 0.0, 1.0, 1.0, margin_px=50.0, uniform=False)
    assert np.allclose(v.scale, (400.0, 200.0))


def test_fit_points_gives_empty_and_single_point_sets_a_box():
    v = Ortho2D(300, 300)
    v.fit_points(np.zeros((0, 2)), margin_px=50.0, min_extent=100.0)
    assert np.allclose(v.center, (0.0, 0.0)) and v.scale[0] == pytest.approx(2.0)
    v.fit_points([[40.0, -20.0]], margin_px=50.0, min_extent=100.0)
    assert np.allclose(v.center, (40.0, -20.0)) and v.scale[0] == pytest.approx(2.0)


def test_resize_keeps_a_positive_size():
    v = Ortho2D()
    v.resize(0, -5)
    assert (v.width, v.height) == (1.0, 1.0)
    assert v.pixels_to_world_length(10.0) == pytest.approx(10.0 / v.scale[0])
    v2 = Ortho2D(scale=(3.0, 2.0))
    assert v2.px_per_unit == 2.0
