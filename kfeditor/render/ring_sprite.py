"""Selection rings as one small texture each, drawn by the editor as ImGui
images: a ring is then two triangles, where an antialiased ImGui circle of
the same size is about a hundred (a thousand selected keyframes cost a
software rasterizer some 20 ms a frame that way).

The texture is white with the ring's coverage in alpha (straight alpha, as
ImGui blends), tinted by the image colour; the band has the stroke
shader's one-pixel ramp on both edges.  Draw it at whole pixels
(:func:`ring_origin`): it is sampled ``GL_NEAREST``.
"""
from __future__ import annotations

import math

import numpy as np
from OpenGL import GL

from kfeditor.render.gl import new_texture


def ring_alpha(radius_px: float, thickness_px: float) -> np.ndarray:
    """``(S, S)`` float32 coverage of a ring of centre radius ``radius_px`` and
    width ``thickness_px`` centred in an ``S x S`` square (``S`` even)."""
    half = radius_px + thickness_px / 2.0 + 1.0
    size = 2 * int(math.ceil(half))
    c = (np.arange(size) + 0.5) - size / 2.0
    d = np.hypot(c[None, :], c[:, None])
    return np.clip(thickness_px / 2.0 + 0.5 - np.abs(d - radius_px), 0.0, 1.0).astype(np.float32)


def ring_origin(x: float, y: float, size: int) -> tuple[float, float]:
    """Top-left corner, at a whole pixel, of a ``size`` ring image centred at
    ``(x, y)`` (within half a pixel)."""
    return float(round(x - size / 2.0)), float(round(y - size / 2.0))


class RingSprites:
    """Ring textures by (radius, thickness), made on first use with the GL
    context current; :meth:`release` frees them (same context)."""

    def __init__(self) -> None:
        self._textures: dict[tuple[float, float], tuple[int, int]] = {}

    def get(self, radius_px: float, thickness_px: float = 2.0) -> tuple[int, int]:
        """``(texture id, size in pixels)`` of the ring."""
        key = (float(radius_px), float(thickness_px))
        if key not in self._textures:
            a = ring_alpha(*key)
            size = a.shape[0]
            rgba = np.empty((size, size, 4), np.uint8)
            rgba[..., :3] = 255
            rgba[..., 3] = np.round(a * 255.0).astype(np.uint8)
            tex = new_texture(size, size, GL.GL_NEAREST, rgba)      # (the ring is symmetric: no flip)
            self._textures[key] = (tex, size)
        return self._textures[key]

    def release(self) -> None:
        if self._textures:
            GL.glDeleteTextures(len(self._textures), [t for t, _ in self._textures.values()])
        self._textures = {}
