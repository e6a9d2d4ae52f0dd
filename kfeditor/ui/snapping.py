"""Snapping while dragging: on the toolbar's Snap toggle,
or while Ctrl is held during a drag.

Each axis snaps on its own, first to another point's x or y within
``SNAP_PX`` pixels (a guide line shows which point it lines up with), else
to the grid the canvas draws (``grid_steps``: it follows the zoom).  On the
speed curve, time snaps to frame times (``k / (frames - 1)``) where frames
are at least ``MIN_FRAME_PX`` apart on screen, else to the grid.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.render import style
from kfeditor.render.geometry import grid_steps
from kfeditor.ui.canvas import rgba32

if TYPE_CHECKING:
    from kfeditor.ui.protocols import CurveWin

SNAP_PX = 6.0
MIN_FRAME_PX = 3.0

Guide = tuple[int, float, np.ndarray]
"""``(axis, value, the other point)``: a line x = value (axis 0) or y = value (axis 1)."""


def active(win: CurveWin) -> bool:
    """Snapping applies now: the toggle is on, or Ctrl is held."""
    return bool(win.snap_on or imgui.get_io().key_ctrl)


def snap(win: CurveWin, xy: ArrayLike, exclude: set[int]) -> tuple[np.ndarray, list[Guide]]:
    """``xy`` snapped per axis (see the module doc) and the guides to draw."""
    p = np.array(xy, dtype=np.float64).reshape(2)
    view = win.canvas.view
    P = win.curve().points
    keep = np.ones(len(P), dtype=bool)
    if exclude:
        ex = np.array([i for i in exclude if i < len(P)], dtype=np.int64)
        keep[ex] = False
    others = P[keep]
    guides: list[Guide] = []
    for axis in (0, 1):
        scale = float(view.scale[axis])
        tol = SNAP_PX * win.canvas.px / scale
        if len(others):
            d = np.abs(others[:, axis] - p[axis])
            k = int(np.argmin(d))
            if d[k] <= tol:
                p[axis] = others[k, axis]
                guides.append((axis, float(p[axis]), others[k].copy()))
                continue
        if win.kind == "speed" and axis == 0:
            n = int(win.app.scene.frames)
            if n >= 2 and scale / (n - 1) >= MIN_FRAME_PX * win.canvas.px:
                p[0] = round(p[0] * (n - 1)) / (n - 1)
                continue
        step = grid_steps(scale)[0]
        p[axis] = round(p[axis] / step) * step
    return p, guides


def draw_guides(win: CurveWin, dl: imgui.ImDrawList, guides: list[Guide], at: ArrayLike) -> None:
    """Dashed-looking thin lines from the snapped point ``at`` to the points it lines up with."""
    col = rgba32(style.SELECTED_COLOR, 0.7)
    a = win.canvas.to_screen(np.asarray(at, dtype=np.float64))
    for _axis, _v, other in guides:
        b = win.canvas.to_screen(other)
        dl.add_line(imgui.ImVec2(*a), imgui.ImVec2(*b), col, 1.0)
        dl.add_circle(imgui.ImVec2(*b), 4.0 * win.canvas.px, col, thickness=win.canvas.px)
