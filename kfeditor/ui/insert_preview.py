"""Where a click would insert, before the click (issue 10 item 6).

Hovering empty canvas shows a ghost point where a click inserts and the
segments the insert would change, dashed; where the insert would be
refused, the reason at the cursor.  It is the real edit tried on
``scene.copy()`` (so the refusal is exactly the click's), cached by (scene,
view, mouse pixel, mode): an idle frame does nothing.  A path edit's
arc-length rebuild is lazy, so trying it costs a copy of the points; only
the pin check needs the rebuilt lengths (~0.2 s on a 10,000-keyframe path):
above ``PIN_CHECK_MAX_POINTS`` the preview shows the geometry and the pins
are checked on the click.  The new segments are evaluated on a small
sub-curve of the control points around the new one (Catmull-Rom is local).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.path import Path
from kfeditor.render import style
from kfeditor.ui.canvas import rgba32

if TYPE_CHECKING:
    from kfeditor.core.speed import SpeedCurve
    from kfeditor.ui.curve_window import CurveWindow

PIN_CHECK_MAX_POINTS = 2000
SAMPLES = 24
DASH_PX = 6.0


def segments_polyline(curve: "Path | SpeedCurve", segs: list[int]) -> list[np.ndarray]:
    """World polylines of segments ``segs`` of ``curve`` (segment k uses
    points k..k+3); a path's are evaluated on a local sub-path (its
    coefficient table is not rebuilt for a preview)."""
    if not segs:
        return []
    u = np.linspace(0.0, 1.0, SAMPLES)
    if isinstance(curve, Path):
        k0, k1 = min(segs), max(segs)
        sub = Path(np.asarray(curve.points)[k0:k1 + 4], alpha=curve.alpha)
        return [sub.evaluate(np.full(SAMPLES, k - k0), u) for k in segs]
    return [curve.evaluate(np.full(SAMPLES, k), u) for k in segs]


def dashed(dl: imgui.ImDrawList, pts: np.ndarray, col: int, width: float = 2.0,
           clip: tuple[float, float, float, float] | None = None) -> None:
    """A polyline (screen pixels) drawn as dashes of ``DASH_PX`` by arc length;
    with ``clip`` (``x0, y0, x1, y1``) only its parts inside that rectangle,
    so the cost stays with what is on screen however far in the view zooms
    (a preview segment can be millions of pixels long)."""
    pts = np.asarray(pts, dtype=np.float64)
    if len(pts) < 2 or not np.isfinite(pts).all():
        return
    a, b = pts[:-1], pts[1:]
    seg = b - a
    length = np.hypot(seg[:, 0], seg[:, 1])
    run = np.concatenate([[0.0], np.cumsum(length)])
    t0, t1 = np.zeros(len(seg)), np.ones(len(seg))
    if clip is not None:
        t0, t1 = _clip_params(a, seg, clip)
    i = np.flatnonzero((t1 > t0) & (length > 0.0))
    if len(i) == 0:
        return
    # the dashes (every 2 DASH_PX of arc length, DASH_PX long) over each visible piece, all at once
    r0, r1 = run[i] + t0[i] * length[i], run[i] + t1[i] * length[i]
    first = np.floor(r0 / (2.0 * DASH_PX)).astype(np.int64)
    count = np.floor(r1 / (2.0 * DASH_PX)).astype(np.int64) - first + 1
    seg_of = np.repeat(np.arange(len(i)), count)
    j = np.repeat(first, count) + np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    lo = np.maximum(j * (2.0 * DASH_PX), r0[seg_of])
    hi = np.minimum(j * (2.0 * DASH_PX) + DASH_PX, r1[seg_of])
    keep = hi > lo
    k = i[seg_of[keep]]
    q = ((lo[keep] - run[k]) / length[k])[:, None]
    r = ((hi[keep] - run[k]) / length[k])[:, None]
    starts, ends = (a[k] + q * seg[k]).tolist(), (a[k] + r * seg[k]).tolist()
    for (px, py), (ex, ey) in zip(starts, ends):
        dl.add_line(imgui.ImVec2(px, py), imgui.ImVec2(ex, ey), col, width)


def _clip_params(a: np.ndarray, seg: np.ndarray, clip: tuple[float, float, float, float]
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Parameters ``[t0, t1]`` of each line ``a + t seg`` (``t`` in [0, 1])
    inside the rectangle (Liang-Barsky); ``t0 >= t1`` where none is."""
    t0, t1 = np.zeros(len(a)), np.ones(len(a))
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis, lo, hi in ((0, clip[0], clip[2]), (1, clip[1], clip[3])):
            d, p = seg[:, axis], a[:, axis]
            ta, tb = (lo - p) / d, (hi - p) / d
            flat = d == 0.0
            enter = np.where(flat, np.where((p >= lo) & (p <= hi), -np.inf, np.inf), np.minimum(ta, tb))
            leave = np.where(flat, np.where((p >= lo) & (p <= hi), np.inf, -np.inf), np.maximum(ta, tb))
            t0, t1 = np.maximum(t0, enter), np.minimum(t1, leave)
    return t0, t1


