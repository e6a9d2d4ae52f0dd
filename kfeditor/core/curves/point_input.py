"""The point an edit is given: its check, and the chord it falls on.

Every coordinate of a scene lies within ``[-COORD_LIMIT, COORD_LIMIT]``;
:func:`_as_point` turns an edit's ``xy`` into a checked ``(2,)`` point (or
None, refused with :data:`BAD_POINT`), and :func:`project_on_chords` finds
the segment an "insert into the nearest segment" goes into.  Shared by
:class:`~kfeditor.core.curves.path.MotionPath`, :class:`~kfeditor.core.timing.speed.SpeedCurve`
and the pinned edits of :mod:`kfeditor.core.editing.timed_edits`.
"""
from __future__ import annotations

import math

import numpy as np

from kfeditor.core.curves import catmull_rom as cr

COORD_LIMIT = 1e7
"""Every coordinate lies within [-1e7, 1e7] (docs/scene-format.md)."""
BAD_POINT = "the point must be finite and within [-1e7, 1e7]"


def _as_point(xy) -> np.ndarray | None:
    try:
        p = np.asarray(xy, dtype=np.float64).reshape(2)
    except (TypeError, ValueError):
        return None
    if not np.all(np.isfinite(p)) or np.any(np.abs(p) > COORD_LIMIT):
        return None
    return p


def project_on_chords(A: np.ndarray, B: np.ndarray, p: np.ndarray) -> tuple[int | None, float]:
    """Project ``p`` on every line ``A[i] B[i]``; keep projections that fall
    inside the segment (parameter in ``[0, 1]``).  Returns the index of the
    closest remaining chord and its distance, or ``(None, inf)``."""
    d = B - A
    # Scaled by each chord's largest component so that tiny chords (1e-170)
    # do not underflow to a zero squared length.
    scale = np.max(np.abs(d), axis=1)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        ds = d / scale[:, None]
        dd = np.einsum("ij,ij->i", ds, ds)
        lam = np.einsum("ij,ij->i", (p - A) / scale[:, None], ds) / dd
    inside = (scale > 0) & (lam >= 0.0) & (lam <= 1.0)
    if not inside.any():
        return None, math.inf
    foot = A + lam[:, None] * d
    dist = cr.norms(foot - p)
    dist[~inside] = np.inf
    i = int(np.argmin(dist))
    return i, float(dist[i])
