"""Keyframe arrival times and velocity (SPEC section 1, issue 9) against an
independent reference: exact rational arithmetic on the speed curve's
Catmull-Rom matrix (bisection to 2^-64 in u), Gauss-Legendre arc lengths
for the path, finite differences of the exact distance for velocity."""
import math
from fractions import Fraction

import numpy as np
import pytest

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.timing.arrivals import arrival_times, keyframe_distances, keyframe_times, velocity
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import invalid_segments
from tests.tolerances import (
    DISTANCE_STATED,
    FINITE_DIFF_REL,
    KEYFRAME_DISTANCE,
    KEYFRAME_RESIDUAL,
    KEYFRAME_SLOPE_MIN,
    KEYFRAME_TIME,
    RESIDUAL_SLOPE_MAX,
    ROUND_OFF,
    TENS_OF_ULPS,
    ULPS,
)

from .reference import dev, ev, exact_distance, exact_poly, exact_root, seg_lengths

EASE = [[-0.2, 1], [0, 0], [1, 1], [1.2, 0]]
VERTICAL_ENDS = [[1, -1], [0, 0], [1, 1], [0, 2]]        # x = 3u^2 - 2u^3, y = u
VERTICAL_MIDDLE = [[-5, -1], [0, 0], [1, 1], [6, 2]]     # x' = 12 (u - 1/2)^2, y = u
# x' and y' share a double root at u = 1/2 on segment 0: slope 1/2 throughout.
CUSP_MIDDLE = [[-0.625, -0.3125], [0, 0], [0.125, 0.0625], [0.75, 0.375], [1, 1], [1.25, 1.5]]
FLAT_MIDDLE = [[-1, -5], [0, 0], [1, 1], [2, 6]]         # x = u, y' = 12 (u - 1/2)^2: a pause at t = 1/2
CUBIC_START = [[1, 1], [0, 0], [1, 1], [6, 6]]           # x = y = u^3: no quadratic part at u = 0

# -- the exact reference ---------------------------------------------------------------

def bisect(c, target):
    """The u in [0, 1] with ev(c, u) == target, for non-decreasing c."""
    return exact_root(c, target)


def exact_arrival(S, d):
    """(exact time as a Fraction, distance slope there) for distance d."""
    Y = [Fraction(float(p[1])) for p in S[1:-1]]
    d = Fraction(float(d))
    k = max(i for i in range(len(Y) - 1) if Y[i] <= d)
    u = bisect(exact_poly(S, k, 1), d)
    cx, cy = exact_poly(S, k, 0), exact_poly(S, k, 1)
    xp, yp = dev(cx, u), dev(cy, u)
    return ev(cx, u), (math.inf if xp == 0 else float(yp / xp))


