"""The animation as Lottie JSON (bodymovin 5.x): one shape layer, the teapot,
moving along the path with the speed curve's timing.

Two motion encodings:

``frames`` (default): one position keyframe per animation frame, frame
``k`` at composition frame ``k`` holding kfeditor's trace position for
``t = k / (N - 1)``, linear interpolation between consecutive frames.
Every integer frame a player shows is exactly the trace (up to float
rounding of the fit transform) in ANY player, whatever the path or speed
curve; between frames (players rendering faster than ``fps``) the object
moves on the chord.  ``--orient`` adds rotation keyframes from the trace
angle the same way (unwrapped, so interpolation never spins the long way
round).  Size grows with the frame count (~120 bytes a frame, ~250 with
``--orient``); refused above ``MAX_FRAME_KEYS`` frames.  Memory does not
grow with the text: the per-frame keys are kept as arrays
(:class:`FrameKeys`, ``build_lottie(..., compact=True)``), the text is
written in blocks (:func:`document_chunks`) and the deviation replay reads
the arrays, ~32 bytes a frame in all.

``bezier``: keys only where a path segment or a speed-curve segment ends
(and every ``BEZIER_PIECE_PX`` px of travel): each piece is the exact
sub-Bezier of the path (spatial tangents) timed by the exact sub-Bezier of
the speed curve (the easing), which is the kfeditor motion exactly IF the
player moves along spatial Beziers at exactly constant speed.  Players
approximate that arc length (rlottie errs by ~0.4 % of a piece's length,
hence the piece limit), so the result is player-dependent (rlottie: under
1 px at 800x600 in the tests).
Size grows with the path and speed-curve complexity, not with the frame
count.  ``--orient`` uses Lottie's auto-orient (``ao``).

Coordinates: scene units, y up, are mapped into the composition (``w x h``
pixels, y down) by a *fit transform*::

    X = w / 2 + scale * (x - cx)        Y = h / 2 - scale * (y - cy)

where ``(cx, cy)`` is the centre of the bounding box of the path (all its
Bezier control points, which contain the curve, and the virtual
keyframes), and ``scale`` (px per scene unit) makes that box fit inside the
composition less a margin of the teapot's radius plus 8 px.  A one-keyframe
path gets ``scale = 1``.  Rotation: Lottie's ``r`` is degrees clockwise on
screen, so ``r = -degrees(angle)``.

The layer's anchor is the silhouette's area centroid, so the animated
position is where the object's centroid is drawn, at any rotation.
"""
from __future__ import annotations

import json
import math
import re
import secrets
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.bezier import bezier_from_coefficients, cubic_value
from kfeditor.core.view import fit_box
from kfeditor.export import teapot
from kfeditor.export.bezier import (
    cubic_derivatives,
    cubic_points,
    params_at_length_fraction,
    path_bounds,
    solve_ease,
    solve_monotone,
    split,
)

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene

LOTTIE_VERSION = "5.7.4"
MAX_FRAME_KEYS = 1_000_000          # one keyframe per frame: keep files sane
MOTIONS = ("frames", "bezier")
BEZIER_PIECE_PX = 64.0              # longest piece of spatial Bezier (rlottie's arc length is approximate)
MARGIN_PX = 8.0

_LINEAR_IN = {"x": [1.0], "y": [1.0]}
_LINEAR_OUT = {"x": [0.0], "y": [0.0]}


