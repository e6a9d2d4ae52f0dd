"""`kfeditor check` and `kfeditor dump` (SPEC section 4), in-process through
kfeditor.cli.main and, for the contract that matters to scripts, as real
subprocesses (`python -m kfeditor`)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path as FsPath

import pytest

from kfeditor.cli import main
from kfeditor.core.scene.model import Scene

REPO = FsPath(__file__).resolve().parents[2]
DEMO = REPO / "assets" / "scenes" / "demo.json"


def run(*args, cwd=REPO):
    return subprocess.run([sys.executable, "-m", "kfeditor", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


# -- subprocess: the real command line -----------------------------------------


def test_check_ok_subprocess():
    r = run("check", DEMO)
    assert (r.returncode, r.stdout, r.stderr) == (0, "ok\n", "")


def test_check_invalid_subprocess(tmp_path):
    f = tmp_path / "bad.json"
    doc = Scene.default().to_dict()
    doc["objects"][0]["speed"]["points"][3] = [0.6, 0.1]     # the curve goes down
    doc["animation"]["frames"] = True
    f.write_text(json.dumps(doc))
    r = run("check", f)
    assert r.returncode == 2
    assert "Traceback" not in r.stdout + r.stderr
    lines = r.stdout.splitlines()
    assert any(ln.startswith(f"{f}: animation.frames: ") for ln in lines), r.stdout
    assert any(ln.startswith(f"{f}: objects[0].speed.points[") for ln in lines), r.stdout
    assert str(f) in r.stderr and "objects[0].speed.points[" in r.stderr


@pytest.mark.parametrize("content", [b"", b"\x00\x01\x02garbage", b"[1, 2]", b'{"format": "kfeditor-scene", '
                                     b'"version": 1, "animation": {"fps": NaN}}'])
def test_bad_input_subprocess_dump_writes_nothing(tmp_path, content):
    f = tmp_path / "bad.json"
    f.write_bytes(content)
    out = tmp_path / "trace.json"
    r = run("dump", f, "-o", out)
    assert r.returncode == 2, r.stderr
    assert r.stdout == ""
    assert r.stderr.startswith(f"{f}: ") and "Traceback" not in r.stderr
    assert not out.exists()


def test_missing_file_subprocess(tmp_path):
    r = run("check", tmp_path / "nope.json")
    assert r.returncode == 2 and "no such file" in r.stdout and "Traceback" not in r.stderr
    r = run("dump", tmp_path / "nope.json")
    assert r.returncode == 2 and r.stdout == "" and f"{tmp_path / 'nope.json'}: no such file" in r.stderr


def test_dump_subprocess_stdout_and_file(tmp_path):
    r = run("dump", DEMO, "--frames", 5)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data == Scene.default().trace(frames=5)
    out = tmp_path / "t.json"
    r = run("dump", DEMO, "-o", out)
    assert r.returncode == 0 and r.stdout == ""
    assert len(json.loads(out.read_text())["objects"][0]["frames"]) == 120


def test_dump_into_closed_pipe_is_quiet():
    # `kfeditor dump big | head -1`: no BrokenPipe traceback, exit 0
    p = subprocess.run(f'"{sys.executable}" -m kfeditor dump "{DEMO}" --frames 200000 | head -c 10',
                       shell=True, cwd=REPO, capture_output=True, text=True, timeout=120)
    assert p.stdout == '{\n  "forma'
    assert "Traceback" not in p.stderr and "Error" not in p.stderr


# -- in-process ------------------------------------------------------------------


@pytest.mark.parametrize("frames", ["1", "0", "-3", "10000001", "abc", "2.5"])
def test_dump_bad_frames(tmp_path, capsys, frames):
    out = tmp_path / "t.json"
    assert main(["dump", str(DEMO), "--frames", frames, "-o", str(out)]) == 2
    o, e = capsys.readouterr()
    assert o == "" and "--frames" in e and "Traceback" not in e
    assert not out.exists()


@pytest.mark.parametrize("frames", ["2", "10000000"])
def test_dump_frames_limits_accepted(tmp_path, capsys, frames, monkeypatch):
    seen = {}
    monkeypatch.setattr(Scene, "write_trace", lambda self, out, frames=None, names=None: seen.setdefault("n", frames))
    assert main(["dump", str(DEMO), "--frames", frames, "-o", str(tmp_path / "t.json")]) == 0
    assert seen["n"] == int(frames)


def test_dump_default_frames_and_stdout(capsys):
    assert main(["dump", str(DEMO)]) == 0
    o, e = capsys.readouterr()
    data = json.loads(o)["objects"][0]
    assert e == "" and len(data["frames"]) == 120 and data["keyframes"] == 5
    assert data["frames"][-1]["time"] == 1.0


def test_dump_output_is_atomic(tmp_path, capsys, monkeypatch):
    out = tmp_path / "t.json"
    out.write_text("previous")

    def fail(self, stream, frames=None, names=None):
        stream.write("partial")
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(Scene, "write_trace", fail)
    assert main(["dump", str(DEMO), "-o", str(out)]) == 2
    _, e = capsys.readouterr()
    assert f"{out}: cannot write: No space left on device" in e
    assert out.read_text() == "previous" and os.listdir(tmp_path) == ["t.json"]


def test_dump_output_is_a_directory(tmp_path, capsys):
    assert main(["dump", str(DEMO), "-o", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_dump_output_dir_missing(tmp_path, capsys):
    out = tmp_path / "no" / "such" / "t.json"
    assert main(["dump", str(DEMO), "-o", str(out)]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_dump_refuses_to_overwrite_its_own_input(tmp_path, capsys):
    f = tmp_path / "s.json"
    Scene.default().save(f)
    before = f.read_bytes()
    assert main(["dump", str(f), "--frames", "3", "-o", str(f)]) == 2
    assert "is the input scene" in capsys.readouterr().err
    assert f.read_bytes() == before


def test_check_arguments(capsys):
    assert main(["check"]) == 2
    assert main(["check", "a.json", "b.json"]) == 2
    assert main(["dump"]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_check_all_sample_scenes(capsys):
    for f in sorted((REPO / "assets" / "scenes").glob("*.json")):
        assert main(["check", str(f)]) == 0, f
    assert capsys.readouterr().out.split() == ["ok"] * len(list((REPO / "assets" / "scenes").glob("*.json")))
