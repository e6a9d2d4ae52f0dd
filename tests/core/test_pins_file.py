"""speed.pins in scene files: load (heal stale distances), every rule of the
format refused with the pin's location, save/load identity, the trace."""
from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from kfeditor.cli import main
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.fields import fields_of, schema_slot
from kfeditor.core.scene.model import Scene, SceneObject, load_scene
from kfeditor.core.scene.validation import schema
from kfeditor.core.timing.pins import Pin
from tests.tolerances import HEAL, POSITION_TIGHT, ULPS

XS = np.arange(-1, 7) * 100.0     # P[1..6] at x = 0 .. 500 on a line: d_i = (i - 1) / 5


def doc(pins, speed=None, path=None):
    return {"format": "kfeditor-scene", "version": 1,
            "path": {"alpha": 0.0, "points": path if path is not None else [[x, 0.0] for x in XS]},
            "speed": {"points": speed or [[-0.25, -0.25], [0, 0], [0.3, 0.123], [0.6, 0.7], [1, 1], [1.25, 1.25]],
                      "pins": pins}}


def problems_of(d, tmp_path, capsys):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(d))
    assert main(["check", str(f)]) == 2
    out = capsys.readouterr().out
    return [line for line in out.splitlines() if line]


def test_stale_distance_is_healed_on_load():
    s = Scene.from_dict(doc([{"keyframe": 3, "point": 2}]))
    assert s.pins == (Pin(3, 2),)
    assert s.speed.points[2, 1] == pytest.approx(0.4, abs=HEAL)     # stored 0.123
    assert s.keyframe_times()[2] == 0.3                              # P[3] is reached at S[2].x exactly
    np.testing.assert_allclose(s.sample([0.3])[0], [200.0, 0.0], atol=POSITION_TIGHT * s.path_length)


def test_save_load_is_the_identity_and_empty_pins_are_not_written(tmp_path):
    s = Scene.from_dict(doc([{"keyframe": 4, "point": 3}, {"keyframe": 2, "point": 2}]))
    assert s.pins == (Pin(2, 2), Pin(4, 3))
    f = tmp_path / "a.json"
    s.save(f)
    t = load_scene(f)
    assert t.to_json() == s.to_json() and t.pins == s.pins
    assert np.array_equal(t.speed.points, s.speed.points)
    plain = Scene.from_dict(doc([]))
    assert '"pins"' not in plain.to_json()


@pytest.mark.parametrize("pins, where, words", [
    ([{"keyframe": 1, "point": 2}], "speed.pins[0].keyframe", "first and last"),
    ([{"keyframe": 6, "point": 2}], "speed.pins[0].keyframe", "first and last"),
    ([{"keyframe": 9, "point": 2}], "speed.pins[0].keyframe", "no such keyframe"),
    ([{"keyframe": 3, "point": 1}], "speed.pins[0].point", "fixed points"),
    ([{"keyframe": 3, "point": 0}], "speed.pins[0].point", "virtual"),
    ([{"keyframe": 3, "point": 2}, {"keyframe": 3, "point": 3}], "speed.pins[1].keyframe", "already pinned"),
    ([{"keyframe": 3, "point": 2}, {"keyframe": 4, "point": 2}], "speed.pins[1].point", "already pinned"),
    ([{"keyframe": 4, "point": 2}, {"keyframe": 3, "point": 3}], "speed.pins[0]", "order in time"),
    ([{"keyframe": 3}], "speed.pins[0]", "missing required key \"point\""),
    ([{"keyframe": 3, "point": 2.5}], "speed.pins[0].point", "integer"),
    ([{"keyframe": True, "point": 2}], "speed.pins[0].keyframe", "boolean"),
    ([{"keyframe": 3, "point": 2, "time": 0.3}], "speed.pins[0]", "unknown key"),
    ({"keyframe": 3, "point": 2}, "speed.pins", "array"),
])
def test_every_pin_rule_is_refused_with_its_location(pins, where, words, tmp_path, capsys):
    lines = problems_of(doc(pins), tmp_path, capsys)
    assert any(f": {where}: " in line and words in line for line in lines), lines


def test_a_pin_the_curve_cannot_hold_names_the_pin(tmp_path, capsys):
    # keyframe 5 (d = 0.8) pinned at t = 0.1 while the next point, (0.6, 0.7), is lower
    lines = problems_of(doc([{"keyframe": 5, "point": 2}]), tmp_path, capsys)
    assert any(": speed.pins[0]: " in line and "keyframe 5" in line for line in lines), lines