@dataclass(frozen=True)
class Fit:
    """Scene units (y up) -> composition pixels (y down)."""

    width: int
    height: int
    scale: float          # px per scene unit (times 2**exp2)
    cx: float             # scene point drawn at the composition centre
    cy: float
    exp2: int = 0         # nonzero only for paths too small for a finite px-per-unit scale

    def to_px(self, xy: ArrayLike) -> np.ndarray:
        p = np.asarray(xy, dtype=np.float64)
        dx, dy = p[..., 0] - self.cx, p[..., 1] - self.cy
        if self.exp2:
            dx, dy = np.ldexp(dx, self.exp2), np.ldexp(dy, self.exp2)
        return np.stack([self.width / 2 + self.scale * dx,
                         self.height / 2 - self.scale * dy], axis=-1)

    def to_scene(self, XY: ArrayLike) -> np.ndarray:
        p = np.asarray(XY, dtype=np.float64)
        dx, dy = (p[..., 0] - self.width / 2) / self.scale, (p[..., 1] - self.height / 2) / self.scale
        if self.exp2:
            dx, dy = np.ldexp(dx, -self.exp2), np.ldexp(dy, -self.exp2)
        return np.stack([self.cx + dx, self.cy - dy], axis=-1)

    def length_px(self, length: float) -> float:
        """A length in scene units as composition px."""
        return self.scale * math.ldexp(float(length), self.exp2)

    def as_dict(self) -> dict:
        if self.exp2:
            return {"width": self.width, "height": self.height, "scale": self.scale,
                    "scale_exp2": self.exp2, "center": [self.cx, self.cy],
                    "x_px": "width/2 + scale*2**scale_exp2*(x - center[0])",
                    "y_px": "height/2 - scale*2**scale_exp2*(y - center[1])"}
        return {"width": self.width, "height": self.height, "scale": self.scale,
                "center": [self.cx, self.cy],
                "x_px": "width/2 + scale*(x - center[0])",
                "y_px": "height/2 - scale*(y - center[1])"}


def shape_scale(width: int, height: int) -> float:
    """Pixels per teapot unit (the body is 2 units wide)."""
    return max(4.0, 0.04 * min(width, height))


def shape_radius_px(shape: str, width: int, height: int) -> float:
    """Largest distance from the anchor to the shape, in px."""
    k = shape_scale(width, height)
    if shape == "dot":
        return k
    x0, y0, x1, y1 = teapot.bounds()
    cx, cy = teapot.CENTROID
    return k * max(math.hypot(x - cx, y - cy) for x in (x0, x1) for y in (y0, y1))


def fit_transform(bounds: Sequence[float], width: int, height: int, margin: float) -> Fit:
    """The fit of ``bounds = (xmin, ymin, xmax, ymax)`` (scene units) into a
    ``width x height`` composition, ``margin`` px on every side.

    A path so small (subnormal coordinates) that its px-per-unit scale would
    overflow gets the scale as ``scale * 2**exp2`` (both finite; the report
    says so); every written number stays finite.  The fit is the view's
    (:func:`kfeditor.core.view.fit_box`) with no floor on the box's sides (a
    side of length 0 leaves the scale to the other one, 1 for a point) and
    no limits on the scale."""
    f = fit_box(bounds, width, height, margin, min_extent=None, scale_limits=None)
    return Fit(int(width), int(height), f.scale[0], f.center[0], f.center[1], f.exp2)


# -- shapes ---------------------------------------------------------------

def _static(v):
    return {"a": 0, "k": v}


def _group(name, contours, colour, rule, k):
    items = []
    for j, c in enumerate(contours):
        items.append({"ty": "sh", "nm": f"{name} outline {j}", "ind": j, "ks": _static({
            "c": True,
            "v": [[k * x, k * y] for x, y in c["v"]],
            "i": [[k * x, k * y] for x, y in c["i"]],
            "o": [[k * x, k * y] for x, y in c["o"]],
        })})
    items.append({"ty": "fl", "nm": f"{name} fill", "c": _static([*colour, 1.0]),
                  "o": _static(100), "r": rule})
    items.append({"ty": "tr", "nm": "transform", "p": _static([0, 0]), "a": _static([0, 0]),
                  "s": _static([100, 100]), "r": _static(0), "o": _static(100),
                  "sk": _static(0), "sa": _static(0)})
    return {"ty": "gr", "nm": name, "np": len(items) - 1, "it": items}


def shape_items(shape: str, k: float) -> tuple[list[dict], tuple[float, float]]:
    """Lottie shape items (top first) and the anchor ``(x, y)`` in layer px."""
    if shape == "dot":
        return [_group("dot", [teapot.ellipse(0.0, 0.0, 1.0, 1.0)], teapot.BLUE, 1, k)], (0.0, 0.0)
    if shape != "teapot":
        raise ValueError(f"unknown shape {shape!r}")
    groups = [_group(n, cs, col, rule, k) for n, cs, col, rule in reversed(teapot.PIECES)]
    cx, cy = teapot.CENTROID
    return groups, (k * cx, k * cy)


# -- motion ---------------------------------------------------------------

