"""The text half of the timing marks , on the window
draw list: each keyframe's arrival label (``f40 · 0.67 s``; a pinned one in
the pin colour) on the Keyframes canvas, the keyframe numbers at the left
end of the Speed Curve canvas's guides, the HUD lines that say how the frame
dots and ghosts are thinned, and the Keyframes toolbar's toggles.

The dots, ghosts, diamonds and guide lines themselves are drawn by the GL
renderer (:mod:`kfeditor.render.timing_marks`).  What is computed here is
pure numpy (:func:`arrival_labels`, :func:`guide_numbers`), cached by the
painter per scene revision and view.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.timing_marks import KeyframeTiming, TimingOptions, ordinal
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.canvas import rgba32
from kfeditor.ui.toolbar import flow, text_w

if TYPE_CHECKING:
    from kfeditor.ui.protocols import PainterLike

LABEL_MIN_GAP_PX = 12.0      # a keyframe closer than this to another on screen gets no label
MAX_LABELS = 200             # more keyframes than this on screen: no labels at all
LABEL_DROP_PX = 14.0         # label centre below the keyframe's centre
TEXT_COLOR = (0.16, 0.20, 0.28, 1.0)


@dataclass(frozen=True)
class Label:
    """Arrival label of keyframe ``P[index]`` centred at ``(x, y)`` (canvas pixels, y down)."""

    index: int
    text: str
    x: float
    y: float
    pinned: bool


def frame_text(t: float, frames: int) -> str:
    """Frame number of normalized time ``t``: ``f40``, or ``f40.5`` when not whole (to 0.1)."""
    f = round(float(t) * (int(frames) - 1), 1)
    return f"f{int(f)}" if f == int(f) else f"f{f:.1f}"


def arrival_text(t: float, frames: int, fps: float) -> str:
    """``f40 · 0.67 s``: frame ``t·(N−1)`` and seconds ``t·(N−1)/fps``."""
    return f"{frame_text(t, frames)} · {float(t) * (int(frames) - 1) / float(fps):.2f} s"


def arrival_labels(kt: KeyframeTiming, points: np.ndarray, view: Ortho2D, frames: int, fps: float,
                   min_gap_px: float = LABEL_MIN_GAP_PX, max_labels: int = MAX_LABELS, px: float = 1.0) -> list[Label]:
    """Labels of the keyframes on screen: none when more than ``max_labels``
    are on screen, and none for a keyframe within ``min_gap_px`` of another
    on-screen one (they would overlap)."""
    if not len(kt.index):
        return []
    P = np.asarray(points, np.float64)[kt.index]
    S = view.world_to_screen(P)
    on = (np.isfinite(S).all(axis=1) & (S[:, 0] >= 0) & (S[:, 0] <= view.width)
          & (S[:, 1] >= 0) & (S[:, 1] <= view.height))
    idx = np.flatnonzero(on)
    if len(idx) == 0 or len(idx) > max_labels:
        return []
    s = S[idx]
    d2 = ((s[:, None, :] - s[None, :, :]) ** 2).sum(axis=2)
    np.fill_diagonal(d2, np.inf)
    keep = idx[d2.min(axis=1) >= (min_gap_px * px) ** 2] if len(idx) > 1 else idx
    return [Label(int(kt.index[k]), arrival_text(kt.times[k], frames, fps), float(S[k, 0]),
                  float(S[k, 1]) + LABEL_DROP_PX * px, bool(kt.pinned[k])) for k in keep]


def guide_numbers(kt: KeyframeTiming, view: Ortho2D, min_gap_px: float) -> list[tuple[int, float, bool]]:
    """``(keyframe index, canvas y, pinned)`` of the guide numbers to write:
    the guides on screen, at least ``min_gap_px`` apart (pinned ones first)."""
    if not len(kt.index):
        return []
    y = view.world_to_screen(np.stack([np.zeros(len(kt.distances)), kt.distances], axis=1))[:, 1]
    on = np.flatnonzero((y >= 0.0) & (y <= view.height))
    order = on[np.lexsort((y[on], ~kt.pinned[on]))]     # pinned first, then top to bottom
    gap = max(min_gap_px, 1.0)
    rows = np.floor(y[order] / gap).astype(np.int64)
    _, first = np.unique(rows, return_index=True)        # at most one per row of gap pixels (vectorized) ...
    cand = order[np.sort(first)][:2000]
    taken: list[float] = []                              # ... then none closer than gap to one already written
    keep = []
    for k in cand.tolist():
        j = bisect.bisect_left(taken, y[k])
        if (j == len(taken) or taken[j] - y[k] >= gap) and (j == 0 or y[k] - taken[j - 1] >= gap):
            taken.insert(j, float(y[k]))
            keep.append(k)
            if len(keep) >= 400:
                break
    keep.sort(key=lambda k: (not kt.pinned[k], y[k]))
    return [(int(kt.index[k]), float(y[k]), bool(kt.pinned[k])) for k in keep]


def hud_lines(painter: PainterLike, frames: int | None = None, path_length: float | None = None) -> list[str]:
    """What the Keyframes HUD says about the dots and ghosts (empty when off).
    With ``frames`` and ``path_length``: a path of length 0 (one keyframe)
    has every frame in one place, and a step beyond the timeline is said as
    the one dot it is."""
    st = painter.timing_stats
    out = []
    if painter.timing.frame_dots and path_length is not None and not path_length > 0.0:
        out.append("dots: none (the path has no length: every frame is at its one keyframe)")
    elif painter.timing.frame_dots and st["dots"]:
        k = st["dot_step"]
        if frames is not None and k >= frames:
            out.append("dots: frame 0 only (the frames are closer than a pixel here)")
        else:
            out.append(f"dots: every frame ({st['dots']})" if k == 1
                       else f"dots: every {ordinal(k)} frame ({st['dots']})")
    if painter.timing.ghosts and st["ghosts"]:
        out.append(f"ghosts: every {ordinal(st['ghost_step'])} frame ({st['ghosts']})")
    return out


def draw_labels(dl: imgui.ImDrawList, origin: tuple[float, float], labels: list[Label]) -> None:
    """Each label centred at its point, on a faint backing so it reads over the path."""
    ox, oy = origin
    lh = imgui.get_text_line_height()
    back = rgba32((1.0, 1.0, 1.0, 0.72))
    for lab in labels:
        w = imgui.calc_text_size(lab.text).x
        x, y = ox + lab.x - w / 2, oy + lab.y - lh / 2
        dl.add_rect_filled(imgui.ImVec2(x - 2, y - 1), imgui.ImVec2(x + w + 2, y + lh + 1), back, 3.0)
        dl.add_text(imgui.ImVec2(x, y), rgba32(style.PIN_COLOR if lab.pinned else TEXT_COLOR), lab.text)


def draw_guide_numbers(dl: imgui.ImDrawList, origin: tuple[float, float],
                       numbers: list[tuple[int, float, bool]]) -> None:
    ox, oy = origin
    lh = imgui.get_text_line_height()
    for i, y, pinned in numbers:
        col = style.PIN_COLOR if pinned else (0.16, 0.20, 0.28, 0.75)
        dl.add_text(imgui.ImVec2(ox + 4, oy + y - lh - 1), rgba32(col), str(i))


def timing_toolbar(painter: PainterLike) -> None:
    """The Keyframes toolbar's toggles: frame dots, ghosts and their step, arrival labels."""
    t = painter.timing
    flow(text_w("|"))
    imgui.text_disabled("|")
    # Ghosts beside Dots (both show where the object is frame by frame), their step with them
    toggles = ((L.CHK_FRAME_DOTS, "frame_dots", "One dot per frame on the path: their spacing shows the speed"),
               (L.CHK_GHOSTS, "ghosts", "Faded copies of the object every k frames (onion skin)"),
               (L.CHK_ARRIVALS, None, "Each keyframe's arrival: frame and seconds (pinned ones in purple)"))
    for label, attr, tip in toggles:
        flow(imgui.get_frame_height() + imgui.get_style().item_inner_spacing.x + text_w(label))
        value = painter.show_arrivals if attr is None else getattr(t, attr)
        changed, value = imgui.checkbox(label, value)
        if changed:
            if attr is None:
                painter.show_arrivals = value
            else:
                setattr(t, attr, value)
        imgui.set_item_tooltip(tip)
        if attr == "ghosts":
            ghost_step(t)


def ghost_step(t: TimingOptions) -> None:
    """"every k" frames between ghosts, right after the Ghosts toggle."""
    w = imgui.calc_text_size("0000").x + 2 * imgui.get_frame_height() + 12
    flow(text_w("every") + imgui.get_style().item_spacing.x + w)
    imgui.text_disabled("every")
    imgui.same_line()
    imgui.set_next_item_width(w)
    changed, k = imgui.input_int(L.GHOST_STEP_INPUT, int(t.ghost_step), 1, 10)
    if changed:
        t.ghost_step = int(min(max(k, 1), 10_000_000))
    imgui.set_item_tooltip("Frames between ghosts")
