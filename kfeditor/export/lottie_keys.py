"""Lottie keys that stay arrays: :class:`FrameKeys` holds a property's
one-linear-key-per-frame list as one float64 array (~8 bytes a value, not
~1 KB a key dict); ``--motion bezier`` keeps its position keys as a
:class:`BezierKeys` and its rotation and mirroring keys as
:class:`TimedKeys`.  :func:`document_chunks` writes a document holding
such lists a block of keys at a time, byte for byte the JSON of
:func:`plain_document`'s expanded form.  So the text of a million keys is
never whole in memory.  :mod:`kfeditor.export.lottie` builds the documents,
:mod:`kfeditor.export.lottie_replay` reads the arrays back as a player does.
"""
from __future__ import annotations

import json
import math
import re
import secrets
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

_LINEAR_IN = {"x": [1.0], "y": [1.0]}
_LINEAR_OUT = {"x": [0.0], "y": [0.0]}

FRAME_BLOCK = 1 << 14
"""Frames sampled at a time (bounds the trace's temporaries)."""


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



class FrameKeys:
    """The key list of a property with one linear keyframe per frame, kept
    as one ``(N, D)`` float64 array instead of N Python dicts (a million
    frames cost 8 bytes a value, not ~1 KB a key).  Key ``f`` is at frame
    ``f`` holding ``values[f]`` followed by ``pad`` zeros (the position's
    ``z``); every key but the last has the linear easing
    ``o = {x: [0], y: [0]}``, ``i = {x: [1], y: [1]}``, except the keys
    marked in ``hold`` (a bool per key), which are hold keys (``"h": 1``:
    the value stays until the next key, as where a sprite's mirroring
    switches).

    :meth:`chunks` writes the list's JSON text in blocks, byte for byte what
    ``json.dumps(self.key_dicts(), separators=(",", ":"))`` gives;
    :meth:`key_dicts` is the plain form (for small documents and tests)."""

    def __init__(self, values: np.ndarray, pad: int = 0, hold: np.ndarray | None = None) -> None:
        v = np.asarray(values, dtype=np.float64)
        if v.ndim != 2 or len(v) < 2:
            raise ValueError("FrameKeys needs an (N, D) array with N >= 2")
        if not np.isfinite(v).all():
            raise ValueError("Out of range float values are not JSON compliant")
        self.values = v
        self.pad = int(pad)
        h = None if hold is None else np.asarray(hold, dtype=bool).reshape(-1)
        if h is not None and len(h) != len(v):
            raise ValueError("FrameKeys: one hold flag per key")
        self.hold = h if h is not None and h[:-1].any() else None

    def __len__(self) -> int:
        return len(self.values)

    def key_dicts(self) -> list[dict]:
        """The keys as Lottie keyframe dicts (what the JSON text holds)."""
        keys = []
        last = len(self.values) - 1
        zeros = [0.0] * self.pad
        hold = self.hold
        for f, row in enumerate(self.values.tolist()):
            key = {"t": f, "s": row + zeros}
            if f != last:
                if hold is not None and hold[f]:
                    key["h"] = 1
                else:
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
        held = ',"h":1}'
        hold = self.hold
        yield "["
        for start in range(0, n, block):
            rows = self.values[start:start + block].tolist()
            parts = []
            for f, row in enumerate(rows, start):
                vals = ",".join([repr(x) for x in row])
                end = "}" if f == n - 1 else (held if hold is not None and hold[f] else ease)
                parts.append(f'{{"t":{f},"s":[{vals}{tail}]' + end)
            yield ("," if start else "") + ",".join(parts)
        yield "]"


_DICT_BLOCK = 4096


def _json_blocks(count: int, dicts: Callable[[int, int], list], block: int) -> Iterator[str]:
    """The JSON array of ``count`` items, ``dicts(start, stop)`` giving the
    items of each block: the same characters as ``json.dumps`` of the whole
    list with compact separators, never the whole text at once."""
    yield "["
    for start in range(0, count, block):
        text = json.dumps(dicts(start, start + block), separators=(",", ":"), allow_nan=False)
        yield ("," if start else "") + text[1:-1]
    yield "]"


class BezierKeys:
    """The position keys of ``--motion bezier`` kept as arrays (about 100
    bytes a key, not the ~1.6 KB of a key's dicts and lists).  Key ``j`` is
    ``kind[j]``: :attr:`FULL` (a spatial Bezier piece with its easing:
    ``t``, ``s``, ``i``, ``o``, ``to``, ``ti``), :attr:`HOLD` (``t``, ``s``,
    ``h: 1``) or :attr:`PLAIN` (``t``, ``s``: the last key).  ``values[j]``
    is ``(t, sx, sy, ix, iy, ox, oy, tox, toy, tix, tiy)``; every ``z`` is 0.

    :meth:`key_dicts` is the plain form; :meth:`chunks` writes its JSON a
    block at a time, the same characters as ``json.dumps`` of the dicts."""

    PLAIN, HOLD, FULL = 0, 1, 2

    def __init__(self, kind: np.ndarray, values: np.ndarray) -> None:
        self.kind = np.asarray(kind, dtype=np.int8)
        self.values = np.asarray(values, dtype=np.float64)
        if self.values.shape != (len(self.kind), 11):
            raise ValueError("BezierKeys needs kinds (K,) and values (K, 11)")
        if not np.isfinite(self.values).all():
            raise ValueError("Out of range float values are not JSON compliant")

    def __len__(self) -> int:
        return len(self.kind)

    def key_dicts(self, start: int = 0, stop: int | None = None) -> list[dict]:
        """Keys ``start .. stop - 1`` as Lottie keyframe dicts."""
        out = []
        for kind, row in zip(self.kind[start:stop].tolist(), self.values[start:stop].tolist()):
            t, sx, sy, ix, iy, ox, oy, tox, toy, tix, tiy = row
            key = {"t": t, "s": [sx, sy, 0.0]}
            if kind == self.FULL:
                key.update({"i": {"x": [ix], "y": [iy]}, "o": {"x": [ox], "y": [oy]},
                            "to": [tox, toy, 0.0], "ti": [tix, tiy, 0.0]})
            elif kind == self.HOLD:
                key["h"] = 1
            out.append(key)
        return out

    def chunks(self, block: int = _DICT_BLOCK) -> Iterator[str]:
        return _json_blocks(len(self), self.key_dicts, block)


