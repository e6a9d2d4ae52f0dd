"""The offscreen context: EGL with no display (no X server at all), glfw with
one; the same pixels either way; one clear line when none can be made.

tools/test.sh runs this file twice: without a display (the in-process
context is EGL) and under Xvfb (glfw), and each time compares the in-process
render with a ``kfeditor render`` subprocess that has no display (EGL).
"""
import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.render.context import EGL_PACKAGES, backend

from .golden_cases import ROOT, SCENES

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="EGL selection is for Linux")


def bare_env(**extra):
    """This environment with no display and nothing that picks a GL platform."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "KFEDITOR_GL", "PYOPENGL_PLATFORM")}
    env["PYTHONPATH"] = str(ROOT)
    env.update(extra)
    return env


def render_cli(out, env):
    return subprocess.run([sys.executable, "-m", "kfeditor", "render", str(SCENES / "demo.json"), "-o", str(out),
                           "--size", "160x120", "--time", "0.4"],
                          env=env, capture_output=True, text=True, timeout=120)


def test_backend_choice():
    assert backend({}) == "egl"
    assert backend({"DISPLAY": ":3"}) == "glfw" and backend({"WAYLAND_DISPLAY": "wayland-0"}) == "glfw"
    assert backend({"DISPLAY": ":3", "KFEDITOR_GL": "egl"}) == "egl"
    assert backend({"KFEDITOR_GL": "GLFW"}) == "glfw"


def test_render_without_display_matches_this_process(gl, tmp_path, capsys):
    here, there = tmp_path / "here.png", tmp_path / "there.png"
    assert main(["render", str(SCENES / "demo.json"), "-o", str(here), "--size", "160x120", "--time", "0.4"]) == 0
    p = render_cli(there, bare_env())
    assert p.returncode == 0, p.stderr
    a = np.asarray(Image.open(here).convert("RGBA"))
    b = np.asarray(Image.open(there).convert("RGBA"))
    assert a.shape == (120, 160, 4)
    # Not a blank picture, and the same pixels whichever context drew them.
    assert len(np.unique(a.reshape(-1, 4), axis=0)) > 20
    assert np.array_equal(a, b), f"{int((a != b).any(axis=2).sum())} pixels differ ({gl.renderer})"


def test_no_egl_says_what_to_install(tmp_path):
    # glvnd with no EGL vendor library: what a machine without libegl-mesa0 gives.
    out = tmp_path / "o.png"
    p = render_cli(out, bare_env(__EGL_VENDOR_LIBRARY_FILENAMES=str(tmp_path / "no-vendor.json")))
    assert p.returncode == 1, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert "no OpenGL context" in lines[0] and f"apt-get install {EGL_PACKAGES}" in lines[0]
    assert "Traceback" not in p.stderr and not out.exists()


def test_pyopengl_set_up_for_glx_first(gl, tmp_path):
    # PYOPENGL_PLATFORM=glx stands for OpenGL.GL imported with GLX before the
    # EGL context exists.  PyOpenGL 4 serves an EGL context anyway (same
    # pixels); 3.1 cannot, and must say so in one line instead of failing
    # deep inside the first draw call.
    import OpenGL
    out, ref = tmp_path / "glx.png", tmp_path / "ref.png"
    p = render_cli(out, bare_env(PYOPENGL_PLATFORM="glx"))
    if int(OpenGL.__version__.split(".")[0]) >= 4:
        assert p.returncode == 0, p.stderr
        assert render_cli(ref, bare_env()).returncode == 0
        assert np.array_equal(np.asarray(Image.open(out)), np.asarray(Image.open(ref)))
    else:
        assert p.returncode == 1 and len(p.stderr.strip().splitlines()) == 1, p.stderr
        assert "PYOPENGL_PLATFORM=egl" in p.stderr and not out.exists()