class FrameKeys:
    """The key list of a property with one linear keyframe per frame, kept
    as one ``(N, D)`` float64 array instead of N Python dicts (a million
    frames cost 8 bytes a value, not ~1 KB a key).  Key ``f`` is at frame
    ``f`` holding ``values[f]`` followed by ``pad`` zeros (the position's
    ``z``); every key but the last has the linear easing
    ``o = {x: [0], y: [0]}``, ``i = {x: [1], y: [1]}``.

    :meth:`chunks` writes the list's JSON text in blocks, byte for byte what
    ``json.dumps(self.key_dicts(), separators=(",", ":"))`` gives;
    :meth:`key_dicts` is the plain form (for small documents and tests)."""

    def __init__(self, values: np.ndarray, pad: int = 0) -> None:
        v = np.asarray(values, dtype=np.float64)
        if v.ndim != 2 or len(v) < 2:
            raise ValueError("FrameKeys needs an (N, D) array with N >= 2")
        if not np.isfinite(v).all():
            raise ValueError("Out of range float values are not JSON compliant")
        self.values = v
        self.pad = int(pad)

    def __len__(self) -> int:
        return len(self.values)

    def key_dicts(self) -> list[dict]:
        """The keys as Lottie keyframe dicts (what the JSON text holds)."""
        keys = []
        last = len(self.values) - 1
        zeros = [0.0] * self.pad
        for f, row in enumerate(self.values.tolist()):
            key = {"t": f, "s": row + zeros}
            if f != last:
                key["i"] = _LINEAR_IN
                key["o"] = _LINEAR_OUT
            keys.append(key)
        return keys

    def chunks(self, block: int = 4096) -> Iterator[str]:
        """The JSON text of the key list (``[{...},...,{...}]``, compact
        separators) in pieces of ``block`` keys; only one block of values
        is ever turned into Python objects."""
        n = len(self.values)
        tail = ",0.0" * self.pad
        ease = ',"i":{"x":[1.0],"y":[1.0]},"o":{"x":[0.0],"y":[0.0]}}'
        yield "["
        for start in range(0, n, block):
            rows = self.values[start:start + block].tolist()
            parts = []
            for f, row in enumerate(rows, start):
                vals = ",".join([repr(x) for x in row])
                parts.append(f'{{"t":{f},"s":[{vals}{tail}]' + (ease if f != n - 1 else "}"))
            yield ("," if start else "") + ",".join(parts)
        yield "]"


def _frame_keys(values, pad: int = 0):
    """One linear keyframe per frame for ``values (N, D)`` (each key's value
    followed by ``pad`` zeros), as ``{"a": 1, "k": FrameKeys}``.  Constant
    values become a static property."""
    v = np.asarray(values, dtype=np.float64)
    if len(v) == 1 or np.all(v == v[0]):
        return _static([float(x) for x in v[0]] + [0.0] * int(pad))
    return {"a": 1, "k": FrameKeys(v, pad)}


def plain_document(doc: dict) -> dict:
    """``doc`` with every :class:`FrameKeys` key list expanded into keyframe
    dicts (a document ``json.dumps`` can write); ``doc`` is not changed."""
    if isinstance(doc, dict):
        return {k: plain_document(v) for k, v in doc.items()}
    if isinstance(doc, list):
        return [plain_document(v) for v in doc]
    if isinstance(doc, FrameKeys):
        return doc.key_dicts()
    return doc


def document_chunks(doc: dict) -> Iterator[str]:
    """The compact JSON text of a Lottie document (a :func:`build_lottie`
    result, plain or compact) in pieces: the same characters as
    ``json.dumps(plain_document(doc), separators=(",", ":"),
    allow_nan=False)``, with each :class:`FrameKeys` list written a block
    at a time, so the text of a million keys is never whole in memory."""
    lists: dict[str, FrameKeys] = {}
    tag = secrets.token_hex(8)

    def skeleton(node):
        if isinstance(node, dict):
            return {k: skeleton(v) for k, v in node.items()}
        if isinstance(node, list):
            return [skeleton(v) for v in node]
        if isinstance(node, FrameKeys):
            token = f"@kfeditor-frame-keys-{tag}-{len(lists)}@"
            lists[token] = node
            return token
        return node

    text = json.dumps(skeleton(doc), separators=(",", ":"), allow_nan=False)
    if not lists:
        yield text
        return
    pattern = "(" + "|".join(re.escape(json.dumps(t)) for t in lists) + ")"
    for piece in re.split(pattern, text):
        token = piece[1:-1] if piece.startswith('"@kfeditor-frame-keys-') else None
        if token in lists:
            yield from lists[token].chunks()
        elif piece:
            yield piece