class TimedKeys:
    """A property's keys at any frames, kept as arrays: key ``j`` at frame
    ``t[j]`` holding ``values[j]``, every key but the last linear (``i``,
    ``o`` as :class:`FrameKeys` writes them) or, where ``hold[j]``, a hold
    key (``"h": 1``).  ``--motion bezier`` keeps its rotation keys (at the
    position keys and where the interpolation needs more) and its
    mirroring's scale keys (all hold) this way: about 40 bytes a key, not
    ~1 KB of dicts and lists.

    :meth:`key_dicts` is the plain form; :meth:`chunks` writes its JSON a
    block at a time, the same characters as ``json.dumps`` of the dicts."""

    def __init__(self, t: np.ndarray, values: np.ndarray, hold: np.ndarray | None = None) -> None:
        self.t = np.asarray(t, dtype=np.float64).reshape(-1)
        v = np.asarray(values, dtype=np.float64)
        self.values = v.reshape(len(self.t), -1)
        self.hold = (np.zeros(len(self.t), dtype=bool) if hold is None
                     else np.asarray(hold, dtype=bool).reshape(-1))
        if len(self.hold) != len(self.t) or not len(self.t):
            raise ValueError("TimedKeys needs times (K,), values (K, D) and a hold flag per key, K >= 1")
        if not (np.isfinite(self.t).all() and np.isfinite(self.values).all()):
            raise ValueError("Out of range float values are not JSON compliant")

    def __len__(self) -> int:
        return len(self.t)

    def key_dicts(self, start: int = 0, stop: int | None = None) -> list[dict]:
        """Keys ``start .. stop - 1`` as Lottie keyframe dicts."""
        last = len(self.t) - 1
        out = []
        rows = zip(range(start, last + 1), self.t[start:stop].tolist(), self.values[start:stop].tolist(),
                   self.hold[start:stop].tolist())
        for j, t, row, held in rows:
            key = {"t": t, "s": row}
            if j != last:
                if held:
                    key["h"] = 1
                else:
                    key["i"] = {"x": [1.0], "y": [1.0]}
                    key["o"] = {"x": [0.0], "y": [0.0]}
            out.append(key)
        return out

    def chunks(self, block: int = _DICT_BLOCK) -> Iterator[str]:
        return _json_blocks(len(self), self.key_dicts, block)


ARRAY_KEYS = (FrameKeys, BezierKeys, TimedKeys)
"""The key lists kept as arrays (expanded by :func:`plain_document`)."""


class _DictBlocks:
    """A long list of key dicts (``--motion bezier``) written as JSON a
    block at a time: the same characters as ``json.dumps`` of the list with
    compact separators, never the whole text at once."""

    def __init__(self, items: list) -> None:
        self.items = items

    def chunks(self, block: int = _DICT_BLOCK) -> Iterator[str]:
        return _json_blocks(len(self.items), lambda a, b: self.items[a:b], block)


def plain_document(doc: dict) -> dict:
    """``doc`` with every array key list (:data:`ARRAY_KEYS`) expanded into keyframe
    dicts (a document ``json.dumps`` can write); ``doc`` is not changed."""
    if isinstance(doc, dict):
        return {k: plain_document(v) for k, v in doc.items()}
    if isinstance(doc, list):
        return [plain_document(v) for v in doc]
    if isinstance(doc, ARRAY_KEYS):
        return doc.key_dicts()
    return doc


def document_chunks(doc: dict) -> Iterator[str]:
    """The compact JSON text of a Lottie document (a :func:`build_lottie`
    result, plain or compact) in pieces: the same characters as
    ``json.dumps(plain_document(doc), separators=(",", ":"),
    allow_nan=False)``, with each array key list (:data:`ARRAY_KEYS`) written a block
    at a time, so the text of a million keys is never whole in memory."""
    lists: dict[str, FrameKeys | BezierKeys | TimedKeys | _DictBlocks] = {}
    tag = secrets.token_hex(8)

    def placeholder(value) -> str:
        token = f"@kfeditor-frame-keys-{tag}-{len(lists)}@"
        lists[token] = value
        return token

    def skeleton(node):
        # A subtree without key lists is kept as it is (not copied: a
        # document of 100k Bezier keys would double).
        if isinstance(node, dict):
            new = {k: skeleton(v) for k, v in node.items()}
            return node if all(new[k] is v for k, v in node.items()) else new
        if isinstance(node, list):
            if len(node) > _DICT_BLOCK and all(type(v) is dict for v in node):
                return placeholder(_DictBlocks(node))        # long key lists: written a block at a time
            new = [skeleton(v) for v in node]
            return node if all(a is b for a, b in zip(new, node)) else new
        if isinstance(node, ARRAY_KEYS):
            return placeholder(node)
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
