"""The rows of an arc-length table: position fitted by arc length, segment
by segment, to a stated accuracy.

Each segment is cut into *rows* (pieces ``[ua, ub]`` of its parameter).
For every row the speed ``|p'(u)|`` is sampled at 17 Chebyshev-Lobatto
nodes and integrated spectrally (its 9-node subset bounds the quadrature
error), and the position is fitted as a degree-``DEG`` polynomial of the *local arc
length* ``sigma`` in ``[0, 1]`` through Chebyshev-Lobatto nodes.  A row is
accepted only when, at test points between the nodes,

* the fitted position is within ``tol`` of the exact cubic, and
* the 17-node and 9-node integrals agree within ``tol``;

otherwise it is split in two and tried again (rows near cusps, where the
speed has a kink, get small).  With ``tol = 1e-10 * path_length`` (the
default) positions are accurate to about ``1e-10`` of the path length,
well inside the promised ``1e-6`` (docs/mathematics.md, "Accuracy").

:func:`build_rows` is pure numpy over the segment coefficients; the table
that indexes and queries the rows is :class:`kfeditor.core.curves.arclength.ArcTable`.
"""
from __future__ import annotations

import numpy as np

from kfeditor.core.curves import catmull_rom as cr

DEG = 7                      # polynomial degree of x(sigma), y(sigma) per row
_NODES = (1.0 - np.cos(np.pi * np.arange(DEG + 1) / DEG)) / 2.0         # Chebyshev-Lobatto in [0, 1]
_TESTS = (1.0 - np.cos(np.pi * (np.arange(DEG) + 0.5) / DEG)) / 2.0     # one between each pair of nodes
_NQ = 16                     # speed sampled at _NQ + 1 Chebyshev-Lobatto points per row


def _integration_matrix(n: int, targets: np.ndarray) -> np.ndarray:
    """``W`` with ``W @ f(x) ~= integral_0^target f`` for the degree-``n``
    interpolant of ``f`` at the ``n + 1`` Chebyshev-Lobatto points of [0, 1]
    (spectral integration, exact for polynomials of degree ``n``)."""
    from numpy.polynomial import chebyshev as ch
    x = -np.cos(np.pi * np.arange(n + 1) / n)         # on [-1, 1], the order of _SAMPLE_U
    V = ch.chebvander(x, n)                           # values = V @ coefs
    inv = np.linalg.inv(V)                            # coefs = inv @ values
    W = np.empty((len(targets), n + 1))
    for i in range(n + 1):
        c = ch.chebint(inv[:, i], lbnd=-1.0)          # basis i's antiderivative from -1
        W[:, i] = ch.chebval(2.0 * targets - 1.0, c) / 2.0   # d(tau) = dx / 2
    return W