def _ease_pieces(q, ua, ub, max_dd, depth=0):
    """Pieces of the speed-curve Bezier ``q`` (time, distance) on
    ``[ua, ub]`` as ``(ta, tb, da, db, x1, y1, x2, y2)`` with the easing
    controls normalized to the piece; split further while an easing
    control's x leaves ``[0, 1]`` (players require it there) or the piece
    covers more than ``max_dd`` of the normalized distance."""
    sub = split(q, ua, ub)
    ta, tb, da, db = sub[0, 0], sub[3, 0], sub[0, 1], sub[3, 1]
    if not tb > ta:
        return []
    x1, x2 = (sub[1, 0] - ta) / (tb - ta), (sub[2, 0] - ta) / (tb - ta)
    bad_ease = not (-1e-12 <= x1 <= 1 + 1e-12 and -1e-12 <= x2 <= 1 + 1e-12)
    if depth < 30 and (bad_ease or db - da > max_dd):
        um = 0.5 * (ua + ub)
        return _ease_pieces(q, ua, um, max_dd, depth + 1) + _ease_pieces(q, um, ub, max_dd, depth + 1)
    if db > da:
        y1, y2 = (sub[1, 1] - da) / (db - da), (sub[2, 1] - da) / (db - da)
    else:
        y1 = y2 = 0.0
    return [(ta, tb, da, db, min(max(x1, 0.0), 1.0), y1, min(max(x2, 0.0), 1.0), y2)]


def _bezier_motion(scene, fit: Fit, max_piece_px: float = BEZIER_PIECE_PX, tail: bool = False):
    """Position keys at the joins of path segments and speed-curve segments
    (and wherever a piece would be longer than ``max_piece_px`` on screen):
    between two keys the object moves along the exact sub-Bezier of one
    path segment (spatial tangents ``to``/``ti``) at the timing of the exact
    sub-Bezier of one speed segment (the easing ``o``/``i``).  For a player
    that moves along spatial Beziers at exact constant speed this is the
    trace at every instant; real players approximate that arc length (the
    error grows with the piece's length, hence ``max_piece_px``).  A piece
    of constant distance (not possible with a valid speed curve, kept for
    robustness) is a hold key.  ``tail`` adds 0.01 px straight
    spatial pieces along the heading before frame 0 (from frame -1) and
    after frame N-1 (to frame N), never shown, because rlottie's
    auto-orient has no direction exactly at the first and last key."""
    path, n = scene.path, int(scene.frames)
    L = float(path.length)
    cum = np.asarray(path.cumulative_lengths, dtype=np.float64)
    seg_len = np.asarray(path.segment_lengths, dtype=np.float64)
    ctrl = np.asarray(path.bezier_segments(), dtype=np.float64)
    Q = bezier_from_coefficients(np.asarray(scene.speed.coefficients, dtype=np.float64))
    joins = cum[1:-1] / L
    max_dd = max_piece_px / fit.length_px(L)
    pieces = []
    for q in Q:
        def y_of(u, q=q):
            return cubic_value(q[:, 1], u)
        us = [0.0] + [solve_monotone(y_of, c) for c in joins[(joins > q[0, 1]) & (joins < q[3, 1])]] + [1.0]
        for ua, ub in zip(us[:-1], us[1:]):
            if ub > ua:
                pieces.extend(_ease_pieces(q, ua, ub, max_dd))

    def locate(d):
        return int(np.clip(np.searchsorted(cum, d * L, side="right") - 1, 0, len(seg_len) - 1))

    keys = []
    start = None
    for ta, _tb, da, db, x1, y1, x2, y2 in pieces:
        i = locate(0.5 * (da + db))
        sa, sb = da * L, db * L
        if seg_len[i] > 0:
            fr = np.clip((np.array([sa, sb]) - cum[i]) / seg_len[i], 0.0, 1.0)
            ua, ub = params_at_length_fraction(ctrl[i], fr)
        else:
            ua = ub = 0.0
        sub = fit.to_px(split(ctrl[i], ua, ub))
        if start is None:
            start = sub[0]
        key = {"t": float(ta * (n - 1)), "s": [float(start[0]), float(start[1]), 0.0]}
        if db > da:
            key.update({"i": {"x": [float(x2)], "y": [float(y2)]}, "o": {"x": [float(x1)], "y": [float(y1)]},
                        "to": [float(sub[1, 0] - start[0]), float(sub[1, 1] - start[1]), 0.0],
                        "ti": [float(sub[2, 0] - sub[3, 0]), float(sub[2, 1] - sub[3, 1]), 0.0]})
        else:
            key["h"] = 1
        keys.append(key)
        start = sub[3]
    last = {"t": float(n - 1), "s": [float(start[0]), float(start[1]), 0.0]}
    keys.append(last)
    if tail:
        heading = -float(scene.angle_at([0.0])[0])
        step = 0.01 * np.array([math.cos(heading), math.sin(heading)])
        first = keys[0]["s"]
        keys.insert(0, {"t": -1.0, "s": [first[0] - float(step[0]), first[1] - float(step[1]), 0.0],
                        "i": {"x": [1.0], "y": [1.0]}, "o": {"x": [0.0], "y": [0.0]},
                        "to": [float(step[0] / 3), float(step[1] / 3), 0.0],
                        "ti": [float(-step[0] / 3), float(-step[1] / 3), 0.0]})
        heading = -float(scene.angle_at([1.0])[0])   # radians on screen (y down)
        step = 0.01 * np.array([math.cos(heading), math.sin(heading)])
        # a (straight) spatial key: players auto-orient along path keys
        last.update({"i": {"x": [1.0], "y": [1.0]}, "o": {"x": [0.0], "y": [0.0]},
                     "to": [float(step[0] / 3), float(step[1] / 3), 0.0],
                     "ti": [float(-step[0] / 3), float(-step[1] / 3), 0.0]})
        keys.append({"t": float(n), "s": [float(start[0] + step[0]), float(start[1] + step[1]), 0.0]})
    return {"a": 1, "k": keys}


