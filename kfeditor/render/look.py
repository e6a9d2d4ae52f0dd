"""What a render shows and on what: the layers (``render --show``) and the
background (``render --background``), parsed once for the command line and
the editor's Export dialog, and the read-back fix for a transparent
background.  No GL.

Layers, bottom first; each is a kind of thing, never one object, so a scene
of many objects shows every visible object's part of a layer:

=============  ==============================================================
``grid``       the grid lines and the axes
``path``       the curves and the lines to the virtual keyframes
``keyframes``  the keyframe teapots and the virtual-keyframe squares
``objects``    the animated objects' sprites (today's blue teapot)
=============  ==============================================================

Transparency.  The renderer blends straight-alpha sources with
``(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)`` on colour and ``(ONE,
ONE_MINUS_SRC_ALPHA)`` on alpha, and premultiplied sprites with ``(ONE,
ONE_MINUS_SRC_ALPHA)``.  Over a background cleared to ``(0, 0, 0, 0)`` that
is exactly the premultiplied "over" operator, and multisample resolves and
box filters average premultiplied values, which is right; so a transparent
frame comes back premultiplied, and :func:`unpremultiply` turns it into the
straight alpha PNG stores.  Over an opaque background nothing changes: the
colour blend is the same and alpha stays 1.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from kfeditor.core.errors import UsageError

LAYERS = ("grid", "path", "keyframes", "objects")
"""Every layer, bottom first (the ``--show`` items)."""

Color = tuple[float, float, float, float]
TRANSPARENT = "transparent"
_HEX = re.compile(r"#([0-9a-fA-F]{6})")


@dataclass(frozen=True)
class Look:
    """``show``: the layers drawn (a subset of :data:`LAYERS`); ``background``:
    the clear colour ``(r, g, b, a)`` in [0, 1], alpha 1 or 0 (transparent),
    or None for the canvas's own (today's paper white).  The default is
    today's picture."""

    show: frozenset[str] = frozenset(LAYERS)
    background: Color | None = None

    def __post_init__(self) -> None:
        unknown = set(self.show) - set(LAYERS)
        if unknown:
            raise ValueError(f"unknown layer(s) {sorted(unknown)}; layers: {', '.join(LAYERS)}")
        object.__setattr__(self, "show", frozenset(self.show))

    @property
    def transparent(self) -> bool:
        """Whether the background is see-through (frames come back with straight alpha)."""
        return self.background is not None and self.background[3] == 0.0

    def shows(self, layer: str) -> bool:
        """Whether ``layer`` (one of :data:`LAYERS`) is drawn."""
        return layer in self.show

    def clear_color(self, canvas_color: Color) -> Color:
        """The colour the canvas is cleared to: ``background``, else ``canvas_color``."""
        return canvas_color if self.background is None else self.background


DEFAULT_LOOK = Look()


def parse_show(text: str, option: str = "--show") -> frozenset[str]:
    """``"grid,objects"`` -> the set of layers.  Items are separated by
    commas (spaces around them ignored, repeats allowed); an empty list
    shows the background alone.  An unknown item is a ``UsageError``
    naming it and the known ones."""
    items = [s.strip() for s in str(text).split(",")]
    if items == [""]:
        return frozenset()
    for s in items:
        if s not in LAYERS:
            what = "an empty item" if s == "" else f"unknown item {s!r}"
            raise UsageError(f"{option} {text}: {what} (choose from {', '.join(LAYERS)}, "
                             "separated by commas)")
    return frozenset(items)


def parse_background(text: str, option: str = "--background") -> Color:
    """``"#rrggbb"`` (either case) -> ``(r, g, b, 1)`` in [0, 1] (``v / 255``
    exactly, so the picture holds the very bytes); ``"transparent"`` ->
    ``(0, 0, 0, 0)``.  Anything else is a ``UsageError``."""
    s = str(text).strip()
    if s.lower() == TRANSPARENT:
        return (0.0, 0.0, 0.0, 0.0)
    m = _HEX.fullmatch(s)
    if m is None:
        raise UsageError(f"{option} {text}: not a colour (give #rrggbb, for example #ffffff, or transparent)")
    v = m.group(1)
    return (int(v[0:2], 16) / 255.0, int(v[2:4], 16) / 255.0, int(v[4:6], 16) / 255.0, 1.0)


def format_show(show: frozenset[str]) -> str:
    """The ``--show`` text of a set of layers, in :data:`LAYERS` order."""
    return ",".join(layer for layer in LAYERS if layer in show)


def unpremultiply(img: np.ndarray) -> np.ndarray:
    """Turn an ``(H, W, 4)`` uint8 premultiplied RGBA frame into straight
    alpha, in place, and return it.  Only partly covered pixels change
    (``rgb * 255 / a``, rounded, at most 255); a fully transparent pixel
    keeps the colour 0 it has (premultiplied colour never exceeds alpha:
    every blend step and every average keeps ``rgb <= a``, and rounding is
    monotonic); an opaque one stays as it is.  The partly covered pixels
    are found first, so a frame that is mostly empty or mostly opaque costs
    about one pass over its alpha channel."""
    flat = img.reshape(-1, 4)
    a = flat[:, 3]
    # (a - 1) wraps 0 to 255: one comparison finds 0 < a < 255
    part = np.flatnonzero((a - np.uint8(1)) < np.uint8(254))
    if part.size:
        px = flat[part].astype(np.float32)
        alpha = px[:, 3:4]
        rgb = np.minimum(np.floor(px[:, :3] * (255.0 / alpha) + 0.5), 255.0)
        flat[part, :3] = rgb.astype(np.uint8)
    return img
