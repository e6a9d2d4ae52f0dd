"""Independent Catmull-Rom evaluation for the export tests.

Two formulations written from the textbook, separately from the core:

* ``barry_goldman(P0, P1, P2, P3, alpha, u)`` the pyramid (Barry & Goldman)
  with knots ``t_{i+1} = t_i + |P_{i+1} - P_i|^alpha`` evaluated at
  ``t = t1 + u (t2 - t1)``;
* ``hermite_bezier(P0, P1, P2, P3, alpha)`` the Bezier controls from the
  Hermite form with non-uniform tangents (the formula in the brief).

They agree for non-degenerate input (tested), and either is compared with
``MotionPath.bezier_segments()`` / ``MotionPath.evaluate``.
"""
from __future__ import annotations

import numpy as np


def knots(P, alpha):
    d = np.linalg.norm(np.diff(np.asarray(P, dtype=np.float64), axis=0), axis=1)
    return d ** alpha if alpha > 0 else np.ones_like(d)


def barry_goldman(P0, P1, P2, P3, alpha, u):
    P = np.array([P0, P1, P2, P3], dtype=np.float64)
    d = knots(P, alpha)
    t0, t1, t2, t3 = 0.0, d[0], d[0] + d[1], d[0] + d[1] + d[2]
    t = (t1 + np.asarray(u, dtype=np.float64)[:, None] * (t2 - t1))

    def lerp(A, B, ta, tb):
        return ((tb - t) * A + (t - ta) * B) / (tb - ta)

    A1 = lerp(P[0], P[1], t0, t1)
    A2 = lerp(P[1], P[2], t1, t2)
    A3 = lerp(P[2], P[3], t2, t3)
    B1 = lerp(A1, A2, t0, t2)
    B2 = lerp(A2, A3, t1, t3)
    return lerp(B1, B2, t1, t2)


def hermite_bezier(P0, P1, P2, P3, alpha):
    P0, P1, P2, P3 = (np.asarray(p, dtype=np.float64) for p in (P0, P1, P2, P3))
    d0, d1, d2 = knots([P0, P1, P2, P3], alpha)
    m1 = (P1 - P0) / d0 - (P2 - P0) / (d0 + d1) + (P2 - P1) / d1
    m2 = (P2 - P1) / d1 - (P3 - P1) / (d1 + d2) + (P3 - P2) / d2
    return np.array([P1, P1 + m1 * d1 / 3.0, P2 - m2 * d1 / 3.0, P2])


def reference_beziers(points, alpha):
    P = np.asarray(points, dtype=np.float64)
    return np.array([hermite_bezier(*P[k:k + 4], alpha) for k in range(len(P) - 3)]).reshape(-1, 4, 2)


def bezier_eval(ctrl, u):
    """One cubic ``(4, 2)`` at ``u (M,)`` by de Casteljau."""
    u = np.asarray(u, dtype=np.float64)[:, None]
    a, b, c, d = (np.asarray(p, dtype=np.float64) for p in ctrl)
    ab, bc, cd = a + u * (b - a), b + u * (c - b), c + u * (d - c)
    abc, bcd = ab + u * (bc - ab), bc + u * (cd - bc)
    return abc + u * (bcd - abc)
