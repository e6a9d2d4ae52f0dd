"""Lines drawn under a canvas's curve, in its static layer (the
editor's other objects, dimmed).

The caller hands :class:`CanvasRenderer` an :class:`Underlay`: world-space
polylines, one colour and width, and a ``key`` that changes whenever the
lines do.  Their strips are built once per (key, zoom) into a VBO of their
own (the same stroke shader and vertex layout as the curve), drawn in one
``glMultiDrawArrays`` into the static layer just under the curve, so an
idle frame, a pan, playback and a drag of the canvas's own curve cost them
nothing but what the static layer already costs (a partial redraw draws
them under the same scissor, so its pixels equal a full redraw's).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from OpenGL import GL

from kfeditor.render import style
from kfeditor.render.geometry import STRIP_FLOATS, stroke_strip
from kfeditor.render.gl import Buffer, Program, attrib


@dataclass
class Underlay:
    """What to draw: ``lines`` (world ``(M, 2)`` arrays), ``color`` (RGBA),
    ``width_px``; ``key``: equal keys promise equal lines."""

    key: tuple
    lines: list = field(default_factory=list)
    color: tuple = (0.35, 0.38, 0.45, 0.45)
    width_px: float = 1.5


def underlay_key(under: Underlay | None, scale: tuple[float, float]) -> tuple | None:
    """What the static layer's picture of ``under`` depends on (None: nothing drawn)."""
    if under is None or not under.lines:
        return None
    return (under.key, float(scale[0]), float(scale[1]), tuple(under.color), float(under.width_px))


class UnderlayStrips:
    """The GL side: a VBO of the underlay's strips, rebuilt when its key or the zoom changes."""

    def __init__(self) -> None:
        self.vbo = Buffer()
        self.vao = GL.glGenVertexArrays(1)
        GL.glBindVertexArray(self.vao)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.vbo.id)
        attrib(0, 2, STRIP_FLOATS, 0)
        attrib(1, 2, STRIP_FLOATS, 2)
        attrib(2, 1, STRIP_FLOATS, 4)
        GL.glBindVertexArray(0)
        self.key = None
        self.origin = np.zeros(2)
        self.firsts = np.zeros(0, np.int32)
        self.counts = np.zeros(0, np.int32)
        self.builds = 0            # VBO rebuilds (tests and the bench: idle frames add none)

    def ensure(self, under: Underlay | None, scale: tuple[float, float]) -> tuple | None:
        """Build for ``under`` at ``scale``; returns the key the static layer depends on."""
        key = underlay_key(under, scale)
        if key is None:
            self.key = None
            self.counts = np.zeros(0, np.int32)
            return None
        if key == self.key:
            return key
        pts = [np.asarray(p, np.float64).reshape(-1, 2) for p in under.lines]
        allp = np.concatenate([p for p in pts if len(p)]) if any(len(p) for p in pts) else np.zeros((0, 2))
        self.origin = 0.5 * (allp.min(axis=0) + allp.max(axis=0)) if len(allp) else np.zeros(2)
        data, firsts, counts, first = [], [], [], 0
        for p in pts:
            if len(p) < 2:
                continue
            arr = stroke_strip(p - self.origin, scale, under.width_px, style.FEATHER_PX)
            if len(arr):
                data.append(arr)
                firsts.append(first)
                counts.append(len(arr))
                first += len(arr)
        self.vbo.upload(np.concatenate(data) if data else np.zeros((0, STRIP_FLOATS), np.float32))
        self.firsts, self.counts = np.array(firsts, np.int32), np.array(counts, np.int32)
        self.key = key
        self.builds += 1
        return key

    def draw(self, program: Program, view_proj: np.ndarray, w: int, h: int, under: Underlay) -> None:
        """Every line in one draw call (the stroke program, premultiplied as the curve's)."""
        if not len(self.counts):
            return
        m = np.eye(4)
        m[0, 3], m[1, 3] = self.origin
        program.use_on_canvas(view_proj @ m, w, h)
        program.set_f("u_feather", style.FEATHER_PX)
        program.set_f("u_color", *under.color)
        program.set_f("u_half_width", under.width_px / 2.0)
        GL.glBindVertexArray(self.vao)
        GL.glMultiDrawArrays(GL.GL_TRIANGLE_STRIP, self.firsts, self.counts, len(self.counts))
        GL.glBindVertexArray(0)

    def release(self) -> None:
        self.vbo.delete()
        GL.glDeleteVertexArrays(1, [self.vao])
