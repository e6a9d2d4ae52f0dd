"""Scene version 2: many objects on one timeline (docs/scene-format.md,
"Objects"; docs/trace.md).  The format and its refusals, the API, the
object-list edits and their undo, spans in the trace against an independent
reference, and version 1 files moving exactly as before."""
from __future__ import annotations

import json
import math
import unicodedata
from pathlib import Path as FsPath

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kfeditor
from kfeditor.cli import main
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.editing.history import History
from kfeditor.core.scene.model import MAX_OBJECTS, Scene, SceneObject, load_scene
from kfeditor.core.timing.speed import SpeedCurve
from tests.tolerances import POSITION_TIGHT, ROUND_OFF, ULPS

ROOT = FsPath(__file__).resolve().parents[2]
V1 = ROOT / "tests" / "data" / "v1"
V1_SCENES = sorted(p.stem for p in V1.glob("*.json") if not p.stem.endswith(".trace"))

BALL = [[0, 0], [0, 0], [100, 0], [100, 0]]
SHADOW = [[0, 0], [0, 10], [100, 10], [200, 30], [200, 30]]
EASE = [[-0.25, -0.25], [0, 0], [0.5, 0.5], [1, 1], [1.25, 1.25]]


def doc(*objects, **top):
    d = {"format": "kfeditor-scene", "version": 2, "animation": {"frames": 9, "fps": 12}, "objects": list(objects)}
    d.update(top)
    return d


def obj(name, points=BALL, **more):
    o = {"name": name, "path": {"points": points}}
    o.update(more)
    return o


def problems(data):
    with pytest.raises(kfeditor.SceneError) as err:
        Scene.from_dict(data)
    return [(p.location, p.message) for p in err.value.problems]


# -- version 1 files ------------------------------------------------------------------------

@pytest.mark.parametrize("name", V1_SCENES)
def test_a_v1_file_reads_as_one_object_moving_exactly_as_before(name):
    s = load_scene(V1 / f"{name}.json")
    assert [o.name for o in s.objects] == ["object"]
    o = s.objects[0]
    assert (o.span, o.visible, o.locked) == ((0.0, 1.0), True, False)
    before = json.loads((V1 / f"{name}.trace.json").read_text())
    now = s.trace()
    assert now["version"] == 2 and now["frame_count"] == len(before["frames"])
    got = now["objects"][0]
    for key in ("path_length", "keyframes", "keyframe_times"):
        assert got[key] == before[key], key              # bit for bit (repr floats parse exactly)
    # every v1 key of every frame bit for bit (v2.1 adds rotation and mirrored to each frame)
    assert [{k: f[k] for k in b} for f, b in zip(got["frames"], before["frames"])] == before["frames"]


def test_a_v1_file_saves_as_v2_and_keeps_its_extra_keys(tmp_path):
    raw = json.loads((V1 / "demo.json").read_text())
    raw["x-tool"] = {"a": 1}
    f = tmp_path / "a.json"
    f.write_text(json.dumps(raw))
    s = load_scene(f)
    assert s.read_version == 1 and s.extra == {"x-tool": {"a": 1}}
    s.save(f)
    back = json.loads(f.read_text())
    assert back["version"] == 2 and list(back)[:4] == ["format", "version", "animation", "objects"]
    assert back["x-tool"] == {"a": 1} and "path" not in back
    assert load_scene(f).read_version == 2


def test_a_v1_file_with_objects_is_refused_and_v1_locations_stay():
    raw = json.loads((V1 / "demo.json").read_text())
    bad = dict(raw, objects=[])
    assert ("objects", 'objects is a version 2 key (this file says "version": 1)') in problems(bad)
    raw["speed"]["points"][2] = [0.5, -1]
    assert any(loc.startswith("speed.points[") for loc, _ in problems(raw))


# -- the format ---------------------------------------------------------------------------

