"""Edits of a scene with its pins held (docs/scene-format.md, "Pins").

Every function takes a scene (``path``, ``speed`` and ``pins`` attributes)
and returns an :class:`EditResult`; a refusal changes nothing.  A path edit
moves the keyframes' distances, so every pinned speed point follows its
keyframe; the edit is refused when the speed curve would then break
monotonicity, with a reason naming the pin.  Speed-curve edits keep pinned
points at their keyframes' distances (they move in time only).  Pins follow
inserts and removals; a pin goes away only with what it ties, and
``EditResult.removed_pins`` says how many an edit removed.

Path drags check a move without applying it: the lengths of the (at most
four) segments a moved point touches are recomputed on the side, so a drag
held at a pin's limit costs a few cheap trials (bisection to the caller's
``precision``, a pixel in scene units), not a rebuild each.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.point_input import BAD_POINT, _as_point
from kfeditor.core.edits import EditResult
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.speed_validity import _segment_reason, invalid_segments

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene


def _with_removed(r: EditResult, removed: int) -> EditResult:
    if not removed:
        return r
    note = f"{removed} pin{'s' if removed != 1 else ''} removed"
    return EditResult(r.ok, f"{r.reason}; {note}" if r.reason else note, r.index, removed)


def _set_speed(scene: Scene, S: np.ndarray) -> None:
    """Replace the speed points by ``S``, already checked valid."""
    if not np.array_equal(S, scene.speed.points):
        scene.speed.assign_checked(S)


def _curve_reason(S: np.ndarray, pins: pn.Pins, ks: list[int]) -> str | None:
    """None when segments ``ks`` of ``S`` are valid, else a reason naming
    the pin whose point shapes the first invalid segment."""
    bad = invalid_segments(S, ks)
    if not bad:
        return None
    k = bad[0]
    why = _segment_reason(S, k)
    for n, p in enumerate(pins):
        if k <= p.point <= k + 3:
            return pn.pin_reason(pins, n, why, S)
    return why


def _held_reason(pins: pn.Pins, d: np.ndarray, S_old: np.ndarray) -> tuple[str | None, np.ndarray]:
    """Can the speed curve hold ``pins`` at distances ``d``?  Returns
    (refusal or None, healed points)."""
    if not pins:
        return None, S_old
    for p in pn.equal_distance_problems(pins, d):
        return p.message.replace("this pin", p.location), S_old
    S = pn.healed(S_old, pins, d)
    ks = pn.segments_of_points([p.point for p in pins], len(S))
    return _curve_reason(S, pins, ks), S


# -- path edits -----------------------------------------------------------------------


_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)
_PANELS = 16


def _trial_lengths(path, i: int, p: np.ndarray) -> np.ndarray:
    """Segment lengths of ``path`` as if control point ``i`` were at ``p``,
    without touching the path: only the (at most four) segments it shapes
    are integrated, by composite Gauss-Legendre (16 panels of 10 nodes:
    relative error far below 1e-12 on smooth stretches; a cusp inside a
    panel costs accuracy, which the check after the real move covers)."""
    seg = path.segment_lengths
    S = len(seg)
    lo, hi = max(i - 3, 0), min(i + 1, S)
    if path.arc_table is None or hi <= lo:
        return seg
    P = np.array(path.points[lo:hi + 3])
    P[i - lo] = p
    C = cr.segment_coefficients(P, path.alpha)            # (k, 4, 2)
    h = 1.0 / _PANELS
    u = ((np.arange(_PANELS)[:, None] + (_GL_X[None, :] + 1.0) / 2.0) * h).ravel()
    w = np.tile(_GL_W * h / 2.0, _PANELS)
    dx = C[:, 1, 0, None] + u * (2 * C[:, 2, 0, None] + u * 3 * C[:, 3, 0, None])
    dy = C[:, 1, 1, None] + u * (2 * C[:, 2, 1, None] + u * 3 * C[:, 3, 1, None])
    seg[lo:hi] = (np.hypot(dx, dy) * w).sum(axis=1)
    return seg


def _move_check(scene: Scene, i: int, p: np.ndarray) -> tuple[str | None, np.ndarray]:
    pins = scene.pins
    seg = _trial_lengths(scene.path, i, p)
    if not seg.sum() > 0.0:
        return "a path of length 0 cannot hold pins (every keyframe would be at distance 0)", scene.speed.points
    d = pn.distances_from_lengths(seg, np.array([q.keyframe for q in pins]))
    return _held_reason(pins, d, np.asarray(scene.speed.points))


def _reheal(scene, i: int, old: np.ndarray) -> str | None:
    """After a path move of point ``i`` (from ``old``): the pinned points at
    the distances the path itself now reports.  Should the curve not hold
    them after all (the trial's quadrature decided a borderline case the
    other way), the move is undone and the reason returned."""
    pins = scene.pins
    if not pins:
        return None
    d = pn.pinned_distances(scene.path, pins)
    why, S = _held_reason(pins, d, np.asarray(scene.speed.points))
    if why is not None:
        scene.path.move(i, old)
        return why
    _set_speed(scene, S)
    return None


def _apply_move(scene, i: int, p: np.ndarray) -> EditResult:
    if not 0 <= i < scene.path.n_points:
        return scene.path.move(i, p)          # its own refusal
    old = np.array(scene.path.points[i])
    r = scene.path.move(i, p)
    if r.ok:
        why = _reheal(scene, i, old)
        if why is not None:
            return EditResult.refused(f"move refused: {why}")
    return r


def move_keyframe(scene: Scene, i: int, xy: ArrayLike) -> EditResult:
    """Move path control point ``i`` (virtual ones too), pins held."""
    p = _as_point(xy)
    if p is None:
        return EditResult.refused(BAD_POINT)
    if scene.pins and 0 <= i < scene.path.n_points:
        why, _ = _move_check(scene, i, p)
        if why:
            return EditResult.refused(f"move refused: {why}")
    return _apply_move(scene, i, p)


def drag_keyframe(scene: Scene, i: int, xy: ArrayLike, precision: float = 0.0) -> EditResult:
    """Move control point ``i`` toward ``xy`` as far as every pin holds: the
    last valid position on the straight way from where it is, found by
    bisection to ``precision`` scene units.  ``reason`` says when it
    stopped short (naming the pin)."""
    p = _as_point(xy)
    if p is None:
        return EditResult.refused(BAD_POINT)
    path = scene.path
    if not scene.pins or not 0 <= i < path.n_points:
        return scene.path.move(i, p)
    why, _ = _move_check(scene, i, p)
    if why is None:
        return _apply_move(scene, i, p)
    # The limit is usually near where the point is (a drag moves a few
    # pixels a frame, and one held past the limit sits on it): search out
    # from there in doubling steps, then bisect the last step.
    start = np.array(path.points[i])
    span = float(np.hypot(*(p - start)))
    step = max(float(precision), 1e-12 * max(path.length, 1e-300))
    lo, hi = 0.0, 1.0
    f = min(step / span, 1.0) if span > 0 else 1.0
    while f < 1.0:
        if _move_check(scene, i, start + f * (p - start))[0] is None:
            lo, f = f, 2.0 * f
        else:
            hi = f
            break
    while (hi - lo) * span > step:
        mid = 0.5 * (lo + hi)
        if _move_check(scene, i, start + mid * (p - start))[0] is None:
            lo = mid
        else:
            hi = mid
    if lo == 0.0:
        return EditResult(False, f"move refused: {why}", i)
    r = _apply_move(scene, i, start + lo * (p - start))
    if not r.ok:
        return EditResult(False, r.reason, i)
    return EditResult(True, f"stopped at the last valid position: {why}", i)


def _path_edit(scene: Scene, apply, remap) -> EditResult:
    """Apply a path edit that may change the segment count; ``remap(pins,
    result)`` gives (new pins, removed count).  Undone on refusal."""
    path = scene.path
    old_P, old_alpha, old_pins = np.array(path.points), path.alpha, scene.pins
    r = apply(path)
    if not r.ok or not old_pins:
        return r
    pins, removed = remap(old_pins, r)
    why, S = None, scene.speed.points
    if pins:
        if not path.length > 0.0:
            why = "a path of length 0 cannot hold pins (every keyframe would be at distance 0)"
        else:
            why, S = _held_reason(pins, pn.pinned_distances(path, pins), np.asarray(scene.speed.points))
    if why:
        path.set_points(old_P, old_alpha)
        return EditResult.refused(why)
    scene.pins = pins
    _set_speed(scene, S)
    return _with_removed(r, removed)


def insert_keyframe(scene: Scene, mode: str, xy: ArrayLike) -> EditResult:
    """Insert a keyframe: ``mode`` is ``"start"``, ``"end"`` or ``"nearest"``."""
    ops = {"start": "insert_start", "end": "insert_end", "nearest": "insert_nearest"}
    if mode not in ops:
        return EditResult.refused(f"unknown insert mode {mode!r}")
    return _path_edit(scene, lambda path: getattr(path, ops[mode])(xy),
                      lambda pins, r: (pn.after_keyframe_insert(pins, r.index), 0))


def remove_keyframe(scene: Scene, i: int) -> EditResult:
    """Remove keyframe ``P[i]``; its pin goes, and so does the pin of a
    keyframe that becomes the first or last one."""
    return _path_edit(scene, lambda path: path.remove(i),
                      lambda pins, r: pn.after_keyframe_remove(pins, i, scene.path.n_points))


def set_alpha(scene: Scene, alpha: float) -> EditResult:
    """Change the parameterization; pinned points follow the new distances."""
    return _path_edit(scene, lambda path: path.set_alpha(alpha), lambda pins, r: (pins, 0))


def _whole(scene: Scene, apply) -> EditResult:
    removed = len(scene.pins)
    r = apply()
    if r.ok and removed:
        scene.pins = ()
        return _with_removed(r, removed)
    return r


def clear_path(scene: Scene) -> EditResult:
    """Remove every keyframe (and so every pin)."""
    return _whole(scene, scene.path.clear)


def reset_path(scene: Scene) -> EditResult:
    """The default path; the pins go with the keyframes they tied."""
    return _whole(scene, scene.path.reset)


# -- speed-curve edits -------------------------------------------------------------------


def _pinned_target(scene: Scene, j: int, xy):
    """A pinned point moves in time only: ``xy`` with its distance held."""
    k = pn.pin_of_point(scene.pins, j)
    p = _as_point(xy)
    if k is None or p is None:
        return xy
    return np.array([p[0], scene.speed.points[j, 1]])


def move_speed_point(scene: Scene, j: int, xy: ArrayLike) -> EditResult:
    return scene.speed.move(j, _pinned_target(scene, j, xy))


def drag_speed_point(scene: Scene, j: int, xy: ArrayLike) -> EditResult:
    return scene.speed.drag(j, _pinned_target(scene, j, xy))


def insert_speed_point(scene: Scene, mode: str, xy: ArrayLike) -> EditResult:
    """Insert a speed point (``"start"`` after (0, 0), ``"end"`` before
    (1, 1), ``"nearest"`` segment); later pinned points keep their pins."""
    ops = {"start": "insert_start", "end": "insert_end", "nearest": "insert_nearest"}
    if mode not in ops:
        return EditResult.refused(f"unknown insert mode {mode!r}")
    r = getattr(scene.speed, ops[mode])(xy)
    if r.ok and scene.pins:
        scene.pins = pn.after_point_insert(scene.pins, r.index)
    return r


def insert_speed_point_at(scene: Scene, index: int, xy: ArrayLike) -> EditResult:
    r = scene.speed.insert_at(index, xy)
    if r.ok and scene.pins:
        scene.pins = pn.after_point_insert(scene.pins, r.index)
    return r


def remove_speed_point(scene: Scene, j: int) -> EditResult:
    r = scene.speed.remove(j)
    if not r.ok or not scene.pins:
        return r
    scene.pins, removed = pn.after_point_remove(scene.pins, j)
    return _with_removed(r, removed)


def clear_speed(scene: Scene) -> EditResult:
    return _whole(scene, scene.speed.clear)


def reset_speed(scene: Scene) -> EditResult:
    return _whole(scene, scene.speed.reset)


def set_speed_points(scene: Scene, points: ArrayLike) -> EditResult:
    """Replace the whole speed curve (a preset): its pins go."""
    return _whole(scene, lambda: scene.speed.set_points(points))


# -- pinning ---------------------------------------------------------------------------------


def pin(scene: Scene, i: int, j: int) -> EditResult:
    """Tie keyframe ``P[i]`` to speed point ``S[j]`` (its distance becomes ``d_i``)."""
    old = scene.pins
    if pn.pin_of_keyframe(old, i) is not None:
        return EditResult.refused(f"keyframe {i} is already pinned")
    if pn.pin_of_point(old, j) is not None:
        return EditResult.refused(f"point {j} is already pinned")
    pins = pn.as_pins(old + (pn.Pin(i, j),))
    probs = pn.structure_problems(pins, scene.path.n_points, scene.speed.n_points, scene.path.length)
    if probs:
        return EditResult.refused(f"cannot pin: {probs[0].message}")
    why, S = _held_reason(pins, pn.pinned_distances(scene.path, pins), np.asarray(scene.speed.points))
    if why:
        return EditResult.refused(f"cannot pin: {why}")
    scene.pins = pins
    _set_speed(scene, S)
    return EditResult(True, "", j)


def unpin(scene: Scene, *, keyframe: int | None = None, point: int | None = None) -> EditResult:
    """Remove the pin on a keyframe or on a speed point (the point stays)."""
    k = pn.pin_of_keyframe(scene.pins, keyframe) if keyframe is not None else pn.pin_of_point(scene.pins, point)
    if k is None:
        return EditResult.refused("not pinned")
    scene.pins = scene.pins[:k] + scene.pins[k + 1:]
    return EditResult(True, "", None)


def pin_at_time(scene: Scene, i: int, t: float) -> EditResult:
    """Pin keyframe ``P[i]`` at time ``t``: move its pinned point there, or
    insert a speed point ``(t, d_i)`` into the segment whose time span holds
    ``t`` and pin it.  All or nothing."""
    t = float(t)
    if not 0.0 < t < 1.0:
        return EditResult.refused("a pinned time lies strictly between 0 and 1")
    k = pn.pin_of_keyframe(scene.pins, i)
    if k is not None:
        j = scene.pins[k].point
        return scene.speed.move(j, (t, scene.speed.points[j, 1]))
    n = scene.path.n_points
    if not 2 <= i <= n - 3:
        return EditResult.refused(f"keyframe {i} cannot be pinned (the first and last keyframes are fixed at 0 and 1)")
    d = pn.distances_from_lengths(scene.path.segment_lengths, np.array([i]))[0]
    for q, dq in zip(scene.pins, pn.pinned_distances(scene.path, scene.pins)):
        if dq == d:
            return EditResult.refused(f"cannot pin keyframe {i}: it is at the same distance as pinned keyframe "
                                      f"{q.keyframe} (the path between them has length 0)")
    times = scene.speed.points[1:-1, 0]
    index = int(np.searchsorted(times, t)) + 1     # before the first control point later than t
    before = (scene.speed.points.copy(), scene.pins)
    r = insert_speed_point_at(scene, index, (t, d))
    if not r.ok:
        return EditResult.refused(f"cannot pin keyframe {i} at t = {t:.6g}: {r.reason}")
    r2 = pin(scene, i, index)
    if not r2.ok:
        scene.speed.assign_checked(before[0])
        scene.pins = before[1]
        return EditResult.refused(f"cannot pin keyframe {i} at t = {t:.6g}: {r2.reason}")
    return r2


def pin_holds_at(scene: Scene, i: int, t: float) -> bool:
    """Whether :func:`pin_at_time` would pin keyframe ``P[i]`` at time ``t``
    (tried on a copy; the scene is untouched)."""
    return bool(pin_at_time(scene.copy(), i, t))


def pin_time_range(scene: Scene, i: int, tol: float = 1e-9) -> tuple[float, float] | None:
    """The times at which keyframe ``P[i]`` could be pinned, as ``(lo, hi)``
    (both valid, each within ``tol`` of the end of the valid stretch), or
    None where there is none.

    Starts from a time that holds (the keyframe's pin, else its arrival
    time, else the first of 63 equally spaced times that does) and bisects
    towards 0 and towards 1, taking the valid times to be one stretch
    around it (a pin's time is bounded by its neighbours on the curve).
    About ``2 log2(1 / tol)`` trials, each an edit of a copy."""
    n = scene.path.n_points
    if not 2 <= i <= n - 3:
        return None
    k = pn.pin_of_keyframe(scene.pins, i)
    start = [float(scene.speed.points[scene.pins[k].point, 0])] if k is not None else []
    local = getattr(scene, "keyframe_local_times", None)     # pins are in the object's local time
    times = local() if local is not None else scene.keyframe_times()
    if i - 1 < len(times):
        start.append(float(times[i - 1]))
    start += [j / 64 for j in range(1, 64)]
    t0 = next((t for t in start if 0.0 < t < 1.0 and pin_holds_at(scene, i, t)), None)
    if t0 is None:
        return None

    def edge(good: float, bad: float) -> float:
        while abs(bad - good) > tol:
            mid = 0.5 * (good + bad)
            if pin_holds_at(scene, i, mid):
                good = mid
            else:
                bad = mid
        return good
    return edge(t0, 0.0), edge(t0, 1.0)


def pin_frame_range(scene: Scene, i: int) -> tuple[int, int] | None:
    """The whole frames ``k`` (time ``k / (frames - 1)``) at which keyframe
    ``P[i]`` could be pinned, as ``(first, last)``, or None where no frame
    holds.  The ends of :func:`pin_time_range`, checked at the frames
    themselves."""
    span = pin_time_range(scene, i)
    if span is None:
        return None
    N = scene.frames
    lo = max(1, math.ceil(span[0] * (N - 1) - 1e-9))
    hi = min(N - 2, math.floor(span[1] * (N - 1) + 1e-9))
    while lo <= hi and not pin_holds_at(scene, i, lo / (N - 1)):
        lo += 1
    while hi >= lo and not pin_holds_at(scene, i, hi / (N - 1)):
        hi -= 1
    return (lo, hi) if lo <= hi else None


def reset_to(scene: Scene, ref: Scene, part: str) -> EditResult:
    """Back to ``ref``'s path (``part == "path"``) or speed curve
    (``"speed"``): the scene as its file was last saved, for Reset.  The
    pins go, as with any whole-curve edit, and come back as ``ref`` has them
    where they hold with the other curve as it is now."""
    if part == "path":
        r = _whole(scene, lambda: scene.path.set_points(ref.path.points, ref.path.alpha))
    elif part == "speed":
        r = _whole(scene, lambda: scene.speed.set_points(ref.speed.points))
    else:
        raise ValueError(f"part must be 'path' or 'speed', not {part!r}")
    if r.ok and ref.pins:
        try:
            scene.pins = ref.pins
        except ValueError:
            return r
        return EditResult(True, "", r.index, max(r.removed_pins - len(ref.pins), 0))
    return r
