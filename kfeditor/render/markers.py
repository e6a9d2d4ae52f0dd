"""Markers and sprites on GL: the antialiased squares and circles (instanced
quads of the marker shader: virtual keyframes, speed points, rings, the time
dot), the keyframe teapot *sprite* and the blue teapot.

Keyframe teapots are one sprite: the tessellated, shaded mesh rendered once
(4x MSAA, premultiplied alpha) and drawn as pixel-aligned instanced quads, so
1,000s of keyframes cost 1,000s of quads instead of millions of triangles.
The blue teapot, which turns with the heading, is drawn from the mesh every
frame, supersampled in a small offscreen target.

Where the markers go (instance positions, thinning, the blue teapot's pose)
is decided without GL in :mod:`kfeditor.render.canvas_geometry` and
:mod:`kfeditor.render.canvas_kinds`.
"""
from __future__ import annotations

import ctypes
import math

import numpy as np
from OpenGL import GL

from kfeditor.render import shaders, style
from kfeditor.render.canvas_geometry import Color
from kfeditor.render.canvas_kinds import MarkerStyle
from kfeditor.render.gl import (
    Buffer,
    MultisampleTarget,
    Program,
    TextureTarget,
    attrib,
    blend_premultiplied,
    blend_straight,
    blit,
)
from kfeditor.render.teapot import marker_mesh

LOC_CENTER = 3          # the per-marker centre attribute of the marker, sprite and teapot shaders


def object_box(px: float = 1.0) -> int:
    """Side in pixels of the square the blue teapot is drawn in (any rotation
    fits), at ``px`` framebuffer pixels per logical pixel."""
    return 2 * int(math.ceil(style.OBJECT_SIZE_PX * px * 0.6)) + 4


def bind_centres(vao: int, vbo: Buffer, first: int) -> None:
    """Bind ``vao`` with its per-instance centre attribute (:data:`LOC_CENTER`,
    two floats, divisor 1) read from ``vbo`` from instance ``first`` on.
    Serves :class:`MarkerPainter` and
    :class:`kfeditor.render.timing_gl.TimingPainter`."""
    GL.glBindVertexArray(vao)
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, vbo.id)
    GL.glEnableVertexAttribArray(LOC_CENTER)
    GL.glVertexAttribPointer(LOC_CENTER, 2, GL.GL_FLOAT, GL.GL_FALSE, 8, ctypes.c_void_p(8 * first))
    GL.glVertexAttribDivisor(LOC_CENTER, 1)


