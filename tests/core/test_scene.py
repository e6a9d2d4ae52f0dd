"""Scene API (SPEC sections 2, 3, 5): load/save round trip, unknown keys,
atomic save, evaluation delegation, revision, trace."""
from __future__ import annotations

import io
import json
import math
import os
from pathlib import Path as FsPath

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import kfeditor
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, LOOP_MODES
from kfeditor.core.scene import model as scene_mod
from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import problems as speed_problems
from tests.tolerances import ROUND_OFF

ASSETS = FsPath(__file__).resolve().parents[2] / "assets" / "scenes"
LINE = [[-1.0, 0.0], [0.0, 0.0], [10.0, 0.0], [11.0, 0.0]]  # uniform CR: x(u) stays monotone, length 10


def line_scene(**kw) -> Scene:
    return Scene(MotionPath(LINE), SpeedCurve(DEFAULT_SPEED_POINTS), **kw)


# -- the public API ----------------------------------------------------------


def test_public_api(tmp_path):
    assert issubclass(kfeditor.SceneError, ValueError)
    f = tmp_path / "line.json"
    line_scene().save(f)
    scene = kfeditor.load_scene(str(f))
    assert isinstance(scene, kfeditor.Scene)
    assert scene.path_length == pytest.approx(10.0, abs=ROUND_OFF)
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(scene.distance_at(t), t, atol=ROUND_OFF)   # default speed: distance == time
    np.testing.assert_allclose(scene.sample(t), np.c_[10 * t, 0 * t], atol=1e-8)
    np.testing.assert_allclose(scene.angle_at(t), 0.0, atol=ROUND_OFF)
    scene.save(tmp_path / "copy.json")
    assert load_scene(tmp_path / "copy.json").to_dict() == scene.to_dict()  # PathLike works too


def test_times_validation():
    s = line_scene()
    assert s.sample([0.5]).shape == (1, 2)
    assert s.distance_at(0.25).shape == (1,)               # a scalar is one time
    assert s.distance_at([]).shape == (0,)
    assert s.distance_at([[0.0, 1.0]]).shape == (2,)        # flattened
    np.testing.assert_array_equal(s.distance_at([-1e-13, 1 + 1e-13]), [0.0, 1.0])  # float overshoot clipped
    for bad in ([1.1], [-0.01], [float("nan")], [0.5, float("inf")], ["x"]):
        with pytest.raises(ValueError):
            s.sample(bad)


def test_empty_and_one_keyframe():
    empty = Scene()
    assert empty.path_length == 0.0
    assert np.isnan(empty.sample([0.0, 1.0])).all()
    one = Scene(MotionPath([[0, 0], [3, 4], [6, 8]]))
    np.testing.assert_array_equal(one.sample([0, 0.5, 1]), [[3, 4]] * 3)
    np.testing.assert_array_equal(one.angle_at([0, 0.5]), [0, 0])


def test_default_scene():
    s = Scene.default()
    assert s.path.n_keyframes >= 2 and s.path_length > 0
    assert (s.frames, s.fps, s.loop) == (120, 60.0, "loop")
    Scene.from_dict(s.to_dict())


def test_defaults_for_missing_sections():
    s = Scene.from_dict({"format": "kfeditor-scene", "version": 1})
    assert s.path.n_points == 0 and s.path.alpha == 0.0
    np.testing.assert_array_equal(s.speed.points, DEFAULT_SPEED_POINTS)
    assert (s.frames, s.fps, s.loop) == (120, 60.0, "loop")
    s = Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"alpha": 0.5},
                         "speed": {}, "animation": {"fps": 30}})
    assert s.path.alpha == 0.5 and s.fps == 30.0 and s.frames == 120


def test_integral_float_frames_accepted():
    s = Scene.from_dict({"format": "kfeditor-scene", "version": 1.0, "animation": {"frames": 12.0}})
    assert s.frames == 12 and type(s.frames) is int


def test_tuples_accepted_in_from_dict():
    s = Scene.from_dict({"format": "kfeditor-scene", "version": 1,
                         "path": {"points": ((0, 0), (1, 1), (2, 0))}})
    assert s.path.n_keyframes == 1