def test_round_trip_and_key_order(tmp_path):
    d = doc(obj("ball"),
            obj("shadow", SHADOW, speed={"points": EASE, "pins": [{"keyframe": 2, "point": 2}]},
                span=[0.25, 0.75], visible=False, locked=True),
            note="kept")
    s = Scene.from_dict(d)
    f = tmp_path / "s.json"
    s.save(f)
    text = f.read_text()
    back = json.loads(text)
    assert list(back) == ["format", "version", "animation", "objects", "note"]
    assert back["animation"] == {"frames": 9, "fps": 12.0, "loop": "loop"}
    assert list(back["objects"][0]) == ["name", "path", "speed"]           # defaults left out
    assert list(back["objects"][1]) == ["name", "path", "speed", "span", "visible", "locked"]
    assert "pins" not in back["objects"][0]["speed"]
    assert back["objects"][1]["speed"]["pins"] == [{"keyframe": 2, "point": 2}]
    assert '"span": [0.25, 0.75]' in text                                  # one line
    s2 = load_scene(f)
    s2.save(f)
    assert f.read_text() == text                                           # stable
    assert s2.snapshot().values == s.snapshot().values
    assert [o.snapshot().values for o in s2.objects] == [o.snapshot().values for o in s.objects]


def test_an_empty_object_list_and_defaults():
    s = Scene.from_dict({"format": "kfeditor-scene", "version": 2})
    assert s.objects == [] and (s.frames, s.fps, s.loop) == (120, 60.0, "loop")
    assert s.to_dict()["objects"] == [] and s.trace(frames=3)["objects"] == []
    o = Scene.from_dict(doc({"name": "x"})).objects[0]
    assert o.path.n_points == 0 and o.speed.n_points == 4 and o.span == (0.0, 1.0)


@pytest.mark.parametrize("data, location, words", [
    (doc(obj("a"), obj("a")), "objects[1].name", '"a" is already the name of objects[0]'),
    (doc(obj("\u00e9"), obj("e\u0301")), "objects[1].name", "is already the name of objects[0]"),
    (doc(obj("")), "objects[0].name", ""),
    (doc(obj(" a")), "objects[0].name", "white space"),
    (doc(obj("a\u00a0")), "objects[0].name", "white space"),
    (doc(obj("a\u200bb")), "objects[0].name", "format"),
    (doc(obj("a\nb")), "objects[0].name", "control"),
    (doc(obj("x" * 65)), "objects[0].name", ""),
    (doc(obj(5)), "objects[0].name", "string"),
    (doc({"path": {}}), "objects[0]", 'missing required key "name"'),
    (doc(obj("a", span=[0.5, 0.5])), "objects[0].span", "t_in < t_out"),
    (doc(obj("a", span=[-0.1, 0.5])), "objects[0].span", "0 <= t_in"),
    (doc(obj("a", span=[False, 1])), "objects[0].span", "[false, 1]"),
    (doc(obj("a", span=[0.2])), "objects[0].span", "2 numbers"),
    (doc(obj("a", span="all")), "objects[0].span", "2 numbers"),
    (doc(obj("a", visible=1)), "objects[0].visible", "boolean"),
    (doc(obj("a", locked=None)), "objects[0].locked", "boolean"),
    (doc(obj("a", color="red")), "objects[0]", 'unknown key "color"'),
    (doc(obj("a", [[0, 0], [1, 1]])), "objects[0].path.points", "0 control points"),
    (doc(obj("a", [[0, 0], [0, 0], [2e7, 0], [0, 0]])), "objects[0].path.points[2][0]", "coordinate"),
    (doc(obj("a", speed={"points": [[-0.25, -0.25], [0, 0], [0.5, 0.6], [0.6, 0.1], [1, 1], [1.25, 1.25]]})),
     "objects[0].speed.points[2]", "goes down"),
    (doc(obj("a", SHADOW, speed={"points": EASE, "pins": [{"keyframe": 9, "point": 2}]})),
     "objects[0].speed.pins[0].keyframe", ""),
    (doc(obj("a"), path={"points": []}), "path", "in version 2 a path belongs to an object: objects[i].path"),
    (doc(obj("a"), speed={"points": EASE}), "speed", "objects[i].speed"),
    (doc(obj("a"), objects=5), "objects", "array"),
    (doc(5), "objects[0]", "must be an object"),
])
def test_each_rule_is_refused_with_its_location(data, location, words):
    found = problems(data)
    assert any(loc == location and words in msg for loc, msg in found), found


def test_the_1001st_object_is_refused():
    many = [obj(f"o{k}", []) for k in range(MAX_OBJECTS + 1)]
    found = problems(doc(*many))
    assert found[0][0] == "objects" and "at most 1000" in found[0][1]
    assert len(Scene.from_dict(doc(*many[:MAX_OBJECTS])).objects) == MAX_OBJECTS


