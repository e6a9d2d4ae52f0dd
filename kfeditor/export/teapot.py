"""A 2D teapot silhouette drawn with a few cubic Bezier outlines.

Local coordinates: y points DOWN (as in Lottie and SVG), the spout points
to +x (the direction of travel when oriented along the path), the body is
two units wide and centred on the origin.  Each piece is a list of closed
contours in Lottie's ``sh`` form: vertices ``v`` with in/out tangents
``i``/``o`` relative to their vertex.  The handle is a ring (two contours,
filled even-odd).

``CENTROID`` is the area centroid of the union of all pieces, used as the
layer anchor so that the rendered object's centroid is the animated
position whatever the rotation (tests find the object by its centroid).
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

BLUE = (0.145, 0.388, 0.922)        # body, spout, handle
DARK_BLUE = (0.094, 0.251, 0.671)   # lid and knob

_K = 0.5522847498307936  # circle arc approximation with 4 cubics


def ellipse(cx: float, cy: float, rx: float, ry: float,
            clockwise: bool = True) -> dict[str, list[tuple[float, float]]]:
    """A closed 4-cubic ellipse contour."""
    v = [(cx + rx, cy), (cx, cy + ry), (cx - rx, cy), (cx, cy - ry)]
    kx, ky = _K * rx, _K * ry
    # tangents for clockwise travel on screen (y down): right -> bottom -> left -> top
    o = [(0, ky), (-kx, 0), (0, -ky), (kx, 0)]
    i = [(0, -ky), (kx, 0), (0, ky), (-kx, 0)]
    if not clockwise:
        v = v[::-1]
        o, i = i[::-1], o[::-1]
    return {"v": v, "i": i, "o": o}


BODY = [{
    "v": [(1.0, 0.0), (0.62, 0.7), (-0.62, 0.7), (-1.0, 0.0), (0.0, -0.64)],
    "i": [(0.0, -0.36), (0.26, 0.0), (0.0, 0.0), (0.0, 0.4), (-0.56, 0.0)],
    "o": [(0.0, 0.4), (0.0, 0.0), (-0.26, 0.0), (0.0, -0.36), (0.56, 0.0)],
}]

SPOUT = [{
    "v": [(0.8, 0.34), (1.66, -0.56), (1.52, -0.68), (0.9, -0.16)],
    "i": [(0.0, 0.0), (-0.22, 0.34), (0.0, 0.0), (0.3, -0.06)],
    "o": [(0.46, 0.02), (0.0, 0.0), (-0.12, 0.28), (0.0, 0.0)],
}]

HANDLE = [ellipse(-1.02, -0.02, 0.44, 0.46), ellipse(-1.02, -0.02, 0.25, 0.28, clockwise=False)]

LID = [{
    "v": [(-0.46, -0.55), (0.46, -0.55), (0.0, -0.9)],
    "i": [(0.0, -0.2), (0.0, 0.0), (0.3, 0.0)],
    "o": [(0.0, 0.0), (0.0, -0.2), (-0.3, 0.0)],
}]

KNOB = [ellipse(0.0, -0.98, 0.12, 0.11)]

# (name, contours, colour, Lottie fill rule: 1 nonzero, 2 even-odd), drawn
# bottom to top; the union of all of them is the silhouette.
PIECES = (
    ("handle", HANDLE, BLUE, 2),
    ("spout", SPOUT, BLUE, 1),
    ("body", BODY, BLUE, 1),
    ("lid", LID, DARK_BLUE, 1),
    ("knob", KNOB, DARK_BLUE, 1),
)

# Area centroid of the union of PIECES (local units), computed once by
# tools/teapot_centroid.py (tests/export/test_lottie.py recomputes it coarsely).
CENTROID = (0.005701022682458826, -0.025637435140778066)


def contour_cubics(contour: dict[str, ArrayLike]) -> np.ndarray:
    """A closed contour as cubic control points ``(V, 4, 2)``."""
    v = np.asarray(contour["v"], dtype=np.float64)
    i = np.asarray(contour["i"], dtype=np.float64)
    o = np.asarray(contour["o"], dtype=np.float64)
    nxt = np.roll(np.arange(len(v)), -1)
    return np.stack([v, v + o, v[nxt] + i[nxt], v[nxt]], axis=1)


def bounds() -> tuple[float, ...]:
    """``(xmin, ymin, xmax, ymax)`` of all control points (contains the
    silhouette, by the convex hull property)."""
    pts = np.concatenate([contour_cubics(c).reshape(-1, 2) for _, cs, _, _ in PIECES for c in cs])
    return tuple(float(x) for x in (*pts.min(axis=0), *pts.max(axis=0)))
