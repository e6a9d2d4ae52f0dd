"""A regular (non-editable) install carries everything kfeditor needs at run
time (SPEC section 5): build a wheel from a copy of the package, install it
into a fresh virtual environment and run every command from a folder outside
the checkout.

The new environment gets kfeditor from the wheel only (``--no-deps``).  Its
dependencies (numpy, PyOpenGL, imgui-bundle, ...) come from the environment
running this test through a ``.pth`` line naming that environment's
site-packages: installing them again would take minutes and the network, and
they are not what is under test.  A ``.pth`` line only adds the folder to
``sys.path`` (the ``.pth`` files *inside* it are not run), so the checkout's
editable-install hook never loads; the test asserts that ``kfeditor`` is
imported from the new environment and never from the checkout.
"""
from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
DEMO = ROOT / "assets" / "scenes" / "demo.json"

# A few frames of the real editor in the installed package, then exit.
EDITOR_SMOKE = """
import sys
from kfeditor.core.scene.model import Scene
from kfeditor.ui.app import EditorApp
from imgui_bundle import immapp
app = EditorApp(Scene.default(), None, data_dir=sys.argv[1], offer_recovery=False)
params = app.runner_params(ini_disable=True)
shown = {"frames": 0}
gui = params.callbacks.show_gui
def counted():
    gui()
    shown["frames"] += 1
    if shown["frames"] >= 5:
        params.app_shall_exit = True
params.callbacks.show_gui = counted
immapp.run(params)
print("frames", shown["frames"], "keyframes", len(app.scene.path.points))
"""


def _fail_or_skip(message: str):
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


def _build_wheel(dest: Path) -> Path:
    """A wheel built from a copy of the package (so the checkout gets no
    build/ or egg-info folders).  With build isolation pip fetches
    setuptools from the package index; without (a machine with no index),
    the build tools of this environment."""
    src = dest / "src"
    shutil.copytree(ROOT / "kfeditor", src / "kfeditor", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    shutil.copy2(ROOT / "pyproject.toml", src / "pyproject.toml")
    out = dest / "wheel"
    errors = []
    for extra in ([], ["--no-build-isolation"]):
        p = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", *extra, "-w", str(out), str(src)],
                           capture_output=True, text=True, timeout=180, cwd=dest)
        wheels = sorted(out.glob("kfeditor-*.whl"))
        if p.returncode == 0 and wheels:
            return wheels[0]
        errors.append(p.stderr.strip().splitlines()[-1:] or ["?"])
    _fail_or_skip(f"cannot build a wheel: {errors}")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """``(bin, env, workdir)``: a fresh venv with the wheel installed, an
    environment without the checkout on any path, and an empty folder outside
    the checkout holding a copy of the demo scene."""
    base = tmp_path_factory.mktemp("install")
    wheel = _build_wheel(base)
    venv = base / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    py = venv / "bin" / "python"
    p = subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                        "--no-index", str(wheel)], capture_output=True, text=True, timeout=180)
    assert p.returncode == 0, p.stderr
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    ours = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"], *site.getsitepackages()}
    (Path(purelib) / "kfeditor-test-deps.pth").write_text("\n".join(sorted(ours)) + "\n")
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    work = base / "work"
    work.mkdir()
    shutil.copy2(DEMO, work / "demo.json")
    return venv / "bin", env, work


def run(installed, *args, display=False, timeout=120):
    bindir, env, work = installed
    if not display:
        env = {k: v for k, v in env.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return subprocess.run([*args], cwd=work, env=env, capture_output=True, text=True, timeout=timeout)


def test_the_installed_package_is_the_one_used(installed):
    bindir, _, work = installed
    # kfeditor.__file__, and every sys.path entry holding a kfeditor package.
    p = run(installed, str(bindir / "python"), "-c",
            "import os, sys, kfeditor; print(kfeditor.__file__); "
            "print(*[os.path.realpath(p or '.') for p in sys.path "
            "if os.path.isfile(os.path.join(p or '.', 'kfeditor', '__init__.py'))])")
    assert p.returncode == 0, p.stderr
    where, *holders = p.stdout.split()
    venv = bindir.parent.resolve()
    assert Path(where).resolve().is_relative_to(venv), where
    assert not Path(where).resolve().is_relative_to(ROOT)
    assert len(holders) == 1 and Path(holders[0]).is_relative_to(venv), holders
    v = run(installed, str(bindir / "kfeditor"), "--version")
    assert v.returncode == 0 and v.stdout.startswith("kfeditor ") and len(v.stdout.split()[1].split(".")) == 3


def test_check_dump_export(installed):
    bindir, _, work = installed
    kf = str(bindir / "kfeditor")
    p = run(installed, kf, "check", "demo.json")
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr
    p = run(installed, kf, "dump", "demo.json", "-o", "trace.json")
    assert p.returncode == 0, p.stderr
    trace = json.loads((work / "trace.json").read_text())
    assert trace["format"] == "kfeditor-trace"
    assert len(trace["objects"][0]["frames"]) == json.loads(DEMO.read_text())["animation"]["frames"]
    p = run(installed, kf, "export", "demo.json", "-o", "path.svg")
    assert p.returncode == 0, p.stderr
    assert ET.parse(work / "path.svg").getroot().tag.endswith("svg")
    p = run(installed, kf, "export", "demo.json", "-o", "anim.json")
    assert p.returncode == 0, p.stderr
    lottie = json.loads((work / "anim.json").read_text())
    assert lottie["layers"] and lottie["op"] > lottie["ip"]


def test_render_matches_the_checkout(installed, tmp_path):
    # No display: the installed package draws through EGL, teapot data and all.
    bindir, env, work = installed
    p = run(installed, str(bindir / "kfeditor"), "render", "demo.json", "-o", "a.png",
            "--size", "200x150", "--time", "0.4")
    assert p.returncode == 0, p.stderr
    checkout = subprocess.run([sys.executable, "-m", "kfeditor", "render", str(DEMO), "-o", str(tmp_path / "b.png"),
                               "--size", "200x150", "--time", "0.4"],
                              cwd=ROOT,
                              env={k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")},
                              capture_output=True, text=True, timeout=120)
    assert checkout.returncode == 0, checkout.stderr
    a = np.asarray(Image.open(work / "a.png").convert("RGBA"))
    b = np.asarray(Image.open(tmp_path / "b.png").convert("RGBA"))
    assert a.shape == (150, 200, 4) and np.array_equal(a, b)


def test_editor_opens(installed):
    bindir, env, work = installed
    py = str(bindir / "python")
    if env.get("DISPLAY"):
        cmd = [py, "-c", EDITOR_SMOKE, str(work / "data")]
    elif shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x800x24 -nolisten tcp -noreset",
               py, "-c", EDITOR_SMOKE, str(work / "data")]
    else:
        _fail_or_skip("no display and no xvfb-run: cannot open the editor")
    p = run(installed, *cmd, display=True, timeout=180)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "frames 5 keyframes 7" in p.stdout, p.stdout + p.stderr[-2000:]
