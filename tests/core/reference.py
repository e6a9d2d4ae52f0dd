"""Independent reference computations for the core tests: dense composite
Gauss-Legendre quadrature and bisection, written without the code under
test's tables (only the segment polynomials, themselves checked against
the closed-form Catmull-Rom matrix)."""
import numpy as np

from tests.tolerances import REAL_ROOT_IMAG

_X, _W = np.polynomial.legendre.leggauss(16)
_X = (_X + 1) / 2
_W = _W / 2


def seg_speed(C, u):
    u = np.asarray(u, dtype=float)[..., None]
    d = (3 * C[3] * u + 2 * C[2]) * u + C[1]
    return np.hypot(d[..., 0], d[..., 1])


def _kinks(C):
    """Parameters where the speed has a minimum (roots of p'.p''), where a
    cusp makes |p'| non-smooth: the quadrature is split there."""
    b, c, d = C[1], C[2], C[3]
    # p' = b + 2c u + 3d u^2, p'' = 2c + 6d u; p'.p'' as a cubic in u.
    q = np.zeros(4)
    for k in range(2):
        q += np.convolve([3 * d[k], 2 * c[k], b[k]], [6 * d[k], 2 * c[k]])
    if not np.any(q):
        return []
    r = np.roots(np.trim_zeros(q, "f"))
    return sorted(float(x.real) for x in r if abs(x.imag) < REAL_ROOT_IMAG and 0 < x.real < 1)


def arc(C, u0, u1, pieces=256):
    """Arc length of one segment over [u0, u1], composite 16-point GL, split
    at the speed minima."""
    cuts = [u0] + [k for k in _kinks(C) if u0 < k < u1] + [u1]
    if len(cuts) > 2:
        return sum(_arc(C, a, b, pieces) for a, b in zip(cuts[:-1], cuts[1:]))
    return _arc(C, u0, u1, pieces)


def _arc(C, u0, u1, pieces):
    e = np.linspace(u0, u1, pieces + 1)
    h = np.diff(e)
    nodes = e[:-1, None] + h[:, None] * _X
    return float((seg_speed(C, nodes) @ _W * h).sum())


def seg_lengths(C, pieces=256):
    return np.array([arc(C[k], 0.0, 1.0, pieces) for k in range(len(C))])


def _u_at_arclength(C, lengths, s, pieces):
    """(segment, u) at arc length s, by bisection on the dense quadrature."""
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    k = int(np.clip(np.searchsorted(cum, s, "right") - 1, 0, len(C) - 1))
    target = s - cum[k]
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = (lo + hi) / 2
        if arc(C[k], 0.0, mid, pieces) < target:
            lo = mid
        else:
            hi = mid
    return k, (lo + hi) / 2


def point_at_arclength(C, lengths, s, pieces=64):
    """Exact-ish position at arc length s."""
    k, u = _u_at_arclength(C, lengths, s, pieces)
    c = C[k]
    return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]


def tangent_at_arclength(C, lengths, s, pieces=64):
    """``p'(u)`` of the exact cubic at arc length ``s``."""
    k, u = _u_at_arclength(C, lengths, s, pieces)
    c = C[k]
    return (3 * c[3] * u + 2 * c[2]) * u + c[1]


# -- exact rational reference for the speed curve ----------------------------------------
# Independent of the code's formulas: the uniform Catmull-Rom matrix on the
# float control points, in exact arithmetic.  Bisection runs on integers (the
# coefficients are dyadic rationals, so one common power-of-two denominator
# makes every comparison an integer one), much faster than Fraction loops.

from fractions import Fraction  # noqa: E402

_CR2 = [[0, 2, 0, 0], [-1, 0, 1, 0], [2, -5, 4, -1], [-1, 3, -3, 1]]   # 2 x uniform Catmull-Rom


def exact_poly(S, k, j):
    """Exact power coefficients ``[c0, c1, c2, c3]`` (Fractions) of coordinate
    ``j`` (0 time, 1 distance) on segment ``k`` (``S[k+1] -> S[k+2]``)."""
    p = [Fraction(float(S[k + i][j])) for i in range(4)]
    return [sum(Fraction(_CR2[r][i]) * p[i] for i in range(4)) / 2 for r in range(4)]


def ev(c, u):
    """The cubic ``c`` at ``u`` (exact for Fractions)."""
    return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]


def dev(c, u):
    """The derivative of the cubic ``c`` at ``u``."""
    return (3 * c[3] * u + 2 * c[2]) * u + c[1]


def exact_root(c, target, bits=64):
    """The ``u`` in ``[0, 1]`` (a Fraction, to ``2**-bits``) where the
    non-decreasing cubic ``c`` first reaches ``target``: the largest dyadic
    ``u`` with ``c(u) < target``."""
    vals = [Fraction(v) for v in c] + [Fraction(target)]
    den = max(v.denominator for v in vals)            # a power of two: every denominator divides it
    a0, a1, a2, a3, tt = (int(v * den) for v in vals)
    n = bits
    # c(j / 2^n) * den * 2^(3n) = a3 j^3 + a2 j^2 2^n + a1 j 2^2n + a0 2^3n
    s1, s2, s3 = 1 << n, 1 << (2 * n), 1 << (3 * n)
    goal = (tt - a0) * s3
    lo, hi = 0, 1 << n
    while hi - lo > 1:
        j = (lo + hi) >> 1
        if ((a3 * j + a2 * s1) * j + a1 * s2) * j < goal:
            lo = j
        else:
            hi = j
    return Fraction(lo, 1 << n)


def exact_distance(S, t):
    """Exact distance (a Fraction, to the bisection's precision) at the float
    time ``t``, on the segment starting at or before ``t``."""
    T = [Fraction(float(p[0])) for p in S[1:-1]]
    tf = Fraction(float(t))
    k = max([i for i in range(len(T) - 1) if T[i] <= tf], default=0)
    return ev(exact_poly(S, k, 1), exact_root(exact_poly(S, k, 0), tf))
