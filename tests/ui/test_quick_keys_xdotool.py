"""Quick shortcuts register (issue 15 item 5): a key pressed and released
within one frame while the editor idles still acts.  The ImGui test engine
injects input below the layer where this went wrong (the trickled event
queue met a modifier released in the frame its key went down), so real X
events are sent with xdotool, at its default key timing."""
import shutil
import subprocess
import threading
import time

import numpy as np
import pytest
from imgui_bundle import immapp

from kfeditor.core.scene.model import Scene
from kfeditor.ui.app import EditorApp
from tests.ui.harness import needs_display

pytestmark = [needs_display, pytest.mark.skipif(shutil.which("xdotool") is None,
                                                reason="needs xdotool (tools/test.sh installs it)")]


def xdo(*args: str) -> str:
    return subprocess.run(["xdotool", *args], capture_output=True, text=True, timeout=10).stdout


def run_with_keys(app: EditorApp, send) -> None:
    """Run the editor (idling as a user sees it) while ``send()`` types."""
    failures = []

    def driver():
        try:
            t0 = time.monotonic()
            wid = []
            while not wid and time.monotonic() - t0 < 20:
                time.sleep(0.3)
                wid = xdo("search", "--name", "kfeditor").split()
            assert wid, "the editor window did not appear"
            xdo("mousemove", "--window", wid[0], "300", "330")      # over the Keyframes canvas: keys go there
            time.sleep(1.0)                                         # the editor idles
            send()
            time.sleep(0.8)
        except Exception as exc:  # noqa: BLE001 - reported by the test below
            failures.append(exc)
        finally:
            app.params.app_shall_exit = True

    p = app.runner_params(ini_disable=True)
    threading.Thread(target=driver, daemon=True).start()
    immapp.run(p)
    assert not failures, failures


def test_six_ctrl_z_with_default_key_timing_undo_six_steps(tmp_path):
    app = EditorApp(Scene.default(), data_dir=str(tmp_path / "data"), offer_recovery=False, window_size=(900, 600))
    for k in range(6):
        assert app.scene.path.move(2, app.scene.path.points[2] + (5.0, 0.0))
        app.doc.commit(f"move {k}")
    assert app.doc.history.position == 6

    def send():
        for _ in range(6):
            xdo("key", "ctrl+z")
            time.sleep(0.6)
    run_with_keys(app, send)
    assert not app.exceptions
    assert app.doc.history.position == 0


def test_two_shift_up_nudges_both_by_ten(tmp_path):
    app = EditorApp(Scene.default(), data_dir=str(tmp_path / "data"), offer_recovery=False, window_size=(900, 600))
    before = np.array(app.scene.path.points[3])
    app.keyframes.selection = {3}
    app.keyframes.primary = 3

    def send():
        for _ in range(2):
            xdo("key", "shift+Up")
            time.sleep(0.6)
    run_with_keys(app, send)
    assert not app.exceptions
    assert app.doc.history.position == 2                       # two nudges, one step each
    moved_px = (app.scene.path.points[3] - before) * app.keyframes.canvas.view.scale
    assert np.allclose(moved_px, (0.0, 20.0))                   # Shift: 10 px each, not 1