def test_every_object_problem_is_reported_by_check(tmp_path, capsys):
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(doc(obj("a", span=[1, 0]), obj("a", visible="no"), obj("b", [[0, 0]]))))
    assert main(["check", str(f)]) == 2
    out = capsys.readouterr().out
    for loc in ("objects[0].span", "objects[1].name", "objects[1].visible", "objects[2].path.points"):
        assert f"{f}: {loc}: " in out, out


# -- the API ------------------------------------------------------------------------------

def two():
    return Scene.from_dict(doc(obj("ball"), obj("shadow", SHADOW, span=[0.25, 0.75])))


def test_objects_and_names():
    s = two()
    assert [o.name for o in s.objects] == ["ball", "shadow"]
    assert s.object("shadow") is s.objects[1]
    with pytest.raises(KeyError, match='"ball", "shadow"'):
        s.object("nope")
    t = Scene.from_dict(doc(obj("caf\u00e9")))
    assert t.object(unicodedata.normalize("NFD", "caf\u00e9")).name == "caf\u00e9"     # stored as written


@pytest.mark.parametrize("n", [0, 2])
def test_v1_names_need_exactly_one_object(n):
    s = Scene.from_dict(doc(*[obj(f"o{k}") for k in range(n)]))
    for what in ("path_length", "path", "speed", "pins"):
        with pytest.raises(ValueError, match=r"scene\.object\(name\)"):
            getattr(s, what)
    for call in (lambda: s.sample([0.5]), lambda: s.distance_at([0.5]), lambda: s.keyframe_times(),
                 lambda: s.keyframe_distances(), lambda: s.velocity_at([0.5]), lambda: s.angle_at([0.5])):
        with pytest.raises(ValueError, match=r"scene\.object\(name\)"):
            call()


def test_v1_names_pass_through_with_the_span_applied():
    s = Scene.from_dict(doc(obj("shadow", SHADOW, span=[0.25, 0.75])))
    o = s.objects[0]
    t = np.linspace(0, 1, 17)
    np.testing.assert_array_equal(s.sample(t), o.sample(t))
    np.testing.assert_array_equal(s.distance_at(t), o.distance_at(t))
    np.testing.assert_array_equal(s.keyframe_times(), o.keyframe_times())
    assert s.keyframe_times()[0] == 0.25 and s.keyframe_times()[-1] == 0.75
    assert s.path_length == o.path_length and s.pins == o.pins


def test_a_scene_built_in_python_refuses_duplicate_names():
    a, b = SceneObject("a"), SceneObject("a")
    with pytest.raises(ValueError, match="already the name"):
        Scene(objects=[a, b])
    s = Scene(objects=[SceneObject("a"), SceneObject("b")])
    with pytest.raises(ValueError, match="already the name of objects\\[0\\]"):
        s.objects[1].name = "a"
    assert s.objects[1].name == "b"


# -- the object-list edits ------------------------------------------------------------------

def state(s):
    return (s.snapshot().values,
            [(o.name, o.path.points.tobytes(), o.speed.points.tobytes(), o.snapshot().values) for o in s.objects])


def test_each_edit_and_its_refusals():
    s = two()
    r = s.add_object()
    assert r.ok and s.objects[2].name == "object" and r.index == 2
    assert s.add_object(name="ball").ok is False
    assert s.add_object(name=" bad").ok is False
    r = s.duplicate_object(0)
    assert r.ok and [o.name for o in s.objects] == ["ball", "ball 2", "shadow", "object"]
    assert np.array_equal(s.objects[1].path.points, s.objects[0].path.points)
    assert s.objects[1].path is not s.objects[0].path
    assert s.rename_object(1, "shadow").ok is False and s.objects[1].name == "ball 2"
    assert s.rename_object(1, "hop").ok and s.object("hop") is s.objects[1]
    assert s.move_object(0, 3).ok and [o.name for o in s.objects] == ["hop", "shadow", "object", "ball"]
    assert s.set_span(1, [0.1, 0.2]).ok and s.objects[1].span == (0.1, 0.2)
    assert s.set_span(1, [0.3, 0.2]).ok is False and s.objects[1].span == (0.1, 0.2)
    assert s.set_locked(1, True).ok
    before = state(s)
    for refused in (s.delete_object(1), s.rename_object(1, "z"), s.move_object(1, 0), s.set_span(1, [0, 1])):
        assert not refused.ok and "locked" in refused.reason
    assert state(s) == before
    assert s.set_visible(1, False).ok and s.objects[1].visible is False      # hiding works while locked
    assert s.set_locked(1, False).ok and s.delete_object(1).ok
    assert [o.name for o in s.objects] == ["hop", "object", "ball"]
    assert s.delete_object(7).ok is False


