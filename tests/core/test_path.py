"""Path mathematics: closed forms, an independent arc-length reference,
edge cases (loops, cusps, coincident points, 1/2/10,000 keyframes)."""
import math

import numpy as np
import pytest

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.path import MotionPath
from tests.core import reference as ref
from tests.tolerances import ARC_ROW, COORD_ROUND_OFF, HEADING_FINITE_DIFF, POSITION_TIGHT, ROUND_OFF


def rng_for(name: str) -> np.random.Generator:
    """Each test's own seeded generator: a test sees the same data alone
    (``-k``) as in the whole run."""
    return np.random.default_rng(sum(map(ord, name)) + 12345)


def walk(n, rng, turn=0.5):
    ang = np.cumsum(rng.normal(0, turn, n))
    step = rng.uniform(10, 40, n)
    return np.cumsum(np.stack([np.cos(ang) * step, np.sin(ang) * step], 1), 0)


def test_uniform_matches_closed_form_matrix():
    P = rng_for("closed form").normal(0, 50, (7, 2))
    C = cr.segment_coefficients(P, 0.0)
    M = 0.5 * np.array([[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]])
    for k in range(len(C)):
        G = P[k:k + 4]
        for u in np.linspace(0, 1, 9):
            expected = np.array([1, u, u * u, u ** 3]) @ M @ G
            assert np.allclose(cr.evaluate(C[k], np.array([u]))[0], expected, atol=ROUND_OFF)


@pytest.mark.parametrize("alpha", [0.0, 0.25, 0.5, 1.0])
def test_interpolates_keyframes_and_bezier_is_exact(alpha):
    P = walk(12, rng_for("test_interpolates_keyframes_and_bezier_is_exact"))
    path = MotionPath(P, alpha)
    C = path.coefficients
    assert np.allclose(path.evaluate(np.arange(len(C)), np.zeros(len(C))), P[1:-2])
    assert np.allclose(path.evaluate(np.arange(len(C)), np.ones(len(C))), P[2:-1])
    B = path.bezier_segments()
    u = np.linspace(0, 1, 11)
    for k in range(len(C)):
        b = B[k]
        bez = ((1 - u) ** 3)[:, None] * b[0] + (3 * (1 - u) ** 2 * u)[:, None] * b[1]\
            + (3 * (1 - u) * u ** 2)[:, None] * b[2] + (u ** 3)[:, None] * b[3]
        assert np.allclose(bez, cr.evaluate(C[k], u), atol=COORD_ROUND_OFF)


def test_centripetal_matches_barry_goldman_pyramid():
    """Non-uniform Catmull-Rom evaluated the textbook way (Barry-Goldman)."""
    P = walk(4, rng_for("test_centripetal_matches_barry_goldman_pyramid"))
    alpha = 0.5
    t = [0.0]
    for i in range(3):
        t.append(t[-1] + np.linalg.norm(P[i + 1] - P[i]) ** alpha)
    C = cr.segment_coefficients(P, alpha)
    for u in np.linspace(0, 1, 7):
        tt = t[1] + u * (t[2] - t[1])
        A1 = (t[1] - tt) / (t[1] - t[0]) * P[0] + (tt - t[0]) / (t[1] - t[0]) * P[1]
        A2 = (t[2] - tt) / (t[2] - t[1]) * P[1] + (tt - t[1]) / (t[2] - t[1]) * P[2]
        A3 = (t[3] - tt) / (t[3] - t[2]) * P[2] + (tt - t[2]) / (t[3] - t[2]) * P[3]
        B1 = (t[2] - tt) / (t[2] - t[0]) * A1 + (tt - t[0]) / (t[2] - t[0]) * A2
        B2 = (t[3] - tt) / (t[3] - t[1]) * A2 + (tt - t[1]) / (t[3] - t[1]) * A3
        Cp = (t[2] - tt) / (t[2] - t[1]) * B1 + (tt - t[1]) / (t[2] - t[1]) * B2
        assert np.allclose(cr.evaluate(C[0], np.array([u]))[0], Cp, atol=COORD_ROUND_OFF)


