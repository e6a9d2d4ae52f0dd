"""The exact Catmull-Rom -> cubic Bezier conversion the SVG export relies on
(``MotionPath.bezier_segments()``), checked against two textbook formulations
written here, the third-party ``splines`` package, and the core's own
evaluation; plus the pure helpers in ``kfeditor.export.bezier``."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kfeditor.core.curves.path import MotionPath
from kfeditor.export import bezier as B
from tests.tolerances import COORD_ROUND_OFF, HUNDREDS_OF_ULPS, ROUND_OFF, TENS_OF_ULPS

from .reference import barry_goldman, bezier_eval, hermite_bezier, reference_beziers

ALPHAS = (0.0, 0.25, 0.5, 1.0)
U = np.linspace(0.0, 1.0, 41)


def _random_points(seed, n=8, scale=300.0):
    return np.random.default_rng(seed).normal(size=(n, 2)) * scale


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("seed", range(5))
def test_textbook_formulations_agree(alpha, seed):
    P = _random_points(seed, 4)
    ctrl = hermite_bezier(*P, alpha)
    want = barry_goldman(*P, alpha, U)
    assert np.allclose(bezier_eval(ctrl, U), want, rtol=0, atol=COORD_ROUND_OFF * np.abs(P).max())


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("seed", range(5))
def test_core_bezier_segments_match_reference(alpha, seed):
    P = _random_points(seed)
    got = MotionPath(P, alpha).bezier_segments()
    assert got.shape == (len(P) - 3, 4, 2)
    assert np.allclose(got, reference_beziers(P, alpha), rtol=0, atol=1e-10 * np.abs(P).max())


@pytest.mark.parametrize("alpha", ALPHAS)
def test_core_bezier_segments_match_splines_package(alpha):
    splines = pytest.importorskip("splines")
    P = _random_points(11, 9)
    spl = splines.CatmullRom(P, alpha=alpha)  # its interior segments are ours
    g = np.asarray(spl.grid, dtype=np.float64)
    ctrl = MotionPath(P, alpha).bezier_segments()
    for k, c in enumerate(ctrl):
        t = g[k + 1] + U * (g[k + 2] - g[k + 1])
        assert np.allclose(bezier_eval(c, U), spl.evaluate(t), rtol=0, atol=COORD_ROUND_OFF * np.abs(P).max())


DEGENERATE = {
    "coincident-middle": [[0, 0], [10, 0], [10, 0], [20, 5], [30, 0]],
    "coincident-virtual": [[0, 0], [0, 0], [10, 10], [20, 0], [20, 0]],
    "all-coincident": [[5, 5]] * 6,
    "cusp": [[0, 0], [10, 0], [0, 0], [10, 0]],
    "loop": [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0], [100, 0], [100, 100]],
    "collinear-backtrack": [[0, 0], [10, 0], [20, 0], [5, 0], [30, 0]],
}


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_bezier_segments_equal_core_evaluation(name, alpha):
    p = MotionPath(DEGENERATE[name], alpha)
    ctrl = p.bezier_segments()
    assert np.isfinite(ctrl).all()
    for k, c in enumerate(ctrl):
        assert np.allclose(bezier_eval(c, U), p.evaluate(k, U), rtol=0, atol=COORD_ROUND_OFF)
    # consecutive segments join exactly at the keyframes
    P = np.asarray(DEGENERATE[name], dtype=np.float64)
    assert np.array_equal(ctrl[:, 0], P[1:-2]) and np.allclose(ctrl[:, 3], P[2:-1], rtol=0, atol=ROUND_OFF)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=4, max_size=9),
       st.sampled_from(ALPHAS))
def test_bezier_segments_equal_core_evaluation_property(pts, alpha):
    p = MotionPath(np.asarray(pts, dtype=np.float64) * 7.5, alpha)
    ctrl = p.bezier_segments()
    for k, c in enumerate(ctrl):
        assert np.allclose(bezier_eval(c, U), p.evaluate(k, U), rtol=0, atol=COORD_ROUND_OFF)


# -- kfeditor.export.bezier helpers ------------------------------------------

def test_cubic_points_and_lengths_closed_forms():
    line = np.array([[[0, 0], [1, 0], [2, 0], [3, 0]]], dtype=float)   # uniform speed 3
    assert np.allclose(B.cubic_points(line, U)[0, :, 0], 3 * U)
    # The quadrature weights are summed by BLAS (speed @ w), in an order that
    # differs between OpenBLAS kernels: measured 3 +- 6e-16 relative
    # (SkylakeX, Haswell, Sandybridge, ...).  1e-14 leaves room for others.
    assert B.cubic_lengths(line)[0] == pytest.approx(3.0, rel=TENS_OF_ULPS)
    # y = x^2 on [0, 1] as a cubic: controls (0,0), (1/3,0), (2/3,1/3), (1,1)
    par = np.array([[[0, 0], [1 / 3, 0], [2 / 3, 1 / 3], [1, 1]]])
    exact = (2 * np.sqrt(5) + np.arcsinh(2)) / 4
    assert B.cubic_lengths(par)[0] == pytest.approx(exact, rel=HUNDREDS_OF_ULPS)
    assert np.allclose(B.cubic_points(par, U)[0, :, 1], U ** 2)


def test_cubic_lengths_match_core_path_lengths():
    for alpha in ALPHAS:
        p = MotionPath(_random_points(3), alpha)
        assert np.allclose(B.cubic_lengths(p.bezier_segments()), p.segment_lengths, rtol=1e-9, atol=0)


def test_solve_ease_linear_and_known_curve():
    x = np.linspace(0, 1, 101)
    assert np.allclose(B.solve_ease(0, 0, 1, 1, x), x, atol=TENS_OF_ULPS)
    # symmetric ease: y(1 - x) = 1 - y(x)
    y = B.solve_ease(0.42, 0.0, 0.58, 1.0, x)
    assert np.allclose(y + y[::-1], 1.0, atol=ROUND_OFF)
    assert np.all(np.diff(y) >= 0)


def test_points_at_length_fraction_constant_speed():
    # a straight cubic with uneven parametrization: arc-length fractions are exact
    c = np.array([[0, 0], [0.1, 0], [0.2, 0], [10, 0]], dtype=float)
    f = np.linspace(0, 1, 33)
    got = B.points_at_length_fraction(c, f)
    assert np.allclose(got[:, 0], 10 * f, atol=1e-10) and np.all(got[:, 1] == 0)
    # a curved one: the length up to each returned point is that fraction
    c = np.array([[0, 0], [30, 80], [90, -40], [100, 30]], dtype=float)
    got = B.points_at_length_fraction(c, f)
    total = B.cubic_lengths(c[None])[0]
    dense = B.cubic_points(c[None], np.linspace(0, 1, 200001))[0]
    cum = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    nearest = np.array([np.argmin(np.linalg.norm(dense - g, axis=1)) for g in got])
    assert np.allclose(cum[nearest] / total, f, atol=2e-5)