HALF_TURN_TIE = 1e-9
"""Radians: a step between consecutive headings within this of a half turn
counts as exactly a half turn (see :func:`unwrap_headings`)."""


def unwrap_headings(angles: np.ndarray) -> np.ndarray:
    """Headings (radians) made continuous for rotation keys: each step from
    one frame to the next is taken as the short way round, in
    ``(-pi + HALF_TURN_TIE, pi + HALF_TURN_TIE]``.  A reversal (a step of a
    half turn, as at a cusp where the path doubles back) therefore always
    turns counter-clockwise in scene coordinates (the angle grows by pi;
    clockwise on screen), however rounding placed the two headings around
    +-pi: the same scene turns the same way on every machine.
    (``np.unwrap`` keeps the sign of a step of exactly +-pi, so ``0 -> pi``
    and ``0 -> -pi``, which differ only in the sign of a zero, would turn
    opposite ways.)"""
    a = np.asarray(angles, dtype=np.float64)
    if a.size < 2:
        return a.copy()
    step = np.diff(a)
    step = np.mod(step + np.pi, 2.0 * np.pi) - np.pi             # [-pi, pi)
    step = np.where(step <= -np.pi + HALF_TURN_TIE, step + 2.0 * np.pi, step)
    out = np.empty_like(a)
    out[0] = a[0]
    np.cumsum(step, out=out[1:])
    out[1:] += a[0]
    return out


FRAME_BLOCK = 1 << 14
"""Frames sampled at a time (bounds the trace's temporaries)."""


def _frame_values(scene, fit: Fit, orient: bool) -> tuple[np.ndarray, np.ndarray | None]:
    """Composition positions ``(N, 2)`` and, with ``orient``, trace headings
    ``(N,)`` (radians) at the frame times, sampled ``FRAME_BLOCK`` frames at
    a time into the two arrays (the same values as one pass)."""
    times = scene.frame_times()
    n = len(times)
    pos = np.empty((n, 2))
    heading = np.empty(n) if orient else None
    for a in range(0, n, FRAME_BLOCK):
        t = times[a:a + FRAME_BLOCK]
        pos[a:a + len(t)] = fit.to_px(scene.sample(t))
        if heading is not None:
            heading[a:a + len(t)] = scene.angle_at(t)
    return pos, heading


