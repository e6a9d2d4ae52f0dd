"""Numbers at the edges of float64 (issue 7, item 7): chords and speeds far
below 1e-154 (whose squares underflow), subnormal-sized paths, and the
behaviour as a control point moves onto its neighbour (SPEC section 1, "At
a cusp", last sentence; the convention is in kfeditor/core/curves/catmull_rom.py)."""
import math

import numpy as np
import pytest

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.curves.point_input import project_on_chords
from kfeditor.core.defaults import DEFAULT_PATH_POINTS
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from tests.tolerances import (
    ANGLE,
    DISTANCE_STATED,
    POSITION,
    POSITION_TIGHT,
    ROUND_OFF,
    TINY_REL,
    TINY_SUBNORMAL_REL,
    ULPS,
)

BASE = np.array(DEFAULT_PATH_POINTS, dtype=np.float64)
EASE = [[-0.2, 1.0], [0.0, 0.0], [1.0, 1.0], [1.2, 0.0]]
# Times well inside segments (never a join or a cusp).
TIMES = np.array([0.0, 0.137, 0.291, 0.4443, 0.6071, 0.7719, 0.913, 1.0])


def _chordal_near(eps, direction=(0.0, 1.0)):
    """A chordal path whose second keyframe sits ``eps`` from the first."""
    d = np.asarray(direction, dtype=np.float64)
    return MotionPath([[0, 0], [0, 0], list(d * eps), [100, 0], [200, 0], [200, 0]], 1.0)


# -- norms ----------------------------------------------------------------

def test_norm_xy_does_not_underflow_and_matches_sqrt_in_the_normal_range():
    x = np.array([3e-200, 0.0, 5e-324, 3.0, 1e-150, 123.456])
    y = np.array([4e-200, 0.0, 0.0, 4.0, 1e-150, -7.5])
    got = cr.norm_xy(x, y)
    assert got[0] == pytest.approx(5e-200, rel=ULPS)
    assert got[1] == 0.0 and got[2] == 5e-324
    assert got[4] == pytest.approx(math.sqrt(2) * 1e-150, rel=ULPS)
    # where the squares are ordinary floats: bit for bit the plain formula
    assert got[3] == 5.0 and got[5] == math.sqrt(123.456 ** 2 + 7.5 ** 2)
    assert cr.norms(np.stack([x, y], axis=-1)).tolist() == got.tolist()
    assert float(cr.norm_xy(3e-200, 4e-200)) == pytest.approx(5e-200, rel=ULPS)


# -- tiny scales ------------------------------------------------------------

def test_chordal_point_1e_170_from_its_neighbour_has_the_exact_length():
    """Was 200.0 (the 1e-170 chord squared to 0 and counted as coincident);
    the exact value is the limit of the same construction at ordinary
    distances (the chord's unit term is independent of its size)."""
    L = _chordal_near(1e-170).length
    assert L == pytest.approx(210.2031171666, rel=1e-10)
    near = [_chordal_near(e).length for e in (1e-3, 1e-6, 1e-9)]
    # converges linearly in eps towards the tiny-chord value
    assert abs(near[0] - L) > abs(near[1] - L) > abs(near[2] - L)
    assert abs(near[2] - L) < 1e-8 * L


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("scale", [1e-170, 1e-300, 1e-310, 2.0 ** -1040])
def test_a_scaled_scene_moves_like_the_original(alpha, scale):
    """Keyframes 1e-170 apart gave path_length 0; subnormal ones crashed."""
    ref = Scene(MotionPath(BASE, alpha), SpeedCurve(EASE))
    tiny = Scene(MotionPath(BASE * scale, alpha), SpeedCurve(EASE))
    L0, L = ref.path_length, tiny.path_length
    assert L > 0
    # the coordinates themselves carry less precision in the subnormal range
    rel = TINY_REL if scale >= 1e-300 else TINY_SUBNORMAL_REL
    assert L == pytest.approx(scale * L0, rel=rel)
    got = tiny.sample(TIMES) / scale
    assert np.abs(got - ref.sample(TIMES)).max() <= max(POSITION, rel) * L0
    diff = np.angle(np.exp(1j * (tiny.angle_at(TIMES) - ref.angle_at(TIMES))))
    assert np.abs(diff).max() < ANGLE
    np.testing.assert_allclose(tiny.distance_at(TIMES), ref.distance_at(TIMES), rtol=0, atol=DISTANCE_STATED)
    for _k, _t, d, xy, ang, vel in tiny.trace_chunks(frames=257):
        assert np.isfinite(xy).all() and np.isfinite(ang).all() and np.isfinite(d).all() and not np.isnan(vel).any()
    np.testing.assert_allclose(tiny.path.segment_lengths / scale, ref.path.segment_lengths, rtol=rel)
    np.testing.assert_allclose(tiny.path.cumulative_lengths / scale, ref.path.cumulative_lengths, rtol=rel)


def test_power_of_two_scale_gives_exactly_scaled_lengths():
    """A tiny path is measured scaled up by a power of two: exact, so a path
    scaled by 2**-700 has exactly 2**-700 times the length."""
    for alpha in (0.0, 0.5):
        a = MotionPath(BASE, alpha).length
        b = MotionPath(BASE * 2.0 ** -700, alpha).length
        assert b == math.ldexp(a, -700)


