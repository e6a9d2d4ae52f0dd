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
count.  Turning: rotation keys at the position keys and between
(:mod:`kfeditor.export.lottie_look`).  The keys stay arrays here too
(:class:`BezierKeys` for the position, about 100 bytes a key;
:class:`TimedKeys` for rotation and the mirroring's scale), written a
block at a time, the same text as their dicts.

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

from kfeditor.core.curves.bezier import bezier_from_coefficients, cubic_value
from kfeditor.core.scene.look import ObjectLook
from kfeditor.core.view import fit_box
from kfeditor.export import lottie_look, teapot
from kfeditor.export.bezier import params_at_length_fraction, path_bounds, solve_monotone, split

# The streamed keys and the replay live in their own modules; their names are
# re-exported here, where the export command and the tests import them.
from kfeditor.export.lottie_keys import (  # noqa: F401
    FRAME_BLOCK,
    BezierKeys,
    Fit,
    FrameKeys,
    TimedKeys,
    document_chunks,
    plain_document,
)
from kfeditor.export.lottie_look import HALF_TURN_TIE, unwrap_headings  # noqa: F401
from kfeditor.export.lottie_replay import deviation_report, evaluate_property  # noqa: F401

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene, SceneObject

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

def _frame_keys(values, pad: int = 0, hold=None):
    """One linear keyframe per frame for ``values (N, D)`` (each key's value
    followed by ``pad`` zeros), as ``{"a": 1, "k": FrameKeys}``.  Constant
    values become a static property."""
    v = np.asarray(values, dtype=np.float64)
    if len(v) == 1 or np.all(v == v[0]):
        return _static([float(x) for x in v[0]] + [0.0] * int(pad))
    return {"a": 1, "k": FrameKeys(v, pad, hold)}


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
    ``tail``: its orientation is given by rotation keys instead).

    The keys are a :class:`BezierKeys` (one row of 11 floats a key, built
    as the pieces come: neither the pieces nor key dicts are ever held
    whole); its JSON is byte for byte that of the key dicts it stands for."""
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

    def pieces():
        # one speed segment's pieces between two path joins at a time: the
        # whole list of pieces is never held
        for q in Q:
            def y_of(u, q=q):
                return cubic_value(q[:, 1], u)
            inside = joins[(joins > q[0, 1]) & (joins < q[3, 1])]
            us = [0.0] + [solve_monotone(y_of, c) for c in inside] + [1.0]
            del inside
            for ua, ub in zip(us[:-1], us[1:]):
                if ub > ua:
                    yield from _ease_pieces(q, ua, ub, max_dd)

    def locate(d):
        return int(np.clip(np.searchsorted(cum, d * L, side="right") - 1, 0, len(seg_len) - 1))

    # One row a key (BezierKeys: ~100 bytes each, not a key's dicts and
    # lists), in a buffer that doubles as keys come.
    F, H, P = BezierKeys.FULL, BezierKeys.HOLD, BezierKeys.PLAIN
    rows = np.zeros((max(16, len(seg_len) + len(Q) + 2), 11))
    kinds = np.full(len(rows), F, dtype=np.int8)
    k = 0
    start = None
    for ta, _tb, da, db, x1, y1, x2, y2 in pieces():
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
        if k + 1 >= len(rows):
            rows = np.concatenate([rows, np.zeros_like(rows)])
            kinds = np.concatenate([kinds, np.full(len(kinds), F, dtype=np.int8)])
        row = rows[k]
        row[0], row[1], row[2] = frame_of(ta), float(start[0]), float(start[1])
        if db > da:
            row[3:7] = (float(x2), float(y2), float(x1), float(y1))
            row[7:11] = (float(sub[1, 0] - start[0]), float(sub[1, 1] - start[1]),
                         float(sub[2, 0] - sub[3, 0]), float(sub[2, 1] - sub[3, 1]))
        else:
            kinds[k] = H
        k += 1
        start = sub[3]
    rows[k, :3] = (frame_of(1.0), float(start[0]), float(start[1]))
    kinds[k] = P
    rows, kinds = rows[:k + 1].copy(), kinds[:k + 1].copy()
    if not whole:
        if rows[0, 0] > 0.0:
            rows = np.vstack([[0.0, rows[0, 1], rows[0, 2]] + [0.0] * 8, rows])
            kinds = np.concatenate([[H], kinds]).astype(np.int8)
        if rows[-1, 0] < n - 1:
            kinds[-1] = H
            rows = np.vstack([rows, [float(n - 1), rows[-1, 1], rows[-1, 2]] + [0.0] * 8])
            kinds = np.concatenate([kinds, [P]]).astype(np.int8)
    elif tail:
        heading = -float(scene.angle_at([0.0])[0])
        step = 0.01 * np.array([math.cos(heading), math.sin(heading)])
        first = rows[0, 1:3]
        head = [-1.0, first[0] - float(step[0]), first[1] - float(step[1]), 1.0, 1.0, 0.0, 0.0,
                float(step[0] / 3), float(step[1] / 3), float(-step[0] / 3), float(-step[1] / 3)]
        heading = -float(scene.angle_at([1.0])[0])   # radians on screen (y down)
        step = 0.01 * np.array([math.cos(heading), math.sin(heading)])
        # a (straight) spatial key: players auto-orient along path keys
        kinds[-1] = F
        rows[-1, 3:11] = (1.0, 1.0, 0.0, 0.0, float(step[0] / 3), float(step[1] / 3),
                          float(-step[0] / 3), float(-step[1] / 3))
        after = [float(n), float(start[0] + step[0]), float(start[1] + step[1])] + [0.0] * 8
        rows = np.vstack([head, rows, after])
        kinds = np.concatenate([[F], kinds, [P]]).astype(np.int8)
    return {"a": 1, "k": BezierKeys(kinds, rows)}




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
            from kfeditor.core.scene.trace import drawn
            objects = drawn(scene)
        else:
            objects = [scene]
    return [o for o in objects if o.path.n_points]


def build_lottie(scene: Scene | SceneObject, *, width: int = 800, height: int = 600, orient: bool = False,
                 shape: str = "teapot", name: str = "kfeditor", motion: str = "frames",
                 compact: bool = False, objects: Sequence[SceneObject] | None = None,
                 look: ObjectLook | None = None, base_dir: str | None = None) -> tuple[dict, Fit]:
    """The Lottie document (a dict) for ``scene`` and the :class:`Fit` used:
    one layer per object of ``objects`` (default the scene's visible ones;
    see :func:`lottie_objects`), the last drawn first.

    With ``compact`` the key lists stay arrays (:class:`FrameKeys`,
    :class:`BezierKeys`, :class:`TimedKeys`)
    (write the text with :func:`document_chunks`; :func:`deviation_report`
    and :func:`evaluate_property` read them as they are); otherwise every
    key is a plain dict, ready for ``json.dumps``.

    Each object is drawn as its sprite and turns by its ``orient``
    (:mod:`kfeditor.export.lottie_look`; images found in ``base_dir``, the
    scene file's folder; an image's header is checked before its bytes are
    read, :class:`~kfeditor.core.scene.look.ImageError` otherwise), or every one
    as ``look`` when given.  ``orient`` (``export --orient``) forces
    ``along_path``.  ``shape="dot"`` replaces the sprites by small discs
    (for tests).  ``motion`` is ``"frames"`` (one key per frame, exact at
    every frame in any player) or ``"bezier"`` (keys only at segment joins,
    see :func:`_bezier_motion`).  No object with a non-empty path gives a
    composition with no layers."""
    if motion not in MOTIONS:
        raise ValueError(f"unknown motion encoding {motion!r}")
    if shape not in ("teapot", "dot"):
        raise ValueError(f"unknown shape {shape!r}")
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
    if not objs:
        return doc, fit_transform((0, 0, 0, 0), width, height, shape_radius_px(shape, width, height) + MARGIN_PX)
    looks = [look if look is not None else ObjectLook(obj.sprite, obj.orient, base_dir) for obj in objs]
    images: dict[str, tuple] = {}
    for lk in looks:
        f = lk.image_file() if shape != "dot" else None
        if f is not None and f not in images:
            images[f] = lottie_look.image_data(f)
    margin_px, boxes = 0.0, []
    for obj, lk in zip(objs, looks):
        b = path_bounds(obj.path)
        if shape == "dot":
            margin_px = max(margin_px, shape_radius_px("dot", width, height))
            boxes.append(b)
            continue
        f = lk.image_file()
        rad = lottie_look.radius(lk.sprite, images[f][1:3] if f else None)
        grow = 0.0
        if lk.sprite.size is None:
            margin_px = max(margin_px, rad * lottie_look.size_px(lk.sprite, None))
        else:
            grow = rad * lk.sprite.size
        boxes.append((b[0] - grow, b[1] - grow, b[2] + grow, b[3] + grow))
    bb = np.asarray(boxes, dtype=np.float64)
    fit = fit_transform((bb[:, 0].min(), bb[:, 1].min(), bb[:, 2].max(), bb[:, 3].max()), width, height,
                        margin_px + MARGIN_PX)
    k = shape_scale(width, height)
    from kfeditor.core.scene.trace import object_index
    for j in reversed(range(len(objs))):        # Lottie: the topmost layer first
        lk = looks[j]
        f = lk.image_file() if shape != "dot" else None
        doc["layers"].append(_object_layer(objs[j], object_index(objs[j], j), fit, shape, k, orient, motion,
                                           frames, lk, images.get(f) if f else None, doc["assets"]))
    return (doc if compact else plain_document(doc)), fit


def _object_layer(obj, index: int, fit: Fit, shape: str, k: float, orient: bool, motion: str, frames: int,
                  look: ObjectLook, image: tuple | None, assets: list) -> dict:
    """One object's layer: its sprite (a shape layer, or a precomposition of
    its image, whose assets go into ``assets``) moving and turning as the
    object does (rotation keyed from the trace, mirroring as hold keys of
    the x scale: :mod:`kfeditor.export.lottie_look`)."""
    sprite = look.sprite
    layer: dict = {"ddd": 0, "ind": index + 1, "ty": 4, "nm": obj.name, "sr": 1}
    if shape == "dot":
        items, anchor = shape_items("dot", k)
        layer["shapes"] = items
    elif image is not None:
        shared = next((a["id"] for a in assets if a.get("p") == image[3]), None)   # one file: one asset
        fields, new_assets, anchor = lottie_look.image_layer_parts(sprite, lottie_look.size_px(sprite, fit), image,
                                                                   str(index), shared)
        layer.update({"ty": 0, **fields})
        assets.extend(new_assets)
    else:
        items, anchor = lottie_look.shape_items(sprite, lottie_look.size_px(sprite, fit))
        layer["shapes"] = items
    turn = lottie_look.effective_orient(look, orient)
    if motion == "bezier" and obj.path.length > 0:
        p = _bezier_motion(obj, fit)
        r, sc = lottie_look.bezier_orientation(obj, turn, p["k"].values[:, 0])
    else:
        pos, heading = _frame_values(obj, fit, True)
        p = _frame_keys(pos, pad=1)
        rdeg, hold, mirrored = lottie_look.frame_orientation(heading, turn)
        del heading
        r = _frame_keys(rdeg[:, None], hold=hold)
        if not r["a"]:
            r = _static(r["k"][0])       # a one-dimensional static value is a number (players refuse [r])
        sc = lottie_look.scale_keys(np.arange(len(mirrored), dtype=np.float64), mirrored)
    ks = {"o": _static(100), "r": r, "p": p, "a": _static([anchor[0], anchor[1], 0.0]), "s": sc}
    layer.update({"ks": ks, "ao": 0, "ip": 0, "op": frames, "st": 0, "bm": 0})
    return layer