def build_lottie(scene: Scene, *, width: int = 800, height: int = 600, orient: bool = False,
                 shape: str = "teapot", name: str = "kfeditor", motion: str = "frames",
                 compact: bool = False) -> tuple[dict, Fit]:
    """The Lottie document (a dict) for ``scene`` and the :class:`Fit` used.

    With ``compact`` the per-frame key lists stay :class:`FrameKeys` arrays
    (write the text with :func:`document_chunks`; :func:`deviation_report`
    and :func:`evaluate_property` read them as they are); otherwise every
    key is a plain dict, ready for ``json.dumps``.

    ``shape`` is ``"teapot"`` (the product) or ``"dot"`` (a disc, for
    tests).  ``motion`` is ``"frames"`` (one key per frame, exact at every
    frame in any player) or ``"bezier"`` (keys only at segment joins, see
    :func:`_bezier_motion`; orientation then uses Lottie's auto-orient).
    An empty path gives a composition with no layers."""
    if motion not in MOTIONS:
        raise ValueError(f"unknown motion encoding {motion!r}")
    frames = int(scene.frames)
    if motion == "frames" and frames > MAX_FRAME_KEYS:
        from kfeditor.core.errors import UsageError
        raise UsageError(f"Lottie export with one keyframe per frame: animation.frames = {frames} "
                         f"is more than {MAX_FRAME_KEYS}; use --motion bezier")
    path = scene.path
    fps = float(scene.fps)
    doc = {"v": LOTTIE_VERSION, "fr": fps, "ip": 0, "op": frames, "w": int(width), "h": int(height),
           "nm": name, "ddd": 0, "assets": [], "layers": [], "markers": [],
           "meta": {"g": "kfeditor"}}
    margin = shape_radius_px(shape, width, height) + MARGIN_PX
    if path.n_points == 0:
        return doc, fit_transform((0, 0, 0, 0), width, height, margin)
    fit = fit_transform(path_bounds(path), width, height, margin)
    k = shape_scale(width, height)
    items, anchor = shape_items(shape, k)
    auto_orient = 0
    if motion == "bezier" and path.length > 0:
        p = _bezier_motion(scene, fit, tail=orient)
        r = _static(0)
        auto_orient = int(orient)
    else:
        pos, heading = _frame_values(scene, fit, orient)
        p = _frame_keys(pos, pad=1)
        if orient:
            rot = unwrap_headings(heading)
            del heading
            np.degrees(rot, out=rot)
            np.negative(rot, out=rot)
            r = _frame_keys(rot[:, None])
        else:
            r = _static(0)
    ks = {"o": _static(100), "r": r, "p": p,
          "a": _static([anchor[0], anchor[1], 0.0]), "s": _static([100, 100, 100])}
    doc["layers"].append({"ddd": 0, "ind": 1, "ty": 4, "nm": shape, "sr": 1, "ks": ks, "ao": auto_orient,
                          "shapes": items, "ip": 0, "op": frames, "st": 0, "bm": 0})
    return (doc if compact else plain_document(doc)), fit


# -- a player-style evaluator ---------------------------------------------

def _ease_value(e, key):
    v = e[key]
    return float(v[0] if isinstance(v, (list, tuple)) else v)


@dataclass(frozen=True)
class _Keys:
    """An animatable property's keys as arrays (what a player reads).
    ``t is None``: key ``j`` at frame ``j`` (a :class:`FrameKeys` list), all
    linear and not spatial (``ease``, ``hold``, ``to``, ``ti`` are then
    ``None``); ``s`` is then the stored values, ``pad`` zeros short."""

    t: np.ndarray | None
    s: np.ndarray
    pad: int = 0
    hold: np.ndarray | None = None
    ease: np.ndarray | None = None
    spatial: np.ndarray | None = None
    to: np.ndarray | None = None
    ti: np.ndarray | None = None


