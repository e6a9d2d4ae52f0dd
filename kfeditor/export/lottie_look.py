"""How the Lottie object looks and turns (docs/looks.md).

Looks: the teapot silhouette, circles, squares, triangles and arrows become
the shape items of a shape layer (``ty 4``), drawn in the composition's
pixels (the sprite's size baked into the outlines, so the layer's scale is
only ever +-100 %); an image becomes an image asset embedded as a data URI
(the file's bytes, base64: nothing decodes it here) inside a precomposition
asset scaled to the sprite's size, shown by a precomp layer (``ty 0``).
Size: ``sprite.size`` scene units times the fit's scale, or
:data:`~kfeditor.core.scene.look.SCREEN_SIZE_PX` px (a content scale of 1).

Turning: the layer's rotation ``r`` is keyed from the trace's ``rotation``
(:func:`kfeditor.core.scene.look.orientation`), never the player's auto-orient
(which cannot hold still outside a span): ``r = -degrees(rotation)``
(Lottie turns clockwise on screen, y down), unwrapped so consecutive keys
never differ by a full turn.  Mirroring is the layer's x scale, -100 %
where the trace says ``mirrored``, switched by hold keys (never
interpolated through 0); where it switches between frames ``k`` and
``k + 1`` the rotation key at ``k`` is a hold key too, so the two switch
together.  Per frame with ``--motion frames``; with ``--motion bezier`` at
the position keys, plus the frames where mirroring switches, plus frames
where a key between would be more than :data:`ROTATION_TOL_DEG` off the
trace; those keys, and the scale's, are kept as
:class:`~kfeditor.export.lottie_keys.TimedKeys` arrays.
"""
from __future__ import annotations

import base64
import math
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.scene.look import (
    SCREEN_SIZE_PX,
    ObjectLook,
    Orient,
    Sprite,
    image_header,
    orientation,
)
from kfeditor.export import teapot
from kfeditor.export.lottie_keys import TimedKeys

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.export.lottie_keys import Fit

ROTATION_TOL_DEG = 0.5          # bezier motion: rotation keys added until interpolation is this close
REFINE_GRID = 20_000            # bezier motion: frames the rotation is checked at (all of them when fewer)
_TRI_X = math.sqrt(3.0) / 4.0


def effective_orient(look: ObjectLook, force_along_path: bool) -> Orient:
    """``look.orient``, with ``along_path`` forced on by ``export --orient``."""
    o = look.orient
    return Orient(True, o.upright, o.offset) if force_along_path else o


# -- sizes -----------------------------------------------------------------------

def _teapot_extent() -> tuple[float, float, float, float]:
    """The silhouette's tight bounding box (teapot units, y down), sampled finely."""
    pts = []
    u = np.linspace(0.0, 1.0, 65)[:, None]
    for _, contours, _, _ in teapot.PIECES:
        for c in contours:
            for b in teapot.contour_cubics(c):
                pts.append((1 - u) ** 3 * b[0] + 3 * (1 - u) ** 2 * u * b[1] + 3 * (1 - u) * u ** 2 * b[2]
                           + u ** 3 * b[3])
    p = np.concatenate(pts)
    return (*p.min(axis=0), *p.max(axis=0))


TEAPOT_EXTENT = _teapot_extent()
TEAPOT_SIDE = max(TEAPOT_EXTENT[2] - TEAPOT_EXTENT[0], TEAPOT_EXTENT[3] - TEAPOT_EXTENT[1])


def size_px(sprite: Sprite, fit: Fit | None) -> float:
    """The sprite's larger side in composition px."""
    if sprite.size is None or fit is None:
        return SCREEN_SIZE_PX
    return fit.length_px(sprite.size)


def radius(sprite: Sprite, image_wh: tuple[int, int] | None = None) -> float:
    """Largest distance from the anchor to the sprite, in units of its size
    (the fit keeps this much room around the path)."""
    if sprite.kind == "teapot":
        x0, y0, x1, y1 = TEAPOT_EXTENT
        cx, cy = teapot.CENTROID
        return max(math.hypot(x - cx, y - cy) for x in (x0, x1) for y in (y0, y1)) / TEAPOT_SIDE
    if sprite.kind == "image" and image_wh is not None:
        w, h = image_wh
        m = float(max(w, h))
        ax, ay = sprite.anchor
        return max(math.hypot((x - ax) * w / m, (y - ay) * h / m) for x in (0, 1) for y in (0, 1))
    return math.sqrt(0.5)       # a unit box around the centre


# -- shapes ------------------------------------------------------------------------

def _static(v):
    return {"a": 0, "k": v}


def _polygon(points) -> dict:
    pts = [[float(x), float(y)] for x, y in points]
    return {"v": pts, "i": [[0.0, 0.0]] * len(pts), "o": [[0.0, 0.0]] * len(pts)}


