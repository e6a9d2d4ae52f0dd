"""Drive the real editor with the ImGui test engine (``immapp.testing``).

``run_app(body, ...)`` starts an ``EditorApp`` with its real runner params,
runs ``body(ctx, app)`` as the engine's test, then exits and returns the app
so the caller can assert on the scene.  Mouse helpers take *world*
coordinates of a window's canvas, so tests read like the user's intent.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from imgui_bundle import imgui
from imgui_bundle.immapp import testing

from kfeditor.ui.app import EditorApp

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"

needs_display = pytest.mark.skipif(not os.environ.get("DISPLAY"),
                                   reason="GUI tests need a display: run under xvfb-run (tools/test.sh)")


def run_app(body, tmp_path, scene=None, filename=None, offer_recovery=False,
            window_size=(1100, 700), tool=None) -> EditorApp:
    """``tool="add"``: both windows start in the Add tool, where a click on
    empty canvas inserts (tests of inserting by clicks)."""
    # a modest window: under llvmpipe every frame's cost is mostly pixels
    app = EditorApp(scene, filename, data_dir=str(tmp_path / "data"), offer_recovery=offer_recovery,
                    window_size=window_size)

    def test(ctx):
        ctx.yield_(4)                    # docking layout and canvas sizes settle
        if tool is not None:
            for w in app.windows():
                w.tool = tool
        body(ctx, app)

    testing.run(test_function=test, runner_params=app.runner_params(ini_disable=True),
                run_speed=testing.TestRunSpeed.fast)
    return app


def screenshot(ctx, name: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    testing.capture(ctx, str(ARTIFACTS / f"{name}.png"))


def to_screen(window, xy) -> imgui.ImVec2:
    p = window.canvas.to_screen(np.asarray(xy, dtype=np.float64))
    return imgui.ImVec2(float(p[0]), float(p[1]))


def move_to(ctx, window, xy) -> None:
    ctx.mouse_move_to_pos(to_screen(window, xy))


def click(ctx, window, xy, button=0, mods=0) -> None:
    move_to(ctx, window, xy)
    if mods:
        ctx.key_down(mods)
    ctx.mouse_click(button)
    if mods:
        ctx.key_up(mods)
    ctx.yield_()


def drag(ctx, window, a, b, steps=4, button=0) -> None:
    move_to(ctx, window, a)
    ctx.mouse_down(button)
    a, b = np.asarray(a, float), np.asarray(b, float)
    for k in range(1, steps + 1):
        move_to(ctx, window, a + (b - a) * k / steps)
    ctx.mouse_up(button)
    ctx.yield_()


def world_tolerance(window, px=1.5) -> float:
    """World distance of ``px`` pixels (mouse positions are whole-ish pixels)."""
    return px / float(min(window.canvas.view.scale))


def key(ctx, chord) -> None:
    ctx.key_press(chord)
    ctx.yield_()


def context_click(ctx, window, xy, item) -> None:
    """Right-click at ``xy`` (world) and choose ``item`` (a label from
    ``kfeditor.ui.imgui_ids``) in the context menu that opens."""
    click(ctx, window, xy, button=1)
    ctx.item_click(f"//$FOCUSED/{item}")
    ctx.yield_()