def _read_keys(prop) -> _Keys | np.ndarray:
    """The keys of ``prop`` as a :class:`_Keys`, or the value of a static one."""
    if not prop.get("a"):
        return np.atleast_1d(np.asarray(prop["k"], dtype=np.float64))
    keys = prop["k"]
    if isinstance(keys, FrameKeys):
        return _Keys(None, keys.values, keys.pad)
    K = len(keys)
    t = np.array([float(kf["t"]) for kf in keys])
    s = np.array([np.atleast_1d(np.asarray(kf["s"], dtype=np.float64)) for kf in keys])
    D = s.shape[1]
    hold = np.array([kf.get("h") == 1 for kf in keys])
    ease = np.zeros((K, 4))
    ease[:, 2:] = 1.0
    spatial = np.zeros(K, dtype=bool)
    to = np.zeros((K, 2))
    ti = np.zeros((K, 2))
    for j, kf in enumerate(keys[:-1]):
        if hold[j]:
            continue
        ease[j] = (_ease_value(kf["o"], "x"), _ease_value(kf["o"], "y"),
                   _ease_value(kf["i"], "x"), _ease_value(kf["i"], "y"))
        if D >= 2 and ("to" in kf or "ti" in kf):
            to[j] = np.asarray(kf.get("to", [0.0, 0.0]), dtype=np.float64)[:2]
            ti[j] = np.asarray(kf.get("ti", [0.0, 0.0]), dtype=np.float64)[:2]
            spatial[j] = bool(np.any(to[j] != 0) or np.any(ti[j] != 0))
    return _Keys(t, s, 0, hold, ease, spatial, to, ti)