class MarkerPainter:
    """The GL objects for markers: programs, the instance VBO, the teapot
    meshes, the sprite and the blue teapot's targets.  Create, use and
    release it with a GL 3.3 core context current (the caller saves state).
    ``px``: framebuffer pixels per logical pixel (sizes of ``style`` times it)."""

    def __init__(self, samples: int = style.MSAA_SAMPLES, object_segments: int = style.OBJECT_SEGMENTS,
                 px: float = 1.0) -> None:
        self.samples = samples
        self.px = float(px)
        self._marker = Program(shaders.MARKER_VS, shaders.MARKER_FS)
        self._teapot = Program(shaders.TEAPOT_VS, shaders.TEAPOT_FS)
        self._sprite_prog = Program(shaders.SPRITE_VS, shaders.SPRITE_FS)
        self._quad_prog = Program(shaders.QUAD_VS, shaders.SPRITE_FS)
        self._inst_vbo = Buffer()
        self._inst_vbo.upload(np.zeros((1, 2), np.float32))
        self._empty_vao, self._inst_vao = GL.glGenVertexArrays(2)
        self._meshes: dict[int, tuple[int, Buffer, Buffer, int]] = {}
        self._object_targets: list[TextureTarget] = []
        self._sprite: TextureTarget | None = None
        self.sprite_size = (0, 0)
        self._object_segments = int(object_segments)
        self._mesh_half_height = float(np.abs(marker_mesh(
            self._object_segments, style.TEAPOT_TILT_DEG, style.TEAPOT_YAW_DEG)[0][:, 1]).max())

    def release(self) -> None:
        """Free every GL object (call with the same context current)."""
        for t in (self._sprite, *self._object_targets):
            if t is not None:
                t.delete()
        self._sprite = None
        self._object_targets = []
        for p in (self._marker, self._teapot, self._sprite_prog, self._quad_prog):
            p.delete()
        self._inst_vbo.delete()
        for vao, vbo, ibo, _ in self._meshes.values():
            vbo.delete()
            ibo.delete()
            GL.glDeleteVertexArrays(1, [vao])
        self._meshes = {}
        GL.glDeleteVertexArrays(2, [self._empty_vao, self._inst_vao])

    def upload_instances(self, centres: np.ndarray) -> None:
        """The ``(I, 2)`` float32 marker centres (relative to the geometry origin)."""
        self._inst_vbo.upload(centres)

    # -- squares and circles ---------------------------------------------------
    def _bind_instances(self, first: int) -> None:
        """Point the per-instance centre attribute at instance ``first``."""
        bind_centres(self._inst_vao, self._inst_vbo, first)

    def _uniforms(self, shape: int, size: float, fill: Color, border: Color, border_px: float,
                  proj: np.ndarray, w: int, h: int) -> None:
        m = self._marker
        m.use_on_canvas(proj, w, h)
        m.set_f("u_size", size)
        m.set_i("u_shape", shape)
        m.set_f("u_fill", *fill)
        m.set_f("u_border", *border)
        m.set_f("u_border_px", border_px)

    def draw_group(self, first: int, count: int, st: MarkerStyle, proj: np.ndarray, w: int, h: int) -> None:
        """Instances ``first .. first + count`` of the instance VBO in style ``st``."""
        if count == 0:
            return
        self._uniforms(st.shape, st.size, st.fill, st.border, style.MARKER_BORDER_PX * self.px, proj, w, h)
        self._bind_instances(first)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)

    def draw_at(self, rel_xy: np.ndarray, shape: int, size: float, fill: Color, border: Color, border_px: float,
                proj: np.ndarray, w: int, h: int) -> None:
        """One marker at a position given as a constant attribute (no VBO change)."""
        self._uniforms(shape, size, fill, border, border_px, proj, w, h)
        GL.glBindVertexArray(self._empty_vao)
        GL.glDisableVertexAttribArray(LOC_CENTER)
        GL.glVertexAttrib2f(LOC_CENTER, float(rel_xy[0]), float(rel_xy[1]))
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)

    # -- the keyframe sprite ---------------------------------------------------
    def drop_sprite(self) -> None:
        """Forget the sprite (a new ``px``): the next :meth:`ensure_sprite` renders it again."""
        if self._sprite is not None:
            self._sprite.delete()
        self._sprite = None
        self.sprite_size = (0, 0)

    def ensure_sprite(self) -> None:
        """Render the teapot mesh once into a premultiplied-alpha sprite."""
        if self._sprite is not None:
            return
        size = style.TEAPOT_SIZE_PX * self.px
        sw = 2 * int(math.ceil(size / 2)) + 4
        sh = 2 * int(math.ceil(size * self._mesh_half_height)) + 4
        ms = MultisampleTarget(sw, sh, max(self.samples, 4))
        self._sprite = TextureTarget(sw, sh, filter=GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, ms.fbo)
        GL.glViewport(0, 0, sw, sh)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glDisable(GL.GL_BLEND)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glClearColor(0.0, 0.0, 0.0, 0.0)
        GL.glClearDepth(1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        self._draw_mesh(np.zeros(2), np.eye(2), style.TEAPOT_COLOR, size, np.eye(4), sw, sh, z0=0.0, zscale=1.0,
                        segments=style.SPRITE_SEGMENTS)
        blit(ms.fbo, self._sprite.fbo, 0, 0, sw, sh)
        ms.delete()
        self.sprite_size = (sw, sh)

    def draw_sprites(self, first: int, count: int, proj: np.ndarray, w: int, h: int) -> None:
        """The keyframe sprite at instances ``first .. first + count`` (call :meth:`ensure_sprite` first)."""
        if count == 0:
            return
        sp = self._sprite_prog
        sp.use_on_canvas(proj, w, h)
        sp.set_f("u_sprite", *self.sprite_size)
        sp.set_i("u_tex", 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, self._sprite.texture)
        blend_premultiplied()
        self._bind_instances(first)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)
        blend_straight()

    # -- the blue teapot -------------------------------------------------------
    def draw_object(self, p: np.ndarray, lo: np.ndarray, rot: np.ndarray, out_fbo: int, w: int, h: int) -> None:
        """The blue teapot centred on framebuffer pixel ``p`` (subpixel exact):
        drawn from the mesh into a ``OBJECT_SUPERSAMPLE`` x larger single-sample
        target (cheaper than MSAA on llvmpipe), box-filtered down by 2:1
        blits, and blended (premultiplied) into the square at ``lo`` of the
        ``w x h`` framebuffer ``out_fbo``."""
        size = object_box(self.px)
        f = style.OBJECT_SUPERSAMPLE
        if not self._object_targets or self._object_targets[-1].width != size:
            for t in self._object_targets:
                t.delete()
            sizes = []
            s = size * f
            while s > size:
                sizes.append(s)
                s //= 2
            self._object_targets = [TextureTarget(s, s, depth=(k == 0)) for k, s in enumerate(sizes)] + \
                [TextureTarget(size, size, depth=not sizes, filter=GL.GL_NEAREST)]
        big = self._object_targets[0]
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, big.fbo)
        GL.glViewport(0, 0, big.width, big.height)
        GL.glDisable(GL.GL_BLEND)
        GL.glClearColor(0.0, 0.0, 0.0, 0.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        centre = (np.asarray(p, np.float64) - lo) / size * 2.0 - 1.0     # clip coordinates in the box
        self._draw_mesh(centre, rot, style.OBJECT_COLOR, style.OBJECT_SIZE_PX * self.px, np.eye(4), size, size,
                        z0=0.0, zscale=0.5)
        for a, b in zip(self._object_targets[:-1], self._object_targets[1:]):
            blit(a.fbo, b.fbo, 0, 0, a.width, a.height, dst=(0, 0, b.width, b.height), linear=True)
        small = self._object_targets[-1]
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, out_fbo)
        GL.glViewport(0, 0, w, h)
        GL.glEnable(GL.GL_BLEND)
        blend_premultiplied()
        q = self._quad_prog
        q.use()
        q.set_f("u_rect", float(lo[0]), float(lo[1]), float(lo[0] + size), float(lo[1] + size))
        q.set_f("u_viewport", w, h)
        q.set_i("u_tex", 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, small.texture)
        GL.glBindVertexArray(self._empty_vao)
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)
        blend_straight()

    def draw_meshes(self, poses: list[tuple[np.ndarray, np.ndarray]], color: Color, size: float,
                    proj: np.ndarray, w: int, h: int) -> None:
        """The shaded mesh at each ``(position relative to the origin, 2x2
        rotation)`` of ``poses`` into the bound (multisampled) framebuffer,
        later ones on top: each gets its own slice of the depth range, so
        one depth clear serves them all (the ghosts of the object)."""
        g = len(poses)
        if not g:
            return
        GL.glClear(GL.GL_DEPTH_BUFFER_BIT)
        for i, (xy, rot) in enumerate(poses):
            self._draw_mesh(xy, rot, color, size, proj, w, h, z0=0.9 - 1.8 * (i + 0.5) / g, zscale=2.0 / g)

    def draw_texture(self, texture: int, w: int, h: int) -> None:
        """A premultiplied ``w x h`` texture over the whole bound ``w x h`` framebuffer."""
        GL.glEnable(GL.GL_BLEND)
        blend_premultiplied()
        q = self._quad_prog
        q.use()
        q.set_f("u_rect", 0.0, 0.0, float(w), float(h))
        q.set_f("u_viewport", w, h)
        q.set_i("u_tex", 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, texture)
        GL.glBindVertexArray(self._empty_vao)
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)
        blend_straight()

    def _mesh(self, segments: int) -> tuple[int, Buffer, Buffer, int]:
        """``(vao, vbo, ibo, index count)`` of the teapot tessellated ``segments`` per patch edge."""
        if segments not in self._meshes:
            pos, nrm, tris = marker_mesh(segments, style.TEAPOT_TILT_DEG, style.TEAPOT_YAW_DEG)
            vao = GL.glGenVertexArrays(1)
            vbo, ibo = Buffer(), Buffer(GL.GL_ELEMENT_ARRAY_BUFFER)
            GL.glBindVertexArray(vao)
            vbo.upload(np.hstack([pos, nrm]).astype(np.float32))
            attrib(0, 3, 6, 0)
            attrib(1, 3, 6, 3)
            ibo.upload(tris.astype(np.uint32).ravel())   # binds the IBO into this VAO
            GL.glBindVertexArray(0)
            self._meshes[segments] = (vao, vbo, ibo, int(tris.size))
        return self._meshes[segments]

    def _draw_mesh(self, rel_xy: np.ndarray, rot: np.ndarray, color: Color, size: float, proj: np.ndarray,
                   w: int, h: int, z0: float, zscale: float, segments: int | None = None) -> None:
        """The shaded teapot mesh, ``size`` pixels wide, at a constant-attribute position."""
        vao, _, _, count = self._mesh(self._object_segments if segments is None else segments)
        t = self._teapot
        t.use_on_canvas(proj, w, h)
        t.set_f("u_size", size)
        t.set_mat2("u_rot", rot)
        t.set_f("u_z0", z0)
        t.set_f("u_zstep", 0.0)
        t.set_f("u_zscale", zscale)
        t.set_f("u_color", *color)
        light = np.asarray(style.LIGHT_DIR, np.float64)
        t.set_f("u_light", *(light / np.linalg.norm(light)))
        t.set_f("u_ambient", style.TEAPOT_AMBIENT)
        t.set_f("u_specular", style.TEAPOT_SPECULAR)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glBindVertexArray(vao)
        GL.glDisableVertexAttribArray(LOC_CENTER)
        GL.glVertexAttrib2f(LOC_CENTER, float(rel_xy[0]), float(rel_xy[1]))
        GL.glDrawElements(GL.GL_TRIANGLES, count, GL.GL_UNSIGNED_INT, None)
        GL.glDisable(GL.GL_DEPTH_TEST)
