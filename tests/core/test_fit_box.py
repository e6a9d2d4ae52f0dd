"""The one view fit (kfeditor.core.view.fit_box): per-side margins, the
rules its callers choose (floor on the box's sides, scale limits, a viewport
that follows the box) and the exact results those callers relied on."""
import math

import numpy as np
import pytest

from kfeditor.core.view import Ortho2D, fit_box, margins_ltrb
from tests.tolerances import COORD_ROUND_OFF


def test_margins_are_one_number_or_four():
    assert margins_ltrb(7) == (7.0, 7.0, 7.0, 7.0)
    assert margins_ltrb((1, 2, 3, 4)) == (1.0, 2.0, 3.0, 4.0)
    with pytest.raises(ValueError, match="left, top, right, bottom"):
        margins_ltrb((1, 2, 3))


def test_per_side_margins_put_the_box_inside_them():
    v = Ortho2D(500, 300)
    v.fit(0.0, 0.0, 4.0, 2.0, margin_px=(10.0, 60.0, 90.0, 40.0), uniform=True)
    s = v.world_to_screen(np.array([[0.0, 0.0], [4.0, 2.0]]))
    # room 400 x 200 px: the box (4 x 2) fills it exactly, 100 px per unit
    assert v.scale[0] == v.scale[1] == 100.0
    assert np.allclose(s, [[10.0, 260.0], [410.0, 60.0]], rtol=0, atol=COORD_ROUND_OFF)


def test_equal_margins_give_the_box_centre_exactly():
    # the shift between viewport centre and room centre is (l - r) / 2 = 0 exactly
    for m in (0.0, 24.137, 1e3):
        f = fit_box((-3.1, 0.7, 2.9, 5.3), 801.3, 97.0, m)
        g = fit_box((-3.1, 0.7, 2.9, 5.3), 801.3, 97.0, (m, m, m, m))
        assert f == g and f.center == ((-3.1 + 2.9) / 2, (0.7 + 5.3) / 2)


def test_a_viewport_smaller_than_its_margins_keeps_the_box_centred_between_them():
    # a 40 px wide canvas with 56 px side margins: 1 px of room, centred
    v = Ortho2D(40, 300)
    v.fit(-0.3, 0.0, 1.3, 1.0, margin_px=(56.0, 66.0, 56.0, 56.0), uniform=False)
    sx, sy = v.world_to_screen(np.array([0.5, 0.5]))
    assert sx == pytest.approx(20.0) and 0.0 <= sy <= 300.0
    assert v.scale[0] == pytest.approx(1.0 / 1.6)


def test_floor_and_limits_versus_none():
    # the editor's rule: sides at least 1e-9, scale within [1e-6, 1e6]
    f = fit_box((5.0, 1.0, 5.0, 3.0), 400, 300, 50.0)
    assert f.scale == (100.0, 100.0)              # uniform: the 2-unit side limits
    g = fit_box((5.0, 1.0, 5.0, 1.0), 400, 300, 50.0)
    assert g.scale == (1e6, 1e6)                  # a point: clipped at the limit
    # Lottie's rule: a side of length 0 leaves the scale to the other, 1 for a point
    assert fit_box((5.0, 1.0, 5.0, 3.0), 400, 300, 50.0, min_extent=None, scale_limits=None).scale == (100.0, 100.0)
    assert fit_box((5.0, 1.0, 5.0, 1.0), 400, 300, 50.0, min_extent=None, scale_limits=None).scale == (1.0, 1.0)
    h = fit_box((0.0, 0.0, 1e-7, 1e-7), 400, 300, 50.0, min_extent=None, scale_limits=None)
    assert h.scale[0] == pytest.approx(2e9) and h.exp2 == 0


def test_a_subnormal_box_gets_a_power_of_two_exponent():
    tiny = 3e-320
    f = fit_box((0.0, 0.0, tiny, tiny / 2), 800, 600, 8.0, min_extent=None, scale_limits=None)
    assert f.exp2 > 0 and math.isfinite(f.scale[0])
    px = f.scale[0] * math.ldexp(tiny, f.exp2)     # the box's width on screen
    assert px == pytest.approx(784.0, rel=1e-9)


def test_a_viewport_that_follows_the_box():
    f = fit_box((1.0, -2.0, 5.0, 0.0), margins=0.5, scale=1.0)
    assert f.rect == (0.5, -2.5, 5.0, 3.0)
    assert (f.width, f.height) == (5.0, 3.0) and f.center == (3.0, -1.0)
    g = fit_box((0.0, 0.0, 2.0, 1.0), margins=(1.0, 2.0, 3.0, 4.0), scale=2.0)
    assert g.rect == (-0.5, -2.0, 4.0, 4.0)       # left 1 px, bottom 4 px at 2 px/unit
    with pytest.raises(ValueError):
        fit_box((0, 0, 1, 1), 100, 100, scale=1.0)
    with pytest.raises(ValueError):
        fit_box((0, 0, 1, 1))
