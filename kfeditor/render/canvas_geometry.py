"""What one canvas draws, as arrays (pure numpy, no GL; tested directly).

A :class:`CanvasGeometry` is the result of one build for a curve at one view
scale: the triangle-strip vertices of every wide line (handles, the curve,
the speed window's box) and the marker instance positions, both relative to
an ``origin`` (float64 here, folded into the projection) so that the float32
VBOs the renderer uploads them into keep their precision far from (0, 0).

Besides the full :func:`build_geometry` there are the two things that make a
keyframe drag cheap on a long path:

* :func:`splice_curve_strip` re-tessellates only the touched segments (every
  run of them, however many: a group drag) and splices them into the kept
  vertex array (bit-identical to a full build);
* :func:`changed_rect` is the framebuffer rectangle an edit can change, so
  the static layer is redrawn only inside it.

Which canvas uses which (the path canvas both, the speed canvas neither) is
decided in :mod:`kfeditor.render.canvas_kinds`.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from kfeditor.core.curves.catmull_rom import visible_polyline
from kfeditor.core.curves.curve import Curve
from kfeditor.core.ranges import concat_ranges
from kfeditor.core.view import Ortho2D
from kfeditor.render.geometry import STRIP_FLOATS, Rect, stroke_strip, topmost_per_cell, touched_segments

Color = tuple[float, ...]
Scale = tuple[float, float]
MAX_RANGE_UPLOADS = 16
"""More spliced runs than this upload the whole strip (one call) instead of one range each."""


@dataclass(frozen=True)
class LineStyle:
    """A wide line's colour and width in pixels."""

    color: Color
    width_px: float


@dataclass
class CanvasGeometry:
    """What one build produced: the two VBOs' contents with their draw ranges,
    plus what the next edit needs to find the vertices and pixels it touches."""

    origin: np.ndarray = field(default_factory=lambda: np.zeros(2))
    # (first vertex, count, colour, width px)
    strips: list[tuple[int, int, Color, float]] = field(default_factory=list)
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, STRIP_FLOATS), np.float32))
    instances: np.ndarray = field(default_factory=lambda: np.zeros((1, 2), np.float32))  # marker centres - origin
    groups: dict[str, tuple[int, int]] = field(default_factory=dict)           # name -> (first instance, count)
    markers_drawn: int = 0            # keyframe markers after de-duplication
    points: np.ndarray | None = None  # (n, 2) control points built from (world)
    alpha: float = 0.0                # the curve's parametrization (an alpha edit moves every segment)
    line: np.ndarray | None = None          # (M, 2) drawn polyline (world), when the curve strip is tracked
    line_starts: np.ndarray | None = None   # (S,) index in ``line`` of each segment's first sample
    line_counts: np.ndarray | None = None   # (S,) samples per segment
    line_vstart: np.ndarray | None = None   # (M + 1,) first strip vertex of each polyline point (None: not spliceable)
    line_first: int = 0                     # vertex index where the curve strip starts (the last strip)
    lines_drawn: int = 0                    # line pieces of the curve's polyline, when ``line`` is not kept
    parts: list["CanvasGeometry"] | None = None   # several objects' builds in one (merge_geometries)

    @property
    def built(self) -> bool:
        """False for the empty geometry a renderer starts with."""
        return self.points is not None


def marker_instances(points: np.ndarray, origin: np.ndarray, scale: Scale, dedup_px: float
                     ) -> tuple[dict[str, tuple[int, int]], int, np.ndarray]:
    """Marker groups ``{"interior": (first, count), "virtual": ...}``, the number
    of interior markers drawn and the ``(I, 2)`` float32 instance array (centres
    relative to ``origin``).  With ``dedup_px > 0`` interior markers closer than
    that many pixels keep only the topmost (see ``topmost_per_cell``)."""
    inner = points[1:-1]
    if len(inner) > 1 and dedup_px > 0:
        inner = topmost_per_cell(inner, dedup_px / np.asarray(scale))
    inst = [("interior", inner), ("virtual", points[[0, -1]])] if len(points) >= 3 else []
    groups, first = {}, 0
    for name, p in inst:
        groups[name] = (first, len(p))
        first += len(p)
    rel = (np.concatenate([p for _, p in inst]) - origin) if inst else np.zeros((1, 2))
    return groups, len(inner), rel.astype(np.float32)


