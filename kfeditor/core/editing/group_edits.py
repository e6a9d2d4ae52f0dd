"""Edits of a selection: several points moved, removed or pasted as one edit.

Like :mod:`kfeditor.core.editing.timed_edits` (whose rules they share), every
function takes a scene and returns an :class:`EditResult`; a refusal changes
nothing.  A group is all or nothing: a speed-curve group move or removal is
refused as a whole when the curve would break monotonicity, and a group
*drag* stops at the last offset that keeps the curve valid and every pin
held (bisection to the caller's ``precision``).  Pinned speed points in a
group move in time only.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.edits import EditResult
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.speed_validity import _segment_reason, invalid_segments

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene


def _indices(indices: Sequence[int] | np.ndarray) -> np.ndarray:
    return np.unique(np.asarray(indices, dtype=np.int64).reshape(-1))


# -- the path -------------------------------------------------------------------------


def _path_group_check(scene: "Scene", heal: bool) -> str | None:
    """After a real group move: can the pins hold?  With ``heal`` the pinned
    points follow their keyframes.  (A refusal is undone by the caller.)"""
    pins = scene.pins
    if not pins:
        return None
    if not scene.path.length > 0.0:
        return "a path of length 0 cannot hold pins (every keyframe would be at distance 0)"
    why, S = te._held_reason(pins, pn.pinned_distances(scene.path, pins), np.asarray(scene.speed.points))
    if why is None and heal:
        te._set_speed(scene, S)
    return why


def _try_group(scene: "Scene", idx: np.ndarray, old: np.ndarray, off: np.ndarray, keep: bool) -> str | None:
    """Move group ``idx`` (at ``old``) by ``off``; None when every pin holds.
    The move stays only when it holds and ``keep``; else the exact old
    positions are put back."""
    r = scene.path.move_many(idx, old + off)
    if not r.ok:
        return r.reason
    why = _path_group_check(scene, keep)
    if why is not None or not keep:
        scene.path.move_many(idx, old)
    return why


def _group(scene: "Scene", indices: Sequence[int]) -> tuple[np.ndarray, np.ndarray] | str:
    idx = _indices(indices)
    if len(idx) and (idx.min() < 0 or idx.max() >= scene.path.n_points):
        return "there is no such control point"
    return idx, np.array(scene.path.points[idx])


def move_keyframes(scene: "Scene", indices: Sequence[int], offset: ArrayLike) -> EditResult:
    """Move control points ``indices`` by ``offset`` (scene units), pins held."""
    g = _group(scene, indices)
    if isinstance(g, str):
        return EditResult.refused(g)
    idx, old = g
    if len(idx) == 0:
        return EditResult(True)
    why = _try_group(scene, idx, old, np.asarray(offset, dtype=np.float64).reshape(2), keep=True)
    if why is not None:
        return EditResult.refused(f"move refused: {why}")
    return EditResult(True, "", int(idx[0]))


def drag_keyframes(scene: "Scene", indices: Sequence[int], offset: ArrayLike, precision: float = 0.0) -> EditResult:
    """Move the group by ``offset`` or, where a pin would not hold, by the
    largest fraction of it that keeps every pin (to ``precision`` units)."""
    r = move_keyframes(scene, indices, offset)
    if r.ok or not scene.pins:
        return r
    idx, old = _group(scene, indices)
    off = np.asarray(offset, dtype=np.float64).reshape(2)
    span = float(np.hypot(*off))
    lo, hi = 0.0, 1.0
    step = max(float(precision), 1e-12 * max(scene.path.length, 1e-300))
    while (hi - lo) * span > step:
        mid = 0.5 * (lo + hi)
        if _try_group(scene, idx, old, mid * off, keep=False) is None:
            lo = mid
        else:
            hi = mid
    if lo == 0.0 or _try_group(scene, idx, old, lo * off, keep=True) is not None:
        return EditResult(False, r.reason, None)
    return EditResult(True, "stopped at the last valid position: " + r.reason.split(": ", 1)[-1], int(idx[0]))


def remove_keyframes(scene: "Scene", indices: Sequence[int]) -> EditResult:
    """Remove keyframes ``indices`` (virtual ones are skipped and said so) in
    one edit; their pins go, and so does the pin of a keyframe that becomes
    the first or last one."""
    idx = _indices(indices)
    n = scene.path.n_points
    virtual = [int(i) for i in idx if i in (0, n - 1)]
    idx = np.array([i for i in idx if 0 < i < n - 1], dtype=np.int64)
    if len(idx) == 0:
        return EditResult.refused("virtual keyframes cannot be removed (drag them to shape the ends)"
                                  if virtual else "nothing selected")
    keep = np.ones(n, dtype=bool)
    keep[idx] = False
    P = np.array(scene.path.points)[keep] if keep.sum() > 2 else np.zeros((0, 2))

    def remap(pins: pn.Pins, _r: EditResult) -> tuple[pn.Pins, int]:
        if len(P) == 0:
            return (), len(pins)
        removed, m = 0, n
        for i in sorted(idx.tolist(), reverse=True):    # later indices first: earlier ones stay put
            m -= 1
            pins, k = pn.after_keyframe_remove(pins, i, m)
            removed += k
        return pins, removed

    r = te._path_edit(scene, lambda path: path.set_points(P, path.alpha), remap)
    if not r.ok:
        return EditResult.refused(f"remove refused: {r.reason}")
    note = (f" ({len(virtual)} virtual keyframe{'s' if len(virtual) > 1 else ''} kept)"
            if virtual and len(P) else "")            # a path left empty keeps none
    done = (f"removed all {len(idx)} keyframes: the path is empty" if len(P) == 0
            else f"removed {len(idx)} keyframe{'s' if len(idx) > 1 else ''}{note}")
    return EditResult(True, f"{done}; {r.reason}" if r.reason else done, None, r.removed_pins)


def paste_keyframes(scene: "Scene", points: ArrayLike, after: int | None = None) -> EditResult:
    """Insert keyframes ``points`` ``(K, 2)`` after control point ``after``
    (default: at the end, before the virtual end), pins following; one edit."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        return EditResult.refused("nothing to paste")
    path = scene.path
    n = path.n_points
    if n == 0:
        P = np.vstack([pts[:1], pts, pts[-1:]]) if len(pts) > 1 else np.array([pts[0]] * 3)
        if len(pts) > 1:                        # virtual ends by reflection, as a first insert does
            P[0] = 2 * pts[0] - pts[1]
            P[-1] = 2 * pts[-1] - pts[-2]
        at = 1
    else:
        at = (n - 1) if after is None else int(np.clip(after + 1, 1, n - 1))
        P = np.insert(np.array(path.points), at, pts, axis=0)
    def remap(pins: pn.Pins, _r: EditResult) -> tuple[pn.Pins, int]:
        for _ in range(len(pts)):
            pins = pn.after_keyframe_insert(pins, at)
        return pins, 0

    r = te._path_edit(scene, lambda path: path.set_points(P, path.alpha), remap)
    if not r.ok:
        return EditResult.refused(f"paste refused: {r.reason}")
    return EditResult(True, f"pasted {len(pts)} keyframe{'s' if len(pts) > 1 else ''}", at)


