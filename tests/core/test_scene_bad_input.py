"""Every bad input of issue 2 ("Bad input it must survive"): exit 2, one line
per problem naming the file and the JSON location, no traceback, nothing
written.  Run in-process through kfeditor.cli.main (fast); a few of them also
run as real subprocesses in test_cli.py."""
from __future__ import annotations

import json
import os

import pytest

import kfeditor
from kfeditor.cli import main
from kfeditor.core import jsonread
from kfeditor.core.errors import SceneError
from kfeditor.core.scene import model as scene_mod


def good(**over):
    """A valid scene document with top-level sections replaced by ``over``."""
    doc = {
        "format": "kfeditor-scene",
        "version": 1,
        "path": {"alpha": 0.0, "points": [[0, 0], [10, 0], [20, 10], [30, 0], [40, 0]]},
        "speed": {"points": [[-0.25, -0.25], [0, 0], [1, 1], [1.25, 1.25]]},
        "animation": {"frames": 24, "fps": 24, "loop": "once"},
    }
    doc.update(over)
    return doc


def path_with(points, alpha=0.0):
    return good(path={"alpha": alpha, "points": points})


def speed_with(points):
    return good(speed={"points": points})


def anim(**over):
    a = {"frames": 24, "fps": 24, "loop": "once"}
    a.update(over)
    return good(animation=a)


def raw(text: str) -> bytes:
    return text.encode("utf-8")


def deep(n: int) -> str:
    return "[" * n + "]" * n


POINTS = '[[0, 0], [10, 0], [20, 10], [30, 0]]'
SPEED = '[[-0.25, -0.25], [0, 0], [1, 1], [1.25, 1.25]]'


def doc_text(path_points=POINTS, speed_points=SPEED, alpha="0", frames="24", fps="24", extra=""):
    return ('{"format": "kfeditor-scene", "version": 1, '
            f'"path": {{"alpha": {alpha}, "points": {path_points}}}, '
            f'"speed": {{"points": {speed_points}}}, '
            f'"animation": {{"frames": {frames}, "fps": {fps}, "loop": "loop"}}{extra}}}')