def _group(name: str, contours, colour, rule: int, k: float) -> dict:
    items = []
    for j, c in enumerate(contours):
        items.append({"ty": "sh", "nm": f"{name} outline {j}", "ind": j, "ks": _static({
            "c": True,
            "v": [[k * x, k * y] for x, y in c["v"]],
            "i": [[k * x, k * y] for x, y in c["i"]],
            "o": [[k * x, k * y] for x, y in c["o"]],
        })})
    items.append({"ty": "fl", "nm": f"{name} fill", "c": _static([*(float(v) for v in colour), 1.0]),
                  "o": _static(100), "r": rule})
    items.append({"ty": "tr", "nm": "transform", "p": _static([0, 0]), "a": _static([0, 0]),
                  "s": _static([100, 100]), "r": _static(0), "o": _static(100),
                  "sk": _static(0), "sa": _static(0)})
    return {"ty": "gr", "nm": name, "np": len(items) - 1, "it": items}


# Local outlines, y DOWN (Lottie's), the larger side of the box 1, centred on the box.
SHAPE_OUTLINES = {
    "circle": [teapot.ellipse(0.0, 0.0, 0.5, 0.5)],
    "square": [_polygon([(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)])],
    "triangle": [_polygon([(_TRI_X, 0.0), (-_TRI_X, 0.5), (-_TRI_X, -0.5)])],
    "arrow": [_polygon([(0.5, 0.0), (0.0, 0.3), (0.0, 0.12), (-0.5, 0.12), (-0.5, -0.12), (0.0, -0.12),
                        (0.0, -0.3)])],
}


def shape_items(sprite: Sprite, px: float) -> tuple[list[dict], tuple[float, float]]:
    """Lottie shape items (top first) of a teapot or shape sprite ``px``
    composition pixels on its larger side, and the layer anchor ``(x, y)``
    in layer px (a shape's box centre; the teapot's area centroid, so the
    animated position is the silhouette's centroid at any rotation)."""
    if sprite.kind == "teapot":
        k = px / TEAPOT_SIDE
        pieces = teapot.PIECES
        if sprite.color is not None:
            body = sprite.rgb
            lid = tuple(0.72 * c for c in body)
            pieces = [(n, cs, lid if col == teapot.DARK_BLUE else body, rule) for n, cs, col, rule in pieces]
        groups = [_group(n, cs, col, rule, k) for n, cs, col, rule in reversed(pieces)]
        cx, cy = teapot.CENTROID
        return groups, (k * cx, k * cy)
    if sprite.kind not in SHAPE_OUTLINES:
        raise ValueError(f"not a shape sprite: {sprite.kind!r}")
    return [_group(sprite.kind, SHAPE_OUTLINES[sprite.kind], sprite.rgb, 1, px)], (0.0, 0.0)


# -- images -----------------------------------------------------------------------

def image_data(path: str) -> tuple[str, int, int, str]:
    """``(kind, width, height, data URI)`` of an image file: the header
    checked first (:func:`kfeditor.core.scene.look.image_header`, which raises
    :class:`~kfeditor.core.scene.look.ImageError`), then its bytes as base64."""
    kind, w, h = image_header(path)
    with open(path, "rb") as f:
        data = f.read()
    mime = "image/png" if kind == "png" else "image/jpeg"
    return kind, w, h, f"data:{mime};base64," + base64.b64encode(data).decode("ascii")


def image_layer_parts(sprite: Sprite, px: float, image: tuple[str, int, int, str], ident: str,
                      image_id: str | None = None) -> tuple[dict, list[dict], tuple[float, float]]:
    """``(layer fields, assets, anchor)`` of an image sprite: the image asset
    (``image_<ident>``; none when ``image_id`` names one already in the
    document: one file shown by several objects is embedded once), a
    precomposition (``comp_<ident>``) holding it scaled to ``px`` on its
    larger side, and the precomp layer's ``refId``, ``w`` and ``h``; the
    anchor is ``sprite.anchor`` of that box."""
    _, w, h, uri = image
    f = px / float(max(w, h))
    cw, ch = max(1, int(math.ceil(w * f))), max(1, int(math.ceil(h * f)))
    comp_id = f"comp_{ident}"
    assets = []
    if image_id is None:
        image_id = f"image_{ident}"
        assets.append({"id": image_id, "w": int(w), "h": int(h), "u": "", "p": uri, "e": 1})
    inner = {"ddd": 0, "ind": 1, "ty": 2, "nm": "image", "refId": image_id, "sr": 1,
             "ks": {"o": _static(100), "r": _static(0), "p": _static([0.0, 0.0, 0.0]),
                    "a": _static([0.0, 0.0, 0.0]), "s": _static([100.0 * f, 100.0 * f, 100.0])},
             "ao": 0, "ip": 0, "op": 1e9, "st": 0, "bm": 0}
    assets.append({"id": comp_id, "nm": "sprite image", "layers": [inner]})
    ax, ay = sprite.anchor
    return {"refId": comp_id, "w": cw, "h": ch}, assets, (ax * w * f, ay * h * f)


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


# -- rotation and mirroring ---------------------------------------------------------

