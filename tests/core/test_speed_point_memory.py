"""A speed curve of many points costs bounded memory per point (issue 17,
item 3): the inverse time table is solved a block of segments at a time,
and arrival times build Taylor nodes only where their queries are, with the
same values bit for bit."""
import tracemalloc

import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.core.timing import arrivals as timing
from kfeditor.core.timing import speed_solve
from kfeditor.core.timing.speed import SpeedCurve
from tests.tolerances import DISTANCE_STATED


def many_points(n: int) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)
    S = np.stack([t, 0.5 * t + 0.5 * t * t * (3 - 2 * t)], 1)
    return np.vstack([-S[1], S, 2.0 - S[-2]])


def test_blocked_inverse_table_equals_one_solve(monkeypatch):
    S = many_points(3000)
    monkeypatch.setattr(speed_solve, "_TABLE_BLOCK", 10 ** 9)
    whole = SpeedCurve(S)
    t = np.linspace(0.0, 1.0, 4001)
    want = whole.distance_at(t)
    monkeypatch.setattr(speed_solve, "_TABLE_BLOCK", 256)
    blocked = SpeedCurve(S)
    np.testing.assert_allclose(blocked.distance_at(t), want, rtol=0, atol=DISTANCE_STATED)


def test_arrival_times_are_unchanged_by_the_node_columns(monkeypatch):
    S = many_points(5000)
    speed = SpeedCurve(S)
    d = np.linspace(0.0, 1.0, 777)
    got = timing.arrival_times(speed, d)
    monkeypatch.setattr(timing, "_NODE_BLOCK", 7)
    assert np.array_equal(timing.arrival_times(speed, d), got)
    ty = timing._knot_taylor(np.ascontiguousarray(S[:, 1]))
    tx = timing._knot_taylor(np.ascontiguousarray(S[:, 0]))
    full = timing._node_taylor(ty, tx, 64)
    assert np.array_equal(np.append(full[0].reshape(-1, 65)[:, :64], 1.0), timing._node_values(ty, 64))
    cols = np.array([0, 31, 32, 64, 65, 1000, full.shape[1] - 1])
    assert np.array_equal(full[:, cols], timing._node_taylor(ty, tx, 64, cols))


def test_speed_point_peak_memory_is_bounded():
    """Peak traced memory of the distance solve and the keyframe times with
    40,000 speed points: under 2 KB a point (was about 11 KB)."""
    n = 40_000
    scene = Scene.default()
    scene.speed = SpeedCurve(many_points(n))
    tracemalloc.start()
    try:
        scene.distance_at([0.25, 0.5])
        scene.keyframe_times()
        _cur, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak / n < 2048
