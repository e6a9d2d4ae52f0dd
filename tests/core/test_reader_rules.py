"""Issue 17: the reader's fast path for big accepted files (item 1), the
Python API following the file's rules (items 16, 17) and read-only targets
(item 18).  The cost bounds themselves are rows of ``tools/bench.py reader``."""
from __future__ import annotations

import io
import json
import os
import stat

import pytest

from kfeditor.cli import main
from kfeditor.core import jsonread
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.model import Scene, load_scene


def scene_text(**extra) -> str:
    doc = Scene.default().to_dict()
    doc.update(extra)
    return json.dumps(doc)


def write(tmp_path, text: str, name="s.json") -> str:
    f = tmp_path / name
    f.write_text(text, encoding="utf-8")
    return str(f)


# -- item 1: the fast path decides like the strict one ---------------------------------


def test_big_unknown_key_is_kept_as_read_without_a_copy(tmp_path):
    f = write(tmp_path, scene_text(big=[0] * 200_000, objs=[{}] * 1000))
    scene = load_scene(f)
    assert scene.extra["big"] == [0] * 200_000 and scene.extra["objs"] == [{}] * 1000
    # what it saves loads again, equal
    out = tmp_path / "again.json"
    scene.save(out)
    assert load_scene(out).extra == scene.extra


def test_fast_path_reads_a_plain_file_without_the_hooks(monkeypatch, tmp_path):
    """An ordinary file never takes the strict (hooked) parse."""
    called = []
    monkeypatch.setattr(jsonread, "_parse_strict", lambda *a: called.append(1) or (None, True))
    f = write(tmp_path, scene_text(note="a: b", nested={"k:1": [1.5, "x:y", None, True, {"a": {}}]}))
    load_scene(f)
    assert not called


@pytest.mark.parametrize("body,location,words", [
    ('{"a": 1, "a": 2}', "x", '"a" appears more than once'),
    ('{"a:": 1, "a:": 2}', "x", '"a:" appears more than once'),        # colons inside strings too
    ('[{"q": "::"}, {"b": 1, "b": 1}]', "x[1]", '"b" appears more than once'),
    ("[1, NaN]", "x[1]", "NaN is not allowed"),
    ("[1e999]", "x[0]", "out of the range of a 64-bit float"),
    ("[" + "9" * 301 + "]", "x[0]", "an integer of 301 characters is too large"),
])
def test_refused_values_in_unknown_keys_keep_their_location(tmp_path, body, location, words):
    text = scene_text(x=0)
    text = text.replace('"x": 0', '"x": ' + body)
    f = write(tmp_path, text)
    with pytest.raises(SceneError) as e:
        load_scene(f)
    assert f"s.json: {location}: " in str(e.value) and words in str(e.value)


def test_a_string_that_looks_like_a_long_number_is_fine(tmp_path):
    f = write(tmp_path, scene_text(x="1" * 500))
    assert load_scene(f).extra["x"] == "1" * 500


def test_too_deep_unknown_key_still_refused(tmp_path):
    value: list = []
    for _ in range(70):
        value = [value]
    f = write(tmp_path, scene_text(deep=value))
    with pytest.raises(SceneError, match="nested too deeply"):
        load_scene(f)


@pytest.mark.parametrize("value,ok", [
    ([0] * 1000, True),
    ([{}] * 1000 + [[]] * 1000, True),
    ([[1, 2.5]] * 5000, True),
    ({"a": [1, {"b": (None, True, "s")}]}, True),
    ([1.0, float("nan")], False),
    ([[0.0] * 300, [float("inf")]], False),
    ({"a": {1: 2}}, True),                      # keys are only checked for Python data
    ([10**400], True),
])
def test_plain_json(value, ok):
    assert jsonread.plain_json(value)[0] is ok


@pytest.mark.parametrize("value", [{"a": {1: 2}}, [10**400], [1, -(10**299)], [True, 2**70 * 10**280],
                                   [object()], [1.5, float("nan")], {"a": [b"bytes"]}])
def test_plain_json_python_rules(value):
    assert jsonread.plain_json(value, python=True)[0] is False


def test_plain_json_counts_keys_and_depth():
    assert jsonread.plain_json([{"a": 1, "b": {"c": 2}}, {}]) == (True, 3)
    assert jsonread.plain_json([[[]]], max_depth=3)[0] is True
    assert jsonread.plain_json([[[]]], max_depth=2)[0] is False


