"""Selections edited as one: group moves and drags (pins held), removals,
pastes, insert by time on the speed curve."""
from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.editing import group_edits as ge
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import invalid_segments
from tests.tolerances import POSITION_TIGHT

XS = np.arange(-1, 9) * 100.0


def line_scene():
    return Scene(MotionPath(np.column_stack([XS, np.zeros_like(XS)])))


def snap(sc):
    s = sc.snapshot()
    return tuple((o.path_points.tobytes(), o.alpha, o.speed_points.tobytes(), o.values) for o in s.objects) + s.values


def test_group_move_and_pins_follow():
    sc = line_scene()
    assert te.pin_at_time(sc, 5, 0.5).ok
    r = ge.move_keyframes(sc, [2, 3], (0.0, 60.0))
    assert r.ok, r.reason
    assert np.allclose(sc.path.points[[2, 3], 1], 60.0)
    S = sc.speed.points
    np.testing.assert_allclose(sc.sample([S[sc.pins[0].point, 0]])[0], sc.path.points[5],
                               atol=POSITION_TIGHT * sc.path_length)


def test_group_drag_stops_where_a_pin_would_break_and_refusal_changes_nothing():
    sc = line_scene()
    assert te.pin_at_time(sc, 3, 0.2).ok and te.pin_at_time(sc, 7, 0.4).ok
    before = snap(sc)
    assert not ge.move_keyframes(sc, [7, 8], (8000.0, 0.0)).ok
    assert snap(sc) == before
    r = ge.drag_keyframes(sc, [7, 8], (8000.0, 0.0), precision=0.5)
    assert r.ok and "stopped" in r.reason and "the pin of keyframe" in r.reason
    assert 600.0 < sc.path.points[7, 0] < 8600.0
    assert not invalid_segments(sc.speed.points)


def test_remove_keyframes_is_one_edit_and_says_what_it_kept():
    sc = line_scene()
    assert te.pin_at_time(sc, 4, 0.3).ok
    n = sc.path.n_points
    r = ge.remove_keyframes(sc, [0, 4, 6])
    assert r.ok and sc.path.n_points == n - 2 and "1 virtual keyframe kept" in r.reason
    assert r.removed_pins == 1 and sc.pins == ()


def test_paste_keyframes_after_a_point_and_into_an_empty_path():
    sc = line_scene()
    assert te.pin_at_time(sc, 5, 0.5).ok
    r = ge.paste_keyframes(sc, [[250.0, 50.0], [260.0, 60.0]], after=3)
    assert r.ok and r.index == 4
    assert np.array_equal(sc.path.points[4:6], [[250.0, 50.0], [260.0, 60.0]])
    assert sc.pins[0].keyframe == 7              # the pinned keyframe moved two places on
    empty = Scene()
    assert ge.paste_keyframes(empty, [[0.0, 0.0], [10.0, 0.0]]).ok
    assert empty.path.n_keyframes == 2


def test_speed_group_move_all_or_nothing_and_drag_clamps():
    sc = Scene(speed=SpeedCurve([[-0.1, -0.1], [0, 0], [0.3, 0.3], [0.6, 0.6], [1, 1], [1.1, 1.1]]))
    before = snap(sc)
    assert not ge.move_speed_points(sc, [2, 3], (0.5, 0.0)).ok          # (0.8, .) then (1.1, .): back in time
    assert snap(sc) == before
    r = ge.drag_speed_points(sc, [2, 3], (0.5, 0.0), precision=1e-4)
    assert r.ok and "stopped" in r.reason
    assert 0.3 < sc.speed.points[2, 0] < 0.8 and not invalid_segments(sc.speed.points)
    assert not ge.move_speed_points(sc, [1, 2], (0.01, 0.0)).ok          # (0, 0) is fixed


def test_remove_speed_points_refused_as_a_whole():
    # Removing (0.17, 0.4) alone would make the curve overshoot; removing
    # both inner points leaves a valid one.
    S = [[-0.22, -0.21], [0.0, 0.0], [0.17, 0.4], [0.71, 0.91], [1.0, 1.0], [1.1, 1.26]]
    assert not invalid_segments(np.array(S, dtype=float))
    sc = Scene(speed=SpeedCurve(S))
    before = snap(sc)
    r = ge.remove_speed_points(sc, [2])
    assert not r.ok and "refused" in r.reason and snap(sc) == before
    assert not ge.remove_speed_points(sc, [1]).ok                       # the fixed start
    r = ge.remove_speed_points(sc, [2, 3])
    assert r.ok and sc.speed.n_points == 4


def test_paste_speed_points_by_time_and_insert_by_time():
    sc = Scene()
    assert ge.paste_speed_points(sc, [[0.7, 0.7], [0.2, 0.2]]).ok
    assert np.allclose(sc.speed.points[2:4, 0], [0.2, 0.7])
    before = snap(sc)
    assert not ge.paste_speed_points(sc, [[0.5, 0.05]]).ok               # goes down after (0.2, 0.2)
    assert snap(sc) == before
    # insert by time: t = 0.45 goes between 0.2 and 0.7 whatever the chords say
    r = ge.insert_speed_point_by_time(sc, (0.45, 0.45))
    assert r.ok and r.index == 3


moves = st.tuples(st.just("move"), st.lists(st.integers(0, 9), min_size=1, max_size=4),
                  st.floats(-0.3, 0.3), st.floats(-0.3, 0.3))
nudge = st.tuples(st.just("nudge"), st.lists(st.integers(0, 9), min_size=1, max_size=4),
                  st.sampled_from([-0.01, 0.01, -0.001, 0.001]), st.sampled_from([-0.01, 0.0, 0.01]))
paste = st.tuples(st.just("paste"), st.lists(st.tuples(st.floats(0.01, 0.99), st.floats(0.0, 1.0)),
                                             min_size=1, max_size=3))
delete = st.tuples(st.just("delete"), st.lists(st.integers(0, 9), min_size=1, max_size=3))


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(moves, nudge, paste, delete), min_size=1, max_size=12))
def test_random_group_edits_keep_the_speed_curve_valid(edits):
    sc = Scene.default()
    for e in edits:
        before = snap(sc)
        if e[0] in ("move", "nudge"):
            r = ge.drag_speed_points(sc, e[1], (e[2], e[3]), precision=1e-4) if e[0] == "move"\
                else ge.move_speed_points(sc, e[1], (e[2], e[3]))
        elif e[0] == "paste":
            r = ge.paste_speed_points(sc, e[1])
        else:
            r = ge.remove_speed_points(sc, e[1])
        if not r.ok:
            assert snap(sc) == before, (e, r.reason)
        S = sc.speed.points
        assert not invalid_segments(S)
        assert tuple(S[1]) == (0.0, 0.0) and tuple(S[-2]) == (1.0, 1.0)
        # dense check of monotonic time and distance
        t = np.linspace(0, 1, 401)
        assert np.all(np.diff(sc.distance_at(t)) >= -1e-12)