def test_attribute_validation():
    s = Scene()
    for name, bad in (("frames", 1), ("frames", True), ("frames", 2.5), ("frames", 10_000_001),
                      ("fps", 0), ("fps", float("nan")), ("fps", 1001), ("fps", "60"),
                      ("loop", "bounce")):
        with pytest.raises(ValueError):
            setattr(s, name, bad)
    with pytest.raises(TypeError):
        s.path = [[0, 0], [1, 1], [2, 2]]
    s.frames = np.int64(30)
    assert s.frames == 30 and type(s.frames) is int


# -- revision ----------------------------------------------------------------


def test_revision_changes_on_every_edit():
    s = Scene.default()
    seen = [s.revision]

    def changed():
        r = s.revision
        assert r not in seen
        seen.append(r)

    assert s.revision == seen[-1]           # reading does not change it
    assert s.path.move(1, (1.0, 2.0)).ok
    changed()
    assert s.speed.move(2, (0.4, 0.3)).ok
    changed()
    s.frames = 48
    changed()
    s.fps = 24
    changed()
    s.loop = "pingpong"
    changed()
    s.path.set_alpha(0.5)
    changed()
    s.path = s.path.copy()                  # same revision number, different object
    changed()
    s.speed = SpeedCurve()
    changed()
    s.frames = 48                           # no change, no bump
    assert s.revision == seen[-1]


# -- trace (SPEC section 3) --------------------------------------------------


def test_trace_frames_and_format():
    s = line_scene(frames=5)
    whole = s.trace()
    assert whole["format"] == "kfeditor-trace" and whole["version"] == 2
    assert whole["frame_count"] == s.frames and whole["fps"] == s.fps and len(whole["objects"]) == 1
    tr = whole["objects"][0]
    assert tr["name"] == "object" and tr["span"] == [0.0, 1.0]
    assert tr["keyframes"] == 2 and tr["path_length"] == pytest.approx(10.0)
    fr = tr["frames"]
    assert [f["frame"] for f in fr] == [0, 1, 2, 3, 4]
    assert [f["time"] for f in fr] == [k / 4 for k in range(5)]
    assert fr[-1]["time"] == 1.0 and fr[-1]["distance"] == pytest.approx(1.0, abs=ROUND_OFF)
    assert fr[2]["x"] == pytest.approx(5.0, abs=1e-8) and fr[2]["angle"] == pytest.approx(0.0, abs=ROUND_OFF)
    assert list(fr[0]) == ["frame", "time", "distance", "x", "y", "angle", "velocity", "rotation", "mirrored"]
    assert len(s.trace(frames=7)["objects"][0]["frames"]) == 7
    with pytest.raises(ValueError):
        s.trace(frames=1)


def test_trace_empty_and_one_keyframe():
    tr = Scene(frames=3).trace()["objects"][0]
    assert tr["keyframes"] == 0 and tr["path_length"] == 0.0
    assert all(f["x"] is None and f["y"] is None and f["angle"] is None for f in tr["frames"])
    assert [f["distance"] for f in tr["frames"]] == pytest.approx([0, 0.5, 1])
    tr = Scene(MotionPath([[0, 0], [3, 4], [9, 9]]), frames=3).trace()["objects"][0]
    assert tr["keyframes"] == 1
    assert all((f["x"], f["y"], f["angle"]) == (3.0, 4.0, 0) for f in tr["frames"])


@pytest.mark.parametrize("scene", [Scene.default(), Scene(frames=4), Scene(MotionPath([[0, 0], [3, 4], [9, 9]]))],
                         ids=["demo", "empty", "one"])
def test_write_trace_equals_trace(scene):
    buf = io.StringIO()
    scene.write_trace(buf, frames=300)
    text = buf.getvalue()
    assert json.loads(text) == scene.trace(frames=300)
    assert "NaN" not in text and "Infinity" not in text