def evaluate_property(prop: dict, frames: ArrayLike,
                      tangents: bool = False) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Value of an animatable Lottie property at ``frames`` (array of frame
    numbers), as a player computes it: before the first key its value,
    after the last key its value; between keys ``a`` and ``b`` the progress
    ``x = (f - t_a) / (t_b - t_a)`` goes through the easing Bezier
    (``o`` of ``a``, ``i`` of ``a``) unless ``a`` is a hold key
    (``h == 1``); a position with spatial tangents ``to``/``ti`` moves along
    that Bezier at (exact) constant speed, otherwise along the straight line.
    Returns ``(M, D)``; with ``tangents`` also ``(M, 2)`` directions of
    motion (what auto-orient follows), NaN where there is none (static,
    hold, outside the keys).  Written independently of :func:`build_lottie`;
    vectorized over keys (a million frame keys evaluate in seconds).  The
    key list may be plain dicts or a :class:`FrameKeys` array (read as the
    dicts it writes, without making them)."""
    return _evaluate(_read_keys(prop), frames, tangents)


def _evaluate(keys: _Keys | np.ndarray, frames, tangents: bool = False):
    f = np.asarray(frames, dtype=np.float64)
    if not isinstance(keys, _Keys):
        out = np.repeat(keys[None, :], len(f), axis=0)
        return (out, np.full((len(f), 2), np.nan)) if tangents else out
    s, t = keys.s, keys.t
    K, d = s.shape
    D = d + keys.pad
    out = np.zeros((len(f), D))
    tan = np.full((len(f), 2), np.nan)
    if t is None:      # key j at frame j: the key before f is floor(f)
        seg = np.floor(f)
        seg = np.where(seg < 0, -1, np.minimum(seg, K - 1)).astype(np.intp)
    else:
        seg = np.searchsorted(t, f, side="right") - 1
    out[seg < 0, :d] = s[0]
    out[seg >= K - 1, :d] = s[-1]
    inner = np.nonzero((seg >= 0) & (seg < K - 1))[0]
    a = seg[inner]
    if t is None:
        x = (f[inner] - a) / 1.0
        y = x
        out[inner, :d] = s[a] + y[:, None] * (s[a + 1] - s[a])
        if d >= 2:
            tan[inner] = s[a + 1, :2] - s[a, :2]
        tan[~(np.linalg.norm(tan, axis=1) > 0)] = np.nan
        return (out, tan) if tangents else out
    hold, spatial = keys.hold, keys.spatial
    x = (f[inner] - t[a]) / (t[a + 1] - t[a])
    e = keys.ease[a]
    # controls on the diagonal give y == x exactly (linear keys): skip the solve
    y = x.copy()
    curved = (e[:, 0] != e[:, 1]) | (e[:, 2] != e[:, 3])
    if curved.any():
        c = e[curved]
        y[curved] = solve_ease(c[:, 0], c[:, 1], c[:, 2], c[:, 3], x[curved])
    y = np.where(hold[a], 0.0, y)
    out[inner] = s[a] + y[:, None] * (s[a + 1] - s[a])
    if D >= 2:
        moving = ~hold[a]
        tan[inner[moving]] = s[a + 1, :2][moving] - s[a, :2][moving]
    for j in np.unique(a[spatial[a]]):
        rows = np.nonzero(a == j)[0]
        ctrl = np.stack([s[j, :2], s[j, :2] + keys.to[j], s[j + 1, :2] + keys.ti[j], s[j + 1, :2]])
        u = params_at_length_fraction(ctrl, y[rows])
        out[inner[rows], :2] = cubic_points(ctrl[None], u)[0]
        tan[inner[rows]] = cubic_derivatives(ctrl[None], u)[0]
    tan[~(np.linalg.norm(tan, axis=1) > 0)] = np.nan
    return (out, tan) if tangents else out


def deviation_report(doc: dict, fit: Fit, scene: Scene, orient: bool, chunk: int = FRAME_BLOCK) -> dict:
    """Largest distance between the Lottie motion (the written keyframes
    evaluated by :func:`evaluate_property` at every frame ``0 .. N-1``) and
    kfeditor's trace (``scene.sample`` at the frame times), in scene units
    and in composition px; with ``orient`` also the largest angle error
    (rotation keys, or auto-orient's direction of motion where defined).
    Works through the frames in blocks of ``chunk`` (bounded memory); the
    keys are read once, a :class:`FrameKeys` list as its array."""
    frames = int(scene.frames)
    rep = {"format": "kfeditor-lottie-report", "version": 1, "frames": frames,
           "fps": float(scene.fps), "fit": fit.as_dict()}
    if not doc["layers"]:
        rep.update({"encoding": "none", "max_deviation": 0.0, "max_deviation_px": 0.0,
                    "worst_frame": None, "note": "empty path: no object"})
        return rep
    layer = doc["layers"][0]
    ks = layer["ks"]
    pk = ks["p"].get("k", ())
    spatial = not isinstance(pk, FrameKeys) and any("to" in k for k in pk if isinstance(k, dict))
    rep["encoding"] = "spatial Bezier keys at segment joins" if spatial else "one linear keyframe per frame"
    p_keys = _read_keys(ks["p"])
    r_keys = _read_keys(ks["r"]) if orient and not layer.get("ao") else None
    worst_units = worst_px = worst_deg = 0.0
    worst_frame = 0
    undefined = 0
    for start in range(0, frames, chunk):
        f = np.arange(start, min(start + chunk, frames), dtype=np.float64)
        times = f / (frames - 1)
        got, tan = _evaluate(p_keys, f, tangents=True)
        got_px = got[:, :2]
        want = np.asarray(scene.sample(times), dtype=np.float64)
        err_units = np.linalg.norm(fit.to_scene(got_px) - want, axis=1)
        err_px = np.linalg.norm(got_px - fit.to_px(want), axis=1)
        i = int(np.argmax(err_units))
        if start == 0 or err_units[i] > worst_units:
            worst_units, worst_frame = float(err_units[i]), start + i
        worst_px = max(worst_px, float(err_px.max()))
        if orient:
            want_deg = -np.degrees(np.asarray(scene.angle_at(times), dtype=np.float64))
            if layer.get("ao"):
                got_deg = np.degrees(np.arctan2(tan[:, 1], tan[:, 0]))
            else:
                got_deg = _evaluate(r_keys, f)[:, 0]
            diff = np.abs((got_deg - want_deg + 180.0) % 360.0 - 180.0)
            defined = np.isfinite(diff)
            undefined += int((~defined).sum())
            if defined.any():
                worst_deg = max(worst_deg, float(diff[defined].max()))
    L = float(scene.path_length)
    rep.update({"max_deviation": worst_units, "max_deviation_px": worst_px, "worst_frame": worst_frame,
                "path_length": L, "max_deviation_relative": worst_units / L if L > 0 else 0.0})
    if orient:
        rep["max_angle_deviation_deg"] = worst_deg
        if undefined:
            rep["frames_without_direction"] = undefined
    return rep
