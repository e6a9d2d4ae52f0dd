"""The canvas both editor windows are built on (imgui_demo's "Canvas").

One invisible button covers the canvas and takes every mouse button, so the
window never sees clicks meant for the curve.  One ``Ortho2D`` maps world
<-> screen for drawing, hit testing, zoom and pan.  The canvas itself only
knows navigation: wheel zooms about the cursor, middle drag or right drag
pans.  What a left press or a right click *means* is the window's business;
the canvas reports them as events for the current frame.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from imgui_bundle import hello_imgui, imgui
from numpy.typing import ArrayLike

from kfeditor.core.view import Ortho2D
from kfeditor.render.geometry import nice_step

ZOOM_PER_WHEEL_NOTCH = 1.15
DRAG_THRESHOLD_PX = 3.0


def rgba32(c: Sequence[float], alpha: float | None = None) -> int:
    """A float colour ``(r, g, b[, a])`` as ImGui's packed u32."""
    a = c[3] if len(c) > 3 else 1.0
    if alpha is not None:
        a = alpha
    return imgui.get_color_u32(imgui.ImVec4(float(c[0]), float(c[1]), float(c[2]), float(a)))


def content_scale() -> float:
    """Screen pixels per logical pixel: hello_imgui's DPI factor, which it
    takes from the display's content scale (2 on a 2x screen, where ImGui's
    text and widgets are twice as large too).  The canvases multiply every
    pixel size by it: markers, line widths, hit radii, margins."""
    try:
        k = float(hello_imgui.dpi_window_size_factor())
    except Exception:  # noqa: BLE001 - no runner (a unit test): 1x
        return 1.0
    return k if k > 0 and math.isfinite(k) else 1.0