# (id, file content (bytes, or a dict/list written as JSON), location, words in the message)
# location "" means the whole file: the line is then "FILE: message".
CASES = [
    ("empty", b"", "", "empty file"),
    ("whitespace", b"  \n\t\n", "", "empty"),
    ("not-json", raw('{"format": "kfeditor-scene",\n  "version": 1,\n  oops}'), "", "line 3, column 3"),
    ("truncated", raw('{"format": "kfeditor-scene", "version": 1, "path": {"points": [[0, 0], [1'), "",
     "not valid JSON"),
    ("trailing-garbage", raw(json.dumps(good()) + " x"), "", "not valid JSON"),
    ("binary", bytes(range(256)) * 8, "", "binary"),
    ("not-utf8", b'{"format": "kfeditor-scene", "x": "\xff\xfe"}', "", "not UTF-8"),
    ("list", [1, 2, 3], "", "top level must be a JSON object"),
    ("string", "a scene", "", "top level must be a JSON object"),
    ("number", 42, "", "top level must be a JSON object"),
    ("null", None, "", "top level must be a JSON object"),
    ("wrong-format", good(format="lottie"), "format", "not a kfeditor scene"),
    ("missing-format", {k: v for k, v in good().items() if k != "format"}, "", '"format"'),
    ("missing-version", {k: v for k, v in good().items() if k != "version"}, "", '"version"'),
    ("future-version", good(version=3), "version", "newer kfeditor"),
    ("version-zero", good(version=0), "version", "unsupported version"),
    ("version-string", good(version="1"), "version", "must be an integer"),
    ("version-bool", good(version=True), "version", "boolean"),
    ("nan-coordinate", raw(doc_text(path_points="[[0, 0], [NaN, 1], [2, 2], [3, 3]]")),
     "path.points[1][0]", "NaN"),
    ("infinity-fps", raw(doc_text(fps="Infinity")), "animation.fps", "Infinity"),
    ("minus-infinity-speed", raw(doc_text(speed_points="[[-0.25, -Infinity], [0, 0], [1, 1], [1.25, 1.25]]")),
     "speed.points[0][1]", "-Infinity"),
    ("overflow-literal", raw(doc_text(alpha="1e999")), "path.alpha", "finite"),
    ("huge-integer", raw(doc_text(frames="1" * 400)), "animation.frames", "too large"),
    ("nan-in-extra", raw(doc_text(extra=', "notes": {"weight": NaN}')), "notes.weight", "NaN"),
    ("frames-string", anim(frames="120"), "animation.frames", "must be an integer"),
    ("frames-true", anim(frames=True), "animation.frames", "boolean"),
    ("frames-float", anim(frames=12.5), "animation.frames", "must be an integer"),
    ("frames-one", anim(frames=1), "animation.frames", "[2, 10000000]"),
    ("frames-zero", anim(frames=0), "animation.frames", "[2, 10000000]"),
    ("frames-negative", anim(frames=-5), "animation.frames", "[2, 10000000]"),
    ("frames-too-many", anim(frames=10_000_001), "animation.frames", "[2, 10000000]"),
    ("frames-null", anim(frames=None), "animation.frames", "null"),
    ("fps-zero", anim(fps=0), "animation.fps", "(0, 1000]"),
    ("fps-negative", anim(fps=-30), "animation.fps", "(0, 1000]"),
    ("fps-too-high", anim(fps=1000.5), "animation.fps", "(0, 1000]"),
    ("fps-string", anim(fps="60"), "animation.fps", "must be a number"),
    ("fps-false", anim(fps=False), "animation.fps", "boolean"),
    ("loop-unknown", anim(loop="bounce"), "animation.loop", "unknown loop mode"),
    ("loop-number", anim(loop=1), "animation.loop", "unknown loop mode"),
    ("animation-unknown-key", anim(frame=12), "animation", '"frame"'),
    ("animation-not-object", good(animation=[120, 60]), "animation", "must be an object"),
    ("path-not-object", good(path=[[0, 0], [1, 1], [2, 2]]), "path", "must be an object"),
    ("path-unknown-key", good(path={"points": [], "tension": 0.5}), "path", '"tension"'),
    ("points-not-array", path_with({"x": 1}), "path.points", "must be an array"),
    ("point-not-array", path_with([[0, 0], 5, [2, 2]]), "path.points[1]", "must be an array"),
    ("point-three-coordinates", path_with([[0, 0], [1, 1], [2, 2, 2], [3, 3]]), "path.points[2]", "[x, y]"),
    ("point-one-coordinate", path_with([[0, 0], [1], [2, 2]]), "path.points[1]", "[x, y]"),
    ("coordinate-string", path_with([[0, 0], ["1", 1], [2, 2]]), "path.points[1][0]", "must be a number"),
    ("coordinate-bool", path_with([[0, 0], [1, True], [2, 2]]), "path.points[1][1]", "boolean"),
    ("coordinate-null", path_with([[0, 0], [1, None], [2, 2]]), "path.points[1][1]", "null"),
    ("two-path-points", path_with([[0, 0], [1, 1]]), "path.points", "at least 3"),
    ("one-path-point", path_with([[0, 0]]), "path.points", "at least 3"),
    ("alpha-negative", path_with([], alpha=-0.1), "path.alpha", "[0, 1]"),
    ("alpha-too-big", path_with([], alpha=1.5), "path.alpha", "[0, 1]"),
    ("alpha-bool", path_with([], alpha=True), "path.alpha", "boolean"),
    ("coordinate-too-big", path_with([[0, 0], [2e7, 0], [2, 2]]), "path.points[1][0]", "10000000"),
    ("coordinate-too-small", path_with([[0, 0], [0, -1e8], [2, 2]]), "path.points[1][1]", "10000000"),
    ("speed-coordinate-too-big", speed_with([[-0.25, -0.25], [0, 0], [1, 1], [1e9, 1.25]]),
     "speed.points[3][0]", "10000000"),
    ("speed-three-points", speed_with([[0, 0], [1, 1], [1.25, 1.25]]), "speed.points", "at least 4"),
    ("speed-not-object", good(speed=[[0, 0]]), "speed", "must be an object"),
    ("speed-point-three-coordinates", speed_with([[-0.25, -0.25], [0, 0, 0], [1, 1], [1.25, 1.25]]),
     "speed.points[1]", "[x, y]"),
    ("speed-no-origin", speed_with([[-0.25, -0.25], [0.1, 0], [1, 1], [1.25, 1.25]]), "speed.points[1]",
     "must be [0, 0]"),
    ("speed-no-end", speed_with([[-0.25, -0.25], [0, 0], [1, 0.9], [1.25, 1.25]]), "speed.points[2]", "must be [1, 1]"),
    ("speed-going-down", speed_with([[-0.25, -0.25], [0, 0], [0.4, 0.8], [0.6, 0.3], [1, 1], [1.25, 1.25]]),
     "speed.points[2]", "goes down"),
    # control points rise, but the curve between (0.5, 0.95) and (1, 1) overshoots distance 1 and comes back
    ("speed-overshoots-distance", speed_with([[-1, -5], [0, 0], [0.5, 0.95], [1, 1], [2, 1]]), "speed.points[2]",
     "overshoots"),
    # control points rise, but time runs past 0.05 and back on the first segment
    ("speed-folds-back-in-time", speed_with([[0, -1], [0, 0], [0.05, 0.5], [1, 1], [1.1, 2]]), "speed.points[1]",
     "folds back in time"),
    ("duplicate-key", raw('{"format": "kfeditor-scene", "version": 1, "animation": {"frames": 10, "frames": 20}}'),
     "animation", "more than once"),
    ("deep-extra", raw('{"format": "kfeditor-scene", "version": 1, "junk": ' + deep(200) + "}"), "junk", "nested"),
    ("deep-parse", raw('{"format": "kfeditor-scene", "version": 1, "junk": ' + deep(100_000) + "}"), "", "nested"),
    ("deep-points", raw(doc_text(path_points="[[0, 0], " + deep(500) + ", [2, 2]]")), "path.points[1]", ""),
]