def test_write_trace_chunks_join(monkeypatch):
    s = Scene.default()
    buf = io.StringIO()
    from kfeditor.core.scene import trace
    orig = trace.object_chunks
    monkeypatch.setattr(trace, "object_chunks", lambda obj, frames=None, chunk=None: orig(obj, frames, chunk=7))
    s.write_trace(buf, frames=50)
    data = json.loads(buf.getvalue())["objects"][0]
    assert [f["frame"] for f in data["frames"]] == list(range(50))


def test_frame_times_exact():
    s = Scene(frames=7)
    t = s.frame_times()
    assert t.tolist() == [k / 6 for k in range(7)]
    assert s.frame_times(2).tolist() == [0.0, 1.0]


# -- save ----------------------------------------------------------------------


def test_saved_file_layout(tmp_path):
    s = Scene.default()
    s.extra = {"zeta": 1, "alpha_tool": {"b": [1, 2], "a": "é"}}
    f = tmp_path / "s.json"
    s.save(f)
    text = f.read_text(encoding="utf-8")
    data = json.loads(text)
    assert list(data) == ["format", "version", "animation", "objects", "alpha_tool", "zeta"]
    obj = data["objects"][0]
    assert list(obj) == ["name", "path", "speed"]
    assert list(obj["path"]) == ["alpha", "points"] and list(data["animation"]) == ["frames", "fps", "loop"]
    assert '        "points": [\n          [-380.0, -120.0],\n' in text     # one point per line
    assert text.endswith("}\n") and "é" in text
    s.save(f)
    assert f.read_text(encoding="utf-8") == text                   # stable


def test_unknown_top_level_keys_kept(tmp_path):
    doc = Scene.default().to_dict()
    doc["x-other-tool"] = {"nested": [1, {"deep": None}], "n": 1.5}
    doc["comment"] = "hello"
    f = tmp_path / "a.json"
    f.write_text(json.dumps(doc))
    s = load_scene(f)
    assert s.extra == {"x-other-tool": {"nested": [1, {"deep": None}], "n": 1.5}, "comment": "hello"}
    s.save(f)
    again = json.loads(f.read_text())
    assert again["x-other-tool"] == doc["x-other-tool"] and again["comment"] == "hello"


def test_lone_surrogate_in_extra_is_saved(tmp_path):
    f = tmp_path / "a.json"
    f.write_text('{"format": "kfeditor-scene", "version": 1, "note": "\\ud800"}')
    s = load_scene(f)
    s.save(f)
    assert load_scene(f).extra == {"note": "\ud800"}


def test_save_failure_leaves_old_file(tmp_path, monkeypatch):
    f = tmp_path / "keep.json"
    f.write_text("old contents")
    s = Scene.default()

    def boom(*a, **k):
        raise OSError(28, "No space left on device")

    for target in ("replace", "fsync"):
        with monkeypatch.context() as m:
            m.setattr(scene_mod.os, target, boom)
            with pytest.raises(OSError):
                s.save(f)
        assert f.read_text() == "old contents"
        assert os.listdir(tmp_path) == ["keep.json"]            # no temporary file left behind
    with monkeypatch.context() as m:
        m.setattr(Scene, "to_json", lambda self, ensure_ascii=False: (_ for _ in ()).throw(RuntimeError("x")))
        with pytest.raises(RuntimeError):
            s.save(f)
    assert f.read_text() == "old contents"
    s.save(f)
    assert load_scene(f).to_dict() == s.to_dict()


def test_save_keeps_permissions_and_follows_symlink(tmp_path):
    real = tmp_path / "real.json"
    Scene().save(real)
    os.chmod(real, 0o640)
    link = tmp_path / "link.json"
    link.symlink_to(real)
    Scene.default().save(link)
    assert link.is_symlink()
    assert os.stat(real).st_mode & 0o777 == 0o640
    assert load_scene(real).path.n_points == Scene.default().path.n_points


def test_save_refuses_non_json_extra(tmp_path):
    f = tmp_path / "x.json"
    f.write_text("old")
    s = Scene()
    s.extra = {"bad": float("nan")}
    with pytest.raises(ValueError):
        s.save(f)
    assert f.read_text() == "old"


