"""A player-style replay of a Lottie document: :func:`evaluate_property`
computes an animatable property at any frames as a player does (easing,
hold keys, spatial Beziers at constant speed, auto-orient's direction), and
:func:`deviation_report` measures how far the written motion is from
kfeditor's trace at every frame.  Written independently of the builder
(:mod:`kfeditor.export.lottie`), from the document alone; a
:class:`~kfeditor.export.lottie_keys.FrameKeys`, ``BezierKeys`` or
``TimedKeys`` list is read as its arrays.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.scene.look import DEFAULT_ORIENT, ObjectLook, Orient, orientation
from kfeditor.export.bezier import cubic_derivatives, cubic_points, params_at_length_fraction, solve_ease
from kfeditor.export.lottie_keys import FRAME_BLOCK, BezierKeys, Fit, FrameKeys, TimedKeys

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene, SceneObject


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
    if isinstance(keys, BezierKeys):
        return _bezier_keys(keys)
    if isinstance(keys, TimedKeys):
        return _timed_keys(keys)
    K = len(keys)
    t = np.array([float(kf["t"]) for kf in keys])
    try:         # lists of equal length (the usual case): no array per key
        s = np.array([kf["s"] for kf in keys], dtype=np.float64)
        if s.ndim != 2:
            raise ValueError
    except ValueError:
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
            to[j] = kf.get("to", (0.0, 0.0))[:2]
            ti[j] = kf.get("ti", (0.0, 0.0))[:2]
            spatial[j] = bool(to[j, 0] != 0 or to[j, 1] != 0 or ti[j, 0] != 0 or ti[j, 1] != 0)
    return _Keys(t, s, 0, hold, ease, spatial, to, ti)


def _bezier_keys(keys: BezierKeys) -> _Keys:
    """:func:`_read_keys` of a :class:`BezierKeys` list, from its arrays
    (the same values as from its key dicts)."""
    v, kind = keys.values, keys.kind
    K = len(v)
    s = np.zeros((K, 3))
    s[:, :2] = v[:, 1:3]
    hold = kind == BezierKeys.HOLD
    full = (kind == BezierKeys.FULL) & (np.arange(K) < K - 1)
    ease = np.zeros((K, 4))
    ease[:, 2:] = 1.0
    ease[full] = v[full][:, [5, 6, 3, 4]]
    to = np.zeros((K, 2))
    ti = np.zeros((K, 2))
    to[full], ti[full] = v[full][:, 7:9], v[full][:, 9:11]
    spatial = full & ((to != 0).any(axis=1) | (ti != 0).any(axis=1))
    return _Keys(v[:, 0].copy(), s, 0, hold, ease, spatial, to, ti)


def _timed_keys(keys: TimedKeys) -> _Keys:
    """:func:`_read_keys` of a :class:`TimedKeys` list (linear or hold keys,
    never spatial), from its arrays."""
    K = len(keys)
    hold = keys.hold.copy()
    hold[-1] = False                  # the last key has no "h"
    ease = np.zeros((K, 4))
    ease[:, 2:] = 1.0
    return _Keys(keys.t.copy(), keys.values, 0, hold, ease, np.zeros(K, dtype=bool), np.zeros((K, 2)),
                 np.zeros((K, 2)))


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


def _length_px(fit: Fit, length: float) -> float:
    try:
        return fit.length_px(length)
    except OverflowError:
        return math.inf


def deviation_report(doc: dict, fit: Fit, scene: Scene | SceneObject, orient: bool = False,
                     chunk: int = FRAME_BLOCK, look: ObjectLook | None = None) -> dict:
    """How far the Lottie motion is from kfeditor's trace, per object: for
    every layer, the object of ``scene`` named as the layer (``nm``), the
    written keyframes evaluated by :func:`evaluate_property` at every frame
    ``0 .. N-1`` against ``object.sample`` at the frame times, in scene units
    and in composition px; the largest angle between the layer's rotation
    and the trace's (``-degrees(rotation)`` of
    :func:`kfeditor.core.scene.look.orientation` for the object's ``orient``, or
    ``look``'s when given; ``orient`` forces ``along_path`` as ``export
    --orient`` does; auto-orient is measured by its direction of motion)
    and ``mirror_mismatches``, the frames whose x scale disagrees with the
    trace's ``mirrored``.

    The report (version 2) lists ``objects`` (one entry per layer, in
    drawing order: ``name``, ``layer`` index, ``encoding``,
    ``max_deviation``, ``max_deviation_px``, ``worst_frame``,
    ``path_length``, ``max_deviation_relative``, with ``orient``
    ``max_angle_deviation_deg``), and at its top the worst of them
    (``worst_object`` names it).  Works through the frames in blocks of
    ``chunk`` (bounded memory); the keys are read once, a
    :class:`FrameKeys` list as its array."""
    frames = int(scene.frames)
    rep = {"format": "kfeditor-lottie-report", "version": 2, "frames": frames,
           "fps": float(scene.fps), "fit": fit.as_dict()}
    if not doc["layers"]:
        rep.update({"encoding": "none", "max_deviation": 0.0, "max_deviation_px": 0.0,
                    "worst_frame": None, "objects": [], "note": "no object with a path: no layer"})
        return rep
    objs = {o.name: o for o in (scene.objects if hasattr(scene, "objects") else [scene])}
    per = []
    for j in reversed(range(len(doc["layers"]))):     # layers[0] is the topmost, the last drawn
        layer = doc["layers"][j]
        obj = objs.get(layer.get("nm"))
        if obj is None:
            raise ValueError(f"layer {j} ({layer.get('nm')!r}) is no object of the scene")
        per.append({"name": obj.name, "layer": j,
                    **_layer_deviation(layer, fit, obj, frames, orient, chunk, look)})
    worst = max(per, key=lambda r: r["max_deviation"])
    encodings = sorted({r["encoding"] for r in per})
    rep.update({"encoding": encodings[0] if len(encodings) == 1 else ", ".join(encodings),
                "max_deviation": worst["max_deviation"],
                "max_deviation_px": max(r["max_deviation_px"] for r in per),
                "worst_frame": worst["worst_frame"], "worst_object": worst["name"],
                "path_length": worst["path_length"], "max_deviation_relative": worst["max_deviation_relative"]})
    rep["max_angle_deviation_deg"] = max(r["max_angle_deviation_deg"] for r in per)
    rep["mirror_mismatches"] = sum(r["mirror_mismatches"] for r in per)
    undefined = sum(r.get("frames_without_direction", 0) for r in per)
    if undefined:
        rep["frames_without_direction"] = undefined
    rep["objects"] = per
    return rep


def _layer_deviation(layer: dict, fit: Fit, obj: SceneObject, frames: int, orient: bool, chunk: int,
                     look: ObjectLook | None = None) -> dict:
    """One layer's motion against its object's trace (see :func:`deviation_report`)."""
    ks = layer["ks"]
    pk = ks["p"].get("k", ())
    spatial = isinstance(pk, BezierKeys) or (
        not isinstance(pk, FrameKeys) and any("to" in k for k in pk if isinstance(k, dict)))
    out: dict = {"encoding": "spatial Bezier keys at segment joins" if spatial else "one linear keyframe per frame"}
    p_keys = _read_keys(ks["p"])
    r_keys = None if layer.get("ao") else _read_keys(ks["r"])
    s_keys = _read_keys(ks["s"]) if "s" in ks else None
    o = look.orient if look is not None else getattr(obj, "orient", DEFAULT_ORIENT)
    turn = Orient(True, o.upright, o.offset) if orient else o
    worst_units = worst_px = worst_deg = 0.0
    worst_frame = 0
    undefined = mismatched = 0
    for start in range(0, frames, chunk):
        f = np.arange(start, min(start + chunk, frames), dtype=np.float64)
        times = f / (frames - 1)
        got, tan = _evaluate(p_keys, f, tangents=True)
        got_px = got[:, :2]
        want = np.asarray(obj.sample(times), dtype=np.float64)
        err_units = np.linalg.norm(fit.to_scene(got_px) - want, axis=1)
        err_px = np.linalg.norm(got_px - fit.to_px(want), axis=1)
        i = int(np.argmax(err_px))
        if start == 0 or err_px[i] > worst_px:
            worst_px, worst_frame = float(err_px[i]), start + i
        worst_units = max(worst_units, float(err_units.max()))
        rot, mirrored = orientation(np.asarray(obj.angle_at(times), dtype=np.float64), turn)
        want_deg = -np.degrees(rot)
        if s_keys is not None:
            mismatched += int(((_evaluate(s_keys, f)[:, 0] < 0) != mirrored).sum())
        if layer.get("ao"):
            got_deg = np.degrees(np.arctan2(tan[:, 1], tan[:, 0]))
        else:
            got_deg = _evaluate(r_keys, f)[:, 0]
        diff = np.abs((got_deg - want_deg + 180.0) % 360.0 - 180.0)
        defined = np.isfinite(diff)
        undefined += int((~defined).sum())
        if defined.any():
            worst_deg = max(worst_deg, float(diff[defined].max()))
    L = float(obj.path_length)
    # The figures agree: the deviation in scene units is the px one scaled
    # back (a difference of scene coordinates rounds away at tiny scales);
    # the relative one is px over the path's length in px.
    unit_px = _length_px(fit, 1.0)        # px per scene unit (inf for a tiny path's 2**exp2)
    if 0.0 < unit_px < math.inf:
        worst_units = worst_px / unit_px
    elif fit.scale > 0:
        worst_units = math.ldexp(worst_px / fit.scale, -fit.exp2)
    L_px = _length_px(fit, L)
    out.update({"max_deviation": worst_units, "max_deviation_px": worst_px, "worst_frame": worst_frame,
                "path_length": L,
                "max_deviation_relative": (worst_px / L_px if 0.0 < L_px < math.inf
                                           else worst_units / L if L > 0 else 0.0)})
    out["max_angle_deviation_deg"] = worst_deg
    out["mirror_mismatches"] = mismatched
    if undefined:
        out["frames_without_direction"] = undefined
    return out