class InsertPreview:
    """The preview of one window (``update`` every frame, ``draw`` after the picture)."""

    def __init__(self) -> None:
        self.key = None
        self.ok = False
        self.reason = ""
        self.point: np.ndarray | None = None
        self.polylines: list[np.ndarray] = []
        self.computed = 0            # how many times it was worked out (tests: idle frames don't)

    def clear(self) -> None:
        self.key = None
        self.ok = False
        self.point = None
        self.polylines = []
        self.reason = ""

    def wanted(self, win: "CurveWindow") -> bool:
        cv = win.canvas
        return bool(cv.hovered and win.hover is None and win.drag is None and win.box is None
                    and not cv.panning and not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)
                    and not win.preview_blocked())

    def update(self, win: "CurveWindow") -> None:
        if not self.wanted(win):
            self.clear()
            return
        mode = win.mode_for_click()
        px = tuple(np.round(win.canvas.mouse_local).astype(int).tolist())
        key = (win.app.scene_key(), win.canvas.view_key(), px, mode)
        if key == self.key:
            return
        self.key = key
        self.computed += 1
        scene = win.app.scene
        trial = scene.copy()
        note = ""
        if win.kind == "path" and trial.pins and trial.path.n_points > PIN_CHECK_MAX_POINTS:
            trial.pins = ()
            note = " (pins are checked on the click)"
        r = win.insert_operation(mode, win.canvas.mouse_world)(trial)
        self.ok, self.point, self.polylines = r.ok, None, []
        if not r.ok:
            from kfeditor.ui.curve_window import mode_name
            self.reason = f"cannot insert ({mode_name(win.kind, mode)}): {r.why}"   # as the click would say it
            return
        self.reason = note
        curve = win.curve_of(trial)
        P = np.asarray(curve.points)
        i = r.index if r.index is not None else 0
        self.point = np.array(P[i])
        S = len(P) - 3
        segs = [k for k in range(i - 3, i + 1) if 0 <= k < S]
        self.polylines = segments_polyline(curve, segs)

    def said(self, win: "CurveWindow") -> bool:
        """The status line says this refusal already (the click was made):
        the box at the cursor would say it a second time."""
        return bool(win.status_is_error and win.status and self.reason
                    and self.reason.split(": ", 1)[-1] in win.status)

    def draw(self, win: "CurveWindow", dl: imgui.ImDrawList) -> None:
        if self.key is None:
            return
        cv = win.canvas
        if not self.ok:
            if self.reason and not self.said(win):
                draw_reason(dl, cv.mouse_local + cv.origin, self.reason, cv.rect)
            return
        col = rgba32(style.SELECTED_COLOR, 0.75)
        for line in self.polylines:
            dashed(dl, cv.to_screen(line), col, clip=cv.rect)
        if self.point is not None:
            p = cv.to_screen(self.point)
            r = 0.5 * (style.TEAPOT_SIZE_PX if win.kind == "path" else style.RING_SIZE_PX)
            dl.add_circle(imgui.ImVec2(*p), r, col, thickness=2.0)
            dl.add_circle_filled(imgui.ImVec2(*p), 3.0, col)
        if self.reason:
            draw_reason(dl, cv.mouse_local + cv.origin, self.reason.strip(), cv.rect, error=False)


def draw_reason(dl: imgui.ImDrawList, at: np.ndarray, text: str, rect: tuple[float, float, float, float],
                error: bool = True) -> None:
    """``text`` in a small opaque box beside the cursor, wrapped to fit the canvas."""
    x0, y0, x1, y1 = rect
    wrap = max(min(360.0, x1 - x0 - 24.0), 80.0)
    size = imgui.calc_text_size(text, False, wrap)
    px, py = at[0] + 16.0, at[1] + 16.0
    px = min(px, x1 - size.x - 12.0)
    if py + size.y + 12.0 > y1:
        py = at[1] - size.y - 20.0
    px, py = max(px, x0 + 4.0), max(py, y0 + 4.0)
    dl.add_rect_filled(imgui.ImVec2(px - 5, py - 4), imgui.ImVec2(px + size.x + 5, py + size.y + 4),
                       rgba32((1.0, 0.97, 0.95, 0.97) if error else (1, 1, 1, 0.95)), 4.0)
    col = rgba32((0.75, 0.1, 0.1, 1.0) if error else (0.2, 0.2, 0.25, 1.0))
    dl.add_text(imgui.get_font(), imgui.get_font_size(), imgui.ImVec2(px, py), col, text, wrap_width=wrap)
