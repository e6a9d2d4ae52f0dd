"""The animation as Lottie JSON (bodymovin 5.x): one shape layer per drawn
object, the teapot, moving along the object's path with its speed curve's
timing during its span and holding still at the path's start before it and
at its end after it.

Layers: one per drawn object with a non-empty path (a scene's visible
objects, or those ``export --object`` names), named (``nm``) exactly as the
object, ``ind`` its index in ``objects`` plus one, visible the whole
animation; Lottie lists the topmost layer first, so ``layers[0]`` is the
last object drawn.  All share one fit transform (below), of all their paths.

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
written in blocks (:func:`document_chunks`; both in
:mod:`kfeditor.export.lottie_keys`) and the deviation replay
(:mod:`kfeditor.export.lottie_replay`) reads the arrays, ~32 bytes a frame
in all.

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

where ``(cx, cy)`` is the centre of the bounding box of the paths (all their
Bezier control points, which contain the curves, and the virtual
keyframes), and ``scale`` (px per scene unit) makes that box fit inside the
composition less a margin of the teapot's radius plus 8 px.  A one-keyframe
path gets ``scale = 1``.  Rotation: Lottie's ``r`` is degrees clockwise on
screen, so ``r = -degrees(angle)``.

The layer's anchor is the silhouette's area centroid, so the animated
position is where the object's centroid is drawn, at any rotation.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.bezier import bezier_from_coefficients, cubic_value
from kfeditor.core.view import fit_box
from kfeditor.export import teapot
from kfeditor.export.bezier import params_at_length_fraction, path_bounds, solve_monotone, split

# The streamed keys and the replay live in their own modules; their names are
# re-exported here, where the export command and the tests import them.
from kfeditor.export.lottie_keys import FRAME_BLOCK, Fit, FrameKeys, document_chunks, plain_document  # noqa: F401
from kfeditor.export.lottie_replay import deviation_report, evaluate_property  # noqa: F401

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene, SceneObject

LOTTIE_VERSION = "5.7.4"
MAX_FRAME_KEYS = 1_000_000          # one keyframe per frame: keep files sane
MOTIONS = ("frames", "bezier")
BEZIER_PIECE_PX = 64.0              # longest piece of spatial Bezier (rlottie's arc length is approximate)
MARGIN_PX = 8.0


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

def _frame_keys(values, pad: int = 0):
    """One linear keyframe per frame for ``values (N, D)`` (each key's value
    followed by ``pad`` zeros), as ``{"a": 1, "k": FrameKeys}``.  Constant
    values become a static property."""
    v = np.asarray(values, dtype=np.float64)
    if len(v) == 1 or np.all(v == v[0]):
        return _static([float(x) for x in v[0]] + [0.0] * int(pad))
    return {"a": 1, "k": FrameKeys(v, pad)}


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
    auto-orient has no direction exactly at the first and last key.

    An object moving during a span ``[t_in, t_out]`` other than ``[0, 1]``
    gets its keys at the global frames of their local times, a hold key at
    frame 0 before ``t_in`` and one from ``t_out`` to the last frame (no
    ``tail``: its orientation is given by rotation keys instead)."""
    path, n = scene.path, int(scene.frames)
    t_in, t_out = getattr(scene, "span", (0.0, 1.0))
    whole = t_in == 0.0 and t_out == 1.0

    def frame_of(tau):
        return float(tau * (n - 1)) if whole else float(((1.0 - tau) * t_in + tau * t_out) * (n - 1))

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
        key = {"t": frame_of(ta), "s": [float(start[0]), float(start[1]), 0.0]}
        if db > da:
            key.update({"i": {"x": [float(x2)], "y": [float(y2)]}, "o": {"x": [float(x1)], "y": [float(y1)]},
                        "to": [float(sub[1, 0] - start[0]), float(sub[1, 1] - start[1]), 0.0],
                        "ti": [float(sub[2, 0] - sub[3, 0]), float(sub[2, 1] - sub[3, 1]), 0.0]})
        else:
            key["h"] = 1
        keys.append(key)
        start = sub[3]
    last = {"t": frame_of(1.0), "s": [float(start[0]), float(start[1]), 0.0]}
    keys.append(last)
    if not whole:
        if keys[0]["t"] > 0.0:
            keys.insert(0, {"t": 0.0, "s": list(keys[0]["s"]), "h": 1})
        if last["t"] < n - 1:
            last["h"] = 1
            keys.append({"t": float(n - 1), "s": list(last["s"])})
    elif tail:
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


