"""Segment lengths against an independent reference.

The other length tests compare the lengths-only fit (``build_lengths``,
the one a group drag uses) with the rows' lengths: two fits of the same
adaptive family, which a near-cusp could fool alike.  Here both are checked
against a reference that shares nothing with them: each segment is cut at
the stationary points of its speed (roots of the cubic d|C'|^2/du, so every
dip of the speed, a cusp's included, sits at a cut), every piece is graded
geometrically towards both ends (pieces down to 2^-54 of it: any dip width
is resolved) and integrated by 20-point Gauss-Legendre.  The reference
checks itself: at two resolutions it agrees to far below the tolerance.
"""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kfeditor.core.curves import arc_rows as ar
from kfeditor.core.curves import catmull_rom as cr
from tests.tolerances import ARC_ROW, REAL_ROOT_IMAG

XG, WG = np.polynomial.legendre.leggauss(20)
GRADE = 2.0 ** -np.arange(1, 55)


def reference_lengths(C: np.ndarray, uniform: int = 64) -> np.ndarray:
    out = np.empty(len(C))
    for s, c in enumerate(C):
        d1, d2, d3 = c[1], 2.0 * c[2], 3.0 * c[3]            # C'(u) = d1 + d2 u + d3 u^2
        sq = sum(np.polymul([d3[j], d2[j], d1[j]], [d3[j], d2[j], d1[j]]) for j in range(2))
        dq = np.polyder(sq)
        roots = np.roots(dq) if np.any(dq != 0) else np.zeros(0)
        roots = np.sort(roots[np.abs(roots.imag) < REAL_ROOT_IMAG].real)
        cuts = np.concatenate([[0.0], roots[(roots > 0) & (roots < 1)], [1.0]])
        total = 0.0
        for a, b in zip(cuts[:-1], cuts[1:]):
            e = np.unique(np.concatenate([np.linspace(a, b, uniform + 1), a + (b - a) * GRADE, b - (b - a) * GRADE]))
            lo, hi = e[:-1], e[1:]
            u = (lo + hi)[:, None] / 2 + (hi - lo)[:, None] / 2 * XG[None, :]
            v = d1 + u[..., None] * (d2 + u[..., None] * d3)
            total += float(((hi - lo)[:, None] / 2 * WG[None, :] * np.sqrt((v * v).sum(-1))).sum())
        out[s] = total
    return out


def _check(P: np.ndarray, alpha: float) -> tuple[float, float]:
    """Worst errors of the lengths-only fit and of the rows, in tolerances."""
    C = cr.segment_coefficients(P, alpha)
    ref = reference_lengths(C)
    assert np.all(np.isfinite(ref))
    tol = ARC_ROW * max(float(ref.sum()), 1e-300)
    assert np.abs(reference_lengths(C, 128) - ref).max() <= 1e-3 * tol      # the reference has converged
    segs = np.arange(len(C))
    lengths = ar.build_lengths(C, segs, tol)
    rows, _ = ar.build_rows(C, segs, tol)
    row_lengths = np.bincount(rows["seg"], weights=rows["length"], minlength=len(C))
    return float(np.abs(lengths - ref).max() / tol), float(np.abs(row_lengths - ref).max() / tol)


def test_spikes_between_close_neighbours():
    # the drag bench's picture: every 10th keyframe lifted far off neighbours 3 units apart
    t = np.linspace(0, 12 * np.pi, 402)
    P = np.stack([np.linspace(-600, 600, 402), 200 * np.sin(t) + 40 * np.sin(7.3 * t)], axis=1)
    P[np.arange(5, 397, 10)] += (-5.0, 40.0)
    for alpha in (0.0, 0.5, 1.0):
        fit, rows = _check(P, alpha)
        assert fit <= 0.1 and rows <= 0.1, (alpha, fit, rows)


@st.composite
def spiky_paths(draw):
    n = draw(st.integers(6, 40))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    spacing = 10.0 ** draw(st.floats(-3, 1))
    P = np.cumsum(rng.normal(size=(n, 2)) * spacing, axis=0)
    k = draw(st.integers(1, max(1, n // 3)))
    at = rng.integers(1, n - 1, k)
    lift = 10.0 ** draw(st.floats(0, 6)) * spacing                 # spikes up to a million spacings tall
    P[at] += rng.normal(size=(k, 2)) * lift
    if draw(st.booleans()):                                        # exact cusps: a point's neighbours coincide
        j = int(rng.integers(1, n - 1))
        P[j + 1] = P[j - 1]
    if draw(st.booleans()):                                        # near-coincident runs
        j = int(rng.integers(0, n - 2))
        P[j + 1] = P[j] + rng.normal(size=2) * spacing * 1e-7
    return P, draw(st.sampled_from([0.0, 0.5, 1.0]))


@settings(max_examples=40, deadline=None)
@given(spiky_paths())
def test_lengths_are_within_the_tolerance_of_the_reference(case):
    P, alpha = case
    fit, rows = _check(P, alpha)
    assert fit <= 1.0 and rows <= 1.0, (fit, rows)
