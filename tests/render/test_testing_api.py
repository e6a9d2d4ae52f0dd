"""kfeditor.testing.assert_frame_matches (issue 19): screenshot regression
tests of a user's own animation, from pytest, including the example test
of docs/cli.md run as a user would run it."""
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.render.compare import MARK
from kfeditor.testing import UPDATE_ENV, assert_frame_matches

from .golden_cases import ROOT, SCENES


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 5
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


@pytest.fixture(autouse=True)
def no_update(monkeypatch):
    monkeypatch.delenv(UPDATE_ENV, raising=False)


def render_golden(scene_file, out, *extra):
    assert main(["render", str(scene_file), "-o", str(out), "--size", "160x120", *extra]) == 0


def test_importing_it_imports_no_gl():
    code = ("import sys, os, kfeditor.testing\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('OpenGL', 'glfw', 'imgui_bundle')"
            " or m.startswith('kfeditor.render') or m.startswith('kfeditor.ui'))\n"
            "assert not bad, bad\n"
            "assert 'PYOPENGL_PLATFORM' not in os.environ\n")
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr


def test_matches_what_render_writes(gl, scene_file, tmp_path):
    from kfeditor.core.scene.model import load_scene
    golden = tmp_path / "g.png"
    render_golden(scene_file, golden, "--frame", "2")
    assert_frame_matches(scene_file, golden, frame=2, size=(160, 120))
    assert_frame_matches(str(scene_file), str(golden), time=0.5, size="160x120")     # frame 2 of 5
    assert_frame_matches(load_scene(str(scene_file)), golden, frame=2, size=(160, 120))
    t = tmp_path / "t.png"
    render_golden(scene_file, t, "--show", "objects", "--background", "transparent")
    assert_frame_matches(scene_file, t, size=(160, 120), show="objects", background="transparent")


def test_a_difference_fails_saying_where_and_by_how_much(gl, scene_file, tmp_path):
    golden, diff = tmp_path / "g.png", tmp_path / "d.png"
    render_golden(scene_file, golden, "--frame", "1")
    img = np.asarray(Image.open(golden)).copy()
    img[100:103, 7:12] = (250, 0, 250)
    Image.fromarray(img).save(golden)
    with pytest.raises(AssertionError) as e:
        assert_frame_matches(scene_file, golden, frame=1, size=(160, 120), diff=diff)
    msg = str(e.value)
    assert msg.startswith(f"{scene_file} at frame 1 differs from {golden}: 15 pixels differ (of 19200) by up to")
    assert "in x 7..11, y 100..102" in msg and f"diff image {diff}" in msg
    marked = (np.asarray(Image.open(diff)) == MARK).all(axis=2)
    assert marked.sum() == 15 and marked[100:103, 7:12].all()
    # within a tolerance as large as the change it passes
    worst = int(re.search(r"by up to (\d+)", msg).group(1))
    assert_frame_matches(scene_file, golden, frame=1, size=(160, 120), tolerance=worst)
    with pytest.raises(AssertionError, match="size differs: rendered 161x120, golden 160x120"):
        assert_frame_matches(scene_file, golden, frame=1, size=(161, 120))


def test_update_goldens_writes_a_missing_golden_only(gl, scene_file, tmp_path, monkeypatch):
    golden = tmp_path / "goldens" / "new.png"
    with pytest.raises(AssertionError, match=f"{UPDATE_ENV}=1"):
        assert_frame_matches(scene_file, golden, frame=3, size=(160, 120))
    assert not golden.exists()
    monkeypatch.setenv(UPDATE_ENV, "1")
    assert_frame_matches(scene_file, golden, frame=3, size=(160, 120))      # written, passes
    ref = tmp_path / "ref.png"
    render_golden(scene_file, ref, "--frame", "3")
    assert np.array_equal(np.asarray(Image.open(golden)), np.asarray(Image.open(ref)))
    # an existing golden is never replaced: a change still fails with the variable set
    with pytest.raises(AssertionError, match="differ"):
        assert_frame_matches(scene_file, golden, frame=0, size=(160, 120))


@pytest.mark.parametrize("kwargs, message", [
    ({"frame": 5}, "frame must be in [0, 4]"),
    ({"frame": 1, "time": 0.5}, "either frame or time"),
    ({"time": 2.0}, "time must be a number in [0, 1]"),
    ({"tolerance": 300}, "--tolerance 300: must be an integer from 0 to 255"),
    ({"size": "0x5"}, "at least 1"),
    ({"show": "ghosts"}, "unknown item 'ghosts'"),
])
def test_bad_arguments_are_value_errors(scene_file, tmp_path, kwargs, message):
    Image.new("RGB", (4, 4)).save(tmp_path / "g.png")
    with pytest.raises(ValueError) as e:
        assert_frame_matches(scene_file, tmp_path / "g.png", **kwargs)
    assert message in str(e.value) and not isinstance(e.value, AssertionError)


def _docs_example():
    text = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    section = text[text.index("### Screenshot tests with pytest"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_docs_example_fails_with_a_diff_when_the_animation_changes(gl, tmp_path):
    """The three-line test of docs/cli.md, run by pytest in a user's folder."""
    example = _docs_example()
    assert len([ln for ln in example.splitlines() if ln.strip()]) == 3
    (tmp_path / "test_walk.py").write_text(example)
    data = json.loads((SCENES / "demo.json").read_text())
    (tmp_path / "walk.json").write_text(json.dumps(data))
    env = {**os.environ, UPDATE_ENV: "1"}

    def pytest_run(env):
        return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_walk.py"],
                              cwd=tmp_path, capture_output=True, text=True, env=env)

    first = pytest_run(env)                       # writes goldens/walk.png
    assert first.returncode == 0, first.stdout + first.stderr
    assert (tmp_path / "goldens" / "walk.png").exists()
    env.pop(UPDATE_ENV)
    assert pytest_run(env).returncode == 0
    path = (data["objects"][0] if "objects" in data else data)["path"]     # scene version 2 or 1
    path["points"][3][1] += 40.0                  # the user moves a keyframe
    (tmp_path / "walk.json").write_text(json.dumps(data))
    failed = pytest_run(env)
    assert failed.returncode == 1
    assert "AssertionError: walk.json at frame 30 differs from goldens/walk.png" in failed.stdout
    assert "pixels differ" in failed.stdout and (tmp_path / "walk-diff.png").exists()