class Canvas:
    """Per-frame input and the world <-> screen mapping of one canvas.

    ``zoom_axes`` says which axes the wheel zooms (both, for the speed
    window too; the speed window simply fits non-uniformly).
    """

    def __init__(self, button_id: str, uniform: bool = True):
        self.button_id = button_id
        self.uniform = uniform
        self.view = Ortho2D()
        self.px = 1.0                    # screen pixels per logical pixel (``content_scale``), set each frame
        self.origin = np.zeros(2)        # absolute screen position of the top-left corner
        self.needs_fit = True            # fit on the first frame the size is known
        self.navigated = False           # the user zoomed or panned since the last fit
        self.hovered = False
        self.active = False
        self.mouse_local = np.zeros(2)
        self.mouse_world = np.zeros(2)
        self.mouse_moved = False
        # events of this frame
        self.left_pressed = False        # left button went down on the canvas
        self.left_down = False           # left button held after a press on the canvas
        self.left_released = False
        self.right_clicked = False       # right button released without dragging (a click)
        self.panning = False
        self._right_dragged = False
        self._right_started_here = False
        self._last_mouse = None

    # -- mapping -------------------------------------------------------------
    def to_screen(self, world: ArrayLike) -> np.ndarray:
        """World ``(N, 2)`` -> absolute screen pixels (for the draw list)."""
        return self.view.world_to_screen(world) + self.origin

    def shows(self, world: ArrayLike) -> bool:
        """Are all the world points ``(N, 2)`` inside the canvas rectangle?"""
        x0, y0, x1, y1 = self.rect
        p = self.to_screen(np.asarray(world, dtype=np.float64).reshape(-1, 2))
        return bool(np.all((p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)))

    def to_world(self, screen_abs: ArrayLike) -> np.ndarray:
        return self.view.screen_to_world(np.asarray(screen_abs, dtype=np.float64) - self.origin)

    @property
    def rect(self) -> tuple[float, float, float, float]:
        return (self.origin[0], self.origin[1], self.origin[0] + self.view.width, self.origin[1] + self.view.height)

    def contains_screen(self, p: Sequence[float]) -> bool:
        x0, y0, x1, y1 = self.rect
        return x0 <= p[0] < x1 and y0 <= p[1] < y1

    def view_key(self) -> tuple:
        """Changes whenever what the canvas shows moves or scales."""
        v = self.view
        return (v.width, v.height, float(v.center[0]), float(v.center[1]), float(v.scale[0]), float(v.scale[1]))

    # -- navigation ----------------------------------------------------------
    def fit_box(self, xmin: float, ymin: float, xmax: float, ymax: float,
                margin_px: float | Sequence[float] = 40.0) -> None:
        """Show the world box with ``margin_px`` pixels around it: one number
        for every side, or ``(left, top, right, bottom)``."""
        self.navigated = False
        self.view.fit(xmin, ymin, xmax, ymax, margin_px=margin_px, uniform=self.uniform)

    def fit_points(self, pts: ArrayLike, margin_px: float | Sequence[float] = 40.0, min_extent: float = 100.0) -> None:
        self.navigated = False
        self.view.fit_points(pts, margin_px=margin_px, min_extent=min_extent)

    # -- the frame -----------------------------------------------------------
    def begin(self, width: float, height: float) -> None:
        """Lay out the invisible button at the cursor and read this frame's
        mouse.  Call once per frame, then draw with :meth:`to_screen`."""
        io = imgui.get_io()
        self.px = content_scale()
        pos = imgui.get_cursor_screen_pos()
        self.origin = np.array([pos.x, pos.y], dtype=np.float64)
        w, h = max(float(width), 16.0), max(float(height), 16.0)
        if (w, h) != (self.view.width, self.view.height):
            self.view.resize(w, h)
            if not self.navigated:
                self.needs_fit = True    # docking settles the size over the first frames
        flags = (imgui.ButtonFlags_.mouse_button_left | imgui.ButtonFlags_.mouse_button_right
                 | imgui.ButtonFlags_.mouse_button_middle)
        imgui.invisible_button(self.button_id, imgui.ImVec2(w, h), flags)
        self.hovered = imgui.is_item_hovered()
        self.active = imgui.is_item_active()

        m = np.array([io.mouse_pos.x, io.mouse_pos.y], dtype=np.float64)
        self.mouse_moved = self._last_mouse is None or not np.array_equal(m, self._last_mouse)
        self._last_mouse = m
        self.mouse_local = m - self.origin
        self.mouse_world = self.view.screen_to_world(self.mouse_local)

        self.left_pressed = self.hovered and imgui.is_mouse_clicked(imgui.MouseButton_.left)
        self.left_down = self.active and imgui.is_mouse_down(imgui.MouseButton_.left)
        self.left_released = imgui.is_mouse_released(imgui.MouseButton_.left)

        # Wheel: zoom about the cursor.
        if self.hovered and io.mouse_wheel != 0.0:
            self.view.zoom_at(self.mouse_local, ZOOM_PER_WHEEL_NOTCH ** io.mouse_wheel)
            self.navigated = True

        # Right button: a click (no movement) is the window's "remove"; a drag pans.
        self.right_clicked = False
        if self.hovered and imgui.is_mouse_clicked(imgui.MouseButton_.right):
            self._right_started_here = True
            self._right_dragged = False
        right_drag = (self._right_started_here and imgui.is_mouse_down(imgui.MouseButton_.right)
                      and imgui.is_mouse_dragging(imgui.MouseButton_.right, DRAG_THRESHOLD_PX * self.px))
        if right_drag:
            self._right_dragged = True
        if self._right_started_here and imgui.is_mouse_released(imgui.MouseButton_.right):
            self.right_clicked = self.hovered and not self._right_dragged
            self._right_started_here = False

        middle_drag = self.active and imgui.is_mouse_down(imgui.MouseButton_.middle)
        self.panning = bool(middle_drag or right_drag)
        if self.panning:
            d = io.mouse_delta
            if d.x or d.y:
                self.view.pan_pixels(d.x, d.y)
                self.navigated = True

    # -- drawing helpers -----------------------------------------------------
    def grid_lines(self, min_spacing_px: float = 24.0,
                   major_every: int = 5) -> tuple[np.ndarray, np.ndarray, float, float]:
        """World positions of the vertical and horizontal grid lines in view:
        ``(xs, ys, major_x_step, major_y_step)``."""
        xmin, ymin, xmax, ymax = self.view.world_bounds()
        sx = nice_step(min_spacing_px / self.view.scale[0])
        sy = nice_step(min_spacing_px / self.view.scale[1])
        if self.uniform:
            sx = sy = max(sx, sy)
        xs = np.arange(np.ceil(xmin / sx), np.floor(xmax / sx) + 1) * sx
        ys = np.arange(np.ceil(ymin / sy), np.floor(ymax / sy) + 1) * sy
        return xs[:400], ys[:400], sx * major_every, sy * major_every