# -- the speed curve ----------------------------------------------------------------------


def _speed_group(scene: "Scene", idx: np.ndarray, off: np.ndarray) -> tuple[np.ndarray | None, str]:
    """The speed points with group ``idx`` moved by ``off`` (pinned ones in
    time only), or (None, reason) when that is not allowed or not valid."""
    S = np.array(scene.speed.points)
    m = len(S)
    if idx.min() < 0 or idx.max() >= m:
        return None, "there is no such point"
    if np.isin(idx, [1, m - 2]).any():
        return None, "(0, 0) and (1, 1) are fixed"
    pinned = np.array([pn.pin_of_point(scene.pins, int(j)) is not None for j in idx])
    S[idx, 0] += off[0]
    S[idx[~pinned], 1] += off[1]
    ks = pn.segments_of_points(idx.tolist(), m)
    bad = invalid_segments(S, ks)
    if bad:
        return None, _segment_reason(S, bad[0])
    return S, ""


def move_speed_points(scene: "Scene", indices: Sequence[int], offset: ArrayLike) -> EditResult:
    """Move speed points ``indices`` by ``offset`` ``(dt, dd)`` as one edit,
    refused as a whole when the curve would break monotonicity."""
    idx = _indices(indices)
    if len(idx) == 0:
        return EditResult(True)
    S, why = _speed_group(scene, idx, np.asarray(offset, dtype=np.float64).reshape(2))
    if S is None:
        return EditResult.refused(f"move refused: {why}")
    scene.speed.assign_checked(S)
    return EditResult(True, "", int(idx[0]))


