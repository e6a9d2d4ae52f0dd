"""`kfeditor` with nowhere to open a window: a clear message and exit 1, no
traceback (SPEC section 4 keeps exit 2 for bad input; the input is fine).
These run without a display on purpose: they take it away."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from kfeditor.ui.app import display_problem

ROOT = Path(__file__).resolve().parents[2]


def _run(env_changes, *args):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update(env_changes)
    return subprocess.run([sys.executable, "-m", "kfeditor", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=60)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="DISPLAY matters on X11/Wayland systems")
def test_no_display_says_how_to_run_it():
    r = _run({})
    assert r.returncode == 1, r.stderr
    assert "kfeditor: cannot open a window: no display (DISPLAY is not set)" in r.stderr
    assert "xvfb-run -a" in r.stderr and "kfeditor [SCENE]" in r.stderr
    assert "Traceback" not in r.stderr and "IM_ASSERT" not in r.stderr and "internal error" not in r.stderr
    assert r.stdout == ""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 only")
def test_display_without_a_server_is_reported_too():
    r = _run({"DISPLAY": ":4711"})
    assert r.returncode == 1, r.stderr
    assert "kfeditor: cannot open a window:" in r.stderr and ":4711" in r.stderr
    assert "Traceback" not in r.stderr and "IM_ASSERT" not in r.stderr


def test_a_bad_scene_is_still_bad_input_without_a_display(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = _run({}, str(bad))
    assert r.returncode == 2, r.stderr
    assert "bad.json" in r.stderr and "cannot open a window" not in r.stderr


def test_display_problem_without_probing():
    if sys.platform.startswith("linux"):
        assert display_problem({}, probe=False) == "no display (DISPLAY is not set)"
    assert display_problem({"DISPLAY": ":0"}, probe=False) is None
    assert display_problem({"WAYLAND_DISPLAY": "wayland-0"}, probe=False) is None