def test_edits_of_a_tiny_path_rebuild_consistently():
    """Partial rebuilds (a drag) on a tiny path, and a drag that makes it
    ordinary-sized again, agree with a path built from scratch."""
    s = 1e-310
    path = MotionPath(BASE * s, 0.5)
    assert path.length > 0
    path.move(3, BASE[3] * s + [7e-311, -2e-311])
    fresh = MotionPath(path.points.copy(), 0.5)
    assert path.length == pytest.approx(fresh.length, rel=ROUND_OFF)
    path.move(3, [250.0, 40.0])            # one point far away: ordinary size now
    fresh = MotionPath(path.points.copy(), 0.5)
    assert path.length == pytest.approx(fresh.length, rel=ROUND_OFF) and path.length > 200
    d = np.array([0.1, 0.37, 0.62, 0.9])
    np.testing.assert_allclose(path.position_at_distance(d), fresh.position_at_distance(d),
                               rtol=0, atol=POSITION_TIGHT * fresh.length)
    path.move(3, BASE[3] * s)                 # and back to tiny
    back = MotionPath(BASE * s, 0.5)
    assert path.length == pytest.approx(back.length, rel=ROUND_OFF)


def test_subnormal_chord_inside_an_ordinary_path_stays_finite():
    p = MotionPath([[0, 0], [0, 0], [0, 1e-310], [100, 0], [200, 0], [200, 0]], 1.0)
    assert p.length == pytest.approx(210.2031171666, rel=1e-10)
    s = np.array([0.0, 3e-311, 1e-310, 2e-310, 1.0, 50.0, p.length])
    pos = p.position_at_arclength(s)
    assert np.isfinite(pos).all()
    assert np.abs(pos[:4]).max() < 1e-300        # the first four are at the start


# -- hit testing -----------------------------------------------------------

def test_hit_testing_works_on_tiny_chords():
    A = np.array([[0.0, 0.0], [0.0, 0.0]])
    B = np.array([[1e-170, 0.0], [0.0, 0.0]])       # a tiny chord, and a zero one
    i, dist = project_on_chords(A, B, np.array([4e-171, 1e-171]))
    assert i == 0 and dist == pytest.approx(1e-171, rel=ROUND_OFF)
    s = 1e-170
    path = MotionPath(BASE * s)
    assert path.nearest_point_index(BASE[2] * s + [1e-172, 0], radius=1e-171) == 2
    assert path.nearest_point_index(BASE[2] * s + [1e-170, 0], radius=1e-171) is None
    # insert into the segment between keyframes 2 and 3 of the tiny path
    mid = 0.5 * (BASE[2] + BASE[3]) * s
    res = path.insert_nearest(mid)
    assert res.ok and res.index == 3


# -- moving a point onto its neighbour ------------------------------------

EPS = [1e-3, 1e-6, 1e-9, 1e-12, 1e-30, 1e-60, 1e-100, 1e-150]
# P[2] at the origin, so that P[2] + eps is exactly representable for every eps
P_NEAR = np.array([[-200.0, -90.0], [-80.0, -60.0], [0.0, 0.0], [90.0, -80.0], [180.0, -10.0], [250.0, -60.0]])


def _moved(alpha, direction, eps):
    P = P_NEAR.copy()
    P[3] = P[2] + np.asarray(direction, dtype=np.float64) * eps
    return Scene(MotionPath(P, alpha), SpeedCurve(EASE))


@pytest.mark.parametrize("alpha", [0.0, 0.5, 0.9])
@pytest.mark.parametrize("direction", [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0)], ids=["+x", "+y", "-x"])
def test_positions_and_length_are_continuous_as_a_point_moves_onto_its_neighbour(alpha, direction):
    """SPEC: continuous in the points for alpha < 1.  The gap shrinks like
    eps**(1 - alpha) (the size of the dropped term), so the value at
    coincidence is the limit from every direction."""
    at = _moved(alpha, direction, 0.0)
    L0 = at.path_length
    xy0 = at.sample(TIMES)
    gaps = []
    for eps in EPS:
        sc = _moved(alpha, direction, eps)
        gap = max(abs(sc.path_length - L0), float(np.abs(sc.sample(TIMES) - xy0).max()))
        gaps.append(gap)
        # bounded by the size of the term that vanishes at coincidence
        assert gap <= 50.0 * eps ** (1.0 - alpha) * L0 + POSITION_TIGHT * L0, (eps, gap)
    assert gaps[-1] <= POSITION_TIGHT * L0
    assert gaps[0] > gaps[-1]


def test_chordal_has_no_limit_and_coincidence_follows_the_convention():
    """alpha = 1: the limit depends on the direction of approach (documented);
    at coincidence the zero chord's terms are dropped, so the doubled
    keyframe has a zero tangent on both sides."""
    limits = [_moved(1.0, d, 1e-150).path_length for d in ((1, 0), (0, 1), (-1, 0))]
    at = _moved(1.0, (1, 0), 0.0)
    values = limits + [at.path_length]
    assert min(abs(a - b) for i, a in enumerate(values) for b in values[i + 1:]) > 1e-3
    # the limits themselves are well defined (converged at 1e-150)
    assert _moved(1.0, (0, 1), 1e-100).path_length == pytest.approx(limits[1], rel=ROUND_OFF)
    C = at.path.coefficients
    # segment 1 runs P[2] -> P[3] (length 0), segment 0 ends at P[2], segment 2 starts at P[3]
    assert np.all(C[1, 1:] == 0.0)
    tiny = 1e-12 * at.path_length                     # zero up to the rounding of the power basis
    assert np.abs(at.path.derivative(0, [1.0])).max() < tiny
    assert np.abs(at.path.derivative(2, [0.0])).max() < tiny


@pytest.mark.parametrize("alpha", [0.5, 1.0])
def test_tiny_but_not_zero_chord_is_not_coincidence(alpha):
    """The convention applies to exact zeros only: a chord of 1e-170 keeps its
    term (for alpha = 1 that is what changes the length)."""
    tiny = _moved(alpha, (0, 1), 1e-170).path_length
    ordinary = _moved(alpha, (0, 1), 1e-9).path_length
    assert tiny == pytest.approx(ordinary, rel=1e-6)
