"""Moving many control points in one edit: only the touched segments
rebuild (several ranges at once), with the same result as a fresh build."""
import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath, _merge_ranges
from tests.tolerances import POSITION_TIGHT, ROUND_OFF


def walk(n, seed):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(0, 50, (n, 2)), axis=0)


def test_ranges_merge_sorted_and_clipped():
    assert _merge_ranges([(5, 9), (-3, 1), (8, 12), (20, 30)], 25) == [(0, 1), (5, 12), (20, 25)]
    assert _merge_ranges([(3, 3)], 10) == []


@pytest.mark.parametrize("pattern", ["scattered", "contiguous", "ends", "far"])
def test_group_move_matches_a_fresh_build(pattern):
    P = walk(400, 1)
    path = MotionPath(P, 0.5)
    _ = path.length
    rng = np.random.default_rng(2)
    idx = {"scattered": rng.choice(400, 60, replace=False),
           "contiguous": np.arange(100, 160),
           "ends": np.array([0, 1, 2, 397, 398, 399]),
           "far": rng.choice(400, 40, replace=False)}[pattern]
    # "far": big moves change how many rows the touched segments need
    new = P[idx] + rng.normal(0, 300 if pattern == "far" else 5, (len(idx), 2))
    before = path.full_rebuilds
    assert path.move_many(idx, new).ok
    _ = path.length
    assert path.full_rebuilds == before and path.partial_rebuilds >= 1   # no full rebuild
    Q = P.copy()
    Q[idx] = new
    fresh = MotionPath(Q, 0.5)
    np.testing.assert_allclose(path.segment_lengths, fresh.segment_lengths, rtol=ROUND_OFF)
    d = np.linspace(0, 1, 2001)
    np.testing.assert_allclose(path.position_at_distance(d), fresh.position_at_distance(d),
                               atol=POSITION_TIGHT * fresh.length)


def test_group_move_refuses_bad_input_and_changes_nothing():
    path = MotionPath(walk(10, 3))
    P = path.points.copy()
    assert not path.move_many([2, 20], [[0, 0], [1, 1]]).ok
    assert not path.move_many([2], [[np.nan, 0]]).ok
    assert not path.move_many([2], [[5e7, 0]]).ok
    assert np.array_equal(path.points, P)


def test_successive_group_moves_accumulate_ranges():
    P = walk(300, 4)
    path = MotionPath(P)
    _ = path.length
    path.move_many([10, 200], P[[10, 200]] + 3.0)
    path.move_many([120], P[[120]] - 2.0)        # before any query: the ranges add up
    Q = P.copy()
    Q[[10, 200]] += 3.0
    Q[120] -= 2.0
    np.testing.assert_allclose(path.segment_lengths, MotionPath(Q).segment_lengths, rtol=ROUND_OFF)