def build_geometry(curve: Curve, scale: Scale, px_per_unit: float, origin: np.ndarray, line: LineStyle,
                   handle: LineStyle, feather_px: float, miter_limit: float, boxes: tuple = (),
                   track_line: bool = False, dedup_px: float = 0.0, alpha: float = 0.0,
                   window: tuple[float, float, float, float] | None = None) -> CanvasGeometry:
    """A full build: the closed ``boxes`` (``(corners (k, 2) world, LineStyle)``)
    first, then (with 3+ control points) the two handle lines from the virtual
    keyframes and the curve's polyline at ``px_per_unit``, then the markers.
    ``track_line`` keeps what :func:`splice_curve_strip` and
    :func:`changed_rect` need (for curves of 4+ points).  ``window`` (a
    world box, at a deep zoom): the polyline is fine only where it may be in
    that box (:func:`~kfeditor.core.curves.catmull_rom.visible_polyline`), and the
    curve strip is not tracked (an edit rebuilds it, which costs what is on
    screen)."""
    geo = CanvasGeometry(origin=np.asarray(origin, np.float64).copy(), alpha=float(alpha))
    o = geo.origin
    pts = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
    strips = []
    for corners, st in boxes:
        corners = np.asarray(corners, np.float64) - o
        strips.append((stroke_strip(corners, scale, st.width_px, feather_px, closed=True), st))
    if len(pts) >= 3:
        for a, c in ((0, 1), (-2, -1)):
            seg = np.array([pts[a], pts[c]]) - o
            strips.append((stroke_strip(seg, scale, handle.width_px, feather_px), handle))
        if window is not None and len(pts) >= 4:
            line_world = visible_polyline(curve.coefficients, scale, window)
            track_line = False
            geo.lines_drawn = max(len(line_world) - 1, 0)
        else:
            line_world = np.asarray(curve.polyline(px_per_unit), dtype=np.float64).reshape(-1, 2)
        if track_line and len(pts) >= 4:
            geo.line = line_world
            geo.line_counts = np.asarray(curve.subdivision_counts(px_per_unit), dtype=np.int64)
            geo.line_starts = np.cumsum(geo.line_counts) - geo.line_counts
        arr, vstart = stroke_strip(line_world - o, scale, line.width_px, feather_px, miter_limit, return_starts=True)
        if geo.line is not None:
            geo.line_vstart = vstart
        strips.append((arr, line))
    data, first = [], 0
    for arr, st in strips:
        if len(arr):
            geo.strips.append((first, len(arr), st.color, st.width_px))
            data.append(arr)
            first += len(arr)
    if geo.strips:
        geo.line_first = geo.strips[-1][0]
    geo.vertices = np.concatenate(data) if data else np.zeros((0, STRIP_FLOATS), np.float32)
    if not (geo.line_vstart is not None and geo.strips and geo.strips[-1][1] == int(geo.line_vstart[-1])):
        geo.line_vstart = None        # the curve strip is not the last one, or cleaning dropped points
    geo.points = pts.copy()
    geo.groups, geo.markers_drawn, geo.instances = marker_instances(pts, o, scale, dedup_px)
    return geo


