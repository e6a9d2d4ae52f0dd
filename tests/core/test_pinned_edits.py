"""Edits with pins held: pinned keyframes keep their times while the path
changes; refusals name the pin and change nothing."""
from types import SimpleNamespace

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.timing.pins import Pin
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import invalid_segments
from tests.tolerances import HEAL, POSITION_TIGHT


def straight_scene(n_key=6):
    xs = np.arange(-1, n_key + 1) * 100.0
    P = np.column_stack([xs, np.zeros_like(xs)])
    return SimpleNamespace(path=MotionPath(P), speed=SpeedCurve(), pins=())


def position_at_time(sc, t):
    return sc.path.position_at_distance(sc.speed.distance_at(np.array([t])))[0]


def state(sc):
    return (sc.path.points.copy(), sc.path.alpha, sc.speed.points.copy(), sc.pins)


def same(a, b):
    return (np.array_equal(a[0], b[0]) and a[1] == b[1] and np.array_equal(a[2], b[2]) and a[3] == b[3])


def test_pin_at_time_inserts_a_point_at_the_keyframe_distance():
    sc = straight_scene()
    r = te.pin_at_time(sc, 3, 0.3)      # keyframe P[3] at x = 200, d = 0.4
    assert r.ok, r.reason
    assert sc.pins == (Pin(3, 2),)
    assert sc.speed.points[2, 0] == 0.3
    assert sc.speed.points[2, 1] == pytest.approx(0.4, abs=HEAL)
    assert np.allclose(position_at_time(sc, 0.3), sc.path.points[3], atol=POSITION_TIGHT * sc.path.length)


def test_moving_the_path_keeps_the_pinned_keyframe_at_its_time():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.3).ok
    for xy in [(50.0, 80.0), (120.0, -60.0), (-40.0, 30.0)]:
        r = te.move_keyframe(sc, 2, xy)
        assert r.ok, r.reason
        assert not invalid_segments(sc.speed.points)
        assert np.allclose(position_at_time(sc, 0.3), sc.path.points[3], atol=POSITION_TIGHT * sc.path.length)


def test_insert_and_remove_shift_the_pins():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.3).ok
    assert te.insert_keyframe(sc, "start", (-250.0, 0.0)).ok
    assert sc.pins == (Pin(4, 2),)
    assert np.allclose(position_at_time(sc, 0.3), sc.path.points[4], atol=POSITION_TIGHT * sc.path.length)
    assert te.insert_speed_point(sc, "start", (0.15, 0.3)).ok
    assert sc.pins == (Pin(4, 3),)
    r = te.remove_speed_point(sc, 2)
    assert r.ok and sc.pins == (Pin(4, 2),) and r.removed_pins == 0
    r = te.remove_keyframe(sc, 4)
    assert r.ok and sc.pins == () and r.removed_pins == 1 and "1 pin removed" in r.reason


def test_a_pinned_keyframe_that_becomes_first_loses_its_pin():
    sc = straight_scene()
    assert te.pin_at_time(sc, 2, 0.25).ok
    r = te.remove_keyframe(sc, 1)
    assert r.ok and r.removed_pins == 1 and sc.pins == ()


def test_refused_path_edit_names_the_pin_and_changes_nothing():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.2).ok     # d = 0.4 at t = 0.2
    assert te.pin_at_time(sc, 5, 0.4).ok     # d = 0.8 at t = 0.4: steep, then flat to (1, 1)
    before = state(sc)
    # Dragging the last keyframe far away makes keyframe 5's distance tiny:
    # the curve would have to go down after t = 0.2.
    r = te.move_keyframe(sc, 6, (5000.0, 0.0))
    assert not r.ok and "the pin of keyframe" in r.reason
    assert same(state(sc), before)


def test_drag_stops_at_the_last_position_the_pins_allow():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.2).ok
    assert te.pin_at_time(sc, 5, 0.4).ok
    r = te.drag_keyframe(sc, 6, (5000.0, 0.0), precision=0.5)
    assert r.ok and "stopped" in r.reason and "the pin of keyframe" in r.reason
    x = sc.path.points[6, 0]
    assert 500.0 < x < 5000.0
    assert not invalid_segments(sc.speed.points)
    # one more pixel is refused: the limit is found to the precision asked
    assert not te.move_keyframe(sc, 6, (x + 1.0, 0.0)).ok


def test_pinned_speed_point_moves_in_time_only():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.3).ok
    d = sc.speed.points[2, 1]
    assert te.move_speed_point(sc, 2, (0.35, 0.9)).ok
    assert sc.speed.points[2, 0] == 0.35 and sc.speed.points[2, 1] == d


def test_whole_curve_edits_remove_pins_and_say_how_many():
    sc = straight_scene()
    assert te.pin_at_time(sc, 3, 0.3).ok and te.pin_at_time(sc, 4, 0.5).ok
    r = te.reset_speed(sc)
    assert r.ok and r.removed_pins == 2 and sc.pins == () and "2 pins removed" in r.reason


def test_equal_distances_get_their_own_reason():
    sc = straight_scene()
    assert te.set_alpha(sc, 0.5).ok     # centripetal: a coincident pair is a zero-length segment
    assert te.pin_at_time(sc, 3, 0.3).ok
    assert te.move_keyframe(sc, 4, tuple(sc.path.points[3])).ok   # P[4] onto P[3]: zero-length segment
    before = state(sc)
    r = te.pin_at_time(sc, 4, 0.5)
    assert not r.ok and "same distance" in r.reason
    assert same(state(sc), before)