def drag_speed_points(scene: "Scene", indices: Sequence[int], offset: ArrayLike, precision: float = 0.0) -> EditResult:
    """The group moved by ``offset`` or by the largest fraction of it that
    keeps the curve valid (bisection to ``precision`` in time/distance units)."""
    idx = _indices(indices)
    off = np.asarray(offset, dtype=np.float64).reshape(2)
    r = move_speed_points(scene, idx, off)
    if r.ok or len(idx) == 0:
        return r
    span = float(np.hypot(*off))
    lo, hi = 0.0, 1.0
    step = max(float(precision), 1e-12)
    while (hi - lo) * span > step:
        mid = 0.5 * (lo + hi)
        if _speed_group(scene, idx, mid * off)[0] is not None:
            lo = mid
        else:
            hi = mid
    if lo == 0.0:
        return EditResult(False, r.reason, None)
    S, _ = _speed_group(scene, idx, lo * off)
    scene.speed.assign_checked(S)
    return EditResult(True, "stopped at the last valid position: " + r.reason.split(": ", 1)[-1], int(idx[0]))


def remove_speed_points(scene: "Scene", indices: Sequence[int]) -> EditResult:
    """Remove speed points ``indices`` in one edit (their pins go), refused
    as a whole when the rest is not a valid curve; the fixed and virtual
    points are never removed."""
    idx = _indices(indices)
    m = scene.speed.n_points
    fixed = [int(j) for j in idx if j in (0, 1, m - 2, m - 1)]
    idx = np.array([j for j in idx if 1 < j < m - 2], dtype=np.int64)
    if len(idx) == 0:
        return EditResult.refused("the fixed points (0, 0), (1, 1) and the virtual points cannot be removed"
                                  if fixed else "nothing selected")
    S = np.delete(np.array(scene.speed.points), idx, axis=0)
    bad = invalid_segments(S)
    if bad:
        return EditResult.refused(f"remove refused: {_segment_reason(S, bad[0])}")
    pins, removed = scene.pins, 0
    for j in sorted(idx.tolist(), reverse=True):
        pins, k = pn.after_point_remove(pins, j)
        removed += k
    scene.speed.assign_checked(S)
    scene.pins = pins
    return te._with_removed(EditResult(True, f"removed {len(idx)} point{'s' if len(idx) > 1 else ''}"), removed)


def paste_speed_points(scene: "Scene", points: ArrayLike) -> EditResult:
    """Insert speed points into the segments whose time spans hold their
    times, as one edit (refused as a whole when the curve would break
    monotonicity); later pins follow."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        return EditResult.refused("nothing to paste")
    if not ((pts[:, 0] > 0) & (pts[:, 0] < 1)).all():
        return EditResult.refused("paste refused: pasted points go strictly between t = 0 and t = 1")
    S = np.array(scene.speed.points)
    pins = scene.pins
    for p in pts[np.argsort(pts[:, 0], kind="stable")]:
        times = S[1:-1, 0]
        at = int(np.searchsorted(times, p[0])) + 1
        S = np.insert(S, at, p, axis=0)
        pins = pn.after_point_insert(pins, at)
    bad = invalid_segments(S)
    if bad:
        return EditResult.refused(f"paste refused: {_segment_reason(S, bad[0])}")
    scene.speed.assign_checked(S)
    scene.pins = pins
    return EditResult(True, f"pasted {len(pts)} point{'s' if len(pts) > 1 else ''}")


def insert_speed_point_by_time(scene: "Scene", xy: ArrayLike) -> EditResult:
    """"Nearest segment" on the speed curve: insert into the segment whose
    time span holds the point's time (not the nearest chord)."""
    p = np.asarray(xy, dtype=np.float64).reshape(2)
    if not 0.0 < p[0] < 1.0:
        return EditResult.refused("a point goes strictly between t = 0 and t = 1")
    times = scene.speed.points[1:-1, 0]
    return te.insert_speed_point_at(scene, int(np.searchsorted(times, p[0])) + 1, p)