def merge_geometries(parts: list[CanvasGeometry], origin: np.ndarray) -> CanvasGeometry:
    """Several builds made with the same ``origin`` (one per object, in
    drawing order) as one geometry: their vertices and marker instances
    concatenated (one upload each), each part's ``strips`` and ``groups``
    shifted to index into them and kept in ``parts``, so a renderer draws
    part after part from the same two buffers.  Not spliceable, not
    ``built`` (a later single build starts afresh)."""
    geo = CanvasGeometry(origin=np.asarray(origin, np.float64).copy(), parts=[])
    verts, inst = [], []
    v0 = i0 = 0
    for p in parts:
        q = CanvasGeometry(origin=geo.origin, alpha=p.alpha, markers_drawn=p.markers_drawn)
        q.strips = [(first + v0, count, color, width) for first, count, color, width in p.strips]
        q.groups = {name: (first + i0, count) for name, (first, count) in p.groups.items()}
        geo.parts.append(q)
        verts.append(p.vertices)
        inst.append(p.instances)
        v0 += len(p.vertices)
        i0 += len(p.instances)
        geo.markers_drawn += p.markers_drawn
    if verts:
        geo.vertices = np.concatenate(verts)
        geo.instances = np.concatenate(inst)
    for q in geo.parts:
        q.instances = geo.instances          # (shared: a part's groups index into it)
    return geo


