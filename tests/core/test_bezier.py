"""kfeditor.core.curves.bezier, the one home of the cubic Bezier primitives: the
Bernstein basis, evaluation, derivatives, de Casteljau split and the
power-basis conversion agree with each other and with the power basis."""
import numpy as np
import pytest

from kfeditor.core.curves import bezier as B
from kfeditor.core.curves import catmull_rom as cr
from tests.tolerances import HUNDREDS_OF_ULPS, ROUND_OFF, TENS_OF_ULPS, ULPS

U = np.linspace(0.013, 0.987, 23)     # never exactly at an end or a join


def _random_cubics(n=5, seed=3):
    return np.random.default_rng(seed).normal(0, 10, (n, 4, 2))


def test_bernstein_is_a_partition_of_unity_with_the_binomial_weights():
    b = np.array(B.bernstein(U))
    assert np.allclose(b.sum(axis=0), 1.0, rtol=0, atol=ULPS)
    assert (b > 0).all()
    u = 0.3
    assert B.bernstein(u) == pytest.approx((0.7 ** 3, 3 * 0.49 * 0.3, 3 * 0.7 * 0.09, 0.027), rel=ULPS)


def test_points_values_and_derivatives_agree():
    c = _random_cubics()
    pts = B.cubic_points(c, U)
    for k in range(len(c)):
        for d in (0, 1):
            assert np.array_equal(B.cubic_value(c[k, :, d], U), pts[k, :, d])
    h = 1e-6
    fd = (B.cubic_points(c, U + h) - B.cubic_points(c, U - h)) / (2 * h)
    assert np.allclose(B.cubic_derivatives(c, U), fd, rtol=1e-7, atol=1e-6)


def test_split_is_the_same_curve_on_the_sub_interval():
    c = _random_cubics(1)[0]
    ua, ub = 0.21, 0.77
    sub = B.split(c, ua, ub)
    s = np.linspace(0.05, 0.95, 11)
    assert np.allclose(B.cubic_points(sub[None], s)[0], B.cubic_points(c[None], ua + s * (ub - ua))[0],
                       rtol=0, atol=ROUND_OFF)


def test_power_basis_conversion_is_exact_on_a_catmull_rom_path():
    P = np.array([[0, 0], [1, 2], [3, 3], [4, 0], [6, 1], [7, 4]], dtype=float)
    C = cr.segment_coefficients(P, 0.5)
    ctrl = B.bezier_from_coefficients(C)
    for k in range(len(C)):
        want = cr.evaluate(C[k], U)
        assert np.allclose(B.cubic_points(ctrl[k:k + 1], U)[0], want, rtol=0, atol=HUNDREDS_OF_ULPS)
    assert np.array_equal(ctrl[:, 0], P[1:-2]) and np.allclose(ctrl[:, 3], P[2:-1], rtol=0, atol=TENS_OF_ULPS)


def test_export_uses_the_core_primitives():
    from kfeditor.export import bezier as EB
    assert EB.cubic_points is B.cubic_points and EB.split is B.split
    assert not hasattr(cr, "bezier_from_coefficients")      # one home for the conversion
