"""The velocity plot under the speed curve.

A strip directly below the Speed Curve canvas, drawn with ImGui's draw
list.  Its x axis *is* the canvas's: every column's time comes from the
canvas's own ``Ortho2D`` (``Canvas.to_world`` of the column's screen x), so
zoom and pan move both together and a time is at the same pixel column in
both.  The plot is the object's speed in scene units per second
(``Scene.velocity_at``) sampled once per pixel column where ``0 <= t <= 1``,
cached by the scene's revision and the view; where the speed curve is
vertical the velocity is infinite: those columns are clipped to the top
and marked in red.  The blue playhead is the current time; pressing or
dragging in the strip scrubs like the canvas's time strip.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.render import style
from kfeditor.render.geometry import nice_step
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import timebar
from kfeditor.ui.canvas import rgba32
from kfeditor.ui.span_axis import to_global, to_local

if TYPE_CHECKING:
    from kfeditor.ui.protocols import SpeedWin

HEIGHT_PX = 96.0
PAD_PX = 6.0
INF_COLOR = (0.85, 0.15, 0.12, 1.0)


def sample_columns(win: SpeedWin) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(screen xs, times, velocities)``: one sample per pixel column of
    the canvas where the time is in [0, 1] (the column's centre)."""
    cv = win.canvas
    x0, _, x1, _ = cv.rect
    obj = win.app.scene
    # the canvas's x is the object's local time; the timeline [0, 1] is global (span_axis)
    lo = max(float(cv.to_screen((to_local(obj, 0.0), 0.0))[0]), x0)
    hi = min(float(cv.to_screen((to_local(obj, 1.0), 0.0))[0]), x1)
    if not hi > lo:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    xs = np.arange(math.floor(lo), math.ceil(hi) + 1, dtype=np.float64)
    t = cv.to_world(np.column_stack([xs, np.zeros_like(xs)]))[:, 0]
    if tuple(obj.span) != (0.0, 1.0):
        t = np.array([to_global(obj, x) for x in t])
    keep = (t >= 0.0) & (t <= 1.0)
    xs, t = xs[keep], t[keep]
    v = win.app.scene.velocity_at(t) if len(t) else np.zeros(0)
    return xs, t, v


class VelocityStrip:
    """State of one window's strip: the cached samples."""

    def __init__(self) -> None:
        self._key = None
        self.xs = np.zeros(0)
        self.times = np.zeros(0)
        self.v = np.zeros(0)
        self.vmax = 1.0
        self.samples_computed = 0          # how often the samples were recomputed (tests, bench)

    def update(self, win: SpeedWin) -> None:
        key = (win.app.scene_key(), win.canvas.view_key(), float(win.canvas.origin[0]))
        if key == self._key:
            return
        self._key = key
        self.xs, self.times, self.v = sample_columns(win)
        finite = self.v[np.isfinite(self.v)]
        top = float(finite.max()) if len(finite) else 0.0
        self.vmax = nice_step(top * 1.05) if top > 0 else 1.0
        self.samples_computed += 1

    def gui(self, win: SpeedWin) -> None:
        """Lay out the strip at the cursor (full canvas width) and draw it."""
        cv = win.canvas
        app = win.app
        pos = imgui.get_cursor_screen_pos()
        k = cv.px                           # the content scale (HiDPI)
        w, h = float(cv.view.width), (HEIGHT_PX - PAD_PX) * k
        imgui.invisible_button(L.VELOCITY_STRIP, imgui.ImVec2(w, h))
        if imgui.is_item_active() and imgui.is_mouse_down(imgui.MouseButton_.left):
            win.scrubbing = True
            mx = imgui.get_io().mouse_pos.x
            timebar.scrub(app, to_global(app.scene, float(cv.to_world((mx, 0.0))[0])))
        elif imgui.is_item_deactivated():
            win.scrubbing = False
        self.update(win)
        top, bottom = pos.y + 14.0 * k, pos.y + h - 4.0 * k
        dl = imgui.get_window_draw_list()
        x0, x1 = pos.x, pos.x + w
        dl.push_clip_rect(imgui.ImVec2(x0, pos.y), imgui.ImVec2(x1, pos.y + h), True)
        dl.add_rect_filled(imgui.ImVec2(x0, pos.y), imgui.ImVec2(x1, pos.y + h), rgba32((0.97, 0.97, 0.98, 1.0)))
        grid = rgba32((0.2, 0.2, 0.22, 0.25))
        dl.add_line(imgui.ImVec2(x0, bottom), imgui.ImVec2(x1, bottom), grid)
        dl.add_line(imgui.ImVec2(x0, top), imgui.ImVec2(x1, top), grid)
        for t in (0.0, 1.0):                 # the unit box's edges, as in the canvas above
            x = float(cv.to_screen((to_local(app.scene, t), 0.0))[0])
            dl.add_line(imgui.ImVec2(x, top), imgui.ImVec2(x, bottom), grid)
        v = self.v
        if len(v):
            scale = (bottom - top) / self.vmax
            inf = np.isinf(v)
            y = np.where(inf, top, bottom - np.clip(np.nan_to_num(v), 0.0, self.vmax) * scale)
            ok = ~np.isnan(v)
            pts = [imgui.ImVec2(float(a), float(b)) for a, b in zip(self.xs[ok], y[ok])]
            if len(pts) > 1:
                dl.add_polyline(pts, rgba32((0.15, 0.55, 0.25, 1.0)), 1.6 * k, 0)
            for x in self.xs[inf]:
                dl.add_triangle_filled(imgui.ImVec2(float(x) - 4 * k, top - 7 * k),
                                       imgui.ImVec2(float(x) + 4 * k, top - 7 * k),
                                       imgui.ImVec2(float(x), top - k), rgba32(INF_COLOR))
        px = win.timeline_x()
        dl.add_line(imgui.ImVec2(px, pos.y), imgui.ImVec2(px, pos.y + h), rgba32(style.OBJECT_COLOR, 0.8), 2.0 * k)
        col = rgba32((0.2, 0.2, 0.22, 1.0))
        now = timebar.velocity_at_playhead(win)
        now_s = "inf" if math.isinf(now) else f"{now:.1f}"
        title = f"velocity (units/s), top {self.vmax:g}"
        dl.add_text(imgui.ImVec2(x0 + 6, pos.y + 1), col, title)
        label_end = x0 + 6 + imgui.calc_text_size(title).x + 8
        dl.add_text(imgui.ImVec2(max(px + 6, label_end), pos.y + 1), rgba32(style.OBJECT_COLOR), now_s)
        dl.pop_clip_rect()