def test_duplicate_names_grow_and_stay_within_the_limit():
    long = "n" * 64
    s = Scene(objects=[SceneObject(long)])
    assert s.duplicate_object(0).ok and s.duplicate_object(0).ok
    names = [o.name for o in s.objects]
    assert names[1:] == ["n" * 62 + " 3", "n" * 62 + " 2"] and all(len(n) <= 64 for n in names)


def test_undo_of_object_edits_restores_exactly_and_keeps_instances():
    s = two()
    h = History(s.snapshot())
    ball, shadow = s.objects
    s.delete_object(0)
    h.commit(s.snapshot(), "delete")
    s.add_object(SceneObject("new", MotionPath([[0, 0], [1, 1], [2, 0]])))
    h.commit(s.snapshot(), "add")
    s.restore(h.undo())
    s.restore(h.undo())
    assert [o.name for o in s.objects] == ["ball", "shadow"]
    assert s.objects[0] is ball and s.objects[1] is shadow          # the same instances come back
    assert ball.timeline is s
    s.restore(h.redo())
    assert [o.name for o in s.objects] == ["shadow"] and ball.timeline is None


OPS = st.one_of(
    st.tuples(st.just("add"), st.sampled_from(["object", "ball", "a b", " bad", "x" * 70])),
    st.tuples(st.just("dup"), st.integers(-1, 6)),
    st.tuples(st.just("del"), st.integers(-1, 6)),
    st.tuples(st.just("ren"), st.integers(0, 6), st.sampled_from(["ball", "b", "c\u0301", "\u0107", "", "q"])),
    st.tuples(st.just("mov"), st.integers(0, 6), st.integers(0, 6)),
    st.tuples(st.just("span"), st.integers(0, 6), st.floats(-0.2, 1.2), st.floats(-0.2, 1.2)),
    st.tuples(st.just("vis"), st.integers(0, 6), st.booleans()),
    st.tuples(st.just("lock"), st.integers(0, 6), st.booleans()),
)


def apply(s, op):
    kind, *a = op
    if kind == "add":
        return s.add_object(name=a[0])
    if kind == "dup":
        return s.duplicate_object(a[0])
    if kind == "del":
        return s.delete_object(a[0])
    if kind == "ren":
        return s.rename_object(a[0], a[1])
    if kind == "mov":
        return s.move_object(a[0], a[1])
    if kind == "span":
        return s.set_span(a[0], [a[1], a[2]])
    if kind == "vis":
        return s.set_visible(a[0], a[1])
    return s.set_locked(a[0], a[1])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(OPS, min_size=1, max_size=25))
def test_random_object_edits_keep_names_unique_and_undo_exactly(ops):
    s = two()
    h = History(s.snapshot())
    states = [state(s)]
    for op in ops:
        before = state(s)
        r = apply(s, op)
        if not r.ok:
            assert state(s) == before, op                       # a refusal changes nothing
            continue
        keys = [unicodedata.normalize("NFC", o.name) for o in s.objects]
        assert len(set(keys)) == len(keys)
        assert all(0 <= o.span[0] < o.span[1] <= 1 for o in s.objects)
        h.commit(s.snapshot(), op[0])
        states.append(state(s))
    back = Scene.from_dict(s.to_dict())                         # what it saves loads
    assert state(back) == state(s)
    while h.can_undo:
        states.pop()
        s.restore(h.undo())
        assert state(s) == states[-1]


# -- the trace: spans against an independent reference ---------------------------------------

def reference_local(t, a, b):
    out = []
    for x in t:
        if x <= a:
            out.append(0.0)
        elif x >= b:
            out.append(1.0)
        else:
            out.append((x - a) / (b - a))
    return np.array(out)


