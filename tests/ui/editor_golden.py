"""The whole editor window as one picture, for tests/ui/test_editor_golden.py
and ``tools/update_goldens.py editor_window`` (which writes the golden on
purpose; the test never does).

What makes it deterministic:

- the real ``EditorApp`` on the built-in demo scene, at ``WINDOW_SIZE``,
  with the default docking layout (``ini_disable``: no layout file from the
  user folder) and DPI factor 1 (no guess from the screen);
- a temporary data folder (no recent files, no recovery offer);
- time fixed at 0 (playback stopped; nothing in the picture depends on the
  clock), no text field focused (no blinking caret);
- the test engine's software mouse cursor off, and the mouse parked over the
  Speed Curve status line, where hovering changes nothing;
- fonts are hello_imgui's defaults from the imgui-bundle package.

The picture is hello_imgui's screenshot of the last frame (the default
framebuffer read back after rendering), RGBA, top row first.
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "goldens" / "editor_window.png"
OBJECTS_GOLDEN = ROOT / "tests" / "goldens" / "editor_window_objects.png"   # three objects (issue 21)
WINDOW_SIZE = (1100, 700)
SETTLE_FRAMES = 12
# Issue 16 item 7: the editor at a content scale of 2 (hello_imgui's DPI
# factor 2, as a 2x screen gives it): a window of HIDPI_SIZE logical pixels,
# twice that on screen, text, widgets and canvases all twice as large.
GOLDEN_2X = ROOT / "tests" / "goldens" / "editor_window_2x.png"
HIDPI_SIZE = (800, 480)


def objects_scene():
    """The three-object golden's scene: "ball", "shadow" (span [0.25, 0.75],
    hidden, and made the active object) and "bird" (locked)."""
    from tests.ui.objects_scene import three_objects
    scene = three_objects()
    scene.object("shadow").visible = False
    return scene


def capture_editor(data_dir: str | None = None, dpi: float = 1.0,
                   window_size: tuple[int, int] = WINDOW_SIZE, objects: bool = False) -> np.ndarray:
    """Run the editor under the test engine until it settles; ``(H, W, 4)``
    uint8 (``dpi``: hello_imgui's DPI factor, the window ``dpi`` times
    ``window_size``; ``objects``: on :func:`objects_scene`, "shadow" active)."""
    from imgui_bundle import hello_imgui, imgui
    from imgui_bundle.immapp import testing

    from kfeditor.ui.app import EditorApp

    data_dir = data_dir or tempfile.mkdtemp(prefix="kfeditor-golden-")
    app = EditorApp(objects_scene() if objects else None, None, data_dir=data_dir, offer_recovery=False,
                    window_size=window_size)
    if objects:
        app.set_active(1)
    params = app.runner_params(ini_disable=True)
    params.dpi_aware_params.dpi_window_size_factor = float(dpi)
    params.fps_idling.enable_idling = False
    state = {}

    def body(ctx):
        engine_io = imgui.test_engine.get_io(hello_imgui.get_imgui_test_engine())
        engine_io.config_mouse_draw_cursor = False
        ctx.yield_(SETTLE_FRAMES)
        x0, y0, x1, y1 = app.speed.canvas.rect
        ctx.mouse_move_to_pos(imgui.ImVec2(float(x0 + 40), float(y1 + imgui.get_frame_height() / 2)))
        ctx.yield_(SETTLE_FRAMES)
        state["time"] = app.time
        state["exceptions"] = list(app.exceptions)
        state["px"] = [(w.canvas.px, w.painter.px_scale) for w in app.windows()]

    testing.run(test_function=body, runner_params=params, run_speed=testing.TestRunSpeed.fast)
    if state.get("exceptions"):
        raise RuntimeError("the editor raised while settling:\n" + "\n".join(state["exceptions"]))
    if state.get("time") != 0.0:
        raise RuntimeError(f"the editor's time moved ({state.get('time')}); the picture would not be stable")
    if any(p != (float(dpi), float(dpi)) for p in state.get("px", [])):
        raise RuntimeError(f"the canvases did not take the DPI factor {dpi}: {state.get('px')}")
    img = np.asarray(hello_imgui.final_app_window_screenshot())
    if img.size == 0:
        raise RuntimeError("hello_imgui returned an empty screenshot")
    if img.shape[2] == 3:
        img = np.dstack([img, np.full(img.shape[:2], 255, np.uint8)])
    img = img.astype(np.uint8)
    img[..., 3] = 255                 # the window has no transparency; alpha in the framebuffer is noise
    return img


def main(argv) -> int:
    """``python tests/ui/editor_golden.py OUT.png [--2x] [--objects]``: write the picture (used by
    tools/update_goldens.py in its own process, so hello_imgui's glfw
    start-up and shut-down do not meet the headless renderer's context)."""
    sys.path.insert(0, str(ROOT))
    from PIL import Image
    hidpi = "--2x" in argv
    objects = "--objects" in argv
    argv = [a for a in argv if a not in ("--2x", "--objects")]
    out = Path(argv[0]) if argv else (GOLDEN_2X if hidpi else OBJECTS_GOLDEN if objects else GOLDEN)
    img = (capture_editor(dpi=2.0, window_size=HIDPI_SIZE) if hidpi
           else capture_editor(objects=objects))
    Image.fromarray(img, "RGBA").save(out, format="PNG", optimize=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