def test_straight_line_exact_length_and_positions():
    P = np.array([[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    path = MotionPath(P)
    assert path.length == pytest.approx(2.0, abs=ROUND_OFF)
    d = np.linspace(0, 1, 101)
    pos = path.position_at_distance(d)
    assert np.allclose(pos[:, 0], 2.0 * d, atol=1e-10)
    assert np.allclose(pos[:, 1], 0.0, atol=ROUND_OFF)
    # Unequal spacing: still on the line, still arc-length exact (not u).
    # Tangents within Fritsch-Carlson's bound, so each segment is monotone.
    P2 = np.array([[-1.0, -1.0], [0.0, 0.0], [1.0, 1.0], [2.5, 2.5], [4.0, 4.0]])
    path2 = MotionPath(P2)
    assert path2.length == pytest.approx(2.5 * math.sqrt(2), rel=ROUND_OFF)
    pos2 = path2.position_at_distance(d)
    assert np.allclose(pos2, np.stack([2.5 * d, 2.5 * d], 1), atol=COORD_ROUND_OFF)


def _check_against_reference(path, n_queries=60, rel=POSITION_TIGHT, rng=None):
    C = path.coefficients
    lengths = ref.seg_lengths(C)
    L = lengths.sum()
    assert path.length == pytest.approx(L, rel=1e-11, abs=ROUND_OFF)
    rng = rng if rng is not None else rng_for("reference queries")
    s = np.concatenate([[0.0, L], rng.uniform(0, L, n_queries)])
    got = path.position_at_arclength(s)
    worst = 0.0
    for si, gi in zip(s, got):
        worst = max(worst, float(np.linalg.norm(ref.point_at_arclength(C, lengths, si) - gi)))
    assert worst <= rel * L, worst / L
    return worst / max(L, 1e-300)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0, 0.3])
def test_random_walk_against_dense_quadrature(alpha):
    _check_against_reference(MotionPath(walk(20, rng_for("test_random_walk_against_dense_quadrature")), alpha))


def test_loops():
    # Wild random points: uniform Catmull-Rom loops between them.
    _check_against_reference(MotionPath(rng_for("loops").uniform(-500, 500, (12, 2))))


def test_cusp_collinear_reversal():
    # x'(u) = 0 inside segment 0 with y == 0: a true cusp (speed 0).
    P = np.array([[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
    path = MotionPath(P)
    C = path.coefficients
    sp = ref.seg_speed(C[0], np.linspace(0, 1, 2001))
    assert sp.min() < 1e-2
    _check_against_reference(path)


def test_cusp_2d():
    # A symmetric 2D cusp: P0 == P3 makes both derivative components vanish together.
    P = np.array([[0.0, 0.0], [-1.0, 1.0], [1.0, 1.0], [0.0, 0.0], [0.0, -1.0]])
    path = MotionPath(P)
    _check_against_reference(path)


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_coincident_points_stay_finite(alpha):
    P = np.array([[0.0, 0.0], [0.0, 0.0], [10.0, 0.0], [10.0, 0.0], [10.0, 0.0], [20.0, 5.0], [20.0, 5.0]])
    path = MotionPath(P, alpha)
    assert np.all(np.isfinite(path.coefficients))
    assert math.isfinite(path.length)
    pos = path.position_at_distance(np.linspace(0, 1, 50))
    assert np.all(np.isfinite(pos))
    assert np.all(np.isfinite(path.angle_at_distance(np.linspace(0, 1, 50))))
    _check_against_reference(path)


def test_one_and_two_keyframes_and_empty():
    empty = MotionPath()
    assert empty.length == 0.0 and empty.n_keyframes == 0
    assert np.all(np.isnan(empty.position_at_distance([0.0, 0.5])))
    one = MotionPath([[3.0, 4.0]] * 3)
    assert one.length == 0.0 and one.n_keyframes == 1
    assert np.array_equal(one.position_at_distance([0, 0.5, 1]), [[3, 4]] * 3)
    assert np.array_equal(one.angle_at_distance([0.3]), [0.0])
    two = MotionPath([[-1.0, 0.0], [0.0, 0.0], [5.0, 0.0], [6.0, 0.0]])
    assert two.length == pytest.approx(5.0, rel=ROUND_OFF)
    assert np.allclose(two.position_at_distance([0.5]), [[2.5, 0.0]], atol=COORD_ROUND_OFF)
    assert np.allclose(two.angle_at_distance([0.5]), [0.0])
    with pytest.raises(ValueError):
        MotionPath([[0, 0], [1, 1]])


def test_ends_are_exact():
    P = walk(30, rng_for("test_ends_are_exact"))
    path = MotionPath(P, 0.5)
    e = path.position_at_distance([0.0, 1.0])
    assert np.array_equal(e[0], P[1]) and np.array_equal(e[1], P[-2])


def test_ten_thousand_keyframes_accuracy():
    path = MotionPath(walk(10_002, np.random.default_rng(7)))
    C = path.coefficients
    L = path.length
    # Reference on a handful of segments only (the reference is slow).
    cum = path.cumulative_lengths
    ks = [0, 1234, 5000, 9998]
    for k in ks:
        Lk = ref.arc(C[k], 0, 1)
        assert cum[k + 1] - cum[k] == pytest.approx(Lk, rel=ARC_ROW, abs=COORD_ROUND_OFF)
        for frac in (0.1, 0.5, 0.93):
            s = cum[k] + frac * Lk
            lo, hi = 0.0, 1.0
            for _ in range(60):
                mid = (lo + hi) / 2
                lo, hi = (mid, hi) if ref.arc(C[k], 0, mid, 64) < frac * Lk else (lo, mid)
            exact = cr.evaluate(C[k], np.array([lo]))[0]
            assert np.linalg.norm(path.position_at_arclength([s])[0] - exact) <= POSITION_TIGHT * L


def test_angle_is_tangent_heading():
    P = walk(10, rng_for("test_angle_is_tangent_heading"))
    path = MotionPath(P)
    d = np.linspace(0.01, 0.99, 25)
    ang = path.angle_at_distance(d)
    eps = 1e-7
    a = path.position_at_distance(d - eps)
    b = path.position_at_distance(d + eps)
    fd = np.arctan2(b[:, 1] - a[:, 1], b[:, 0] - a[:, 0])
    assert np.allclose(np.angle(np.exp(1j * (ang - fd))), 0, atol=HEADING_FINITE_DIFF)


def test_tighter_tolerance_is_never_worse():
    """Metamorphic: the arc table's error bound holds as it is tightened."""
    from kfeditor.core.curves.arclength import ArcTable
    P = walk(8, rng_for("test_tighter_tolerance_is_never_worse"))
    C = cr.segment_coefficients(P, 0.0)
    lengths = ref.seg_lengths(C)
    s = rng_for("tighter").uniform(0, lengths.sum(), 25)
    exact = np.array([ref.point_at_arclength(C, lengths, x) for x in s])
    prev = None
    for tol in (1e-4, 1e-6, 1e-8, 1e-10):
        tab = ArcTable(C, rel_tol=tol)
        err = np.linalg.norm(tab.positions(s) - exact, axis=1).max() / lengths.sum()
        assert err <= max(tol, 1e-13) * 1.5
        if prev is not None:
            assert err <= prev * 1.5 + 1e-14
        prev = err


def test_subdivision_counts_formula_and_cap():
    P = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [26.0, 0.0], [30.0, 0.0]])
    path = MotionPath(P)
    counts = path.subdivision_counts(2.0)
    # (|K0K1| + 4|K1K2| + |K2K3|) / 6 in pixels at 2 px/unit.
    assert list(counts) == [math.ceil((20 + 80 + 12) / 6), math.ceil((20 + 48 + 8) / 6)]
    assert path.subdivision_counts(1e-6).tolist() == [1, 1]
    assert path.subdivision_counts(1e9).max() <= 512
    big = MotionPath(walk(10_002, rng_for("test_subdivision_counts_formula_and_cap")))
    assert big.subdivision_counts(1e9).sum() <= 1_000_000
    assert len(path.polyline(2.0)) == counts.sum() + 1


def test_incremental_move_equals_fresh_build():
    P = walk(2_000, np.random.default_rng(3))
    path = MotionPath(P)
    _ = path.length
    full_before = path.full_rebuilds
    path.move(1000, P[1000] + [5.0, -3.0])
    path.move(1001, P[1001] + [1.0, 2.0])
    d = np.random.default_rng(1).random(2000)
    got = path.position_at_distance(d)
    assert path.full_rebuilds == full_before and path.partial_rebuilds >= 1
    fresh = MotionPath(path.points.copy())
    assert fresh.length == pytest.approx(path.length, rel=ROUND_OFF)
    assert np.abs(fresh.position_at_distance(d) - got).max() <= POSITION_TIGHT * path.length


def test_points_view_is_read_only():
    path = MotionPath(walk(5, rng_for("test_points_view_is_read_only")))
    with pytest.raises(ValueError):
        path.points[0, 0] = 1.0


def test_evaluate_segments_is_evaluate_of_the_gathered_blocks_bit_for_bit():
    rng = np.random.default_rng(11)
    for trial in range(300):
        S, N = int(rng.integers(1, 40)), int(rng.integers(0, 200))
        C = rng.normal(size=(S, 4, 2)) * 10.0 ** rng.uniform(-100, 100)
        if trial % 5 == 0:
            C[rng.integers(0, S)] = np.nan
        k, u = rng.integers(0, S, N), rng.random(N)
        if trial % 7 == 0:
            u[: N // 3] = rng.choice([0.0, 1.0, -0.0])
        a, b = cr.evaluate(C[k], u), cr.evaluate_segments(C, k, u)
        assert a.shape == b.shape == (N, 2) and a.tobytes() == b.tobytes()


def test_concat_ranges_strings_the_ranges_together_in_order():
    from kfeditor.core.ranges import concat_ranges
    got = concat_ranges(np.array([5, 0, 9, 3]), np.array([8, 2, 9, 1]))     # empty and reversed add nothing
    assert got.dtype == np.int64 and got.tolist() == [5, 6, 7, 0, 1]
    assert concat_ranges(np.zeros(0, np.int64), np.zeros(0, np.int64)).tolist() == []