@pytest.mark.parametrize("span", [(0.0, 1.0), (0.25, 0.75), (0.1, 0.3), (0.6, 1.0)])
def test_span_trace_against_a_reference(span):
    frames, fps = 41, 24.0
    whole = Scene.from_dict(doc(obj("o", SHADOW, speed={"points": EASE}), animation={"frames": frames, "fps": fps}))
    ref = whole.objects[0]                       # span [0, 1]: the local motion
    s = Scene.from_dict(doc(obj("o", SHADOW, speed={"points": EASE}, span=list(span)),
                            animation={"frames": frames, "fps": fps}))
    tr = s.trace()["objects"][0]
    t = np.arange(frames) / (frames - 1)
    tau = reference_local(t, *span)
    got = np.array([[f["time"], f["distance"], f["x"], f["y"], f["velocity"]] for f in tr["frames"]])
    np.testing.assert_array_equal(got[:, 0], t)
    np.testing.assert_allclose(got[:, 1], ref.distance_at(tau), rtol=0, atol=ROUND_OFF)
    np.testing.assert_allclose(got[:, 2:4], ref.sample(tau), rtol=0, atol=POSITION_TIGHT * ref.path_length)
    a, b = span
    inside = (t >= a) & (t <= b)
    v_local = ref.velocity_at(tau, frames=frames, fps=fps)
    np.testing.assert_allclose(got[inside, 4], v_local[inside] / (b - a), rtol=ROUND_OFF)
    assert np.all(got[~inside, 4] == 0.0)
    kt = np.array(tr["keyframe_times"])
    np.testing.assert_allclose(kt, (1 - ref.keyframe_times()) * a + ref.keyframe_times() * b, rtol=0, atol=ULPS)
    assert kt[0] == a and kt[-1] == b
    assert tr["span"] == [a, b]


def test_pins_are_local_and_a_pinned_keyframe_arrives_at_its_global_time():
    s = Scene.from_dict(doc(obj("o", SHADOW, speed={"points": EASE, "pins": [{"keyframe": 2, "point": 2}]},
                                span=[0.2, 0.6])))
    o = s.objects[0]
    assert o.keyframe_local_times()[1] == pytest.approx(0.5, abs=ROUND_OFF)
    assert o.keyframe_times()[1] == pytest.approx(0.4, abs=ROUND_OFF)
    np.testing.assert_allclose(o.sample([0.4])[0], o.path.points[2], atol=POSITION_TIGHT * o.path_length)


def test_dump_objects_by_name(tmp_path, capsys):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc(obj("ball"), obj("shadow", SHADOW), obj("third"))))
    out = tmp_path / "t.json"
    assert main(["dump", str(f), "--object", "third", "--object", "ball", "-o", str(out)]) == 0
    tr = json.loads(out.read_text())
    assert [o["name"] for o in tr["objects"]] == ["ball", "third"]            # scene order
    assert tr["frame_count"] == 9 and tr["fps"] == 12.0
    assert main(["dump", str(f), "--object", "nope"]) == 2
    err = capsys.readouterr().err
    assert '"nope"' in err and '"ball", "shadow", "third"' in err and "Traceback" not in err


def test_dump_refuses_more_than_the_row_limit(tmp_path, capsys):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(doc(*[obj(f"o{k}") for k in range(11)])))
    assert main(["dump", str(f), "--frames", "10000000", "-o", str(tmp_path / "t.json")]) == 2
    err = capsys.readouterr().err
    assert "--frames" in err and "--object" in err and not (tmp_path / "t.json").exists()


def test_velocity_at_the_span_ends_is_the_limit_from_inside():
    o = Scene.from_dict(doc(obj("o", SHADOW, span=[0.25, 0.75]))).objects[0]
    v = o.velocity_at([0.25 - 1e-9, 0.25, 0.5, 0.75, 0.75 + 1e-9], frames=9, fps=12)
    inner = o.velocity_at([0.25 + 1e-12, 0.75 - 1e-12], frames=9, fps=12)
    assert v[0] == 0.0 and v[-1] == 0.0
    assert v[1] == pytest.approx(inner[0], rel=1e-6) and v[3] == pytest.approx(inner[1], rel=1e-6)
    assert math.isfinite(v[2]) and v[2] > 0


def test_a_detached_object_uses_the_default_timeline():
    o = SceneObject("o", MotionPath([[0, 0], [0, 0], [1, 0], [1, 0]]), SpeedCurve(EASE))
    assert (o.frames, o.fps, o.loop) == (120, 60.0, "loop")
    assert o.velocity_at([0.5]).shape == (1,)