def lottie_objects(scene: Scene | SceneObject, objects: Sequence[SceneObject] | None = None
                   ) -> list[SceneObject]:
    """The objects that get a layer, in drawing order: ``objects`` (default
    a scene's visible ones, or the one object) with a non-empty path."""
    if objects is None:
        if hasattr(scene, "objects"):
            from kfeditor.core.trace import drawn
            objects = drawn(scene)
        else:
            objects = [scene]
    return [o for o in objects if o.path.n_points]


def build_lottie(scene: Scene | SceneObject, *, width: int = 800, height: int = 600, orient: bool = False,
                 shape: str = "teapot", name: str = "kfeditor", motion: str = "frames",
                 compact: bool = False, objects: Sequence[SceneObject] | None = None) -> tuple[dict, Fit]:
    """The Lottie document (a dict) for ``scene`` and the :class:`Fit` used:
    one layer per object of ``objects`` (default the scene's visible ones;
    see :func:`lottie_objects`), the last drawn first.

    With ``compact`` the per-frame key lists stay :class:`FrameKeys` arrays
    (write the text with :func:`document_chunks`; :func:`deviation_report`
    and :func:`evaluate_property` read them as they are); otherwise every
    key is a plain dict, ready for ``json.dumps``.

    ``shape`` is ``"teapot"`` (the product) or ``"dot"`` (a disc, for
    tests).  ``motion`` is ``"frames"`` (one key per frame, exact at every
    frame in any player) or ``"bezier"`` (keys only at segment joins, see
    :func:`_bezier_motion`; orientation then uses Lottie's auto-orient).
    No object with a non-empty path gives a composition with no layers."""
    if motion not in MOTIONS:
        raise ValueError(f"unknown motion encoding {motion!r}")
    frames = int(scene.frames)
    if motion == "frames" and frames > MAX_FRAME_KEYS:
        from kfeditor.core.errors import UsageError
        raise UsageError(f"Lottie export with one keyframe per frame: animation.frames = {frames} "
                         f"is more than {MAX_FRAME_KEYS}; use --motion bezier")
    objs = lottie_objects(scene, objects)
    fps = float(scene.fps)
    doc = {"v": LOTTIE_VERSION, "fr": fps, "ip": 0, "op": frames, "w": int(width), "h": int(height),
           "nm": name, "ddd": 0, "assets": [], "layers": [], "markers": [],
           "meta": {"g": "kfeditor"}}
    margin = shape_radius_px(shape, width, height) + MARGIN_PX
    if not objs:
        return doc, fit_transform((0, 0, 0, 0), width, height, margin)
    b = np.asarray([path_bounds(o.path) for o in objs], dtype=np.float64)
    fit = fit_transform((b[:, 0].min(), b[:, 1].min(), b[:, 2].max(), b[:, 3].max()), width, height, margin)
    k = shape_scale(width, height)
    from kfeditor.core.trace import object_index
    for j in reversed(range(len(objs))):        # Lottie: the topmost layer first
        doc["layers"].append(_object_layer(objs[j], object_index(objs[j], j), fit, shape, k, orient, motion,
                                           frames))
    return (doc if compact else plain_document(doc)), fit


def _object_layer(obj, index: int, fit: Fit, shape: str, k: float, orient: bool, motion: str, frames: int) -> dict:
    """One object's shape layer: the teapot (or dot) moving as the object does."""
    items, anchor = shape_items(shape, k)
    auto_orient = 0
    whole = tuple(getattr(obj, "span", (0.0, 1.0))) == (0.0, 1.0)
    if motion == "bezier" and obj.path.length > 0:
        p = _bezier_motion(obj, fit, tail=orient and whole)
        r = _static(0)
        auto_orient = int(orient and whole)
        if orient and not whole:       # auto-orient has no direction while the object waits
            r = _rotation_keys(_frame_values(obj, fit, True)[1])
    else:
        pos, heading = _frame_values(obj, fit, orient)
        p = _frame_keys(pos, pad=1)
        r = _rotation_keys(heading) if orient else _static(0)
    ks = {"o": _static(100), "r": r, "p": p,
          "a": _static([anchor[0], anchor[1], 0.0]), "s": _static([100, 100, 100])}
    return {"ddd": 0, "ind": index + 1, "ty": 4, "nm": obj.name, "sr": 1, "ks": ks, "ao": auto_orient,
            "shapes": items, "ip": 0, "op": frames, "st": 0, "bm": 0}


def _rotation_keys(heading: np.ndarray) -> dict:
    """Rotation keys (one per frame) from the trace headings (radians)."""
    rot = unwrap_headings(heading)
    np.degrees(rot, out=rot)
    np.negative(rot, out=rot)
    return _frame_keys(rot[:, None])