def random_valid_curves(n, seed):
    """Random speed curves accepted by the exact validity test, some with a
    distance slope that vanishes at an end (an ease)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        m = int(rng.integers(4, 9))
        inner = np.sort(rng.uniform(0.05, 0.95, (m - 4, 2)), axis=0)
        S = np.vstack([[0, 0], [0, 0], inner, [1, 1], [1, 1]]).astype(float)
        S[0] = S[1] - (S[2] - S[1]) * rng.uniform(0.2, 1.5, 2)
        S[-1] = S[-2] + (S[-2] - S[-3]) * rng.uniform(0.2, 1.5, 2)
        if rng.random() < 0.3:
            S[0, 1] = S[2, 1]          # distance slope exactly 0 at t = 0
        if rng.random() < 0.3:
            S[-1, 1] = S[-3, 1]        # ... and at t = 1
        if not invalid_segments(S):
            out.append(S)
    return out


CURVES = [np.array(c, dtype=float) for c in
          (DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS, EASE, VERTICAL_ENDS, VERTICAL_MIDDLE, CUSP_MIDDLE,
           FLAT_MIDDLE, CUBIC_START)]\
    + random_valid_curves(14, seed=9)


def test_reference_matches_the_code_polynomials():
    S = CURVES[9]
    C = SpeedCurve(S).coefficients
    for k in range(len(S) - 3):
        for j in range(2):
            assert np.allclose([float(v) for v in exact_poly(S, k, j)], C[k, :, j], rtol=0, atol=ULPS)


# -- keyframe distances --------------------------------------------------------------------


def walk(n, seed, turn):
    rng = np.random.default_rng(seed)
    ang = np.cumsum(rng.normal(0, turn, n))
    step = rng.uniform(10, 40, n)
    return np.cumsum(np.stack([np.cos(ang) * step, np.sin(ang) * step], 1), 0)


def _paths():
    loop = walk(12, 3, 1.6)                      # tight turns: loops and cusps
    dup = walk(9, 4, 0.4)
    dup = np.insert(dup, [3, 3, 6], dup[[3, 3, 6]], axis=0)   # coincident keyframes
    flat = np.array([[0, 0], [5, 5], [5, 5], [5, 5], [5, 5], [9, 1], [12, 0]], float)  # a zero-length segment
    return [(np.array(DEFAULT_PATH_POINTS, float), 0.0), (walk(10, 1, 0.35), 0.5), (loop, 0.0), (loop, 1.0),
            (dup, 0.0), (dup, 0.5), (flat, 0.0)]


@pytest.mark.parametrize("P, alpha", _paths())
def test_keyframe_distances_match_quadrature(P, alpha):
    path = MotionPath(P, alpha)
    d = keyframe_distances(path)
    lengths = seg_lengths(cr.segment_coefficients(P, alpha))
    ref = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()
    assert d.shape == (path.n_keyframes,)
    assert d[0] == 0.0 and d[-1] == 1.0
    assert np.all(np.diff(d) >= 0)
    assert np.abs(d - ref).max() <= KEYFRAME_DISTANCE
    # Keyframes joined by a zero-length segment share one distance, hence
    # one arrival time, exactly.
    same = np.flatnonzero(lengths == 0.0)
    t = keyframe_times(path, SpeedCurve(DEMO_SPEED_POINTS))
    assert np.array_equal(t[same], t[same + 1])
    assert np.all(np.diff(t) >= 0)


def test_edge_cases():
    speed = SpeedCurve(EASE)
    empty = MotionPath()
    assert keyframe_distances(empty).shape == (0,) and keyframe_times(empty, speed).shape == (0,)
    one = MotionPath([[1, 2], [3, 4], [5, 6]])
    assert keyframe_distances(one).tolist() == [0.0]
    assert keyframe_times(one, speed).tolist() == [0.0]
    same = MotionPath([[3, 3]] * 6)                     # four keyframes on one spot: length 0
    assert same.length == 0.0
    assert keyframe_times(same, speed).tolist() == [0.0] * 4
    two = MotionPath([[-1, 0], [0, 0], [10, 0], [11, 0]])
    assert keyframe_times(two, speed).tolist() == [0.0, 1.0]
    assert arrival_times(speed, []).shape == (0,)


def test_first_and_last_exactly():
    P = walk(30, 8, 0.5)
    for S in CURVES:
        t = keyframe_times(MotionPath(P), SpeedCurve(S))
        assert t[0] == 0.0 and t[-1] == 1.0
        assert arrival_times(SpeedCurve(S), [0.0, 1.0]).tolist() == [0.0, 1.0]


# -- arrival times -------------------------------------------------------------------------


_WORST = {"residual": 0.0, "time": 0.0}


def _ulp(x):
    return math.ulp(max(abs(x), 1e-300))


@pytest.mark.parametrize("index", range(len(CURVES)))
def test_arrival_times_against_exact(index):
    S = CURVES[index]
    speed = SpeedCurve(S)
    rng = np.random.default_rng(index)
    d = np.concatenate([rng.random(40), rng.random(6) * 1e-6, 1 - rng.random(6) * 1e-6, S[2:-2, 1],
                        0.5 + (rng.random(6) - 0.5) * 1e-4])
    t = arrival_times(speed, d)
    for di, ti in zip(d, t):
        t_exact, slope = exact_arrival(S, di)
        residual = abs(float(exact_distance(S, ti) - Fraction(float(di))))
        err = abs(float(Fraction(float(ti)) - t_exact))
        if slope <= RESIDUAL_SLOPE_MAX:
            assert residual <= KEYFRAME_RESIDUAL, (di, ti, residual)
        else:
            # Nearly vertical: rounding t to a float moves the distance by
            # slope * ulp; t is then as close to the exact time as a float gets.
            assert residual <= KEYFRAME_RESIDUAL or err <= 4 * _ulp(ti), (di, ti, residual, err)
        if slope >= KEYFRAME_SLOPE_MIN:
            assert err <= KEYFRAME_TIME, (di, ti, err, slope)
        _WORST["residual"] = max(_WORST["residual"], residual if slope <= RESIDUAL_SLOPE_MAX else 0.0)
        _WORST["time"] = max(_WORST["time"], err if slope >= KEYFRAME_SLOPE_MIN else 0.0)
    # A control point's distance gives its time exactly.
    assert np.array_equal(arrival_times(speed, S[1:-1, 1]), S[1:-1, 0])
    print(f"max |distance(t_i) - d_i| = {_WORST['residual']:.2e} (slope <= 1e3), "
          f"max |t_i - t*| = {_WORST['time']:.2e} (slope >= 1e-3), so far (-s shows it)")


def test_order_nan_and_clipping():
    speed = SpeedCurve(DEMO_SPEED_POINTS)
    rng = np.random.default_rng(3)
    d = np.sort(rng.random(5000))              # sorted: the merge search
    p = rng.permutation(len(d))                # shuffled: the binary search
    assert np.array_equal(arrival_times(speed, d)[p], arrival_times(speed, d[p]))
    out = arrival_times(speed, [np.nan, -0.5, 1.5, 0.5])
    assert np.isnan(out[0]) and out[1] == 0.0 and out[2] == 1.0
    assert abs(speed.distance_at(out[3:])[0] - 0.5) <= DISTANCE_STATED


def test_large_path_residuals():
    path = MotionPath(walk(10_002, 2, 0.35))
    for S in (DEMO_SPEED_POINTS, EASE, CUBIC_START, CURVES[11]):
        speed = SpeedCurve(S)
        d = keyframe_distances(path)
        t = keyframe_times(path, speed)
        assert np.array_equal(t, arrival_times(speed, d))
        assert np.abs(speed.distance_at(t) - d).max() <= KEYFRAME_RESIDUAL
        assert np.all(np.diff(t) >= 0)


# -- locate ----------------------------------------------------------------------------------


def test_locate_is_where_distance_at_evaluates():
    for S in (DEMO_SPEED_POINTS, VERTICAL_ENDS, CURVES[12]):
        speed = SpeedCurve(S)
        t = np.concatenate([np.random.default_rng(1).random(500), speed.points[1:-1, 0]])
        k, u = speed.locate(t)
        xy = speed.evaluate(k, u)
        assert np.abs(xy[:, 0] - t).max() <= ROUND_OFF       # distance_at's own solve tolerance
        assert np.abs(xy[:, 1] - speed.distance_at(t)).max() <= DISTANCE_STATED
        knots = speed.points[1:-1, 0]
        kk, uk = speed.locate(knots)
        # At a knot: the segment starting there (the last one at t == 1), u exact.
        assert kk.tolist() == list(range(len(knots) - 1)) + [len(knots) - 2]
        assert uk.tolist() == [0.0] * (len(knots) - 1) + [1.0]
    k, u = SpeedCurve().locate([np.nan])
    assert np.isnan(u[0])


def test_distance_and_locate_is_both_calls_bit_for_bit():
    rng = np.random.default_rng(4)
    for S in (DEMO_SPEED_POINTS, VERTICAL_ENDS, CURVES[12]):
        speed = SpeedCurve(S)
        big = np.arange(600_000) / 599_999.0            # several chunks (threads)
        for t in (np.concatenate([rng.random(500), speed.points[1:-1, 0], [0.0, 1.0, np.nan, -1.0, 2.0]]), big):
            d, k, u = speed.distance_and_locate(t)
            k2, u2 = speed.locate(t)
            assert np.array_equal(d, speed.distance_at(t), equal_nan=True)
            assert np.array_equal(k, k2) and np.array_equal(u, u2, equal_nan=True)
            assert np.array_equal(velocity(L, speed, t, FRAMES, FPS, located=(k, u)),
                                  velocity(L, speed, t, FRAMES, FPS), equal_nan=True)


# -- velocity --------------------------------------------------------------------------------

L, FRAMES, FPS = 250.0, 121, 30.0
SCALE = L * FPS / (FRAMES - 1)


def test_velocity_is_infinite_where_time_stands_still():
    v = velocity(L, SpeedCurve(VERTICAL_ENDS), [0.0, 1.0, 0.5, 0.25], FRAMES, FPS)
    assert v[0] == math.inf and v[1] == math.inf
    # x = 3u^2 - 2u^3, y = u: distance' = 1 / (6 u (1 - u)).
    for t, vi in zip([0.5, 0.25], v[2:]):
        u = float(bisect(exact_poly(VERTICAL_ENDS, 0, 0), Fraction(t)))
        assert vi == pytest.approx(SCALE / (6 * u * (1 - u)), rel=ROUND_OFF)
    v = velocity(L, SpeedCurve(VERTICAL_MIDDLE), [0.5, 0.5 + 1e-6, 0.5 - 1e-3], FRAMES, FPS)
    assert v[0] == math.inf                     # x(1/2) == 1/2 exactly, x'(1/2) == 0 < y'
    for t, vi in zip([0.5 + 1e-6, 0.5 - 1e-3], v[1:]):
        # t - 1/2 = 4 (u - 1/2)^3, distance' = 1 / (12 (u - 1/2)^2).
        w = math.copysign(abs((t - 0.5) / 4) ** (1 / 3), t - 0.5)
        assert vi == pytest.approx(SCALE / (12 * w * w), rel=1e-6)


@pytest.mark.parametrize("S, t, limit", [
    ([[1, 1], [0, 0], [1, 1], [2, 4]], 0.0, 0.5),      # x' = y' = 0 at u = 0: y''/x'' = 2 / 4
    ([[-1, 1], [0, 0], [1, 1], [0, 0]], 1.0, 1.5),     # ... at u = 1: y''/x'' = -6 / -4
    ([[1, 1], [0, 0], [1, 1], [6, 6]], 0.0, 1.0),      # x = y = u^3: third order
    (CUSP_MIDDLE, 0.0625, 0.5),                        # common double root inside a segment
])
def test_velocity_limit_where_both_derivatives_vanish(S, t, limit):
    speed = SpeedCurve(S)
    assert invalid_segments(np.array(S, float)) == []
    assert velocity(L, speed, [t], FRAMES, FPS)[0] == pytest.approx(limit * SCALE, rel=ULPS)
    # The limit is the limit: finite differences of the exact distance nearby.
    h = 1e-13                      # the slope drifts like sqrt(h) off an end
    a, b = (max(t - h, 0.0), t) if t > 0.5 else (t, t + h)
    slope = float((exact_distance(S, b) - exact_distance(S, a)) / (Fraction(b) - Fraction(a)))
    assert slope == pytest.approx(limit, rel=1e-5)


def test_velocity_on_a_common_double_root_stays_exact_nearby():
    speed = SpeedCurve(CUSP_MIDDLE)
    t = 0.0625 + np.array([-1e-9, -1e-12, 1e-15, 1e-6, 0.01, -0.05])
    assert np.abs(velocity(L, speed, t, FRAMES, FPS) / SCALE - 0.5).max() <= ROUND_OFF


@pytest.mark.parametrize("index", range(len(CURVES)))
def test_velocity_against_finite_differences(index):
    S = CURVES[index]
    speed = SpeedCurve(S)
    rng = np.random.default_rng(100 + index)
    T = S[1:-1, 0]
    h = 1e-4
    ts = [t for t in rng.uniform(0.01, 0.99, 40) if np.abs(T - t).min() > 4 * h][:8]
    v = velocity(L, speed, ts, FRAMES, FPS)
    for t, vi in zip(ts, v):
        def D(x):
            return exact_distance(S, x)

        def central(hh, t=t):   # called in this iteration only: t bound for clarity
            return (D(t + hh) - D(t - hh)) / (Fraction(t + hh) - Fraction(t - hh))
        fd = float((4 * central(h / 2) - central(h)) / 3)       # Richardson: O(h^4)
        _, slope = exact_arrival(S, float(D(t)))
        if slope > 1e3:
            continue                                             # near vertical: no finite difference
        assert abs(vi / SCALE - fd) <= FINITE_DIFF_REL * max(1.0, abs(fd)), (t, vi / SCALE, fd)


def test_velocity_edges_and_bad_input():
    speed = SpeedCurve(EASE)
    assert velocity(0.0, SpeedCurve(VERTICAL_ENDS), [0.0, 0.3, 1.0], FRAMES, FPS).tolist() == [0.0] * 3
    out = velocity(L, speed, [np.nan, 0.0, 1.0, -1.0, 0.5], FRAMES, FPS)
    assert np.isnan(out[0])
    assert out[1] == 0.0 and out[2] == 0.0 and out[3] == 0.0      # the ease-in-out stands still at its ends
    # At u = 1/2: x = 0.6 u + 1.2 u^2 - 0.8 u^3 = 1/2, x' = 1.2; y = 3u^2 - 2u^3, y' = 1.5.
    assert out[4] == pytest.approx(SCALE * 1.5 / 1.2, rel=TENS_OF_ULPS)
    for frames, fps, msg in [(1, 30.0, "frames"), (2.5, 30.0, "frames"), (True, 30.0, "frames"),
                             (10, 0.0, "fps"), (10, math.nan, "fps")]:
        with pytest.raises(ValueError, match=msg):
            velocity(L, speed, [0.5], frames, fps)
    with pytest.raises(ValueError, match="path_length"):
        velocity(-1.0, speed, [0.5], 10, 30.0)
