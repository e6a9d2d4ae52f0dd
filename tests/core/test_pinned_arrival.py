"""A pinned keyframe arrives at its pin point's time bit for bit (issue 15
item 4): ``keyframe_times`` and the dumped trace, live and after a save and
load, however the path was reshaped."""
from __future__ import annotations

import json

import numpy as np
import pytest

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene import scene_json
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing import arrivals as timing
from kfeditor.core.timing.pins import Pin
from tests.tolerances import ROUND_OFF

FRAMES = 48
FRAME = 40


def _pinned_demo(move: tuple[float, float]) -> Scene | None:
    """The demo at 48 frames, its speed point 3 lowered so that keyframe 3
    can be pinned at frame 40, pinned there, then keyframe 2 moved (None
    where the pin refuses the move)."""
    s = Scene.default()
    s.frames = FRAMES
    assert te.move_speed_point(s, 3, (0.65, 0.45))
    r = te.pin_at_time(s, 3, FRAME / (FRAMES - 1))
    assert r, r.reason
    if not te.move_keyframe(s, 2, s.path.points[2] + np.asarray(move, dtype=np.float64)):
        return None
    return s


def _reloaded(s: Scene) -> Scene:
    return Scene.from_dict(json.loads(scene_json.scene_text(s)))


# Moves of keyframe 2 of which several left the solved arrival time one or
# two ulps off the pin's (after a reload, whose heal keeps a stored distance
# within 1e-12): every one must be exact.
MOVES = [(a, b) for a in range(-60, 61, 6) for b in range(-60, 61, 3)]


def test_pinned_keyframe_arrives_at_its_pin_time_exactly_in_the_trace():
    s = _reloaded(_pinned_demo((-60.0, 21.0)))
    pin = s.pins[0]
    assert pin == Pin(3, pin.point)
    want = FRAME / (FRAMES - 1)
    assert s.speed.points[pin.point, 0] == want
    tr = s.trace()["objects"][0]          # trace version 2: one entry per object
    assert tr["keyframe_times"][2] == want
    assert tr["frames"][FRAME]["time"] == want
    assert s.keyframe_times()[2] == want


@pytest.mark.parametrize("reload", [False, True], ids=["live", "reloaded"])
def test_every_reshape_keeps_the_pinned_arrival_exact(reload):
    want = FRAME / (FRAMES - 1)
    off = []
    moved = 0
    for move in MOVES:
        s = _pinned_demo(move)
        if s is None:
            continue
        moved += 1
        if reload:
            s = _reloaded(s)
        t = s.keyframe_times()
        if t[2] != want:
            off.append((move, t[2]))
        assert np.all(np.diff(t) >= 0.0)
    assert moved > len(MOVES) // 2
    assert off == []


def test_unpinned_keyframes_still_solved():
    s = _reloaded(_pinned_demo((-60.0, 21.0)))
    t = s.keyframe_times()
    solved = timing.arrival_times(s.speed, timing.keyframe_distances(s.path))
    keep = np.arange(len(t)) != 2
    assert np.array_equal(t[keep], solved[keep])
    assert abs(solved[2] - t[2]) < ROUND_OFF          # the solve itself was close, only not exact


def test_keyframe_beside_a_zero_length_stretch_arrives_with_the_pinned_one():
    """A keyframe at a pinned keyframe's distance (four coincident control
    points make a segment of length 0) arrives at the same time: the list
    stays non-decreasing."""
    from kfeditor.core.curves.path import MotionPath
    from kfeditor.core.timing.speed import SpeedCurve
    P = np.array(Scene.default().path.points)
    path = MotionPath(np.insert(P, 5, [P[4]] * 3, axis=0))        # P[4] .. P[7] coincide
    d = timing.keyframe_distances(path)
    assert d[4] == d[5]                                     # keyframes 5 and 6
    speed = SpeedCurve([[-0.3, 0.0], [0.0, 0.0], [0.6, float(d[5])], [1.0, 1.0], [1.3, 1.0]])
    t = timing.keyframe_times(path, speed, [Pin(5, 2)])
    assert t[4] == t[5] == 0.6
    assert np.all(np.diff(t) >= 0.0)