def write_case(tmp_path, name, content) -> str:
    f = tmp_path / f"{name}.json"
    if isinstance(content, bytes):
        f.write_bytes(content)
    else:
        f.write_text(json.dumps(content))
    return str(f)


def assert_report(text: str, filename: str, location: str, words: str):
    assert "Traceback" not in text
    lines = [ln for ln in text.splitlines() if ln.strip()]
    assert lines, "no problem reported"
    for ln in lines:
        assert ln.startswith(filename + ": "), ln
    prefix = f"{filename}: {location}: " if location else f"{filename}: "
    hits = [ln for ln in lines if ln.startswith(prefix)]
    assert hits, f"no line starts with {prefix!r}:\n{text}"
    assert any(words in ln for ln in hits), f"{words!r} not in {hits}"


@pytest.mark.parametrize("name,content,location,words", CASES, ids=[c[0] for c in CASES])
def test_check_refuses(tmp_path, capsys, name, content, location, words):
    f = write_case(tmp_path, name, content)
    assert main(["check", f]) == 2
    out, err = capsys.readouterr()
    assert_report(out, f, location, words)
    assert "ok" not in out.split()
    assert f in err and "Traceback" not in err


@pytest.mark.parametrize("name,content,location,words", CASES, ids=[c[0] for c in CASES])
def test_dump_refuses_and_writes_nothing(tmp_path, capsys, name, content, location, words):
    f = write_case(tmp_path, name, content)
    fresh = tmp_path / "fresh.json"
    old = tmp_path / "old.json"
    old.write_text("previous contents")
    assert main(["dump", f, "-o", str(fresh)]) == 2
    assert main(["dump", f, "-o", str(old)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert_report(err, f, location, words)
    assert not fresh.exists()
    assert old.read_text() == "previous contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([f"{name}.json", "old.json"])


@pytest.mark.parametrize("name,content,location,words", CASES, ids=[c[0] for c in CASES])
def test_api_raises_scene_error(tmp_path, name, content, location, words):
    f = write_case(tmp_path, name, content)
    with pytest.raises(kfeditor.SceneError) as info:
        kfeditor.load_scene(f)
    assert isinstance(info.value, ValueError)
    assert any(p.location == location for p in info.value.problems), info.value.problems
    assert info.value.source == f


def test_missing_file(tmp_path, capsys):
    f = str(tmp_path / "nope.json")
    assert main(["check", f]) == 2
    out, _ = capsys.readouterr()
    assert_report(out, f, "", "no such file")


def test_directory(tmp_path, capsys):
    assert main(["check", str(tmp_path)]) == 2
    out, _ = capsys.readouterr()
    assert_report(out, str(tmp_path), "", "directory")


def test_unreadable_file(tmp_path, capsys, monkeypatch):
    f = write_case(tmp_path, "locked", good())
    os.chmod(f, 0)
    if os.geteuid() == 0:  # root reads anything: simulate the refusal instead
        def denied(*a, **k):
            raise PermissionError(13, "Permission denied")
        monkeypatch.setattr(jsonread, "open", denied, raising=False)
    try:
        assert main(["check", f]) == 2
    finally:
        os.chmod(f, 0o644)
    out, _ = capsys.readouterr()
    assert_report(out, f, "", "permission denied")


def test_file_over_size_limit_refused_before_reading(tmp_path, capsys, monkeypatch):
    f = tmp_path / "huge.json"
    with open(f, "wb") as fh:  # sparse: costs no disk
        fh.truncate(jsonread.MAX_FILE_BYTES + 1)

    def must_not_open(*a, **k):
        raise AssertionError("a file over the limit was opened")
    monkeypatch.setattr(jsonread, "open", must_not_open, raising=False)
    assert main(["check", str(f)]) == 2
    out, _ = capsys.readouterr()
    assert_report(out, str(f), "", "64 MiB")


def test_file_just_under_limit_is_read(tmp_path, monkeypatch):
    monkeypatch.setattr(jsonread, "MAX_FILE_BYTES", 200)
    f = tmp_path / "small.json"
    f.write_text(json.dumps({"format": "kfeditor-scene", "version": 1}))
    assert kfeditor.load_scene(str(f)).path.n_points == 0
    f.write_text(json.dumps(good()) + " " * 200)
    with pytest.raises(SceneError, match="limited"):
        kfeditor.load_scene(str(f))


def test_many_independent_problems_reported_together(tmp_path, capsys):
    doc = good(version=1, path={"alpha": 2, "points": [[0, 0], [1, 1]]},
               speed={"points": [[0, 0], [1, 1]]}, animation={"frames": True, "fps": 0, "loop": "x"})
    f = write_case(tmp_path, "many", doc)
    assert main(["check", f]) == 2
    out, _ = capsys.readouterr()
    for loc in ("path.alpha", "path.points", "speed.points", "animation.frames", "animation.fps",
                "animation.loop"):
        assert f"{f}: {loc}: " in out, (loc, out)
    assert len(out.splitlines()) == 6


def test_bad_points_listed_one_line_each(tmp_path, capsys):
    pts = [[0, 0]] + [[i, "x"] for i in range(1, 6)] + [[9, 9]]
    f = write_case(tmp_path, "pts", path_with(pts))
    assert main(["check", f]) == 2
    out, _ = capsys.readouterr()
    for i in range(1, 6):
        assert f"{f}: path.points[{i}][1]: must be a number" in out


def test_problem_list_is_capped(tmp_path, capsys):
    pts = [[0, 0]] + [[i, 2e7] for i in range(1, 500)] + [[9, 9]]
    f = write_case(tmp_path, "cap", path_with(pts))
    assert main(["check", f]) == 2
    out, _ = capsys.readouterr()
    lines = out.splitlines()
    assert len(lines) == scene_mod.MAX_REPORTED + 1
    assert "more problem" in lines[-1]


def test_from_dict_python_values(tmp_path):
    with pytest.raises(SceneError) as info:
        kfeditor.Scene.from_dict(good(path={"points": [[0, 0], [float("nan"), 1], [2, 2]]}))
    assert [p.location for p in info.value.problems] == ["path.points[1][0]"]
    with pytest.raises(SceneError) as info:
        kfeditor.Scene.from_dict(good(notes={"when": object()}))
    assert info.value.problems[0].location == "notes.when"
    with pytest.raises(SceneError):
        kfeditor.Scene.from_dict(good(animation={"fps": float("nan")}))
    circular = []
    circular.append(circular)
    with pytest.raises(SceneError, match="nested"):
        kfeditor.Scene.from_dict(good(loop=circular))
    # the source names the file in every line
    with pytest.raises(SceneError) as info:
        kfeditor.Scene.from_dict([], source="x.json")
    assert str(info.value).startswith("x.json: ")


def test_schema_is_valid_draft_2020_12():
    from jsonschema import Draft202012Validator
    sch = scene_mod.schema()
    Draft202012Validator.check_schema(sch)
    assert sch["$schema"].endswith("2020-12/schema")
    # the schema alone agrees with the semantic checker on structure
    v = Draft202012Validator(sch)
    assert not list(v.iter_errors(good()))
    assert list(v.iter_errors(path_with([[0, 0], [1, 1]])))
    assert list(v.iter_errors(anim(frames=True)))