_SAMPLE_U = (1.0 - np.cos(np.pi * np.arange(_NQ + 1) / _NQ)) / 2.0
_TARGETS = np.concatenate([_NODES, _TESTS])
_W_FINE_T = _integration_matrix(_NQ, _TARGETS)                  # (targets, _NQ+1)
# Every other point of the 17 is the 9-point Chebyshev-Lobatto set: a coarser
# rule for free, whose disagreement bounds the quadrature error.
_W_COARSE_T = np.zeros_like(_W_FINE_T)
_W_COARSE_T[:, ::2] = _integration_matrix(_NQ // 2, _TARGETS)
MAX_DEPTH = 36               # a row is never split below 2**-36 of its segment
DEFAULT_RELATIVE_TOL = 1e-10


def _speed_samples(a: tuple, b: tuple, ua: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Speed ``|p'(u)|`` ``(_NQ+1, R)`` at the rows' 17 sample points, from the
    rows' x and y coefficients 1..3 (hypot-safe: no underflow of the squares
    on tiny paths)."""
    (a1, a2, a3), (b1, b2, b3) = a, b
    u = ua + w * _SAMPLE_U[:, None]
    return cr.norm_xy((3.0 * a3 * u + 2.0 * a2) * u + a1, (3.0 * b3 * u + 2.0 * b2) * u + b1)


def _fit_rows(C: np.ndarray, seg: np.ndarray, ua: np.ndarray, ub: np.ndarray):
    """Fit candidate rows.  Returns ``(length, coef, err)``: row arc length
    ``(R,)``, polynomial coefficients ``(2 * (DEG+1), R)`` in sigma (x
    coefficients then y, lowest degree first), the coefficients
    ``(DEG+1, R)`` of the segment parameter u(sigma), and the error
    estimate ``(R,)`` in scene units.

    Arc lengths come from the speed sampled at 17 Chebyshev-Lobatto points
    of the row, integrated spectrally; the 9-point rule on every other
    sample bounds the quadrature error.  The error estimate is the larger
    of that bound and the misfit against the exact cubic at a test point
    between every pair of nodes.

    Arrays are laid out point-major, ``(points, R)``, so every step is a
    contiguous vector operation over the rows.
    """
    a0, a1, a2, a3 = (np.ascontiguousarray(C[seg, j, 0]) for j in range(4))
    b0, b1, b2, b3 = (np.ascontiguousarray(C[seg, j, 1]) for j in range(4))
    w = ub - ua
    sp = _speed_samples((a1, a2, a3), (b1, b2, b3), ua, w)
    s_all = (_W_FINE_T @ sp) * w                         # arc length ua -> nodes, tests
    quad_err = np.abs(s_all - (_W_COARSE_T @ sp) * w).max(axis=0)
    n = DEG + 1
    s_nodes = s_all[:n]
    s_nodes[0] = 0.0
    length = s_nodes[-1].copy()
    safe = np.where(length > 0, length, 1.0)
    sig_nodes = s_nodes / safe
    sig_tests = s_all[n:] / safe
    # Exact positions at the nodes and tests.
    u_pts = ua + w * _TARGETS[:, None]                   # (2 DEG + 1, R)
    px = ((a3 * u_pts + a2) * u_pts + a1) * u_pts + a0
    py = ((b3 * u_pts + b2) * u_pts + b1) * u_pts + b0
    gaps = np.diff(sig_nodes, axis=0).min(axis=0)
    ok_fit = (length > 0) & (gaps > 1e-7)
    xs = np.where(ok_fit, sig_nodes, _NODES[:, None])
    # x(sigma), y(sigma) and u(sigma) through the same nodes (headings come
    # from the exact cubic's derivative at this u, not from the fitted
    # polynomial's), interpolated together.
    xyu = _interpolate_monomial_stack(xs, (px[:n], py[:n], u_pts[:n]))
    coef = np.concatenate([xyu[:, 0], xyu[:, 1]])
    ucoef = xyu[:, 2]
    bad = ~ok_fit
    if bad.any():
        ucoef[:, bad] = 0.0
        ucoef[0, bad] = ua[bad]
        ucoef[1, bad] = w[bad]
        # No length, or nodes squeezed together by a near-zero speed: the
        # straight line between the ends; the error estimate decides.
        coef[:, bad] = 0.0
        coef[0, bad] = px[0, bad]
        coef[1, bad] = px[n - 1, bad] - px[0, bad]
        coef[n, bad] = py[0, bad]
        coef[n + 1, bad] = py[n - 1, bad] - py[0, bad]
    ex = _horner(coef[:n], sig_tests) - px[n:]
    ey = _horner(coef[n:], sig_tests) - py[n:]
    err = np.maximum(cr.norm_xy(ex, ey).max(axis=0), quad_err)
    err = np.where(np.isfinite(err), err, np.inf)
    return length, coef, ucoef, err


FIT_CHUNK = 8192
"""Candidate rows fitted per :func:`_fit_rows` call: a split level of a group
move can hold 50,000 rows, whose ``(17, R)`` work arrays would not stay in
cache (about 20% slower).  Chunks are balanced, so none is small enough to
take the few-rows solve of :func:`_interpolate_monomial`."""


def _fit_in_chunks(fit, C: np.ndarray, seg: np.ndarray, ua: np.ndarray, ub: np.ndarray) -> tuple:
    """``fit`` (:func:`_fit_rows` or :func:`_fit_lengths`) over at most about
    :data:`FIT_CHUNK` rows at a time, its outputs joined along the rows."""
    R = len(seg)
    if R <= FIT_CHUNK:
        return fit(C, seg, ua, ub)
    step = -(-R // -(-R // FIT_CHUNK))
    parts = [fit(C, seg[i:i + step], ua[i:i + step], ub[i:i + step]) for i in range(0, R, step)]
    return tuple(np.concatenate([q[j] for q in parts], axis=-1) for j in range(len(parts[0])))


def _row_order(rank: np.ndarray, ua: np.ndarray, n_segments: int) -> np.ndarray:
    """The order that sorts rows by (segment rank, ua): one float key, the
    rank plus ua, exact while the rank needs at most 16 bits (16 + a dyadic
    ua of at most MAX_DEPTH bits fits a double; distinct rows have distinct
    keys), else a two-key sort."""
    if n_segments <= 1 << 16:
        return np.argsort(rank + ua, kind="stable")
    return np.lexsort((ua, rank))


def _horner(coef: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Evaluate ``(D+1, R)`` monomial coefficients at ``x`` ``(Q, R)``."""
    acc = np.broadcast_to(coef[-1], x.shape).copy()
    for j in range(len(coef) - 2, -1, -1):
        acc *= x
        acc += coef[j]
    return acc


def _interpolate_monomial_stack(x: np.ndarray, ys: tuple[np.ndarray, ...]) -> np.ndarray:
    """:func:`_interpolate_monomial` of several value sets ``ys`` (each
    ``(D+1, R)``) through the same nodes ``x``, as ``(D+1, len(ys), R)``:
    the node differences are formed once for all of them, and every
    element goes through exactly the operations of a separate call."""
    n, R = x.shape
    if R <= 48:
        return np.stack([_interpolate_monomial(x, y) for y in ys], axis=1)
    dd = np.stack(ys, axis=1)                     # (n, m, R)
    for level in range(1, n):
        for i in range(n - 1, level - 1, -1):
            dd[i] -= dd[i - 1]
            dd[i] /= x[i] - x[i - level]
    neg = -x
    coef = np.zeros_like(dd)
    coef[0] = dd[n - 1]
    for k in range(n - 2, -1, -1):
        nk = neg[k]
        for j in range(n - 1 - k, 0, -1):
            coef[j] *= nk
            coef[j] += coef[j - 1]
        coef[0] *= nk
        coef[0] += dd[k]
    return coef


def _interpolate_monomial(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Interpolating polynomials through ``(x[j, r], y[j, r])`` for all rows
    ``r`` at once: Newton divided differences, expanded to monomial
    coefficients ``(D+1, R)`` (lowest degree first).  ``x`` strictly
    increasing along axis 0."""
    n = len(x)
    if x.shape[1] <= 48:
        # Few rows (an edit's rebuild): one batched solve beats n^2 tiny
        # vector operations.
        V = x.T[:, :, None] ** np.arange(n)
        return np.linalg.solve(V, y.T[:, :, None])[:, :, 0].T
    dd = y.copy()
    for level in range(1, n):
        for i in range(n - 1, level - 1, -1):
            dd[i] -= dd[i - 1]
            dd[i] /= x[i] - x[i - level]
    # p = dd0 + (x - x0)(dd1 + (x - x1)(dd2 + ...)), expanded from the inside.
    coef = np.zeros_like(y)
    coef[0] = dd[n - 1]
    for k in range(n - 2, -1, -1):
        xk = x[k]
        for j in range(n - 1 - k, 0, -1):
            coef[j] *= -xk
            coef[j] += coef[j - 1]
        coef[0] *= -xk
        coef[0] += dd[k]
    return coef


BUILD_CHUNK = 8192
"""Segments fitted at once: the fit's work arrays (about 20 floats per
sample point and row) then stay a few tens of MB however long the path is,
instead of ~5 KB per keyframe for the whole path at once."""


def _build_in_chunks(C: np.ndarray, segments: np.ndarray, tol: float | None, rel_tol: float):
    """:func:`build_rows` for many segments, :data:`BUILD_CHUNK` at a time,
    with the tolerance and noise floor of the whole set (as one call)."""
    scale = float(np.abs(C[segments]).max())
    parts = [segments[i:i + BUILD_CHUNK] for i in range(0, len(segments), BUILD_CHUNK)]
    if tol is None:
        lengths = np.concatenate([_fit_rows(C, p, np.zeros(len(p)), np.ones(len(p)))[0] for p in parts])
        total = float(lengths.sum())
        tol = rel_tol * total if total > 0 else 0.0
    built = [build_rows(C, p, tol, rel_tol, _scale=scale)[0] for p in parts]
    rows = {k: np.concatenate([b[k] for b in built], axis=-1) for k in built[0]}
    rows["coef"] = np.ascontiguousarray(rows["coef"])
    rows["ucoef"] = np.ascontiguousarray(rows["ucoef"])
    return rows, float(tol or 0.0)


def _split(seg: np.ndarray, ua: np.ndarray, ub: np.ndarray, err: np.ndarray, rej: np.ndarray, tol: float,
           depth: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The next level's candidate rows: the rejected rows ``rej``, each cut
    into equal pieces.  The error shrinks like h**(DEG+1): a failing row is
    split into as many pieces as that predicts (a power of two, at least 2)
    at once instead of being halved level by level."""
    ratio = np.where(np.isfinite(err[rej]), err[rej] / tol, 2.0 ** (DEG + 1))
    levels = np.clip(np.ceil(np.log2(np.maximum(ratio, 2.0)) / (DEG + 1)), 1, 4).astype(np.int64)
    levels = np.minimum(levels, MAX_DEPTH - depth)
    pieces = 2 ** np.maximum(levels, 1)
    seg_r, ua_r, w_r = seg[rej], ua[rej], (ub[rej] - ua[rej]) / pieces
    idx = np.repeat(np.arange(len(seg_r)), pieces)
    j = np.arange(len(idx)) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    ua_new = ua_r[idx] + j * w_r[idx]
    ub_new = np.where(j == pieces[idx] - 1, ub[rej][idx], ua_new + w_r[idx])
    return seg_r[idx], ua_new, ub_new, depth + (int(levels.max()) if len(levels) else 1)


# Chebyshev coefficients of the 17 speed samples (values -> coefficients),
# their last four rows: how much of the speed the samples do not resolve.
_CHEB_TAIL = np.linalg.inv(np.polynomial.chebyshev.chebvander(-np.cos(np.pi * np.arange(_NQ + 1) / _NQ), _NQ))[-4:]
TAIL_FACTOR = 10.0
"""A length-only row is accepted when ``TAIL_FACTOR`` times the size of its
speed samples' last Chebyshev coefficients (times the row's width) is
within the tolerance, as well as the 17- and 9-point rules' difference:
that difference alone is fooled near a near-cusp, where both rules miss
the same narrow dip of the speed (2e-4 off on one segment of a test
path, against 1.5e-8 with this test; tests/core/test_deferred_rows.py)."""


_LENGTH_ROWS = np.vstack([_W_FINE_T[DEG], _W_COARSE_T[DEG], _CHEB_TAIL])


def _fit_lengths(C: np.ndarray, seg: np.ndarray, ua: np.ndarray, ub: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Arc length of candidate rows and its error estimate, without the
    position fit of :func:`_fit_rows` (same 17-point spectral rule)."""
    w = ub - ua
    sp = _speed_samples(tuple(np.ascontiguousarray(C[seg, j, 0]) for j in (1, 2, 3)),
                        tuple(np.ascontiguousarray(C[seg, j, 1]) for j in (1, 2, 3)), ua, w)
    m = _LENGTH_ROWS @ sp                     # fine and coarse integrals, tail coefficients
    length = m[0] * w
    err = np.maximum(np.abs(m[0] - m[1]) * w, (TAIL_FACTOR * np.abs(m[2:]).max(axis=0)) * w)
    return length, np.where(np.isfinite(err), err, np.inf)


def build_lengths(C: np.ndarray, segments: np.ndarray, tol: float, *, _scale: float | None = None) -> np.ndarray:
    """Arc lengths of the given (sorted) segments to about ``tol`` each, by
    the rows' adaptive splitting without their position fit (about a third
    of the work of :func:`build_rows`).  Each length is summed over its
    pieces in order of ``ua``, so it depends on that segment alone."""
    segments = np.asarray(segments, dtype=np.int64)
    if len(segments) == 0:
        return np.zeros(0)
    seg, ua, ub = segments.copy(), np.zeros(len(segments)), np.ones(len(segments))
    scale = _scale if _scale is not None else float(np.abs(C[segments]).max())
    limit = max(tol, 64 * np.finfo(float).eps * max(scale, 1e-300))
    depth = 0
    parts = {"rank": [], "ua": [], "length": []}
    while len(seg):
        length, err = _fit_in_chunks(_fit_lengths, C, seg, ua, ub)
        accept = (err <= limit) | (depth >= MAX_DEPTH)
        parts["rank"].append(np.searchsorted(segments, seg[accept]))
        parts["ua"].append(ua[accept])
        parts["length"].append(length[accept])
        rej = ~accept
        if not rej.any():
            break
        seg, ua, ub, depth = _split(seg, ua, ub, err, rej, limit, depth)
    rank, ua, length = (np.concatenate(parts[k]) for k in ("rank", "ua", "length"))
    order = _row_order(rank, ua, len(segments))        # summed in order of ua within each segment
    return np.bincount(rank[order], weights=length[order], minlength=len(segments))


def build_rows(C: np.ndarray, segments: np.ndarray, tol: float | None, rel_tol: float = DEFAULT_RELATIVE_TOL,
               *, _scale: float | None = None) -> tuple[dict[str, np.ndarray], float]:
    """Adaptive rows for the given segments (sorted segment indices).

    ``tol``: absolute position tolerance in scene units, or None to derive
    it as ``rel_tol`` times the total length of these segments.  Returns a
    dict of row arrays sorted by (segment, ua) and the tolerance used.
    More than :data:`BUILD_CHUNK` segments are built in chunks (bounded
    memory).
    """
    segments = np.asarray(segments, dtype=np.int64)
    if len(segments) > BUILD_CHUNK:
        return _build_in_chunks(C, segments, tol, rel_tol)
    seg = segments.copy()
    ua = np.zeros(len(seg))
    ub = np.ones(len(seg))
    depth = 0
    done = {k: [] for k in ("seg", "ua", "ub", "length", "coef", "ucoef")}
    if _scale is not None:
        scale = _scale
    else:
        scale = float(np.abs(C[segments]).max()) if len(segments) else 1.0
    while len(seg):
        length, coef, ucoef, err = _fit_in_chunks(_fit_rows, C, seg, ua, ub)
        if tol is None:
            total = float(length.sum())
            tol = rel_tol * total if total > 0 else 0.0
        # Below this, differences are floating-point noise of the coordinates.
        floor = 64 * np.finfo(float).eps * max(scale, 1e-300)
        accept = (err <= max(tol, floor)) | (depth >= MAX_DEPTH)
        for key, arr in (("seg", seg), ("ua", ua), ("ub", ub), ("length", length)):
            done[key].append(arr[accept])
        n = DEG + 1
        # Positions as complex numbers x + iy: one gather and one multiply-add
        # per coefficient evaluates both coordinates (about 25% faster).
        done["coef"].append(coef[:n, accept] + 1j * coef[n:, accept])
        done["ucoef"].append(ucoef[:, accept])
        rej = ~accept
        if not rej.any():
            break
        seg, ua, ub, depth = _split(seg, ua, ub, err, rej, max(tol, floor), depth)
    empty = {"coef": (DEG + 1, 0), "ucoef": (DEG + 1, 0)}
    rows = {k: np.concatenate(v, axis=-1) if v else np.zeros(empty.get(k, 0), dtype=complex if k == "coef" else float)
            for k, v in done.items()}
    order = _row_order(np.searchsorted(segments, rows["seg"]), rows["ua"], len(segments))
    rows = {k: np.take(v, order, axis=-1) for k, v in rows.items()}    # take: C-contiguous, fast
    return rows, float(tol or 0.0)

