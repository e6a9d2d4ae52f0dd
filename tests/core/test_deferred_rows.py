"""Deferred arc-table rows (``MotionPath.defer_rows``, ``ArcTable.update_segment_set(defer=True)``):
an edit measures the lengths it changed (``build_lengths``) and fits rows only
where a query lands; every answer stays within the table's tolerance, and
settling gives the complete table."""
import numpy as np
import pytest

from kfeditor.core.curves import arc_rows as ar
from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.path import DEFER_MIN, MotionPath
from kfeditor.core.editing import group_edits as ge
from tests.tolerances import ANGLE, ARC_ROW, DISTANCE, ROW_REMEASURE


def wavy(n: int) -> np.ndarray:
    t = np.linspace(0, 12 * np.pi, n + 2)
    return np.stack([np.linspace(-600, 600, n + 2), 200 * np.sin(t) + 40 * np.sin(7.3 * t)], axis=1)


def spiky(alpha: float = 0.0, n: int = 2000, lift=(-5.0, 40.0)) -> tuple[MotionPath, np.ndarray]:
    """Every 10th keyframe lifted far off neighbours 0.6 apart: a near-cusp
    (the speed dips almost to 0) next to each, the hard case for lengths."""
    P = wavy(n)
    idx = np.arange(5, n - 3, 10)
    P[idx] += lift
    return MotionPath(P, alpha), idx


def row_lengths(C: np.ndarray, segs: np.ndarray, tol: float) -> np.ndarray:
    rows, _ = ar.build_rows(C, segs, tol)
    return np.bincount(rows["seg"], weights=rows["length"], minlength=len(C))[segs]


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_lengths_alone_agree_with_the_rows_near_near_cusps(alpha):
    path, _ = spiky(alpha)
    C = path.coefficients
    tol = ARC_ROW * path.length
    segs = np.arange(len(C))
    diff = np.abs(ar.build_lengths(C, segs, tol) - row_lengths(C, segs, tol))
    assert diff.max() <= 0.1 * tol