def lottie_degrees(rotation: np.ndarray) -> np.ndarray:
    """Trace rotations (radians, any sequence) -> Lottie ``r`` values:
    unwrapped (each step the short way round), then ``-degrees``."""
    r = unwrap_headings(np.asarray(rotation, dtype=np.float64))
    np.degrees(r, out=r)
    np.negative(r, out=r)
    r += 0.0                 # no -0.0 in the file
    return r


def scale_keys(times: np.ndarray, mirrored: np.ndarray) -> dict:
    """The layer's scale: static ``[+-100, 100, 100]``, or hold keys at
    ``times[0]`` and wherever ``mirrored`` changes (the x scale -100 %
    where it is true)."""
    m = np.asarray(mirrored, dtype=bool)
    if not m.size or (m == m[0]).all():
        return _static([-100.0 if m.size and m[0] else 100.0, 100.0, 100.0])
    at = np.concatenate([[0], np.flatnonzero(m[1:] != m[:-1]) + 1])
    values = np.full((len(at), 3), 100.0)
    values[m[at], 0] = -100.0
    return {"a": 1, "k": TimedKeys(np.asarray(times, dtype=np.float64)[at], values, np.ones(len(at), dtype=bool))}


def frame_orientation(angle: np.ndarray, orient: Orient) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(Lottie r per frame, hold flag per frame, mirrored per frame)``
    from the trace headings ``angle`` (radians, one per frame)."""
    rot, mir = orientation(angle, orient)
    r = lottie_degrees(rot)
    hold = np.zeros(len(r), dtype=bool)
    hold[:-1] = mir[1:] != mir[:-1]
    return r, hold, mir


def bezier_orientation(scene: Scene, orient: Orient, key_frames: np.ndarray) -> tuple[dict, dict]:
    """``(r property, s property)`` for ``--motion bezier``: rotation keys at
    the position keys' frames ``key_frames`` (fractional frames in
    ``[0, N-1]``), at the frames on both sides of each mirroring switch, and
    at the frames where interpolating between keys errs by more than
    :data:`ROTATION_TOL_DEG` (checked on every frame, or on
    :data:`REFINE_GRID` frames of a longer animation)."""
    n = int(scene.frames)
    last = n - 1

    def at(frames):
        f = np.asarray(frames, dtype=np.float64)
        return orientation(np.asarray(scene.angle_at(np.clip(f / last, 0.0, 1.0)), dtype=np.float64), orient)

    if n <= REFINE_GRID:
        grid = np.arange(n, dtype=np.float64)
    else:
        grid = np.unique(np.round(np.linspace(0, last, REFINE_GRID)))
    _, gm = at(grid)
    keys = set(float(k) for k in np.clip(key_frames, 0, last)) | {0.0, float(last)}
    for j in np.flatnonzero(gm[1:] != gm[:-1]):           # mirroring switches: find the frame pair
        lo, hi = int(grid[j]), int(grid[j + 1])
        m_lo = bool(gm[j])
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if bool(at([mid])[1][0]) == m_lo:
                lo = mid
            else:
                hi = mid
        keys |= {float(lo), float(hi)}
    # a mirroring switch inside the refinement grid's gaps is found above; now the tolerance
    grid_rot, grid_mir = at(grid)
    want = lottie_degrees(grid_rot)
    for _ in range(24):
        t = np.array(sorted(keys))
        rot, mir = at(t)
        r = lottie_degrees(rot)
        hold = np.zeros(len(t), dtype=bool)
        hold[:-1] = mir[1:] != mir[:-1]
        got = _interp(t, r, hold, grid)
        err = np.abs((got - want + 180.0) % 360.0 - 180.0)
        bad = err > ROTATION_TOL_DEG
        if not bad.any():
            break
        seg = np.searchsorted(t, grid, side="right") - 1
        added = False
        for s_ in np.unique(seg[bad]):
            rows = np.flatnonzero(bad & (seg == s_))
            f = float(grid[rows[np.argmax(err[rows])]])
            if f not in keys:
                keys.add(f)
                added = True
        if not added:
            break
    t = np.array(sorted(keys))
    rot, mir = at(t)
    r = lottie_degrees(rot)
    hold = np.zeros(len(t), dtype=bool)
    hold[:-1] = mir[1:] != mir[:-1]
    if len(t) == 1 or np.all(r == r[0]):
        r_prop = _static(float(r[0]))
    else:
        r_prop = {"a": 1, "k": TimedKeys(t, r[:, None], hold)}
    return r_prop, scale_keys(t, mir)


def _interp(t: np.ndarray, v: np.ndarray, hold: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Keys ``(t, v)`` (linear, hold where ``hold``) evaluated at frames ``f``."""
    seg = np.clip(np.searchsorted(t, f, side="right") - 1, 0, len(t) - 1)
    nxt = np.minimum(seg + 1, len(t) - 1)
    span = t[nxt] - t[seg]
    x = np.where(span > 0, (f - t[seg]) / np.where(span > 0, span, 1.0), 0.0)
    x = np.where(hold[seg], 0.0, x)
    return v[seg] + x * (v[nxt] - v[seg])
