"""Property: any sequence of path and speed edits on a pinned scene keeps
every pinned keyframe at its time, the speed curve valid on a dense check,
refused edits change nothing, and save/load is the identity."""
from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed_validity import invalid_segments
from tests.tolerances import POSITION_TIGHT

coord = st.floats(-400, 400, allow_nan=False)
edit = st.one_of(
    st.tuples(st.just("move"), st.integers(0, 12), coord, coord),
    st.tuples(st.just("drag"), st.integers(0, 12), coord, coord),
    st.tuples(st.just("insert"), st.sampled_from(["start", "end", "nearest"]), coord, coord),
    st.tuples(st.just("remove"), st.integers(0, 12)),
    st.tuples(st.just("alpha"), st.sampled_from([0.0, 0.5, 1.0])),
    st.tuples(st.just("speed_move"), st.integers(0, 8), st.floats(-0.3, 1.3), st.floats(-0.3, 1.3)),
    st.tuples(st.just("speed_insert"), st.sampled_from(["start", "end", "nearest"]),
              st.floats(0.01, 0.99), st.floats(0.01, 0.99)),
    st.tuples(st.just("speed_remove"), st.integers(0, 8)),
    st.tuples(st.just("pin"), st.integers(2, 8), st.floats(0.05, 0.95)),
    st.tuples(st.just("unpin"), st.integers(2, 8)),
)


def apply(sc, e):
    kind = e[0]
    if kind == "move":
        return te.move_keyframe(sc, e[1], (e[2], e[3]))
    if kind == "drag":
        return te.drag_keyframe(sc, e[1], (e[2], e[3]), precision=0.5)
    if kind == "insert":
        return te.insert_keyframe(sc, e[1], (e[2], e[3]))
    if kind == "remove":
        return te.remove_keyframe(sc, e[1])
    if kind == "alpha":
        return te.set_alpha(sc, e[1])
    if kind == "speed_move":
        return te.drag_speed_point(sc, e[1], (e[2], e[3]))
    if kind == "speed_insert":
        return te.insert_speed_point(sc, e[1], (e[2], e[3]))
    if kind == "speed_remove":
        return te.remove_speed_point(sc, e[1])
    if kind == "pin":
        return te.pin_at_time(sc, e[1], e[2])
    return te.unpin(sc, keyframe=e[1])


def snapshot(sc):
    s = sc.snapshot()
    return tuple((o.path_points.tobytes(), o.alpha, o.speed_points.tobytes(), o.values) for o in s.objects) + s.values


def check(sc):
    S = sc.speed.points
    assert not invalid_segments(S)
    L = sc.path_length
    for p in sc.pins:
        assert 2 <= p.keyframe <= sc.path.n_points - 3 and 2 <= p.point <= len(S) - 3
        np.testing.assert_allclose(sc.sample([S[p.point, 0]])[0], sc.path.points[p.keyframe], atol=POSITION_TIGHT * L)
    # the pins are in time order and the distances strictly increase along them
    pts = [p.point for p in sc.pins]
    assert pts == sorted(pts)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(edits=st.lists(edit, min_size=1, max_size=14))
def test_random_edits_keep_pins(edits, tmp_path_factory):
    sc = Scene.default()
    assert te.pin_at_time(sc, 3, 0.45).ok
    for e in edits:
        before = snapshot(sc)
        r = apply(sc, e)
        if not r.ok:
            assert snapshot(sc) == before, (e, r.reason)
        check(sc)
    f = tmp_path_factory.mktemp("p") / "s.json"
    sc.save(f)
    from kfeditor.core.scene.model import load_scene
    back = load_scene(f)
    assert snapshot(back) == snapshot(sc)
