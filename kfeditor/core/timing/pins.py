"""Pins: a keyframe tied to a time (``speed.pins`` of the scene file).

A pin ``(keyframe=i, point=j)`` ties speed point ``S[j]`` to path keyframe
``P[i]``: the distance of ``S[j]`` is always ``d_i``, the keyframe's
normalized arc length, so the object reaches keyframe ``i`` at time
``S[j].x`` whatever the path looks like.  This module holds the rules
(:func:`problems`), the remapping of indices when points are inserted or
removed, and the *healing* step that writes every pinned distance back into
the speed points; :mod:`kfeditor.core.editing.timed_edits` applies edits to a
scene with its pins held.

Rules (docs/scene-format.md, "Pins"): ``2 <= i <= n-3`` and
``2 <= j <= m-3``; each keyframe and each point pinned at most once; pins
sorted by keyframe have increasing points; a path of length 0 has no pins;
no two pins share a distance; and with every pinned distance held the
speed curve is valid.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from kfeditor.core.errors import Problem

if TYPE_CHECKING:
    from kfeditor.core.curves.path import MotionPath


@dataclass(frozen=True, order=True)
class Pin:
    """Keyframe ``P[keyframe]`` is reached at the time of speed point ``S[point]``."""

    keyframe: int
    point: int

    def to_json(self) -> dict:
        return {"keyframe": int(self.keyframe), "point": int(self.point)}


Pins = tuple[Pin, ...]


def as_pins(items: Iterable) -> Pins:
    """Pins from ``Pin`` objects, ``(i, j)`` pairs or ``{"keyframe", "point"}``
    dicts, sorted by keyframe (no checks beyond the types)."""
    out = []
    for p in items:
        if isinstance(p, Pin):
            out.append(p)
        elif isinstance(p, dict):
            out.append(Pin(int(p["keyframe"]), int(p["point"])))
        else:
            i, j = p
            out.append(Pin(int(i), int(j)))
    return tuple(sorted(out))


# -- distances -------------------------------------------------------------------------


def distances_from_lengths(segment_lengths: np.ndarray, keyframes: np.ndarray) -> np.ndarray:
    """Normalized arc length ``d_i`` of keyframes ``P[i]`` (indices into the
    control points, ``1 <= i <= n-2``) from the path's segment lengths.
    ``P[i]`` starts segment ``i - 1``; the last keyframe is exactly 1 and a
    path of length 0 gives 0 everywhere."""
    keyframes = np.asarray(keyframes, dtype=np.int64)
    cum = np.concatenate([[0.0], np.cumsum(segment_lengths)])
    total = cum[-1]
    if not total > 0.0:
        return np.zeros(len(keyframes))
    d = cum[keyframes - 1] / total
    d[keyframes - 1 >= len(segment_lengths)] = 1.0
    return np.clip(d, 0.0, 1.0)


def pinned_distances(path: MotionPath, pins: Pins) -> np.ndarray:
    """``d_i`` of every pinned keyframe, in pin order."""
    if not pins:
        return np.zeros(0)
    return distances_from_lengths(path.segment_lengths, np.array([p.keyframe for p in pins]))


#: a stored pinned distance this close to its keyframe's is kept as it is: the
#: same path measured by a fresh build or after incremental edits can differ
#: in the last bits, and a save/load round trip must give the same scene
HEAL_TOLERANCE = 1e-12


def healed(S: np.ndarray, pins: Pins, d: np.ndarray, keep_within: float = 0.0) -> np.ndarray:
    """A copy of the speed points with every pinned point's distance set to
    its keyframe's ``d`` (``d`` in pin order); a stored distance within
    ``keep_within`` of it is kept (loading uses :data:`HEAL_TOLERANCE`)."""
    S = np.array(S, dtype=np.float64)
    if pins:
        j = np.array([p.point for p in pins])
        d = np.asarray(d, dtype=np.float64)
        stale = np.abs(S[j, 1] - d) > keep_within
        S[j[stale], 1] = d[stale]
    return S


def segments_of_points(points: Iterable[int], m: int) -> list[int]:
    """Speed segments whose shape depends on any of the given control points
    (segment ``k`` uses ``S[k..k+3]``), sorted."""
    ks: set[int] = set()
    for j in points:
        ks.update(range(max(j - 3, 0), min(j + 1, m - 3)))
    return sorted(ks)


# -- index bookkeeping -----------------------------------------------------------------------


def after_keyframe_insert(pins: Pins, index: int) -> Pins:
    """Pins once a keyframe was inserted at control-point index ``index``."""
    return tuple(Pin(p.keyframe + (p.keyframe >= index), p.point) for p in pins)


def after_keyframe_remove(pins: Pins, index: int, n_after: int) -> tuple[Pins, int]:
    """Pins once control point ``index`` was removed (``n_after`` control
    points remain): its pin goes, later indices shift down, and a pinned
    keyframe that is now the first or last one loses its pin.  Returns the
    pins and how many were removed."""
    kept = []
    for p in pins:
        if p.keyframe == index:
            continue
        i = p.keyframe - (p.keyframe > index)
        if 2 <= i <= n_after - 3:
            kept.append(Pin(i, p.point))
    return tuple(kept), len(pins) - len(kept)


def after_point_insert(pins: Pins, index: int) -> Pins:
    """Pins once a speed point was inserted at index ``index``."""
    return tuple(Pin(p.keyframe, p.point + (p.point >= index)) for p in pins)


def after_point_remove(pins: Pins, index: int) -> tuple[Pins, int]:
    """Pins once speed point ``index`` was removed; returns (pins, removed)."""
    kept = tuple(Pin(p.keyframe, p.point - (p.point > index)) for p in pins if p.point != index)
    return kept, len(pins) - len(kept)


def pin_of_keyframe(pins: Pins, i: int) -> int | None:
    """Position in ``pins`` of the pin on keyframe ``P[i]``, or None."""
    for k, p in enumerate(pins):
        if p.keyframe == i:
            return k
    return None


def pin_of_point(pins: Pins, j: int) -> int | None:
    """Position in ``pins`` of the pin on speed point ``S[j]``, or None."""
    for k, p in enumerate(pins):
        if p.point == j:
            return k
    return None


# -- rules ------------------------------------------------------------------------------------------


_KEYFRAME_FIXED = ("the first and last keyframes (and the virtual ones) cannot be pinned: "
                   "distance 0 and 1 are held by the fixed points")
_POINT_FIXED = "the fixed points (0, 0), (1, 1) and the virtual points cannot be pinned"


def _index_text(value: int) -> str:
    """An index for a message: as written when short, else in short float
    form (``1e+300``, which is how a file may have written it), never a
    301-digit integer."""
    if abs(value) < 10**16:
        return str(value)
    try:
        return repr(float(value))
    except OverflowError:
        return f"an integer of {len(str(abs(value))) if abs(value).bit_length() < 14000 else 'thousands of'} digits"


def _index_problem(out: list[Problem], where: str, value: int, size: int, seen: dict[int, int], k: int,
                   noun: str, fixed: str) -> None:
    """Pin ``k``'s keyframe or point index ``value`` (of ``size``): one that
    does not exist, cannot be pinned (``fixed`` says why) or is pinned
    already goes into ``out``; a good one into ``seen``."""
    if not 2 <= value <= size - 3:
        what = f"there is no such {noun}" if not 0 <= value < size else fixed
        out.append(Problem(where, f"{_index_text(value)}: {what} (pinnable: 2 .. {size - 3})"))
    elif value in seen:
        out.append(Problem(where, f"{noun} {value} is already pinned by speed.pins[{seen[value]}]"))
    else:
        seen[value] = k


def structure_problems(pins: Sequence[Pin], n: int, m: int, path_length: float,
                       locations: Sequence[str] | None = None) -> list[Problem]:
    """Every index rule of the pins (not the curve's validity).  ``pins`` in
    file order; ``locations[k]`` names pin ``k`` (default ``speed.pins[k]``);
    ``n`` path control points, ``m`` speed points."""
    loc = list(locations) if locations is not None else [f"speed.pins[{k}]" for k in range(len(pins))]
    out: list[Problem] = []
    if pins and not path_length > 0.0:
        return [Problem(loc[0], "a path of length 0 cannot hold pins (every keyframe is at distance 0)")]
    seen_i: dict[int, int] = {}
    seen_j: dict[int, int] = {}
    for k, p in enumerate(pins):
        _index_problem(out, f"{loc[k]}.keyframe", p.keyframe, n, seen_i, k, "keyframe", _KEYFRAME_FIXED)
        _index_problem(out, f"{loc[k]}.point", p.point, m, seen_j, k, "point", _POINT_FIXED)
    if out:
        return out
    order = sorted(range(len(pins)), key=lambda k: pins[k].keyframe)
    for a, b in zip(order, order[1:]):
        if pins[b].point <= pins[a].point:
            out.append(Problem(loc[b], f"keyframe {pins[b].keyframe} comes after keyframe {pins[a].keyframe} "
                                       f"but its point {pins[b].point} is not after point {pins[a].point} "
                                       f"(pins must keep the keyframes' order in time)"))
    return out


def equal_distance_problems(pins: Sequence[Pin], d: np.ndarray,
                            locations: Sequence[str] | None = None) -> list[Problem]:
    """Two pins whose keyframes sit at the same distance (a zero-length
    stretch of path between them) cannot both hold: the object would have
    to be at two times in one place without moving."""
    loc = list(locations) if locations is not None else [f"speed.pins[{k}]" for k in range(len(pins))]
    out = []
    order = sorted(range(len(pins)), key=lambda k: pins[k].keyframe)
    for a, b in zip(order, order[1:]):
        if not d[b] > d[a]:
            out.append(Problem(loc[b], f"keyframes {pins[a].keyframe} and {pins[b].keyframe} are at the same "
                                       f"distance (the path between them has length 0), so they cannot both "
                                       f"be pinned (pinned by speed.pins[{a}] and this pin)"))
    return out


def pin_reason(pins: Pins, k: int, why: str, S: np.ndarray | None = None) -> str:
    """A refusal naming pin ``k`` (its position in sorted order) as a person
    sees it: by its keyframe's number and, with the speed points ``S``, its
    time (JSON locations such as ``speed.pins[k]`` are for file messages)."""
    p = pins[k]
    at = f" at t = {float(S[p.point, 0]):.4g}" if S is not None and 0 <= p.point < len(S) else ""
    return f"the pin of keyframe {p.keyframe}{at} would not hold: {why}"
