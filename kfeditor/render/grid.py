"""The canvas background and grid (minor / major lines, the axes) on GL:
instanced one-pixel lines, so pan and zoom change only uniforms."""
from __future__ import annotations

import math

from OpenGL import GL

from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.geometry import grid_steps
from kfeditor.render.gl import Program


def draw_grid(grid: Program, rect: Program, empty_vao: int, view: Ortho2D, w: int, h: int,
              box: tuple[float, float, float, float] | None, px: float = 1.0, lines: bool = True) -> None:
    """The background ``box`` (world rectangle, or None), then, with ``lines``,
    the minor / major grid lines and the axes; lines at least
    ``GRID_MIN_SPACING_PX * px`` apart."""
    sx, sy = float(view.scale[0]), float(view.scale[1])
    cx, cy = float(view.center[0]), float(view.center[1])

    def fb_x(x):
        return (x - cx) * sx + w / 2.0

    def fb_y(y):
        return (y - cy) * sy + h / 2.0

    GL.glBindVertexArray(empty_vao)
    if box is not None:
        rp = rect
        rp.use()
        rp.set_f("u_viewport", w, h)
        rp.set_f("u_rect", fb_x(box[0]), fb_y(box[1]), fb_x(box[2]), fb_y(box[3]))
        rp.set_f("u_color", *style.BACKGROUND)
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)
    if not lines:
        return
    g = grid
    g.use()
    g.set_f("u_viewport", w, h)
    g.set_f("u_width", float(max(round(px), 1)))
    g.set_f("u_minor_color", *style.GRID_MINOR)
    g.set_f("u_major_color", *style.GRID_MAJOR)
    for axis, (s_, c, f, extent) in enumerate(((sx, cx, fb_x, w), (sy, cy, fb_y, h))):
        step, every = grid_steps(s_, style.GRID_MIN_SPACING_PX * px)
        spacing = step * s_
        phase = math.floor(f(round(c / (step * every)) * (step * every))) + 0.5
        k0 = math.ceil((-1.0 - phase) / spacing)
        first = phase + k0 * spacing
        count = int(math.floor((extent + 1.0 - first) / spacing)) + 1
        g.set_i("u_axis", axis)
        g.set_f("u_span", 0.0, float(h if axis == 0 else w))
        if 0 < count < 100000:
            g.set_f("u_first", first)
            g.set_f("u_spacing", spacing)
            g.set_i("u_first_index", k0 % every)
            g.set_i("u_every", every)
            GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)
    g.set_f("u_minor_color", *style.GRID_AXIS)
    g.set_f("u_major_color", *style.GRID_AXIS)
    g.set_i("u_every", 1)
    g.set_i("u_first_index", 0)
    g.set_f("u_spacing", 0.0)
    for axis, pos, extent in ((0, fb_x(0.0), h), (1, fb_y(0.0), w)):
        if -2.0 < pos < (w if axis == 0 else h) + 2.0:
            g.set_i("u_axis", axis)
            g.set_f("u_span", 0.0, float(extent))
            g.set_f("u_first", math.floor(pos) + 0.5)
            GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, 1)