def test_equal_distances_get_their_own_reason(tmp_path, capsys):
    pts = [[x, 0.0] for x in XS]
    pts[4] = pts[3]                      # P[3] == P[4]: a zero-length segment with alpha 0.5
    d = doc([{"keyframe": 3, "point": 2}, {"keyframe": 4, "point": 3}], path=pts)
    d["path"]["alpha"] = 0.5
    lines = problems_of(d, tmp_path, capsys)
    assert any(": speed.pins[1]: " in line and "same distance" in line for line in lines), lines


def test_a_path_of_length_zero_has_no_pins(tmp_path, capsys):
    d = doc([{"keyframe": 3, "point": 2}], path=[[1.0, 2.0]] * 8)
    lines = problems_of(d, tmp_path, capsys)
    assert any(": speed.pins[0]: " in line and "length 0" in line for line in lines), lines


def test_dump_render_export_refuse_a_bad_pin(tmp_path, capsys):
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc([{"keyframe": 1, "point": 2}])))
    for argv in (["dump", str(f)], ["export", str(f), "-o", str(tmp_path / "x.svg")],
                 ["render", str(f), "-o", str(tmp_path / "x.png")]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert f"{f}: speed.pins[0].keyframe:" in err and "Traceback" not in err


def test_the_trace_has_keyframe_times_and_velocity():
    s = Scene.from_dict(doc([{"keyframe": 3, "point": 2}]))
    tr = s.trace(frames=11)["objects"][0]
    assert tr["keyframe_times"][2] == 0.3 and tr["keyframe_times"][0] == 0.0 and tr["keyframe_times"][-1] == 1.0
    v = np.array([f["velocity"] for f in tr["frames"]])
    t = np.array([f["time"] for f in tr["frames"]])
    np.testing.assert_allclose(v, s.velocity_at(t, frames=11), rtol=ULPS)
    assert np.all(v > 0)


def test_the_published_schema_declares_every_field():
    sch = schema()
    for owner in (Scene, SceneObject):
        for f in fields_of(owner):
            holder, key = schema_slot(sch, owner.__name__, f)
            assert holder[key] == f.schema, f.name


KEYFRAME_SETS = [c for r in (1, 2, 3) for c in itertools.combinations(range(2, 6), r)]


@st.composite
def pinned_cases(draw):
    """One to three pins, each keyframe ``i`` (of 2 .. 5, at distance
    ``(i - 1) / 5``) held at a time within 0.05 of that distance: distinct,
    increasing times by construction (the distances are 0.2 apart), and a
    speed curve that never folds back (a single pin holds from 0.128 to
    0.872 on this path, and the steps between pins keep their slopes
    between 2/3 and 2), so every example reaches the check."""
    keys = draw(st.sampled_from(KEYFRAME_SETS))
    offsets = draw(st.lists(st.floats(-0.05, 0.05), min_size=len(keys), max_size=len(keys)))
    return [(i, (i - 1) / 5 + o) for i, o in zip(keys, offsets)]


@settings(max_examples=25, deadline=None)
@given(pinned_cases())
def test_pins_loaded_from_a_file_hold(pins):
    times = [t for _, t in pins]
    assert times == sorted(set(times))
    speed = [[-0.25, -0.25], [0, 0]] + [[t, 0.5] for t in times] + [[1, 1], [1.25, 1.25]]
    raw = [{"keyframe": i, "point": 2 + n} for n, (i, _) in enumerate(pins)]
    s = Scene.from_dict(doc(raw, speed=speed))
    event("reached the check")      # --hypothesis-show-statistics: every example
    for (i, _), t in zip(pins, times):
        np.testing.assert_allclose(s.sample([t])[0], s.path.points[i], atol=POSITION_TIGHT * s.path_length)


def test_a_pin_that_folds_the_speed_curve_back_is_refused_by_name():
    # keyframe 2 (distance 0.2) at time 0.05: the first segment would have
    # to run back in time to get there from the origin's tangent
    speed = [[-0.25, -0.25], [0, 0], [0.05, 0.5], [1, 1], [1.25, 1.25]]
    with pytest.raises(SceneError) as err:
        Scene.from_dict(doc([{"keyframe": 2, "point": 2}], speed=speed))
    assert "speed.pins[0]" in str(err.value) and "folds back in time" in str(err.value)