# -- item 16: from_dict applies the file's rules to Python data ----------------------------


@pytest.mark.parametrize("extra,location,words", [
    ({"big": 10**400}, "big", "an integer of 401 characters is too large"),
    ({"big": [1, -(10**300)]}, "big[1]", "is too large"),
    ({"big": {"n": 10**5000}}, "big.n", "is too large"),
    ({1: 2}, "", "key 1 is not a string"),
    ({"m": {(1, 2): "x"}}, "m", "is not a string"),
    ({"nan": [float("nan")]}, "nan[0]", "numbers must be finite"),
    ({"o": [object()]}, "o[0]", "not a JSON value"),
])
def test_from_dict_refuses_what_the_file_refuses(extra, location, words):
    doc = Scene.default().to_dict()
    doc.update(extra)
    with pytest.raises(SceneError) as e:
        Scene.from_dict(doc)
    assert any(p.location == location and words in p.message for p in e.value.problems), str(e.value)


def test_from_dict_accepts_the_largest_file_integers(tmp_path):
    doc = Scene.default().to_dict()
    doc["big"] = [10**300 - 1, -(10**299 - 1)]
    scene = Scene.from_dict(doc)
    out = tmp_path / "big.json"
    scene.save(out)
    assert load_scene(out).extra["big"] == doc["big"]
    assert main(["check", str(out)]) == 0


# -- item 17: load_scene's argument, numeric arguments ----------------------------------------


@pytest.mark.parametrize("arg,shown", [(None, "<NoneType>"), (123, "<int>"), (1.5, "<float>"),
                                       (["s.json"], "<list>")])
def test_load_scene_of_a_non_name_is_a_scene_error(arg, shown):
    with pytest.raises(SceneError) as e:
        load_scene(arg)
    assert str(e.value).startswith(f"{shown}: not a file name or a stream")


def test_load_scene_reads_a_text_or_binary_stream():
    text = Scene.default().to_json()
    assert load_scene(io.StringIO(text)).to_json() == text
    assert load_scene(io.BytesIO(text.encode())).to_json() == text


def test_load_scene_of_a_bad_stream_names_it(tmp_path):
    with pytest.raises(SceneError, match=r"^<stream>: not valid JSON"):
        load_scene(io.StringIO("{"))
    f = tmp_path / "named.json"
    f.write_text("[]")
    with open(f, encoding="utf-8") as fh, pytest.raises(SceneError, match="named.json: the top level"):
        load_scene(fh)


@pytest.mark.parametrize("fps", ["60", b"60", True, [60], 0, -1, 1e9, 10**400])
def test_velocity_fps_follows_the_fps_rule(fps):
    with pytest.raises(ValueError, match="fps"):
        Scene.default().velocity_at([0.5], fps=fps)


def test_velocity_fps_numbers_still_work():
    s = Scene.default()
    assert s.velocity_at([0.5], fps=30).shape == (1,)
    assert s.velocity_at([0.5], fps=30.0)[0] == s.velocity_at([0.5], fps=30)[0]


@pytest.mark.parametrize("alpha", ["0.5", True, None, [0.5]])
def test_path_alpha_must_be_a_number(alpha):
    from kfeditor.core.curves.path import MotionPath
    with pytest.raises(ValueError, match="alpha must be a number"):
        MotionPath(alpha=alpha)
    assert not MotionPath().set_alpha(alpha).ok


# -- item 18: read-only targets are refused (also for root) -----------------------------------


@pytest.fixture
def read_only(tmp_path):
    f = tmp_path / "ro.json"
    f.write_text("old")
    f.chmod(0o444)
    yield f
    f.chmod(0o644)


def test_cli_refuses_a_read_only_target(read_only, capsys):
    scene = write(read_only.parent, Scene.default().to_json(), "scene.json")
    assert main(["dump", scene, "-o", str(read_only)]) == 2
    assert "ro.json: cannot write: the file is read-only" in capsys.readouterr().err
    assert read_only.read_text() == "old" and stat.S_IMODE(read_only.stat().st_mode) == 0o444


def test_save_refuses_a_read_only_file(read_only):
    with pytest.raises(PermissionError, match="read-only"):
        Scene.default().save(read_only)
    assert read_only.read_text() == "old"
    assert not [n for n in os.listdir(read_only.parent) if n.startswith(".kf-")]
