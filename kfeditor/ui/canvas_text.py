"""Text on the canvases that must never cover itself or a point: tick labels
of the Speed Curve axes and of the Keyframes grid, the cursor readout's
digits, and where the HUD box goes.

Ticks are nice steps (1, 2 or 5 x 10^k, :func:`~kfeditor.render.geometry.nice_step`)
chosen from the view's scale, so there are labels at every zoom; a label
whose rectangle would touch one already placed is skipped
(:class:`Placer`), and labels are placed in order of importance.  The
geometry here is plain numbers (text widths come from a ``measure``
callable), so it is tested without a window; the windows draw the result.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Sequence

import numpy as np

from kfeditor.core.view import Ortho2D
from kfeditor.render.geometry import grid_steps, nice_step

if TYPE_CHECKING:
    from imgui_bundle import imgui

    from kfeditor.core.scene.model import SceneObject
    from kfeditor.ui.canvas import Canvas
    from kfeditor.ui.protocols import App, KeyframesWin

Rect = tuple[float, float, float, float]       # x0, y0, x1, y1 (screen pixels, y down)
Measure = Callable[[str], float]               # text width in pixels
GAP_PX = 4.0                                   # labels at least this far apart
POINT_CLEAR_PX = 10.0                          # a grid label keeps this far from a point's centre


@dataclass(frozen=True)
class TextLabel:
    """``text`` with its top-left corner at ``(x, y)``; ``w`` x ``h`` pixels."""

    text: str
    x: float
    y: float
    w: float
    h: float

    @property
    def rect(self) -> Rect:
        """``(x0, y0, x1, y1)``."""
        return (self.x, self.y, self.x + self.w, self.y + self.h)


def overlaps(a: Rect, b: Rect, gap: float = 0.0) -> bool:
    """Do the rectangles come closer than ``gap`` pixels?"""
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


class Placer:
    """Rectangles taken so far; :meth:`take` refuses one that would touch them
    or leave ``bounds``."""

    def __init__(self, bounds: Rect, gap: float = GAP_PX) -> None:
        self.bounds = bounds
        self.gap = gap
        self.taken: list[Rect] = []
        self.labels: list[TextLabel] = []

    def block(self, r: Rect) -> None:
        """Keep labels off ``r`` (the playhead's handle, ...)."""
        self.taken.append(r)

    def fits(self, r: Rect) -> bool:
        b = self.bounds
        inside = r[0] >= b[0] and r[1] >= b[1] and r[2] <= b[2] and r[3] <= b[3]
        return inside and not any(overlaps(r, t, self.gap) for t in self.taken)

    def take(self, label: TextLabel) -> bool:
        if not self.fits(label.rect):
            return False
        self.taken.append(label.rect)
        self.labels.append(label)
        return True

    def first_fit(self, candidates: Sequence[TextLabel]) -> TextLabel | None:
        """The first of ``candidates`` that fits (taken), or None."""
        for c in candidates:
            if self.take(c):
                return c
        return None


def decimals(step: float) -> int:
    """Decimals that tell values ``step`` apart (0 for whole steps)."""
    if not (step > 0 and math.isfinite(step)):
        return 0
    return max(0, int(math.ceil(-math.log10(step) - 1e-9)))


def fmt(v: float, step: float) -> str:
    """``v`` with as many decimals as its tick step needs (no ``-0``)."""
    d = decimals(step)
    s = f"{v:.{d}f}"
    return s[1:] if s.startswith("-") and float(s) == 0.0 else s


def ticks(lo: float, hi: float, px_per_unit: float, min_px: float = 48.0,
          clamp: tuple[float, float] | None = None, limit: int = 400) -> tuple[np.ndarray, float]:
    """Nice tick values in ``[lo, hi]`` (within ``clamp`` when given), at least
    ``min_px`` apart, and their step."""
    if clamp is not None:
        lo, hi = max(lo, clamp[0]), min(hi, clamp[1])
    if not (px_per_unit > 0 and math.isfinite(px_per_unit) and hi >= lo):
        return np.zeros(0), 1.0
    step = nice_step(min_px / px_per_unit)
    k0, k1 = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    k = np.arange(k0, min(k1, k0 + limit) + 1, dtype=np.float64)
    return k * step, step


def readout(world: Sequence[float], view: Ortho2D) -> str:
    """The cursor position with enough digits that one pixel changes the last one."""
    dx, dy = (decimals(1.0 / float(s)) for s in view.scale)
    return f"({float(world[0]):.{dx}f}, {float(world[1]):.{dy}f})"


# -- the Speed Curve axes ------------------------------------------------------------


@dataclass(frozen=True)
class SpeedAxes:
    """Where the Speed Curve's axis text and the playhead's handle go."""

    labels: list[TextLabel]
    row_y: float                 # top of the time labels' row
    handle: Rect                 # the playhead's triangle


def speed_axes(rect: Rect, view: Ortho2D, origin: Sequence[float], time_ticks: list[tuple[float, str]],
               time_name: str, playhead_x: float, measure: Measure, line_h: float,
               keep_off: Sequence[Rect] = ()) -> SpeedAxes:
    """Labels of both axes of the unit box, never overlapping each other or
    the playhead's handle.  ``rect``: the canvas on screen; ``origin``: its
    top-left corner; ``time_ticks``: ``(t, text)`` (``timebar.time_ticks``).

    The time labels sit under the box's bottom edge, or along the canvas's
    bottom when that edge is out of view (zoomed in); the distance labels
    left of the box's left edge, or along the canvas's left side.  The box
    ends (0 and 1) are placed first, then the axis names, then the rest."""
    x0, y0, x1, y1 = rect
    ox, oy = float(origin[0]), float(origin[1])

    def sx(t: float) -> float:
        return float(view.world_to_screen(np.array([t, 0.0]))[0]) + ox

    def sy(d: float) -> float:
        return float(view.world_to_screen(np.array([0.0, d]))[1]) + oy

    placer = Placer(rect)
    row_y = min(max(sy(0.0) + 4.0, y0 + 2.0), y1 - 2 * line_h - 12.0)
    hy = row_y + line_h + GAP_PX + 1.0
    handle = (playhead_x - 6.0, hy, playhead_x + 6.0, hy + 8.0)
    placer.block(handle)
    for r in keep_off:                   # the HUD box
        placer.block(r)

    def at_x(t: float, s: str) -> TextLabel:
        w = measure(s)
        return TextLabel(s, sx(t) - w / 2, row_y, w, line_h)

    ys, ystep = ticks(*sorted((view.screen_to_world(np.array([0.0, view.height]))[1],
                               view.screen_to_world(np.array([0.0, 0.0]))[1])),
                      float(view.scale[1]), min_px=max(2.2 * line_h, 24.0), clamp=(0.0, 1.0))
    left_edge = sx(0.0)

    def at_y(d: float) -> TextLabel:
        s = fmt(d, ystep)
        w = measure(s)
        lx = max(left_edge - 6.0 - w, x0 + 4.0)
        return TextLabel(s, lx, sy(d) - line_h / 2, w, line_h)

    ends = [(t, s) for t, s in time_ticks if t in (0.0, 1.0)]
    inner = [(t, s) for t, s in time_ticks if t not in (0.0, 1.0)]
    for t, s in ends:
        placer.take(at_x(t, s))
    for d in ys:
        if d in (0.0, 1.0):
            placer.take(at_y(float(d)))
    # the axis names: after the "1" tick, or on the second row at the box's right end
    w = measure(time_name)
    right = sx(1.0)
    placer.first_fit([TextLabel(time_name, right + measure("1") / 2 + 10.0, row_y, w, line_h),
                      TextLabel(time_name, right - w, row_y + line_h + 2.0, w, line_h),
                      TextLabel(time_name, x1 - 8.0 - w, row_y + line_h + 2.0, w, line_h),
                      TextLabel(time_name, x0 + 8.0, row_y + line_h + 2.0, w, line_h)])
    w = measure("distance")
    top = sy(1.0)
    # (more places than two: after a Reset's fit the HUD can cover both of the first)
    placer.first_fit([TextLabel("distance", left_edge + 6.0, top - line_h - 4.0, w, line_h),
                      TextLabel("distance", max(left_edge + 6.0, x0 + 4.0), y0 + 4.0, w, line_h),
                      TextLabel("distance", left_edge + 6.0, top + 4.0, w, line_h),
                      TextLabel("distance", max(left_edge - 6.0 - w, x0 + 4.0), top - 2 * line_h - 6.0, w, line_h),
                      TextLabel("distance", left_edge + 6.0, (top + sy(0.0)) / 2 - line_h / 2, w, line_h)])
    for t, s in inner:
        placer.take(at_x(t, s))
    for d in ys:
        if d not in (0.0, 1.0):
            placer.take(at_y(float(d)))
    return SpeedAxes(placer.labels, row_y, handle)


# -- the Keyframes grid ------------------------------------------------------------------


def grid_labels(rect: Rect, view: Ortho2D, origin: Sequence[float], points_screen: np.ndarray,
                measure: Measure, line_h: float, keep_off: Sequence[Rect] = ()) -> list[TextLabel]:
    """Coordinates of the major grid lines (the ones drawn darker): x along
    the canvas's bottom edge, y along its left edge.  A label that would touch
    another one, a rectangle of ``keep_off`` or come within ``POINT_CLEAR_PX``
    of a point (``points_screen``, absolute screen pixels) is left out."""
    x0, y0, x1, y1 = rect
    ox, oy = float(origin[0]), float(origin[1])
    placer = Placer(rect)
    for r in keep_off:
        placer.block(r)
    P = np.asarray(points_screen, np.float64).reshape(-1, 2)
    P = P[np.isfinite(P).all(axis=1)]
    P = P[(P[:, 0] > x0 - 20) & (P[:, 0] < x1 + 20) & (P[:, 1] > y0 - 20) & (P[:, 1] < y1 + 20)]

    def clear_of_points(lab: TextLabel) -> bool:
        if not len(P):
            return True
        a, b, c, d = lab.rect
        dx = np.maximum(np.maximum(a - P[:, 0], P[:, 0] - c), 0.0)
        dy = np.maximum(np.maximum(b - P[:, 1], P[:, 1] - d), 0.0)
        return bool((dx * dx + dy * dy).min() >= POINT_CLEAR_PX ** 2)

    xmin, ymin, xmax, ymax = view.world_bounds()
    out = []
    for axis, lo, hi in ((0, xmin, xmax), (1, ymin, ymax)):
        major = label_step(float(view.scale[axis]), 64.0 if axis == 0 else 2.5 * line_h)
        k0, k1 = math.ceil(lo / major), math.floor(hi / major)
        for k in range(k0, min(k1, k0 + 200) + 1):
            v = k * major
            s = fmt(v, major)
            w = measure(s)
            if axis == 0:
                px = float(view.world_to_screen(np.array([v, 0.0]))[0]) + ox
                lab = TextLabel(s, px + 3.0, y1 - line_h - 3.0, w, line_h)
            else:
                py = float(view.world_to_screen(np.array([0.0, v]))[1]) + oy
                lab = TextLabel(s, x0 + 3.0, py - line_h - 1.0, w, line_h)
            if clear_of_points(lab) and placer.take(lab):
                out.append(lab)
    return out


def grid_label_strips(view: Ortho2D, measure: Measure, line_h: float) -> tuple[float, float]:
    """``(left width, bottom height)`` in pixels of the strips along the
    canvas's left and bottom edges where :func:`grid_labels` writes the y
    and x coordinates: the HUD stays out of them, so it never covers one."""
    xmin, ymin, xmax, ymax = view.world_bounds()
    major = label_step(float(view.scale[1]), 2.5 * line_h)
    k0, k1 = math.ceil(ymin / major), math.floor(ymax / major)
    widest = max((measure(fmt(k * major, major)) for k in range(k0, min(k1, k0 + 200) + 1)), default=0.0)
    return widest + 3.0 + GAP_PX, line_h + 3.0 + GAP_PX


def rect_samples(rects: Sequence[Rect]) -> np.ndarray:
    """Corners and centre of each rectangle, ``(5 N, 2)``: what the HUD's
    corner choice counts (as it counts points) to keep off labels."""
    R = np.asarray(rects, np.float64).reshape(-1, 4)
    if not len(R):
        return np.zeros((0, 2))
    cx, cy = (R[:, 0] + R[:, 2]) / 2, (R[:, 1] + R[:, 3]) / 2
    xs = np.stack([R[:, 0], R[:, 2], R[:, 0], R[:, 2], cx], axis=1)
    ys = np.stack([R[:, 1], R[:, 1], R[:, 3], R[:, 3], cy], axis=1)
    return np.stack([xs.ravel(), ys.ravel()], axis=1)


def label_step(px_per_unit: float, min_px: float) -> float:
    """The step between grid labels: the smallest 1, 2 or 5 x 10^k at least
    ``min_px`` pixels that is a multiple of the minor grid step (so every
    label sits on a drawn grid line)."""
    minor, _ = grid_steps(px_per_unit)
    e = math.floor(math.log10(minor) + 1e-12)
    for k in range(e, e + 12):
        for m in (1, 2, 5):
            v = m * 10.0 ** k
            q = v / minor
            if v >= minor * (1 - 1e-9) and abs(q - round(q)) < 1e-6 and v * px_per_unit >= min_px:
                return v
    return minor * 1e12


# -- the HUD box -------------------------------------------------------------------------

CORNERS = ("top-left", "top-right", "bottom-left", "bottom-right")


def corner_rect(rect: Rect, size: tuple[float, float], corner: str, margin: float = 8.0) -> Rect:
    x0, y0, x1, y1 = rect
    w, h = size
    px = x0 + margin if corner.endswith("left") else x1 - margin - w
    py = y0 + margin if corner.startswith("top") else y1 - margin - h
    return (px, py, px + w, py + h)


def points_in(r: Rect, points_screen: np.ndarray, pad: float = 8.0) -> int:
    """How many points come within ``pad`` pixels of ``r``."""
    P = np.asarray(points_screen, np.float64).reshape(-1, 2)
    if not len(P):
        return 0
    inside = ((P[:, 0] > r[0] - pad) & (P[:, 0] < r[2] + pad) & (P[:, 1] > r[1] - pad) & (P[:, 1] < r[3] + pad))
    return int(inside.sum())


def hud_corner(rect: Rect, size: tuple[float, float], points_screen: np.ndarray | None,
               preferred: str, current: str | None = None) -> tuple[str, int]:
    """The corner for the HUD box: the one (``current`` first, then
    ``preferred``, then the others) with the fewest points under it, and how
    many points that still covers."""
    order = [c for c in (current, preferred) if c] + [c for c in CORNERS if c not in (current, preferred)]
    if points_screen is None:
        return order[0], 0
    best, count = order[0], None
    for c in order:
        n = points_in(corner_rect(rect, size, c), points_screen)
        if count is None or n < count:
            best, count = c, n
        if n == 0:
            break
    return best, int(count or 0)


# -- drawing (the window draw list) ----------------------------------------------------

TEXT_COLOR = (0.2, 0.2, 0.22, 1.0)
CHIP_COLOR = (0.965, 0.960, 0.945, 0.85)       # the paper colour: a label reads over a line under it
EMPTY_HINT = "click to add a keyframe"


def draw_labels(dl: imgui.ImDrawList, labels: Sequence[TextLabel], color: tuple = TEXT_COLOR,
                chip: bool = True) -> None:
    """Each label, on a faint paper-coloured chip."""
    from imgui_bundle import imgui

    from kfeditor.ui.canvas import rgba32
    back, col = rgba32(CHIP_COLOR), rgba32(color)
    for lab in labels:
        if chip:
            dl.add_rect_filled(imgui.ImVec2(lab.x - 2, lab.y), imgui.ImVec2(lab.x + lab.w + 2, lab.y + lab.h),
                               back, 2.0)
        dl.add_text(imgui.ImVec2(lab.x, lab.y), col, lab.text)


def keyframes_overlays(win: KeyframesWin, dl: imgui.ImDrawList, hud_lines: list[str]) -> Rect:
    """The Keyframes canvas's text: the HUD clear of the points, the grid's
    coordinates, and on an empty path what to do.  Returns the HUD's rectangle."""
    from imgui_bundle import imgui

    from kfeditor.ui.canvas import rgba32
    cv = win.canvas
    path = win.curve()
    pts = cv.to_screen(path.points) if len(path.points) else np.zeros((0, 2))
    state = win._hud_state
    strips_key = (cv.view_key(), imgui.get_text_line_height())
    cached = win._label_strips
    if cached is None or cached[0] != strips_key:       # the view moved: the widest y label may have changed
        cached = win._label_strips = (strips_key, grid_label_strips(
            cv.view, lambda s: imgui.calc_text_size(s).x, imgui.get_text_line_height()))
    left, bottom = cached[1]
    x0, y0, x1, y1 = cv.rect
    hud_rect = hud(dl, cv, hud_lines, avoid=pts, state=state, inside=(x0 + left, y0, x1, y1 - bottom))
    key = (win.app.scene_key(), cv.view_key(), hud_rect)
    cache = win._grid_labels
    if cache is None or cache[0] != key:
        lh = imgui.get_text_line_height()
        labels = grid_labels(cv.rect, cv.view, cv.origin, pts, lambda s: imgui.calc_text_size(s).x, lh,
                             keep_off=[hud_rect])
        cache = win._grid_labels = (key, labels)
    win.grid_label_rects = [lab.rect for lab in cache[1]]
    draw_labels(dl, cache[1], (0.35, 0.35, 0.38, 1.0))
    if path.n_keyframes == 0:
        x0, y0, x1, y1 = cv.rect
        sz = imgui.calc_text_size(EMPTY_HINT)
        p = imgui.ImVec2((x0 + x1 - sz.x) / 2, (y0 + y1 - sz.y) / 2)
        dl.add_rect_filled(imgui.ImVec2(p.x - 10, p.y - 6), imgui.ImVec2(p.x + sz.x + 10, p.y + sz.y + 6),
                           rgba32((1.0, 1.0, 1.0, 0.85)), 4.0)
        dl.add_text(p, rgba32((0.16, 0.20, 0.28, 1.0)), EMPTY_HINT)
        win.empty_hint_shown = True
    else:
        win.empty_hint_shown = False
    return hud_rect


# -- the HUD: a text box in the corner that covers fewest points -------------------

def _wrap_lines(lines: list[str], max_w: float) -> list[str]:
    """HUD lines narrower than ``max_w``: a wide line breaks at its
    three-space separators (``"keyframes 5   segments 3"``)."""
    from imgui_bundle import imgui

    out = []
    for line in lines:
        if imgui.calc_text_size(line).x <= max_w or "   " not in line:
            out.append(line)
            continue
        cur = ""
        for part in line.split("   "):
            trial = f"{cur}   {part}" if cur else part
            if cur and imgui.calc_text_size(trial).x > max_w:
                out.append(cur)
                cur = part
            else:
                cur = trial
        out.append(cur)
    return out


def hud(dl: imgui.ImDrawList, canvas: Canvas, lines: list[str], corner: str = "top-left",
        avoid: np.ndarray | None = None, state: dict | None = None,
        inside: tuple[float, float, float, float] | None = None,
        avoid_rects: list | None = None) -> tuple[float, float, float, float]:
    """Small text block with a translucent backing in a corner of the canvas;
    returns its screen rectangle.

    Lines wider than the canvas wrap.  With ``avoid`` (the points' absolute
    screen positions) the box goes to the corner that covers fewest of them
    (``corner`` first; ``state`` keeps the chosen corner between frames so it
    does not hop), and where it still covers one it is drawn faint, so the
    point shows through: the HUD is only drawn, never takes the mouse.
    ``inside``: the part of the canvas its corners are in (clear of the tick
    label strips); ``avoid_rects``: rectangles (tick labels) it avoids as it
    avoids points."""
    from imgui_bundle import imgui

    from kfeditor.ui.canvas import rgba32
    x0, y0, x1, y1 = box = tuple(inside) if inside is not None else canvas.rect
    pad = 6.0
    lines = _wrap_lines(lines, max(x1 - x0 - 16 - 2 * pad, 40.0))
    sizes = [imgui.calc_text_size(s) for s in lines]
    w = max((s.x for s in sizes), default=0.0) + 2 * pad
    lh = imgui.get_text_line_height_with_spacing()
    h = lh * len(lines) + 2 * pad - (lh - imgui.get_text_line_height())
    current = state.get("corner") if state is not None else None
    if avoid_rects:
        avoid = np.concatenate([np.zeros((0, 2)) if avoid is None else np.asarray(avoid, np.float64).reshape(-1, 2),
                                rect_samples(avoid_rects)])
    where, covered = hud_corner(box, (w, h), avoid, corner, current)
    if state is not None:
        state["corner"] = where
    px, py, _, _ = corner_rect(box, (w, h), where)
    back, text_alpha = (0.78, 1.0) if covered == 0 else (0.35, 0.6)
    dl.add_rect_filled(imgui.ImVec2(px, py), imgui.ImVec2(px + w, py + h), rgba32((1, 1, 1, back)), 4.0)
    col = rgba32((0.1, 0.1, 0.12, text_alpha))
    for i, s in enumerate(lines):
        dl.add_text(imgui.ImVec2(px + pad, py + pad + i * lh), col, s)
    return (px, py, px + w, py + h)


def object_label(obj: SceneObject) -> str:
    """An object's name as the editor says it, with "hidden" / "locked"."""
    flags = [w for w, on in (("hidden", not obj.visible), ("locked", obj.locked)) if on]
    return json.dumps(obj.name, ensure_ascii=False) + (f" ({', '.join(flags)})" if flags else "")


def active_lines(app: App) -> list[str]:
    """The HUD's first line naming the active object, in a scene of several."""
    if len(app.doc.scene.objects) < 2:
        return []
    return [f"object {object_label(app.scene)}"]