def test_lengths_alone_agree_with_the_rows_on_random_paths():
    rng = np.random.default_rng(5)
    worst = 0.0
    for trial in range(120):
        m = int(rng.integers(4, 120))
        P = rng.normal(size=(m, 2)) * 10
        if trial % 3 == 0:
            P[rng.integers(1, m - 1, m // 4)] += rng.normal(size=(m // 4, 2)) * 1e-3
        if trial % 4 == 0:
            P = np.round(P)                           # collinear runs, exact cusps
        if trial % 5 == 0:
            P[rng.integers(0, m, m // 3)] = P[1]      # coincident points
        C = cr.segment_coefficients(P, float(rng.choice([0.0, 0.5, 1.0])))
        tol = ARC_ROW * max(float(np.sum(np.hypot(*np.diff(P, axis=0).T))), 1e-300)
        segs = np.arange(len(C))
        worst = max(worst, float(np.abs(ar.build_lengths(C, segs, tol) - row_lengths(C, segs, tol)).max()) / tol)
    assert worst <= 0.1


def test_the_difference_test_alone_would_miss_a_near_cusp():
    """What TAIL_FACTOR is for: with it off, one segment's length is far off."""
    path, _ = spiky()
    C = path.coefficients
    tol = ARC_ROW * path.length
    segs = np.arange(len(C))
    exact = row_lengths(C, segs, tol)
    saved = ar.TAIL_FACTOR
    try:
        ar.TAIL_FACTOR = 0.0
        assert np.abs(ar.build_lengths(C, segs, tol) - exact).max() > 10 * tol
    finally:
        ar.TAIL_FACTOR = saved


def _pair():
    eager, idx = spiky()
    lazy, _ = spiky()
    assert eager.length > 0 and lazy.length > 0       # tables built before the edits
    lazy.defer_rows = True
    return eager, lazy, idx


def test_a_deferred_group_move_answers_like_the_full_table():
    eager, lazy, idx = _pair()
    tol = eager.arc_table.tol
    for k in range(3):
        off = np.array([3.0 * np.cos(k), 5.0 * np.sin(k)])
        for p in (eager, lazy):
            p.move_many(idx, p.points[idx] + off)
        assert lazy.arc_table.n_pending >= len(idx)          # rows wait for queries
        assert abs(lazy.length - eager.length) <= tol
        assert np.abs(lazy.cumulative_lengths - eager.cumulative_lengths).max() <= tol
        d = np.linspace(0.0, 1.0, 121)                       # a frame's dots
        assert np.abs(lazy.position_at_distance(d) - eager.position_at_distance(d)).max() <= tol
        assert lazy.arc_table.n_pending > len(idx)            # ... and only those were fitted
    d = np.random.default_rng(1).random(5000)
    assert np.abs(lazy.position_at_distance(d) - eager.position_at_distance(d)).max() <= tol
    ang = lazy.angle_at_distance(d) - eager.angle_at_distance(d)
    assert np.abs(np.angle(np.exp(1j * ang))).max() <= ANGLE
    lazy.settle()
    assert lazy.arc_table.n_pending == 0 and not lazy.defer_rows
    # every segment has its rows' own length again (measured ones are within a tenth of tol)
    assert np.abs(lazy.segment_lengths - eager.segment_lengths).max() <= ROW_REMEASURE * tol
    assert np.abs(lazy.position_at_distance(d) - eager.position_at_distance(d)).max() <= tol


def test_settle_moves_the_revision_on_when_it_changed_the_table():
    # Caches keyed on the revision (timing marks, arrival labels) must not
    # keep the last drag frame's lengths once the table is complete.
    eager, lazy, idx = _pair()
    for p in (eager, lazy):
        p.move_many(idx, p.points[idx] + (2.0, -3.0))
    before = lazy.cumulative_lengths.copy()
    r = lazy.revision
    lazy.settle()
    assert lazy.revision == r + 1
    after = lazy.cumulative_lengths
    assert np.abs(after - eager.cumulative_lengths).max() <= ROW_REMEASURE * eager.arc_table.tol
    assert not np.array_equal(before, after)                 # (what a stale cache would have kept)
    r = lazy.revision
    lazy.settle()                                            # nothing left to complete
    assert lazy.revision == r
    plain = MotionPath(eager.points)
    assert plain.length > 0
    plain.settle()                                           # a path that never deferred
    assert plain.revision == 0


def test_a_deferred_table_finds_the_cusps():
    P = np.array([[0, 0], [0, 0], [10, 0], [20, 0], [10, 0], [10, 10], [10, 20], [20, 20], [20, 20]] * 30, float)
    P += np.repeat(np.arange(30)[:, None] * [0.0, 40.0], 9, axis=0)
    eager, lazy = MotionPath(P), MotionPath(P)
    assert eager.length > 0 and lazy.length > 0       # tables built before the edits
    lazy.defer_rows = True
    idx = np.arange(2, len(P) - 3, 6)                  # separate ranges, >= DEFER_MIN segments
    for p in (eager, lazy):
        p.move_many(idx, p.points[idx] + (0.0, 1e-3))
    assert lazy.arc_table.n_pending > 0
    pe, de = eager.arc_table.stationary_points()
    pl, dl = lazy.arc_table.stationary_points()
    assert len(pe) == len(pl) and len(pe) > 0
    assert np.abs(pe - pl).max() <= eager.arc_table.tol and np.allclose(de, dl, atol=DISTANCE)


def test_deferral_is_for_big_edits_only_and_off_by_default():
    path, idx = spiky()
    assert path.length > 0
    path.move_many(idx, path.points[idx] + 1.0)
    assert path.length > 0
    assert path.arc_table.n_pending == 0                  # off by default
    path.defer_rows = True
    few = idx[: DEFER_MIN // 8]                           # touches fewer than DEFER_MIN segments
    path.move_many(few, path.points[few] + 1.0)
    assert path.length > 0
    assert path.arc_table.n_pending == 0
    path.move_many(idx, path.points[idx] + 1.0)
    assert path.length > 0
    assert path.arc_table.n_pending > 0
    path.move(int(idx[0]), path.points[idx[0]] + 2.0)    # a one-range edit fits at once
    assert path.length > 0
    assert not path.arc_table._pending[idx[0] - 2:idx[0] + 2].any()


def test_group_edit_core_with_deferral_stays_within_tolerance():
    """ge.move_keyframes under deferral: the same points, lengths within tolerance."""
    from kfeditor.core.scene.model import Scene
    pts = spiky()[0].points.tolist()
    doc = {"format": "kfeditor-scene", "version": 1, "path": {"points": pts}}
    a, b = Scene.from_dict(doc), Scene.from_dict(doc)
    assert a.path_length > 0 and b.path_length > 0
    b.path.defer_rows = True
    sel = np.arange(7, len(pts) - 4, 9)
    for s in (a, b):
        assert ge.move_keyframes(s, sel, (2.0, -3.0))
    assert np.array_equal(a.path.points, b.path.points)
    assert abs(a.path_length - b.path_length) <= a.path.arc_table.tol
    t = np.linspace(0, 1, 50)
    assert np.abs(np.asarray(a.sample(t)) - np.asarray(b.sample(t))).max() <= a.path.arc_table.tol * 10


def test_a_deferred_edit_that_grows_the_path_many_times_re_derives_the_tolerance_lazily():
    eager, lazy, idx = _pair()
    tol0 = eager.arc_table.tol
    for p in (eager, lazy):
        p.move_many(idx, p.points[idx] + (0.0, 3000.0))     # spikes: the path grows far beyond 16x
    assert eager.length > 16 * 1e10 * tol0
    assert eager.arc_table.tol > 16 * tol0 and lazy.arc_table.tol > 16 * tol0   # both re-derived
    assert lazy.arc_table.n_pending == len(lazy.coefficients)                    # every row waits
    tol = eager.arc_table.tol
    assert abs(lazy.length - eager.length) <= tol
    d = np.random.default_rng(2).random(400)
    assert np.abs(lazy.position_at_distance(d) - eager.position_at_distance(d)).max() <= 2 * tol
    lazy.settle()
    assert lazy.arc_table.n_pending == 0
    assert np.abs(lazy.position_at_distance(d) - eager.position_at_distance(d)).max() <= 2 * tol


def test_no_arc_length_moves_under_a_query_so_cusp_headings_hold():
    """Keyframes on exact cusps (a point with both neighbours 3 units to its
    left): one query of every keyframe's heading on a deferred table gives
    the headings of the complete table (rows fitted inside the query keep
    their segment's measured length; otherwise queries computed from the
    old lengths miss the 1e-12 L cusp window and turn round)."""
    from kfeditor.core.timing import arrivals as timing
    base, idx = spiky(0.0, 2000)
    P = np.array(base.points)
    cusps = idx[150:] + 3
    for k in cusps:
        P[k - 1] = P[k] + (-3.0, 0.0)
        P[k + 1] = P[k] + (-3.0, 0.0)
    moved = np.unique(np.concatenate([idx, cusps - 1, cusps, cusps + 1]))
    for trial in range(6):
        eager, lazy = MotionPath(P), MotionPath(P)
        assert eager.length > 0 and lazy.length > 0
        lazy.defer_rows = True
        off = np.random.default_rng(trial).normal(size=2) * (1.0, 3.0)
        for p in (eager, lazy):
            p.move_many(moved, p.points[moved] + off)
        a_lazy = lazy.angle_at_distance(timing.keyframe_distances(lazy))[cusps - 1]
        a_eager = eager.angle_at_distance(timing.keyframe_distances(eager))[cusps - 1]
        assert np.abs(np.angle(np.exp(1j * (a_lazy - a_eager)))).max() <= ANGLE


def test_a_query_on_a_deferred_table_moves_no_length():
    # The mechanism behind the cusp test above, without sampling at a
    # singularity: rows fitted inside a query are scaled to their segment's
    # measured length, so lengths (and the distances the query was computed
    # from) move by rounding only, a few ulps: far inside the cusp rule's
    # 1e-12 L window.  Rows with their own lengths move them thousands of ulps.
    from kfeditor.core.timing import arrivals as timing
    eager, lazy, idx = _pair()
    other = MotionPath(lazy.points)
    assert other.length > 0
    other.defer_rows = True
    for p in (eager, lazy, other):
        p.move_many(idx, p.points[idx] + (4.0, -2.5))
    L = lazy.length
    pending = lazy.arc_table.n_pending
    before, cum = lazy.segment_lengths.copy(), lazy.cumulative_lengths.copy()
    d = np.random.default_rng(3).random(400)
    lazy.position_at_distance(d)
    lazy.angle_at_distance(d)
    lazy.angle_at_distance(timing.keyframe_distances(lazy))
    assert lazy.arc_table.n_pending < pending                # rows were fitted inside the queries
    ulps = np.abs(lazy.segment_lengths - before) / np.spacing(before)
    assert ulps.max() <= 8
    assert np.abs(lazy.cumulative_lengths - cum).max() <= 8 * np.spacing(L)
    own = other.segment_lengths.copy()
    other.arc_table.materialize(keep_lengths=False)          # what the queries must not do
    assert (np.abs(other.segment_lengths - own) / np.spacing(own)).max() > 1000
