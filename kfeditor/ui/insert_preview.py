"""Where a click would insert, before the click.

Hovering empty canvas shows a ghost point where a click inserts and the
segments the insert would change, dashed; where the insert would be
refused, a small grey note beside the cursor that covers no point and no
label (none where there is no such place; red once a click was refused
there: mere hovering never shows red).  It is the real edit tried on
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

from kfeditor.core.curves.path import MotionPath
from kfeditor.render import style
from kfeditor.ui.canvas import rgba32
from kfeditor.ui.imgui_ids import mode_name

if TYPE_CHECKING:
    from kfeditor.core.timing.speed import SpeedCurve
    from kfeditor.ui.protocols import CurveWin

PIN_CHECK_MAX_POINTS = 2000
SAMPLES = 24
DASH_PX = 6.0


def segments_polyline(curve: "MotionPath | SpeedCurve", segs: list[int]) -> list[np.ndarray]:
    """World polylines of segments ``segs`` of ``curve`` (segment k uses
    points k..k+3); a path's are evaluated on a local sub-path (its
    coefficient table is not rebuilt for a preview)."""
    if not segs:
        return []
    u = np.linspace(0.0, 1.0, SAMPLES)
    if isinstance(curve, MotionPath):
        k0, k1 = min(segs), max(segs)
        sub = MotionPath(np.asarray(curve.points)[k0:k1 + 4], alpha=curve.alpha)
        return [sub.evaluate(np.full(SAMPLES, k - k0), u) for k in segs]
    return [curve.evaluate(np.full(SAMPLES, k), u) for k in segs]


def dashed(dl: imgui.ImDrawList, pts: np.ndarray, col: int, width: float = 2.0,
           clip: tuple[float, float, float, float] | None = None, px: float = 1.0) -> None:
    """A polyline (screen pixels) drawn as dashes of ``DASH_PX`` by arc length
    (dash and width times ``px``, the content scale); with ``clip``
    (``x0, y0, x1, y1``) only its parts inside that rectangle, so the cost
    stays with what is on screen however far in the view zooms (a preview
    segment can be millions of pixels long)."""
    pts = np.asarray(pts, dtype=np.float64)
    dash = DASH_PX * px
    width = width * px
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
    # the dashes (every 2 dash of arc length, dash long) over each visible piece, all at once
    r0, r1 = run[i] + t0[i] * length[i], run[i] + t1[i] * length[i]
    first = np.floor(r0 / (2.0 * dash)).astype(np.int64)
    count = np.floor(r1 / (2.0 * dash)).astype(np.int64) - first + 1
    seg_of = np.repeat(np.arange(len(i)), count)
    j = np.repeat(first, count) + np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    lo = np.maximum(j * (2.0 * dash), r0[seg_of])
    hi = np.minimum(j * (2.0 * dash) + dash, r1[seg_of])
    keep = hi > lo
    k = i[seg_of[keep]]
    q = ((lo[keep] - run[k]) / length[k])[:, None]
    r = ((hi[keep] - run[k]) / length[k])[:, None]
    starts, ends = (a[k] + q * seg[k]).tolist(), (a[k] + r * seg[k]).tolist()
    for (sx, sy), (ex, ey) in zip(starts, ends):
        dl.add_line(imgui.ImVec2(sx, sy), imgui.ImVec2(ex, ey), col, width)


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
        self.refused_key = None      # the preview key of the last refused click (its note is red)
        self.note_rect: tuple[float, float, float, float] | None = None   # the note drawn last (tests)

    def clear(self) -> None:
        self.key = None
        self.ok = False
        self.point = None
        self.polylines = []
        self.reason = ""
        self.note_rect = None

    def wanted(self, win: CurveWin) -> bool:
        cv = win.canvas
        return bool(win.tool == "add" and cv.hovered and win.hover is None and win.drag is None and win.box is None
                    and not cv.panning and not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)
                    and not win.preview_blocked())

    def update(self, win: CurveWin) -> None:
        if not self.wanted(win):
            self.clear()
            return
        mode = win.mode_for_click()
        px = tuple(np.round(win.canvas.mouse_local).astype(int).tolist())
        key = (win.app.scene_key(), win.canvas.view_key(), px, mode)
        if key == self.key:
            return
        self.key = key
        self.note_rect = None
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

    def said(self, win: CurveWin) -> bool:
        """The status line says this refusal already (the click was made):
        the box at the cursor would say it a second time."""
        return bool(win.status_is_error and win.status and self.reason
                    and self.reason.split(": ", 1)[-1] in win.status)

    def draw(self, win: CurveWin, dl: imgui.ImDrawList) -> None:
        if self.key is None:
            return
        cv = win.canvas
        if not self.ok:
            # A refusal is a quiet note beside the cursor (where it covers no
            # point or label; none where there is no such place), red only
            # once a click was refused here; the reason is said once: once
            # the status line says it, the note keeps only what was refused.
            if self.reason:
                text = self.reason.split(": ", 1)[0] if self.said(win) else self.reason
                self.note_rect = draw_note(dl, cv.mouse_local + cv.origin, text, cv.rect, obstacles(win),
                                           error=self.clicked_here(), px=cv.px)
            return
        col = rgba32(style.SELECTED_COLOR, 0.75)
        for line in self.polylines:
            dashed(dl, cv.to_screen(line), col, clip=cv.rect, px=cv.px)
        if self.point is not None:
            p = cv.to_screen(self.point)
            r = 0.5 * (style.TEAPOT_SIZE_PX if win.kind == "path" else style.RING_SIZE_PX) * cv.px
            dl.add_circle(imgui.ImVec2(*p), r, col, thickness=2.0 * cv.px)
            dl.add_circle_filled(imgui.ImVec2(*p), 3.0 * cv.px, col)
        if self.reason:
            self.note_rect = draw_note(dl, cv.mouse_local + cv.origin, self.reason.strip(), cv.rect, obstacles(win),
                                       px=cv.px)

    def refused_click(self) -> None:
        """A click here was refused: the note turns red until the mouse moves
        (or the scene or the mode changes; a status line that grows may move the view)."""
        self.refused_key = None if self.key is None else (self.key[0], self.key[2], self.key[3])

    def clicked_here(self) -> bool:
        """Was a click refused where the mouse is now (the note is red)?"""
        return self.key is not None and self.refused_key == (self.key[0], self.key[2], self.key[3])


Rect = tuple[float, float, float, float]
NOTE_WRAP_PX = 230.0
NOTE_FONT_SCALE = 0.85
NOTE_GAP_PX = 14.0
NOTE_COLOR = (0.38, 0.38, 0.42, 1.0)
NOTE_ERROR_COLOR = (0.75, 0.1, 0.1, 1.0)


def obstacles(win: CurveWin) -> list[Rect]:
    """What a note must not cover (absolute screen rectangles, last frame's):
    every control point with its marker, the arrival labels, the HUD, the
    grid's and axes' labels, the Speed Curve's keyframe numbers and a wrapped
    status message's band."""
    cv = win.canvas
    out: list[Rect] = []
    P = np.asarray(win.curve().points)
    if len(P):
        S = cv.to_screen(P)
        x0, y0, x1, y1 = cv.rect
        vis = (S[:, 0] > x0 - 40) & (S[:, 0] < x1 + 40) & (S[:, 1] > y0 - 40) & (S[:, 1] < y1 + 40)
        r = (0.5 * (style.TEAPOT_SIZE_PX if win.kind == "path" else style.RING_SIZE_PX) + 2.0) * cv.px
        out += [(x - r, y - r, x + r, y + r) for x, y in S[vis][:2000].tolist()]
    lh = imgui.get_text_line_height()
    ox, oy = cv.origin
    for lab in getattr(win.painter, "labels", []):
        w = imgui.calc_text_size(lab.text).x
        out.append((ox + lab.x - w / 2 - 2, oy + lab.y - lh / 2 - 1, ox + lab.x + w / 2 + 2, oy + lab.y + lh / 2 + 1))
    for i, y, _ in getattr(win.painter, "guide_numbers", []):
        out.append((ox, oy + y - lh - 1, ox + 8 + imgui.calc_text_size(str(i)).x, oy + y))
    for name in ("grid_label_rects", "axis_label_rects"):
        out += list(getattr(win, name, []) or [])
    hud = getattr(win, "hud_rect", None)
    if hud is not None:
        out.append(tuple(hud))
    lines = getattr(win, "_status_lines", None) or []
    if len(lines) > 1:      # a wrapped message's band over the canvas's bottom edge (CurveWindow._status_overlay)
        x0, _, x1, y1 = cv.rect
        out.append((x0, y1 - (len(lines) - 1) * lh - 4, x1, y1))
    return out


def note_place(at: tuple[float, float], size: tuple[float, float], rect: Rect,
               blocked: list[Rect], px: float = 1.0) -> tuple[float, float] | None:
    """Top-left corner for a note of ``size`` beside the cursor ``at``: the
    place nearest the cursor (below-right first), never over the cursor,
    inside ``rect`` and touching none of ``blocked`` (all absolute pixels);
    None where every place within ~130 px covers something."""
    w, h = size
    x0, y0, x1, y1 = rect
    g = NOTE_GAP_PX * px
    steps = np.arange(6) * 24.0 * px
    xs = np.concatenate([g + steps, -w - g - steps, [-w / 2]])
    ys = np.concatenate([g + steps, -h - g - steps, [-h / 2]])
    dx, dy = (a.ravel() for a in np.meshgrid(xs, ys))
    # how far the note's nearest edge is from the cursor (the preferred first)
    gap = np.maximum(np.maximum(np.maximum(dx, -(dx + w)), 0), np.maximum(np.maximum(dy, -(dy + h)), 0))
    ok = gap >= g * 0.99                      # never over (or right at) the cursor
    order = np.lexsort((dy < 0, dx < 0, np.round(gap)))
    B = np.asarray(blocked, dtype=np.float64).reshape(-1, 4)
    for k in order:
        if not ok[k]:
            continue
        a = (at[0] + dx[k] - 4, at[1] + dy[k] - 3, at[0] + dx[k] + w + 4, at[1] + dy[k] + h + 3)
        if a[0] < x0 or a[1] < y0 or a[2] > x1 or a[3] > y1:
            continue
        if not np.any((a[0] < B[:, 2]) & (B[:, 0] < a[2]) & (a[1] < B[:, 3]) & (B[:, 1] < a[3])):
            return (float(at[0] + dx[k]), float(at[1] + dy[k]))
    return None


def draw_note(dl: imgui.ImDrawList, at: np.ndarray, text: str, rect: Rect, blocked: list[Rect],
              error: bool = False, px: float = 1.0) -> Rect | None:
    """``text`` in small grey type beside the cursor, where it covers none of
    ``blocked`` (red with ``error``); nothing where there is no such place.
    Returns the note's rectangle (None: not drawn)."""
    wrap = max(min(NOTE_WRAP_PX * imgui.get_font_size() / 16.0, rect[2] - rect[0] - 40.0), 80.0)
    imgui.push_font(imgui.get_font(), imgui.get_style().font_size_base * NOTE_FONT_SCALE)   # small type
    font_size = imgui.get_font_size()
    size = imgui.calc_text_size(text, False, wrap)
    imgui.pop_font()
    place = note_place((float(at[0]), float(at[1])), (size.x, size.y), rect, blocked, px)
    if place is None:
        return None
    px, py = place
    dl.add_rect_filled(imgui.ImVec2(px - 4, py - 3), imgui.ImVec2(px + size.x + 4, py + size.y + 3),
                       rgba32((1.0, 1.0, 1.0, 0.78)), 3.0)
    dl.add_text(imgui.get_font(), font_size, imgui.ImVec2(px, py),
                rgba32(NOTE_ERROR_COLOR if error else NOTE_COLOR), text, wrap_width=wrap)
    return (px - 4, py - 3, px + size.x + 4, py + size.y + 3)
