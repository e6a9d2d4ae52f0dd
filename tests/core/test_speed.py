"""Speed curve: exact validity, time -> distance accuracy, edits that keep
the curve monotonic (property tests with hypothesis)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import problems
from tests.tolerances import DISTANCE_STATED, HUNDREDS_OF_ULPS, ROUND_OFF

from .reference import exact_distance


def dense_monotone(sc, n=400):
    """Independent check by dense sampling of the control polygon's curve."""
    u = np.linspace(0, 1, n)
    for k in range(sc.n_segments):
        p = sc.evaluate(np.full(n, k), u)
        if np.any(np.diff(p[:, 0]) <= -1e-12) or np.any(np.diff(p[:, 1]) < -1e-12):
            return False
    return True


def test_spec_examples():
    assert problems(DEFAULT_SPEED_POINTS) == []
    assert problems([[-0.2, 1], [0, 0], [1, 1], [1.2, 0]]) == []  # ease-in-out touching 0 at the ends
    assert problems(DEMO_SPEED_POINTS) == []


@pytest.mark.parametrize("pts, where", [
    ([[-0.25, -0.25], [0, 0], [1, 1]], ""),                          # too few
    ([[-0.25, -0.25], [0, 0.1], [1, 1], [1.25, 1.25]], "[1]"),        # start not (0,0)
    ([[-0.25, -0.25], [0, 0], [1, 0.9], [1.25, 1.25]], "[2]"),        # end not (1,1)
    ([[-0.5, 0], [0, 0], [0.5, 1.2], [1, 1], [1.5, 1]], "[2]"),       # goes down
    ([[-0.5, 0], [0, 0], [0.6, 0.5], [0.4, 0.6], [1, 1], [1.5, 1]], "[2]"),  # back in time
    # Control points rise, the curve between them overshoots in distance:
    ([[-1, -6], [0, 0], [0.5, 0.5], [1, 1], [2, 4]], "[1]"),
    # Control points' times increase but the curve folds back in time:
    ([[-6, 0], [0, 0], [0.5, 0.5], [1, 1], [4, 1]], "[1]"),
])
def test_invalid_curves_are_named(pts, where):
    probs = problems(pts)
    assert probs, pts
    assert probs[0].location == where
    with pytest.raises(ValueError):
        SpeedCurve(pts)


def test_touching_zero_is_valid_but_dipping_is_not():
    # y'(0) = (y2 - y0) / 2 == 0 exactly: the distance slope touches 0 at t = 0.
    assert problems([[-1, 1], [0, 0], [1, 1], [2, 2]]) == []
    # A hair higher virtual point: the distance dips just after t = 0.
    assert problems([[-1, 1 + 2 ** -40], [0, 0], [1, 1], [2, 2]]) != []
    # y' = 6u - 6u^2 on the only segment: zero at both ends, valid.
    assert problems([[-1, 1], [0, 0], [1, 1], [2, 0]]) == []


def test_exact_arithmetic_decides_near_boundary():
    # y'(1) = (y3 - y1) / 2: exactly 0 is valid, 2**-60 below is not, though
    # a float evaluation of the quadratic cannot tell the two apart reliably.
    assert problems([[-1, -1], [0, 0], [1, 1], [2, 0.0]]) == []
    assert problems([[-1, -1], [0, 0], [1, 1], [2, -2.0 ** -60]]) != []
    # Interior double root of x'(u): x' = 3 (2u - 1)^2 / 4 ... built from
    # x0 = 1, x3 = 0: x' = 6u - 6u^2 (ends) -- and a strictly positive one.
    assert problems([[1, -1], [0, 0], [1, 1], [0, 2]]) == []


@pytest.mark.parametrize("pts", [DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS, [[-0.2, 1], [0, 0], [1, 1], [1.2, 0]],
                                 [[-1, 0], [0, 0], [0.25, 0.1], [0.5, 0.5], [0.75, 0.9], [1, 1], [2, 1]]])
def test_distance_accuracy(pts):
    sc = SpeedCurve(pts)
    rng = np.random.default_rng(0)
    t = np.concatenate([[0.0, 1.0], sc.points[1:-1, 0], rng.random(2000)])
    d = sc.distance_at(t)
    # Independent: the exact rational distance at every float time, to the
    # bounds the class documents (2e-14 vectorized, 1e-15 scalar).
    for ti, di in zip(t, d):
        exact = float(exact_distance(sc.points, ti))
        assert abs(di - exact) <= 2e-14
        assert abs(sc.distance(float(ti)) - exact) <= DISTANCE_STATED
    assert np.array_equal(sc.distance_at([0.0, 1.0]), [0.0, 1.0])


