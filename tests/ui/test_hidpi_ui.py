"""Issue 16 item 7 on a real 2x X screen: Xvfb with ``-noreset``, then
``xrdb -nocpp -load`` of ``Xft.dpi: 192``, so glfw reports a content scale
of 2 and hello_imgui doubles text, widgets and the window.  The canvases
take the same factor: markers, lines and hit radii twice as large (a
keyframe teapot is hit 25 px from its centre, which at 1x misses).  The
editor runs in its own process on that screen (tests/ui/hidpi_probe.py)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from tests.ui.harness import ARTIFACTS, needs_display

pytestmark = [needs_display, pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xrdb")),
                                                reason="needs Xvfb and xrdb (x11-xserver-utils)")]
ROOT = ARTIFACTS.parent


def start_2x_screen(tmp_path):
    """A new Xvfb screen (its display chosen by the server) at Xft.dpi 192."""
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1600x1000x24", "-noreset",
                             "-nolisten", "tcp"], pass_fds=(w,), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        display = ":" + f.readline().strip()
    res = tmp_path / "Xresources"
    res.write_text("Xft.dpi: 192\n")
    subprocess.run(["xrdb", "-nocpp", "-load", str(res)], env={**os.environ, "DISPLAY": display}, check=True,
                   timeout=30)
    return xvfb, display


def test_canvases_take_the_content_scale_of_a_2x_screen(tmp_path):
    xvfb, display = start_2x_screen(tmp_path)
    try:
        ARTIFACTS.mkdir(exist_ok=True)
        out, shot = tmp_path / "probe.json", ARTIFACTS / "hidpi_xrdb_2x.png"
        r = subprocess.run([sys.executable, str(ROOT / "tests" / "ui" / "hidpi_probe.py"), str(out), str(shot)],
                           env={**os.environ, "DISPLAY": display}, cwd=ROOT, timeout=300,
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        got = json.loads(out.read_text())
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=30)
    assert got["dpi_factor"] == 2.0
    assert got["px"] == [2.0, 2.0] and got["renderer_px"] == [2.0, 2.0]
    assert got["window"] == [1400.0, 900.0]
    assert got["hover_25px"] == 3 and got["hover_40px"] is None
