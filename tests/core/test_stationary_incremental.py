"""The stationary points (cusps) of a path after edits are exactly those a
fresh screen finds: an edit rescreens only the segments it touched."""
import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.curves.stationary import screen_segments


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_incremental_screen_equals_a_fresh_one(alpha):
    rng = np.random.default_rng(int(alpha * 10) + 1)
    P = np.cumsum(rng.normal(0, 50, (60, 2)), axis=0)
    P[10] = P[11]                  # a doubled keyframe
    P[20] = P[22]                  # a turn-back
    path = MotionPath(P, alpha)
    _ = path.length
    path.arc_table.stationary_points()           # the screen exists from here on
    for step in range(8):
        i = int(rng.integers(0, 60))
        q = path.points[i] + rng.normal(0, 40, 2)
        if step % 3 == 2:
            q = path.points[i + 1] if i + 1 < 60 else path.points[i - 1]    # make a new doubled point
        path.move(i, q)
        if step == 5:
            path.move_many([3, 30, 45], path.points[[3, 30, 45]] + 7.0)
        table = path.arc_table
        got = table.screen()
        fresh = screen_segments(table.C, table.segment_lengths, np.arange(len(table.C)))
        for a, b in zip(got, fresh):
            assert np.array_equal(a, b, equal_nan=True)