def _runs(segs: np.ndarray, starts: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First and last segment of each run of the sorted touched ``segs``,
    runs closer than four polyline samples apart merged (their re-tessellated
    vertices would overlap: every vertex also depends on its two neighbours)."""
    new_run = np.ones(len(segs), bool)
    if len(segs) > 1:
        gap = starts[segs[1:]] - (starts[segs[:-1]] + counts[segs[:-1]])   # untouched samples between
        new_run[1:] = gap >= 4
    first = np.flatnonzero(new_run)
    last = np.concatenate([first[1:] - 1, [len(segs) - 1]])
    return segs[first], segs[last]


def splice_curve_strip(old: CanvasGeometry, curve: Curve, scale: Scale, px_per_unit: float, line: LineStyle,
                       feather_px: float, miter_limit: float, dedup_px: float = 0.0, alpha: float = 0.0,
                       ) -> tuple[CanvasGeometry, list[tuple[int, np.ndarray]] | None] | None:
    """Interior control points moved, the view scale did not (a drag, also of
    a scattered selection): re-evaluate only the touched segments' polyline
    samples, re-tessellate just those points of the curve strip (all runs of
    touched segments in one ``stroke_strip`` call) and splice them into the
    kept vertex array.  Gives exactly the vertices a full build would.

    Returns ``(geometry, updates)``: ``updates`` lists ``(first vertex,
    vertices)`` ranges to upload when every run kept its vertex count (a few
    runs: upload just those), None when the whole ``geometry.vertices`` must
    be uploaded (one memcpy; the cost was the tessellation, not the bytes).
    Returns ``(old, [])`` when no point moved (a new revision of the same
    points: :meth:`~kfeditor.core.curves.path.MotionPath.settle`).
    Returns None (nothing to splice) when not applicable: other point count
    or alpha, an end or handle involved, duplicate points, an untracked curve
    strip."""
    if not old.built or old.line is None or old.line_vstart is None:
        return None
    P = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
    n = len(P)
    if len(old.points) != n or float(alpha) != old.alpha or n < 8:
        return None
    moved = np.flatnonzero((old.points != P).any(axis=1))
    if len(moved) == 0:
        return old, []          # a new revision of the same points (Path.settle): nothing to draw anew
    if moved.min() < 2 or moved.max() > n - 3:
        return None
    counts = np.asarray(curve.subdivision_counts(px_per_unit), dtype=np.int64)
    S = n - 3
    if len(counts) != S or len(old.line_counts) != S:
        return None
    segs = touched_segments(moved, S)
    others = np.ones(S, bool)
    others[segs] = False
    if not np.array_equal(counts[others], old.line_counts[others]):
        return None
    starts = np.cumsum(counts) - counts
    j0, j1 = _runs(segs, old.line_starts, old.line_counts)
    lo_old = old.line_starts[j0]                       # samples [lo, hi) of each run are new
    hi_old = old.line_starts[j1] + old.line_counts[j1]
    lo, hi = starts[j0], starts[j1] + counts[j1]
    # every run's segments in one evaluation, then the new polyline: kept and fresh pieces in turn
    run_segs = concat_ranges(j0, j1 + 1)
    c = counts[run_segs]
    local = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
    fresh = curve.evaluate(np.repeat(run_segs, c), local / np.repeat(c, c))
    fresh_at = np.concatenate([[0], np.cumsum(hi - lo)])
    keep_from = np.concatenate([[0], hi_old])
    keep_to = np.concatenate([lo_old, [len(old.line)]])
    pieces = [old.line[keep_from[0]:keep_to[0]]]
    for r in range(len(j0)):
        pieces += [fresh[fresh_at[r]:fresh_at[r + 1]], old.line[keep_from[r + 1]:keep_to[r + 1]]]
    polyline = np.concatenate(pieces)
    # Line points k0 .. k1 of a run get new vertices (they or a neighbour
    # moved).  A vertex depends on its point and the two neighbours: the
    # run's window ws .. we-1 adds one point each side (none past an end of
    # the line, where the strip's caps are).  The windows strung together make
    # one stroke; the context points' vertices (joined to the next window) are
    # dropped.
    M = len(polyline)
    k0, k1 = np.maximum(lo - 1, 0), np.minimum(hi, M - 1)
    ws, we = np.maximum(lo - 2, 0), np.minimum(hi + 2, M)
    wlen = we - ws
    wat = np.concatenate([[0], np.cumsum(wlen)])
    widx = np.repeat(ws - wat[:-1], wlen) + np.arange(int(wat[-1]))
    o = old.origin
    sub, st = stroke_strip(polyline[widx] - o, scale, line.width_px, feather_px, miter_limit, return_starts=True)
    if st is None:
        return None
    qa, qb = wat[:-1] + (k0 - ws), wat[:-1] + (k1 - ws) + 1     # the kept points in the windows, [qa, qb)
    vs, f = old.line_vstart, old.line_first
    k0o, k1o = np.maximum(lo_old - 1, 0), np.minimum(hi_old, len(old.line) - 1)
    v0_old, v1_old = vs[k0o], vs[k1o + 1]               # the old vertices of those points
    # Strung together: the kept vertices before run 0, run 0's new ones, the
    # kept ones up to run 1, ... (no Python loop over the runs but the slicing).
    a_new, b_new = st[qa], st[qb]                        # each run's new vertices in ``sub``
    grow = (b_new - a_new) - (v1_old - v0_old)
    shift_after = np.cumsum(grow)
    v0 = v0_old + (shift_after - grow)                  # where each run's vertices now start
    keep_lo = np.concatenate([[0], f + v1_old]).tolist()
    keep_hi = np.concatenate([f + v0_old, [len(old.vertices)]]).tolist()
    pieces = [old.vertices[keep_lo[0]:keep_hi[0]]]
    for a, b, c, d in zip(a_new.tolist(), b_new.tolist(), keep_lo[1:], keep_hi[1:]):
        pieces += [sub[a:b], old.vertices[c:d]]
    # first strip vertex of every line point: kept points shift by the growth before them
    pk_lo, pk_hi = np.concatenate([[0], k1o + 1]), np.concatenate([k0o, [len(vs)]])
    lens = np.empty(2 * len(j0) + 1, dtype=np.int64)
    lens[0::2], lens[1::2] = pk_hi - pk_lo, qb - qa
    at = np.cumsum(lens) - lens
    vstart = np.empty(int(lens.sum()), dtype=vs.dtype)
    vstart[concat_ranges(at[0::2], at[0::2] + lens[0::2])] = (
        vs[concat_ranges(pk_lo, pk_hi)] + np.repeat(np.concatenate([[0], shift_after]), lens[0::2]))
    vstart[concat_ranges(at[1::2], at[1::2] + lens[1::2])] = (
        st[concat_ranges(qa, qb)] + np.repeat(v0 - a_new, lens[1::2]))
    geo = copy.copy(old)
    geo.vertices = np.concatenate(pieces)
    geo.strips = [*old.strips[:-1], (f, len(geo.vertices) - f, *old.strips[-1][2:])]
    geo.line, geo.line_counts, geo.line_starts = polyline, counts, starts
    geo.line_vstart = vstart
    geo.points = P.copy()
    geo.groups, geo.markers_drawn, geo.instances = marker_instances(P, o, scale, dedup_px)
    if np.any(grow != 0) or len(j0) > MAX_RANGE_UPLOADS:
        return geo, None                                # upload everything (one memcpy)
    return geo, [(f + int(v), sub[a:b]) for v, a, b in zip(v0.tolist(), a_new.tolist(), b_new.tolist())]


def changed_rect(old: CanvasGeometry, new: CanvasGeometry, view: Ortho2D, w: int, h: int,
                 marker_pad: float, line_pad: float, handle_pad: float,
                 max_fraction: float = 0.5) -> Rect | None:
    """Framebuffer rectangle ``(x0, y0, x1, y1)`` that holds every pixel the
    edit from ``old`` to ``new`` geometry can change (the union of what every
    moved point can reach: a group drag moves many), or None when a full
    redraw is simpler (other point count, other alpha, an untracked curve
    strip, or the union covers more than ``max_fraction`` of the canvas);
    ``(0, 0, 0, 0)`` when nothing moved.

    Moving ``P[i]`` changes segments ``i-3 .. i`` (each uses four points),
    the handle lines when ``i`` is an end, the marker at ``P[i]`` and, by
    the marker de-duplication, the markers sharing its old or new cell (all
    within ``marker_pad`` pixels of the point); one extra polyline sample on
    each side covers the joins (``line_pad`` / ``handle_pad``: the half width
    of the curve / handle strokes, mitres and antialiasing included)."""
    if not old.built or not new.built:
        return None
    P0, P1 = old.points, new.points
    n = len(P1)
    if len(P0) != n or n < 3 or old.alpha != new.alpha:
        return None
    moved = np.flatnonzero((P0 != P1).any(axis=1))
    if len(moved) == 0:
        return (0, 0, 0, 0)
    S = n - 3
    if S > 0:
        for g in (old, new):
            if g.line is None or g.line_starts is None or len(g.line_starts) != S:
                return None

    def groups():                        # (world points, pad in pixels), the cheap ones first
        yield np.vstack([P0[moved], P1[moved]]), marker_pad
        for a, b in ((0, 1), (n - 2, n - 1)):
            if np.any((moved == a) | (moved == b)):
                yield np.vstack([P0[[a, b]], P1[[a, b]]]), handle_pad
        if S > 0:
            segs = touched_segments(moved, S)
            for g in (old, new):
                lo = np.maximum(g.line_starts[segs] - 1, 0)
                hi = np.minimum(g.line_starts[segs] + g.line_counts[segs] + 2, len(g.line))
                idx = concat_ranges(lo, hi)
                if len(idx):
                    yield g.line[idx], line_pad

    box = None
    for world, pad in groups():
        # The view maps x up and y down monotonically (every rounding step
        # too), so the extremes' images are exactly the images' extremes.
        x, y = world[:, 0], world[:, 1]               # (column by column: numpy's axis=0 min is slow)
        sc = view.world_to_screen(np.array([[x.min(), y.max()], [x.max(), y.min()]]))
        if not np.isfinite(sc).all():
            return None
        fx0, fx1 = sc[:, 0].min() - pad, sc[:, 0].max() + pad
        fy0, fy1 = h - sc[:, 1].max() - pad, h - sc[:, 1].min() + pad
        box = (fx0, fy0, fx1, fy1) if box is None else (min(box[0], fx0), min(box[1], fy0),
                                                         max(box[2], fx1), max(box[3], fy1))
        x0, y0 = max(0, math.floor(box[0])), max(0, math.floor(box[1]))
        x1, y1 = min(w, math.ceil(box[2])), min(h, math.ceil(box[3]))
        if x1 > x0 and y1 > y0 and (x1 - x0) * (y1 - y0) > max_fraction * w * h:
            return None                  # most of the canvas already: a full redraw (the box only grows)
    if x1 <= x0 or y1 <= y0:
        return (0, 0, 0, 0)
    return (x0, y0, x1, y1)
