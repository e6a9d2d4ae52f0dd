"""The ``Curve`` protocol: what the renderer and the exporters may use of a
Catmull-Rom curve, whether it is the motion :class:`~kfeditor.core.curves.path.MotionPath`
or the :class:`~kfeditor.core.timing.speed.SpeedCurve` (like kurbo's ``ParamCurve``:
one capability, written down once, instead of duck typing).

Both curves are control points ``(n, 2)`` whose first and last are virtual,
``n - 3`` cubic segments between them, and a ``revision`` that every edit
increments (caches key on it).  Anything one curve has and the other lacks
(the path's arc length and heading, the speed curve's ``distance``) is not
part of the protocol: code that needs it names the concrete class.
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Curve(Protocol):
    """A revision-stamped chain of cubic segments through control points."""

    revision: int
    """Incremented by every edit; a cache built for another revision is stale."""

    @property
    def points(self) -> np.ndarray:
        """Control points ``(n, 2)`` float64, read-only; ``P[0]`` and ``P[n-1]`` are virtual."""
        ...

    @property
    def n_points(self) -> int:
        """``n``, the number of control points (virtual ones included)."""
        ...

    @property
    def n_segments(self) -> int:
        """Cubic segments ``S`` (``n - 3`` for ``n >= 3``); segment ``k`` runs from ``P[k+1]`` to ``P[k+2]``."""
        ...

    @property
    def coefficients(self) -> np.ndarray:
        """``(S, 4, 2)`` power-basis coefficients: segment ``k`` is ``sum_j C[k, j] u^j``."""
        ...

    def evaluate(self, k: int | np.ndarray, u: float | np.ndarray) -> np.ndarray:
        """Positions on segment(s) ``k`` at parameters ``u`` in ``[0, 1]``; ``(N, 2)``."""
        ...

    def subdivision_counts(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        """Line segments to draw each cubic segment with at ``px_per_unit``; ``(S,)`` int64, each ``1..cap``."""
        ...

    def polyline(self, px_per_unit: float, cap: int = 512) -> np.ndarray:
        """The drawing polyline: segment ``k`` sampled at ``subdivision_counts[k] + 1``
        uniform ``u``, shared end points once; ``(sum(counts) + 1, 2)``."""
        ...