def test_copy_is_independent():
    s = Scene.default()
    s.extra = {"k": [1]}
    c = s.copy()
    c.path.move(1, (5.0, 5.0))
    c.extra["k"].append(2)
    c.frames = 10
    assert s.to_dict() != c.to_dict()
    assert s.extra == {"k": [1]} and s.frames == 120


# -- round trip (hypothesis) -----------------------------------------------------

coord = st.floats(min_value=-1e7, max_value=1e7, allow_nan=False, allow_infinity=False)
point = st.tuples(coord, coord)


@st.composite
def speed_points(draw):
    k = draw(st.integers(0, 4))
    jitter = st.floats(-0.3, 0.3)
    inner = [((i + 1) / (k + 1) + draw(jitter) / (k + 1), (i + 1) / (k + 1) + draw(jitter) / (k + 1))
             for i in range(k)]
    first = (-draw(st.floats(0.05, 1.0)), -draw(st.floats(0.0, 1.0)))
    last = (1 + draw(st.floats(0.05, 1.0)), 1 + draw(st.floats(0.0, 1.0)))
    pts = [first, (0.0, 0.0), *inner, (1.0, 1.0), last]
    assume(not speed_problems(pts))
    return pts


json_leaf = st.none() | st.booleans() | st.integers(-10**20, 10**20) |\
    st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8)
json_value = st.recursive(json_leaf, lambda inner: st.lists(inner, max_size=3) |
                          st.dictionaries(st.text(max_size=5), inner, max_size=3), max_leaves=8)


@st.composite
def scenes(draw):
    n = draw(st.sampled_from([0, 3, 4, 5, 8]))
    pts = draw(st.lists(point, min_size=n, max_size=n))
    alpha = draw(st.sampled_from([0.0, 0.5, 1.0]) | st.floats(0, 1))
    extra = draw(st.dictionaries(st.text(min_size=1, max_size=6).filter(lambda k: k not in scene_mod.KNOWN_KEYS),
                                 json_value, max_size=3))
    return Scene(MotionPath(pts, alpha=alpha), SpeedCurve(draw(speed_points())),
                 frames=draw(st.integers(2, 10_000_000)),
                 fps=draw(st.floats(min_value=0, max_value=1000, exclude_min=True)),
                 loop=draw(st.sampled_from(LOOP_MODES)), extra=extra)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                  HealthCheck.filter_too_much])
@given(scene=scenes())
def test_save_load_identity(tmp_path, scene):
    f = tmp_path / "rt.json"
    scene.save(f)
    back = load_scene(f)
    assert back.to_dict() == scene.to_dict()
    np.testing.assert_array_equal(back.path.points, scene.path.points)   # bit-exact floats
    np.testing.assert_array_equal(back.speed.points, scene.speed.points)
    assert back.path.alpha == scene.path.alpha and back.fps == scene.fps
    back.save(f)
    assert load_scene(f).to_json() == scene.to_json()


# -- sample scenes ---------------------------------------------------------------

SAMPLES = sorted(ASSETS.glob("*.json"))


def test_samples_exist():
    names = {p.stem for p in SAMPLES}
    assert {"demo", "ease-in-out", "loop", "cusp", "one-keyframe", "empty"} <= names


@pytest.mark.parametrize("f", SAMPLES, ids=[p.stem for p in SAMPLES])
def test_sample_scene_loads_and_is_canonical(f):
    s = load_scene(f)
    assert s.to_json() == f.read_text(encoding="utf-8")   # written by Scene.save
    tr = s.trace(frames=50)
    assert len(tr["objects"]) == len(s.objects)
    for obj, got in zip(s.objects, tr["objects"]):
        assert len(got["frames"]) == 50
        if obj.path.n_keyframes >= 2:
            assert all(math.isfinite(fr["x"]) for fr in got["frames"])


def test_utf8_bom_and_crlf_accepted(tmp_path):
    f = tmp_path / "bom.json"
    f.write_bytes(b"\xef\xbb\xbf" + Scene.default().to_json().replace("\n", "\r\n").encode())
    assert load_scene(f).to_dict() == Scene.default().to_dict()
