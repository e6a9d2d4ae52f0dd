"""Headless rendering keeps working after an editor window (hello_imgui)
has opened and closed in the same process: hello_imgui terminates glfw,
which destroys our hidden window; the next render must notice and start
afresh instead of crashing on a dead context."""
import os

import numpy as np
import pytest

from kfeditor.core.scene.model import Scene


@pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="opens an editor window: needs a display "
                    "(tools/test.sh runs this file under xvfb-run)")
def test_render_after_an_imgui_window_closed():
    from kfeditor.render.headless import render_frame
    first = render_frame(Scene.default(), 160, 120, 0.0)
    from imgui_bundle import hello_imgui, immapp
    params = hello_imgui.RunnerParams()
    params.app_window_params.window_geometry.size = (200, 150)
    frames = {"n": 0}

    def gui():
        frames["n"] += 1
        if frames["n"] > 3:
            params.app_shall_exit = True
    params.callbacks.show_gui = gui
    immapp.run(params)
    again = render_frame(Scene.default(), 160, 120, 0.0)
    assert np.array_equal(first, again)