def test_identity_curve_and_scalar_cursor():
    sc = SpeedCurve()
    t = np.linspace(0, 1, 1001)
    assert np.abs(sc.distance_at(t) - t).max() < ROUND_OFF
    demo = SpeedCurve(DEMO_SPEED_POINTS)
    vec = demo.distance_at(t)
    scal = np.array([demo.distance(x) for x in t])           # increasing: cursor path
    back = np.array([demo.distance(x) for x in t[::-1]])     # decreasing: search path
    assert np.abs(vec - scal).max() < HUNDREDS_OF_ULPS
    assert np.abs(vec[::-1] - back).max() < HUNDREDS_OF_ULPS


def test_monotonic_output():
    sc = SpeedCurve(DEMO_SPEED_POINTS)
    d = sc.distance_at(np.linspace(0, 1, 100001))
    assert np.all(np.diff(d) >= -1e-15)


def test_fixed_points_and_virtual_rules():
    sc = SpeedCurve(DEMO_SPEED_POINTS)
    before = sc.points.copy()
    for r in (sc.move(1, [0.1, 0.1]), sc.move(len(before) - 2, [0.9, 0.9]), sc.remove(1),
              sc.remove(len(before) - 2), sc.remove(0), sc.drag(1, [0.5, 0.5])):
        assert not r.ok and r.reason
    assert np.array_equal(sc.points, before)
    assert sc.move(0, [-0.4, 0.0]).ok  # virtual points move


def test_refused_edit_changes_nothing_and_says_why():
    sc = SpeedCurve(DEMO_SPEED_POINTS)
    before, rev = sc.points.copy(), sc.revision
    r = sc.move(2, [0.35, 0.95])  # above the next point: distance would go down
    assert not r.ok and "distance" in r.reason
    assert np.array_equal(sc.points, before) and sc.revision == rev
    r = sc.insert_nearest([0.5, -3.0])
    assert not r.ok


def test_drag_stops_at_last_valid_position():
    sc = SpeedCurve(DEMO_SPEED_POINTS)
    r = sc.drag(2, [0.35, 0.95])
    assert r.ok and "stopped" in r.reason
    y = sc.points[2, 1]
    assert 0.3 < y < 0.95
    assert problems(sc.points) == []
    # A little further up is invalid: it really is the boundary.
    S = sc.points.copy()
    S[2, 1] = y + 1e-6
    assert problems(S) != []


def test_inserts():
    sc = SpeedCurve()
    assert sc.insert_start([0.2, 0.15]).index == 2
    assert sc.insert_end([0.8, 0.85]).index == sc.n_points - 3
    assert np.allclose(sc.points[-3], [0.8, 0.85])
    r = sc.insert_nearest([0.5, 0.52])
    assert r.ok and np.allclose(sc.points[r.index], [0.5, 0.52])
    assert problems(sc.points) == []
    assert sc.clear().ok and np.array_equal(sc.points, DEFAULT_SPEED_POINTS)      # linear, nothing left over
    assert sc.reset().ok and np.array_equal(sc.points, DEMO_SPEED_POINTS)         # the start-up curve


coord = st.floats(min_value=-0.5, max_value=1.5, allow_nan=False)
op = st.tuples(st.sampled_from(["start", "end", "nearest", "move", "drag", "remove"]),
               st.integers(0, 20), coord, coord)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(op, min_size=1, max_size=25))
def test_random_edit_sequences_keep_the_curve_monotonic(ops):
    sc = SpeedCurve(DEMO_SPEED_POINTS)
    edit = {"start": lambda i, xy: sc.insert_start(xy), "end": lambda i, xy: sc.insert_end(xy),
            "nearest": lambda i, xy: sc.insert_nearest(xy), "move": lambda i, xy: sc.move(i, xy),
            "drag": lambda i, xy: sc.drag(i, xy), "remove": lambda i, xy: sc.remove(i)}
    for name, i, x, y in ops:
        before = sc.points.copy()
        r = edit[name](i % sc.n_points, [x, y])
        if not r.ok:
            assert np.array_equal(sc.points, before), (name, r)
        assert problems(sc.points) == []
        assert dense_monotone(sc), (name, sc.points.tolist())
    d = sc.distance_at(np.linspace(0, 1, 2001))
    assert np.all(np.diff(d) >= -1e-12)
