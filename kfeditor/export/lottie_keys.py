"""Per-frame Lottie keys that stay arrays: :class:`FrameKeys` holds a
property's one-linear-key-per-frame list as one float64 array (~8 bytes a
value, not ~1 KB a key dict), :func:`document_chunks` writes a document
holding such lists a block of keys at a time, byte for byte the JSON of
:func:`plain_document`'s expanded form.  So the text of a million keys is
never whole in memory.  :mod:`kfeditor.export.lottie` builds the documents,
:mod:`kfeditor.export.lottie_replay` reads the arrays back as a player does.
"""
from __future__ import annotations

import json
import math
import re
import secrets
from collections.abc import Iterator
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
