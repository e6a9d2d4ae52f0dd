"""The Speed Curve window's time axis with spans (docs/scene-format.md,
"Objects": local and global time).

The active object's speed curve lives in its *local* time ``tau`` and the
canvas's world x stays that local time, so every editing rule of the
window works unchanged.  The axis is *global*, though: with the span
``[t_in, t_out]`` local time ``tau`` sits at global ``t_in + tau * (t_out -
t_in)``, a linear map, so the canvas is a global axis whose unit box (the
curve's [0, 1]) is the span.  The tick labels, the playhead, scrubbing and
the span handles are in global time; moving a span keeps the global axis
where it is on screen (:func:`keep_global_view`), so the curve visibly
stretches or slides inside the handles.

Pins are local: moving a span moves the pinned keyframes with it in global
time.  A pin set at frame ``k`` stores the local time whose global time is
exactly ``k / (N - 1)`` (:func:`local_time_at`: the neighbouring doubles
are searched, the nearest kept where none is exact).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from kfeditor.core.edits import EditResult
from kfeditor.core.scene.scene_object import global_times

if TYPE_CHECKING:
    from kfeditor.core.scene.scene_object import SceneObject
    from kfeditor.core.view import Ortho2D

SEARCH_ULPS = 64        #: doubles tried on each side of the first guess


def span_of(obj: "SceneObject") -> tuple[float, float]:
    a, b = obj.span
    return float(a), float(b)


def to_local(obj: "SceneObject", t: float) -> float:
    """Global ``t`` as the local x of the canvas (not clamped: before the
    span it is negative, after it above 1)."""
    a, b = span_of(obj)
    return (float(t) - a) / (b - a)


def to_global(obj: "SceneObject", x: float) -> float:
    """The canvas's local ``x`` as global time (not clamped)."""
    a, b = span_of(obj)
    return (1.0 - float(x)) * a + float(x) * b


def local_time_at(obj: "SceneObject", t: float) -> float:
    """The local time whose global time is ``t`` exactly, searching the
    doubles next to ``(t - t_in) / (t_out - t_in)``; the nearest where none
    is exact.  The identity for the span [0, 1]."""
    a, b = span_of(obj)
    t = float(t)
    if (a, b) == (0.0, 1.0):
        return t
    guess = min(max((t - a) / (b - a), 0.0), 1.0)
    cand = [guess]
    lo = hi = guess
    for _ in range(SEARCH_ULPS):
        lo, hi = math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf)
        cand += [lo, hi]
    c = np.clip(np.array(cand), 0.0, 1.0)
    g = global_times(c, (a, b))
    err = np.abs(g - t)
    exact = np.flatnonzero(err == 0.0)
    k = int(exact[0]) if len(exact) else int(np.argmin(err))
    return float(c[k])


def pin_time(obj: "SceneObject", t: float, what: str) -> tuple[float | None, EditResult | None]:
    """The local time to pin at global ``t``, or the refusal: a pin lies
    strictly inside the object's span."""
    a, b = span_of(obj)
    if not a < t < b:
        if (a, b) == (0.0, 1.0):
            return None, EditResult.refused(f"{what}: a pinned time lies strictly between 0 and 1")
        return None, EditResult.refused(f"{what}: t = {t:.4g} is outside the object's span "
                                        f"[{a:.4g}, {b:.4g}]; it moves only during its span")
    return local_time_at(obj, t), None


def snap_to_frame(t: float, frames: int) -> float:
    """The time of the frame nearest ``t`` (in [0, 1])."""
    n = max(int(frames) - 1, 1)
    return min(max(round(float(t) * n), 0), n) / n


def keep_global_view(view: "Ortho2D", old: tuple[float, float], new: tuple[float, float]) -> None:
    """After the span went from ``old`` to ``new``: change the canvas's x
    mapping so every global time stays at its screen position."""
    a, b = old
    a2, b2 = new
    w, w2 = b - a, b2 - a2
    g_center = a + float(view.center[0]) * w
    view.scale[0] = float(view.scale[0]) * w2 / w
    view.center[0] = (g_center - a2) / w2


class LocalClock:
    """The active object as the Speed Curve *renderer* sees it: evaluated in
    local time (the canvas's x), so the keyframe guides and the time dot sit
    on the curve.  Everything else is the object's own."""

    def __init__(self, obj: "SceneObject"):
        self.obj = obj

    def __getattr__(self, name: str) -> Any:
        return getattr(self.obj, name)

    def keyframe_times(self) -> np.ndarray:
        return self.obj.keyframe_local_times()

    def distance_at(self, times: Any) -> np.ndarray:
        return self.obj.speed.distance_at(np.asarray(times, dtype=np.float64))

    def sample(self, times: Any) -> np.ndarray:
        return self.obj.path.position_at_distance(self.distance_at(times))
