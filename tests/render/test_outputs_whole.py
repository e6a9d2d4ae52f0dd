"""Issue 17, items 4 and 6: a PNG sequence that cannot be written whole
leaves its folder as it was, and ``-o /dev/stdout`` (``/dev/fd/N``) on a
regular file is one PNG written in place."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from kfeditor.cli import main

from .golden_cases import SCENES

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 4
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


def test_sequence_blocked_by_a_folder_leaves_the_folder_as_it_was(scene_file, tmp_path, capsys):
    seq = tmp_path / "seq"
    (seq / "frame_00001.png").mkdir(parents=True)
    (seq / "frame_00000.png").write_bytes(b"old")
    (seq / "notes.txt").write_text("mine")
    before = sorted(os.listdir(seq))
    assert main(["render", str(scene_file), "-o", f"{seq}/", "--size", "32x24", "--quiet"]) == 2
    assert capsys.readouterr().err == f"{seq}/: cannot write: frame_00001.png there is a folder, not a file\n"
    assert sorted(os.listdir(seq)) == before
    assert (seq / "frame_00000.png").read_bytes() == b"old"


def test_commit_checks_every_name_before_the_first_move(tmp_path):
    """The folder commit itself (a folder appearing while frames are drawn)."""
    from kfeditor.core.output import output_folder
    seq = tmp_path / "seq"
    seq.mkdir()
    (seq / "a.png").write_bytes(b"old")
    with pytest.raises(IsADirectoryError, match="b.png there is a folder"):
        with output_folder(str(seq)) as tmp:
            for name in ("a.png", "b.png"):
                Path(tmp, name).write_bytes(b"new")
            (seq / "b.png").mkdir()
    assert (seq / "a.png").read_bytes() == b"old"
    assert sorted(os.listdir(seq)) == ["a.png", "b.png"]


@pytest.mark.parametrize("name", ["/dev/stdout", "/dev/fd/1"])
def test_render_to_a_descriptor_on_a_regular_file(gl, scene_file, tmp_path, name):
    out = tmp_path / "out.png"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    with open(out, "wb") as f:
        r = subprocess.run([sys.executable, "-m", "kfeditor", "render", str(scene_file), "-o", name,
                            "--time", "0.5", "--size", "64x48"], stdout=f, stderr=subprocess.PIPE, env=env)
    assert r.returncode == 0, r.stderr.decode()
    data = out.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and data.count(b"IEND") == 1
    assert sorted(os.listdir(tmp_path)) == ["out.png", "scene.json"]