@pytest.mark.parametrize("data, location", [
    (doc(obj("x" * 65)), "objects[0].name"),
    (doc(obj("")), "objects[0].name"),
    (doc(obj("a", span=[-0.1, 0.5])), "objects[0].span"),
    (doc(obj("a", span=[False, 1])), "objects[0].span"),
])
def test_one_problem_is_one_line(data, location):
    found = problems(data)
    assert [loc for loc, _ in found] == [location], found
    assert "'" not in found[0][1] and "False" not in found[0][1]        # plain words, JSON values


def test_a_refused_number_is_said_once_where_it_is():
    text = '{"format": "kfeditor-scene", "version": 2, "animation": {"frames": 1e400},'\
           ' "objects": [{"name": "a", "span": [0, 1e400]}]}'
    from kfeditor.core.jsonread import parse_json_bytes
    data, clean = parse_json_bytes(text.encode())
    with pytest.raises(kfeditor.SceneError) as err:
        Scene.from_dict(data, _clean=clean)
    locs = [p.location for p in err.value.problems]
    assert locs == ["animation.frames", "objects[0].span[1]"], str(err.value)


@pytest.mark.parametrize("version", [3, "2", True])
def test_a_file_that_is_not_version_1_is_not_told_it_is(version):
    found = problems({"format": "kfeditor-scene", "version": version, "objects": []})
    assert [loc for loc, _ in found] == ["version"], found


def test_an_object_with_an_unknown_key_still_has_its_curves_checked():
    bad = {"points": [[-0.25, -0.25], [0, 0], [0.5, 0.6], [0.6, 0.1], [1, 1], [1.25, 1.25]]}
    found = problems(doc(obj("a", zz=1, speed=bad), {"speed": bad}))
    locs = [loc for loc, _ in found]
    assert "objects[0]" in locs and "objects[0].speed.points[2]" in locs
    assert "objects[1]" in locs and "objects[1].speed.points[2]" in locs


def test_extra_keys_never_write_a_file_that_is_refused(tmp_path):
    s = Scene(extra={"path": {"points": []}})
    with pytest.raises(ValueError, match="belongs to an object"):
        s.save(tmp_path / "a.json")
    assert not (tmp_path / "a.json").exists()


def test_a_span_compares_equal_to_its_list():
    o = Scene.from_dict(doc(obj("a", span=[0.25, 0.75]))).objects[0]
    assert o.span == [0.25, 0.75] and o.span == (0.25, 0.75) and [0.25, 0.75] == o.span
    assert o.span != [0.25, 0.5] and (o.span.t_in, o.span.t_out) == (0.25, 0.75)


def test_a_very_narrow_span_warns_nothing(recwarn):
    s = Scene.from_dict(doc(obj("a", span=[0, 5e-324])))
    s.trace(frames=5)
    s.objects[0].velocity_at([0.0, 0.5])
    assert not [w for w in recwarn.list if issubclass(w.category, RuntimeWarning)]


def test_check_reports_the_problems_of_every_object():
    bad = [obj(f"o{k}", span=[0.5, 0.1]) for k in range(60)]
    found = problems(doc(*bad))
    assert [loc for loc, _ in found] == [f"objects[{k}].span" for k in range(60)]


@pytest.mark.parametrize("version", [1, 2])
def test_a_bad_point_in_the_first_file_a_process_checks_is_located(tmp_path, version):
    """The point validator is made before the first point list is checked
    (a fresh process once exited 1 here, an internal error)."""
    import subprocess
    import sys
    pts = [[0, 0], [1, "x"], [2, 2]]
    data = ({"format": "kfeditor-scene", "version": 1, "path": {"points": pts}} if version == 1 else
            {"format": "kfeditor-scene", "version": 2, "objects": [{"name": "a", "path": {"points": pts}}]})
    f = tmp_path / "s.json"
    f.write_text(json.dumps(data))
    r = subprocess.run([sys.executable, "-m", "kfeditor", "check", str(f)], capture_output=True, text=True)
    where = "path.points[1][1]" if version == 1 else "objects[0].path.points[1][1]"
    assert r.returncode == 2 and f"{f}: {where}: must be a number" in r.stdout, r.stdout + r.stderr
