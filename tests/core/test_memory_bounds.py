"""Memory that does not grow with the animation (issue 7, item 8), core
part: the arc table of a long path is built a chunk of segments at a time,
so the transient work arrays stay bounded, with the same result."""
import tracemalloc

import numpy as np

from kfeditor.core.curves import arc_rows as A
from kfeditor.core.curves.path import MotionPath
from tests.tolerances import ROUND_OFF


def walk(n, seed=3, turn=0.35):
    rng = np.random.default_rng(seed)
    ang = np.cumsum(rng.normal(0, turn, n))
    step = rng.uniform(10, 40, n)
    return np.cumsum(np.stack([np.cos(ang) * step, np.sin(ang) * step], 1), 0)


def test_chunked_build_equals_one_build(monkeypatch):
    P = walk(3000)
    whole = MotionPath(P)
    monkeypatch.setattr(A, "BUILD_CHUNK", 10 ** 9)
    L_whole = whole.length
    monkeypatch.setattr(A, "BUILD_CHUNK", 256)
    chunked = MotionPath(P)
    assert chunked.length == L_whole          # same tolerance, same rows
    assert chunked.arc_table.n_rows == whole.arc_table.n_rows
    d = np.linspace(0.0013, 0.9987, 997)
    np.testing.assert_allclose(chunked.position_at_distance(d), whole.position_at_distance(d),
                               rtol=0, atol=ROUND_OFF * L_whole)
    # an edit's partial rebuild (few segments) still works on the chunked table
    chunked.move(1500, P[1500] + [3.0, -2.0])
    fresh = MotionPath(chunked.points.copy())
    assert abs(chunked.length - fresh.length) <= ROUND_OFF * fresh.length


def test_arc_table_build_peak_memory_is_bounded():
    """Peak traced memory of building a 40,000-keyframe table: under 2 KB a
    keyframe (was ~3.2 KB: every segment's work arrays at once)."""
    P = walk(40002)
    tracemalloc.start()
    try:
        path = MotionPath(P)
        assert path.length > 0
        _cur, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak / 40000 < 2000
