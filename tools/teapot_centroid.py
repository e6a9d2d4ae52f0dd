#!/usr/bin/env python3
"""Compute ``kfeditor.export.teapot.CENTROID``, the area centroid of the 2D
teapot silhouette (the union of its pieces, each with its own fill rule).

    .venv/bin/python tools/teapot_centroid.py [RESOLUTION]   # default 2400

A one-off computation: the package keeps only the constant
(tests/export/test_lottie.py checks it against this at resolution 400,
within 2e-3; the grid estimate itself moves by ~1e-3 between resolutions
400 and 2400, far below a pixel at any composition size).  The centroid is the mean of the cell centres of a grid that
fall inside the silhouette, tested by winding numbers of the flattened
outlines; its error is about cell size squared over the outline length.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from kfeditor.core.curves.bezier import cubic_points  # noqa: E402
from kfeditor.export import teapot  # noqa: E402


def contour_polygon(contour: dict, per_cubic: int = 64) -> np.ndarray:
    """A closed contour flattened to a polygon ``(V * per_cubic, 2)``."""
    c = teapot.contour_cubics(contour)
    u = np.linspace(0.0, 1.0, per_cubic, endpoint=False)
    return cubic_points(c, u).reshape(-1, 2)


def winding(poly: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Winding number of the closed polygon ``poly`` around points ``(x, y)``."""
    b = np.roll(poly, -1, axis=0)
    wind = np.zeros(x.shape, dtype=np.int64)
    for (ax, ay), (bx, by) in zip(poly, b):
        up = (ay <= y) & (by > y)
        down = (by <= y) & (ay > y)
        if not (up.any() or down.any()):
            continue
        cross = (bx - ax) * (y - ay) - (x - ax) * (by - ay)
        wind += np.where(up & (cross > 0), 1, 0) - np.where(down & (cross < 0), 1, 0)
    return wind


def union_mask(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Which points ``(xs, ys)`` (same shape) lie in the silhouette."""
    mask = np.zeros(xs.shape, dtype=bool)
    for _, contours, _, rule in teapot.PIECES:
        wind = sum(winding(contour_polygon(c), xs, ys) for c in contours)
        mask |= (wind % 2 == 1) if rule == 2 else (wind != 0)
    return mask


def union_centroid(resolution: int = 2400) -> tuple[float, float, float]:
    """``(cx, cy, area)`` of the silhouette from a ``resolution``-wide grid
    of cell centres."""
    x0, y0, x1, y1 = teapot.bounds()
    h = (x1 - x0) / resolution
    xs = x0 + h * (np.arange(resolution) + 0.5)
    ys = np.arange(y0 + h / 2, y1, h)
    gx, gy = np.meshgrid(xs, ys)
    m = union_mask(gx, gy)
    return float(gx[m].mean()), float(gy[m].mean()), float(m.sum() * h * h)


def main(argv: list[str]) -> int:
    res = int(argv[0]) if argv else 2400
    cx, cy, area = union_centroid(res)
    print(f"CENTROID = ({cx!r}, {cy!r})  # area {area:.6f}, resolution {res}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
