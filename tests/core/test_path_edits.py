"""Path edits: inserts in each mode, reflection of virtual keyframes, refusals."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS
from tests.tolerances import POSITION_TIGHT


def test_grow_from_empty_reflects_virtuals_at_two():
    p = MotionPath()
    assert p.insert_end([0, 0]).ok and p.n_keyframes == 1 and p.length == 0
    assert p.insert_end([10, 0]).ok
    assert np.array_equal(p.points, [[-10, 0], [0, 0], [10, 0], [20, 0]])
    p2 = MotionPath([[5, 5]] * 3)
    assert p2.insert_start([0, 5]).ok
    assert np.array_equal(p2.points, [[-5, 5], [0, 5], [5, 5], [10, 5]])


def test_insert_start_end_nearest():
    p = MotionPath([[-10, 0], [0, 0], [10, 0], [20, 0], [30, 0]])
    assert p.insert_start([-5, 1]).index == 1
    # the virtual start keeps its offset (-10, 0) from the first keyframe
    assert np.array_equal(p.points[1], [-5, 1]) and np.array_equal(p.points[0], [-15, 1])
    assert p.insert_end([25, 1]).index == p.n_points - 2
    assert np.array_equal(p.points[-1], [35, 1])      # (+10, 0) from the new last keyframe
    r = p.insert_nearest([15, 3])  # projects inside chord (10,0)-(20,0)
    assert r.ok and np.array_equal(p.points[r.index], [15, 3])
    assert np.array_equal(p.points[r.index - 1], [10, 0]) and np.array_equal(p.points[r.index + 1], [20, 0])


def test_insert_nearest_refusals():
    p = MotionPath([[-10, 0], [0, 0], [10, 0], [20, 0]])
    r = p.insert_nearest([-5, 3])  # beyond the ends of the only chord
    assert not r.ok and "beyond the ends" in r.reason
    before = p.points.copy()
    assert np.array_equal(p.points, before)
    assert not MotionPath([[1, 1]] * 3).insert_nearest([0, 0]).ok


def test_insert_nearest_picks_closest_chord():
    p = MotionPath([[0, -10], [0, 0], [10, 0], [10, 10], [0, 10], [0, 20]])
    r = p.insert_nearest([5, 9])  # nearer to the top chord (10,10)-(0,10)
    assert np.array_equal(p.points[r.index - 1], [10, 10])


def test_remove_and_virtual_rules():
    p = MotionPath(DEFAULT_PATH_POINTS)
    n = p.n_points
    assert not p.remove(0).ok and not p.remove(n - 1).ok
    assert p.remove(2).ok and p.n_points == n - 1
    one = MotionPath([[1, 2]] * 3)
    assert one.remove(1).ok and one.n_points == 0
    assert p.move(0, [-1000, 0]).ok  # virtual points can be moved


def test_bad_coordinates_refused():
    p = MotionPath(DEFAULT_PATH_POINTS)
    before, rev = p.points.copy(), p.revision
    for xy in ([np.nan, 0], [0, np.inf], [2e7, 0], "x"):
        assert not p.insert_end(xy).ok
        assert not p.move(1, xy).ok
    assert not p.move(99, [0, 0]).ok
    assert np.array_equal(p.points, before) and p.revision == rev


def test_revision_and_clear_reset():
    p = MotionPath(DEFAULT_PATH_POINTS)
    r0 = p.revision
    p.move(1, [0, 0])
    assert p.revision == r0 + 1
    assert p.clear().ok and p.n_points == 0 and p.length == 0
    assert p.reset().ok and np.array_equal(p.points, DEFAULT_PATH_POINTS)


xy = st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["start", "end", "nearest", "move", "remove"]), st.integers(0, 50), xy),
                max_size=30))
def test_random_edits_keep_derived_data_consistent(ops):
    p = MotionPath(DEFAULT_PATH_POINTS)
    edit = {"start": lambda i, q: p.insert_start(q), "end": lambda i, q: p.insert_end(q),
            "nearest": lambda i, q: p.insert_nearest(q), "move": lambda i, q: p.move(i, q),
            "remove": lambda i, q: p.remove(i)}
    for name, i, q in ops:
        edit[name](i % max(p.n_points, 1), q)
        assert p.n_points == 0 or p.n_points >= 3
        _ = p.length  # interleave queries so incremental rebuilds are exercised
    fresh = MotionPath(p.points.copy(), p.alpha)
    assert abs(fresh.length - p.length) <= POSITION_TIGHT * max(1.0, p.length)
    d = np.linspace(0, 1, 33)
    if p.n_points:
        assert np.allclose(fresh.position_at_distance(d), p.position_at_distance(d), atol=1e-8 * max(1, p.length))
