"""Deep-zoom tessellation (issue 15 item 1): what is in view, not the zoom,
sets the cost; inside the view the polyline is as fine as at an ordinary zoom."""
import numpy as np
import pytest

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.scene.model import Scene


def wavy(n):
    t = np.linspace(0, 12 * np.pi, n + 2)
    return np.stack([np.linspace(-600, 600, n + 2), 200 * np.sin(t) + 40 * np.sin(7.3 * t)], axis=1)


def window_at(c, scale, w=1500, h=860):
    hw, hh = 1.5 * w / scale, 1.5 * h / scale
    return (c[0] - hw, c[1] - hh, c[0] + hw, c[1] + hh)


def inside(p, win):
    return (p[:, 0] >= win[0]) & (p[:, 0] <= win[2]) & (p[:, 1] >= win[1]) & (p[:, 1] <= win[3])


@pytest.mark.parametrize("points", [Scene.default().path.points, wavy(1000)], ids=["demo", "1000"])
@pytest.mark.parametrize("scale", [1e3, 1e5, 1e6])
def test_points_follow_the_visible_length_and_stay_fine(points, scale):
    from kfeditor.core.curves.path import MotionPath
    path = MotionPath(points)
    C = path.coefficients
    c = cr.evaluate(C[len(C) // 2], np.array([0.37]))[0]       # the view centred on the path
    win = window_at(c, scale)
    assert cr.needs_window(path.points, (scale, scale))
    pl = cr.visible_polyline(C, (scale, scale), win)
    # the same drawn six times finer: its length inside the window, in px, is the visible length
    fine = cr.visible_polyline(C, (scale, scale), win, piece_px=cr.VISIBLE_PIECE_PX / 6)
    seg_in = inside(fine[:-1], win) & inside(fine[1:], win)
    visible_px = float(np.hypot(*np.diff(fine, axis=0)[seg_in].T).sum() * scale)
    assert visible_px > 1000
    assert len(pl) <= len(C) + 1 + visible_px / (0.5 * cr.VISIBLE_PIECE_PX) + 64
    # ends of the segments in order, and inside the window no piece longer than a few px
    assert np.array_equal(pl[0], cr.evaluate(C[0], np.array([0.0]))[0])
    assert np.array_equal(pl[-1], cr.evaluate(C[-1], np.array([1.0]))[0])
    both = inside(pl[:-1], win) & inside(pl[1:], win)
    assert float(np.hypot(*np.diff(pl, axis=0)[both].T).max() * scale) <= cr.VISIBLE_PIECE_PX * (1 + 1e-9)
    # and within a fraction of a pixel of the curve there: each piece's midpoint vs the fine one
    mids = ((pl[:-1] + pl[1:])[both] / 2)[::7]
    near = fine[inside(fine, win)]
    gap = np.min(np.hypot(mids[:, None, 0] - near[None, :, 0], mids[:, None, 1] - near[None, :, 1]), axis=1)
    assert float(gap.max()) * scale <= 0.5


def test_ordinary_zoom_needs_no_window():
    P = Scene.default().path.points
    assert not cr.needs_window(P, (1.0, 1.0))
    assert not cr.needs_window(np.zeros((0, 2)), (1e6, 1e6))


def test_off_screen_segments_are_one_chord_each():
    from kfeditor.core.curves.path import MotionPath
    C = MotionPath(wavy(1000)).coefficients
    pl = cr.visible_polyline(C, (1e6, 1e6), (1e4, 1e4, 1e4 + 1, 1e4 + 1))   # far from the path
    assert len(pl) == len(C) + 1
