"""Bad input through the Python API and odd file names (issue 7, "Bad
input"): booleans and strings are not times (as in scene files), a huge
integer time is a ValueError, bytes file names work for save as for load,
and a file name that is not UTF-8 never crashes ``check``."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path as FsPath

import numpy as np
import pytest

import kfeditor
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.model import Scene, display_name

REPO = FsPath(__file__).resolve().parents[2]

NOT_TIMES = [
    (True, "boolean"),
    (False, "boolean"),
    (np.bool_(True), "boolean"),
    ([0.25, True], "boolean"),
    ([[0.1], [0.2, False]], "boolean"),
    (np.array([True, False]), "boolean"),
    ("0.5", "string"),
    (["0.5"], "string"),
    (np.array(["0.5"]), "string"),
    (None, "null"),
    ([0.5, None], "null"),
    (0.5 + 0j, "complex"),
]


@pytest.mark.parametrize("method", ["sample", "distance_at", "angle_at"])
@pytest.mark.parametrize("value,word", NOT_TIMES, ids=[repr(v)[:24] for v, _ in NOT_TIMES])
def test_non_numbers_are_not_times(method, value, word):
    scene = Scene.default()
    with pytest.raises(ValueError, match="times must be numbers") as info:
        getattr(scene, method)(value)
    assert word in str(info.value)


@pytest.mark.parametrize("method", ["sample", "distance_at", "angle_at"])
@pytest.mark.parametrize("value", [10 ** 400, [0.5, 10 ** 400], -(10 ** 400)])
def test_huge_integer_is_a_value_error_not_overflow(method, value):
    with pytest.raises(ValueError) as info:
        getattr(Scene.default(), method)(value)
    assert not isinstance(info.value, OverflowError)
    assert "too large" in str(info.value)


def test_numbers_of_every_kind_are_still_times():
    scene = Scene.default()
    ref = scene.sample([0.0, 0.25, 1.0])
    for times in ([0, 0.25, 1], (0, 0.25, 1), np.array([0, 0.25, 1]), np.array([0, 0.25, 1], dtype=np.float32),
                  [np.int64(0), np.float32(0.25), 1], [[0.0, 0.25, 1.0]], np.array([0, 0.25, 1], dtype=object)):
        np.testing.assert_array_equal(scene.sample(times), ref)
    assert scene.sample(1).shape == (1, 2) and scene.sample([]).shape == (0, 2)
    # out of range still says so (10**20 is a number, just not a time)
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        scene.sample(10 ** 20)


def test_save_accepts_bytes_like_load(tmp_path):
    scene = Scene.default()
    target = os.fsencode(tmp_path / "copy.json")
    scene.save(target)
    back = kfeditor.load_scene(target)
    np.testing.assert_array_equal(back.path.points, scene.path.points)
    odd = os.fsencode(tmp_path) + b"/\xff-copy.json"         # not UTF-8 either
    scene.save(odd)
    assert kfeditor.load_scene(odd).frames == scene.frames


def test_load_problems_with_a_bytes_name_are_scene_errors(tmp_path):
    """Was a TypeError (bytes joined into the message)."""
    with pytest.raises(SceneError, match="no such file"):
        kfeditor.load_scene(os.fsencode(tmp_path / "missing.json"))
    bad = os.fsencode(tmp_path) + b"/\xfdbad.json"
    with open(bad, "w") as f:
        f.write('{"format": 3}')
    with pytest.raises(SceneError) as info:
        kfeditor.load_scene(bad)
    text = str(info.value)
    assert "\\xfdbad.json: " in text and "format" in text
    text.encode("ascii")        # printable anywhere


def test_display_name():
    assert display_name("walk.json") == "walk.json"
    assert display_name(b"\xff.json") == "\\xff.json"
    assert display_name(os.fsdecode(b"a\xfe.json")) == "a\\xfe.json"
    assert display_name("caf\u00e9.json") == "caf\u00e9.json"       # valid UTF-8 is kept
    assert display_name(FsPath("x") / "y.json") == os.path.join("x", "y.json")


def _check(name: bytes, cwd, encoding: str):
    env = dict(os.environ, PYTHONIOENCODING=encoding, PYTHONPATH=str(REPO))
    return subprocess.run([sys.executable, "-m", "kfeditor", "check", name], cwd=cwd, env=env,
                          capture_output=True, timeout=120)


@pytest.mark.parametrize("encoding", ["utf-8:strict", "ascii", "latin-1:strict"])
def test_check_with_a_non_utf8_file_name_never_crashes(tmp_path, encoding):
    good = b"\xff.json"
    Scene.default().save(os.fsencode(tmp_path) + b"/" + good)
    with open(os.fsencode(tmp_path) + b"/\xfdbad.json", "w") as f:
        f.write('{"format": 3}')
    r = _check(good, tmp_path, encoding)
    assert (r.returncode, r.stdout, r.stderr) == (0, b"ok\n", b"")
    r = _check(b"\xfe-missing.json", tmp_path, encoding)
    assert r.returncode == 2 and r.stderr == b"\\xfe-missing.json: no such file\n"
    r = _check(b"\xfdbad.json", tmp_path, encoding)
    assert r.returncode == 2, r.stderr
    assert b"internal error" not in r.stderr and b"Traceback" not in r.stderr
    assert r.stdout.startswith(b"\\xfdbad.json: ") and b"format" in r.stdout
