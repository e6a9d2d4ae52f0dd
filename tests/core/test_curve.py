"""Path and SpeedCurve both satisfy the Curve protocol the renderer and the
exporters use, and every member means the same on both."""
import numpy as np
import pytest

from kfeditor.core.curves.curve import Curve
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.timing.speed import SpeedCurve
from tests.tolerances import ROUND_OFF

PATH_POINTS = [[-40.0, 5.0], [0.0, 0.0], [30.0, 20.0], [70.0, -10.0], [90.0, 40.0], [120.0, 45.0]]
SPEED_POINTS = [[-0.3, -0.2], [0.0, 0.0], [0.4, 0.25], [1.0, 1.0], [1.3, 1.2]]


def curves():
    return [MotionPath(PATH_POINTS, alpha=0.5), SpeedCurve(SPEED_POINTS)]


@pytest.mark.parametrize("curve", curves(), ids=["path", "speed"])
def test_is_a_curve(curve):
    assert isinstance(curve, Curve)


@pytest.mark.parametrize("curve", curves(), ids=["path", "speed"])
def test_every_member_behaves_as_documented(curve):
    P = curve.points
    n = len(P)
    assert P.shape == (n, 2) and P.dtype == np.float64 and not P.flags.writeable
    assert curve.n_points == n and curve.n_segments == n - 3
    S = curve.n_segments
    C = curve.coefficients
    assert C.shape == (S, 4, 2)
    # each segment starts and ends at its interpolated control points
    k = np.arange(S)
    assert np.allclose(curve.evaluate(k, np.zeros(S)), P[1:-2], atol=ROUND_OFF)
    assert np.allclose(curve.evaluate(k, np.ones(S)), P[2:-1], atol=ROUND_OFF)
    assert np.allclose(curve.evaluate(0, [0.3]), C[0, 0] + 0.3 * C[0, 1] + 0.09 * C[0, 2] + 0.027 * C[0, 3])
    ppu = 40.0 if isinstance(curve, SpeedCurve) else 2.0
    counts = curve.subdivision_counts(ppu)
    assert counts.shape == (S,) and counts.dtype == np.int64 and (counts >= 1).all()
    assert (curve.subdivision_counts(ppu, cap=2) <= 2).all()
    line = curve.polyline(ppu)
    assert line.shape == (int(counts.sum()) + 1, 2)
    assert np.allclose(line[0], P[1]) and np.allclose(line[-1], P[-2])
    first = int(counts[0])
    assert np.allclose(line[1], curve.evaluate(0, [1.0 / first]))
    assert len(curve.polyline(ppu, cap=1)) == S + 1


@pytest.mark.parametrize("curve", curves(), ids=["path", "speed"])
def test_revision_counts_edits(curve):
    r = curve.revision
    assert isinstance(r, int)
    i = 2
    assert curve.move(i, curve.points[i] + (0.01, 0.005)).ok
    assert curve.revision > r


def test_a_scene_or_a_partial_curve_is_not_a_curve():
    from kfeditor.core.scene.model import Scene

    class NoPolyline:
        revision = 0
        points = np.zeros((0, 2))
        n_points = n_segments = 0
        coefficients = np.zeros((0, 4, 2))

        def evaluate(self, k, u):
            return np.zeros((1, 2))

        def subdivision_counts(self, px_per_unit, cap=512):
            return np.zeros(0, np.int64)

    assert not isinstance(Scene.default(), Curve)
    assert not isinstance(NoPolyline(), Curve)
