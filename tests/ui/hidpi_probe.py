"""Run the editor on the display in $DISPLAY with hello_imgui's own DPI guess
(nothing forced) and report what the canvases took, for
tests/ui/test_hidpi_ui.py, which starts a 2x X screen for it (Xvfb, then
``xrdb`` with ``Xft.dpi: 192``: glfw reports a content scale of 2).

``python tests/ui/hidpi_probe.py OUT.json SHOT.png``
"""
from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def main(argv) -> int:
    sys.path.insert(0, str(ROOT))
    import numpy as np
    from imgui_bundle import hello_imgui, imgui
    from imgui_bundle.immapp import testing

    from kfeditor.ui.app import EditorApp

    out, shot = Path(argv[0]), argv[1]
    app = EditorApp(None, None, data_dir=tempfile.mkdtemp(prefix="kfeditor-hidpi-"), offer_recovery=False,
                    window_size=(700, 450))
    params = app.runner_params(ini_disable=True)
    result = {}

    def body(ctx):
        ctx.yield_(8)
        w = app.keyframes
        result["dpi_factor"] = float(hello_imgui.dpi_window_size_factor())
        result["px"] = [win.canvas.px for win in app.windows()]
        result["renderer_px"] = [win.painter.renderer.px_scale for win in app.windows()]
        result["font_size"] = float(imgui.get_font_size())
        # a keyframe teapot is hit 25 px from its centre (15 logical px times 2 = 30)
        p = w.canvas.to_screen(app.scene.path.points[3]) + np.array([25.0, 0.0])
        ctx.mouse_move_to_pos(imgui.ImVec2(float(p[0]), float(p[1])))
        ctx.yield_(2)
        result["hover_25px"] = w.hover
        p = w.canvas.to_screen(app.scene.path.points[3]) + np.array([40.0, 0.0])
        ctx.mouse_move_to_pos(imgui.ImVec2(float(p[0]), float(p[1])))
        ctx.yield_(2)
        result["hover_40px"] = w.hover
        result["window"] = [float(imgui.get_io().display_size.x), float(imgui.get_io().display_size.y)]
        testing.capture(ctx, shot)

    testing.run(test_function=body, runner_params=params, run_speed=testing.TestRunSpeed.fast)
    out.write_text(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
