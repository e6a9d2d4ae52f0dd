"""CanvasRenderer: draws one editor canvas (the Keyframes path view or the
Speed Curve view) into a multisampled framebuffer and returns the resolved
texture.  The editor shows that texture with ``imgui.image`` (flip the V
coordinate: GL's origin is bottom-left); ``kfeditor render`` and the golden
tests read it back with ``read_pixels``.

Retained geometry
-----------------
Curve strips and marker instance positions live in VBOs built for a key
``(curve object, curve.revision, view scale)``.  They are rebuilt only when
that key changes: an edit (new revision) or a zoom (new scale).  Pan changes
only the projection uniform; playback moves the animated teapot through a
constant vertex attribute; selection and hover are uniforms too.  Every
rebuild increments ``rebuild_count``, so tests can prove idle frames and pans
cost no rebuild.

Layers
------
What does not depend on the time, the selection or the hover (background,
grid, curves, keyframe markers) is drawn into a *static layer* texture, redrawn
only when the geometry or the view (pan, zoom, size) changes.  A frame copies
that layer and redraws only the small rectangles around the dynamic items (the
blue teapot, the rings, the speed window's time dot) through the multisampled
buffer.  A frame whose inputs are all unchanged does no GL work at all.
Counters: ``rebuild_count`` (VBO rebuilds), ``layer_count`` (static layer
redraws), ``frame_count`` (frames composited).

An edit that moves a few control points (a keyframe drag) and leaves the view
alone redraws the static layer only inside the rectangle the change can reach
(old and new polyline of the touched segments, their markers, under a
scissor), and copies only that rectangle to the output: a drag frame on
10,000 keyframes then costs a small rectangle of fill, not the whole canvas.
``partial_layer_count`` counts those; the result equals a full redraw.

Keyframe teapots are one *sprite*: the tessellated, shaded mesh rendered once
(4x MSAA, premultiplied alpha) and drawn as pixel-aligned instanced quads, so
1,000s of keyframes cost 1,000s of quads instead of millions of triangles.
The blue teapot, which turns with the heading, is drawn from the mesh every
frame.

Positions are stored relative to an origin (float64 on the CPU, folded into
the projection) so float32 VBOs keep their precision far from (0, 0).
"""
from __future__ import annotations

import copy
import ctypes
import math

import numpy as np
from OpenGL import GL

from kfeditor.render import shaders, style
from kfeditor.render.geometry import STRIP_FLOATS, bounds_of, nice_step, stroke_strip
from kfeditor.render.gl import (Buffer, MultisampleTarget, Program, SavedState, TextureTarget, attrib,
                               blit)
from kfeditor.render.teapot import marker_mesh

KINDS = ("path", "speed")
_LOC_CENTER = 3


def grid_steps(scale_px, min_spacing_px=style.GRID_MIN_SPACING_PX):
    """Minor grid step in world units for ``scale_px`` pixels per unit, and how
    many minor steps make a major one (so majors land on 1, 2, 5 x 10^k too)."""
    step = nice_step(min_spacing_px / scale_px)
    mant = round(step / 10.0 ** math.floor(math.log10(step) + 1e-12))
    return step, (2 if mant == 5 else 5)


def _translate(origin):
    m = np.eye(4)
    m[0, 3], m[1, 3] = origin
    return m


UPRIGHT_TIE = 1e-9
"""A heading within this many radians of straight up or down is not mirrored."""


def _rotation(angle, keep_upright=True):
    """2x2 in-plane rotation of the marker by ``angle`` (radians).  With
    ``keep_upright`` a heading to the left mirrors the teapot instead of
    turning it upside down (its spout still points along the heading).
    Headings within ``UPRIGHT_TIE`` of vertical are never mirrored, so an
    ulp of rounding in the heading (which differs between CPUs) cannot
    flip the picture of a path that runs straight up or down."""
    if not math.isfinite(angle):
        return np.eye(2)
    if keep_upright and math.cos(angle) < -UPRIGHT_TIE:
        a = angle - math.pi
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s], [s, c]]) @ np.diag([-1.0, 1.0])
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


class _Geometry:
    """What one build produced: draw ranges into the shared VBOs, plus what
    the next build needs to find the pixels an edit touched."""

    def __init__(self):
        self.origin = np.zeros(2)
        self.strips = []          # (first, count, color, width_px)
        self.markers_drawn = 0    # keyframe sprites after de-duplication
        self.groups = {}          # name -> (first instance, count)
        self.points = None        # (n, 2) control points built from (world)
        self.alpha = None
        self.line = None          # (M, 2) drawn polyline (world)
        self.line_starts = None   # (S,) index in ``line`` of each segment's first sample
        self.line_counts = None   # (S,) samples per segment
        self.line_vstart = None   # (M + 1,) first strip vertex of each polyline point (None: not in place-able)
        self.line_first = 0       # VBO vertex index where the path strip starts
        self.strip_data = None    # the strip VBO's contents (path canvases), for in-place updates


def _touched_segments(moved: np.ndarray, S: int) -> np.ndarray:
    """Sorted segments (of ``S``) that use any moved control point: segment
    k uses points k .. k+3."""
    segs = np.unique((moved[:, None] - np.arange(4)[None, :]).ravel())
    return segs[(segs >= 0) & (segs < S)]


class CanvasRenderer:
    """Draw a canvas of ``kind`` ``"path"`` (Keyframes window, headless render)
    or ``"speed"`` (Speed Curve window).  Create and use it only while a GL
    3.3+ core context is current (the editor's, or an ``OffscreenContext``);
    it saves and restores the GL state it changes."""

    def __init__(self, kind="path", samples=style.MSAA_SAMPLES, teapot_segments=style.OBJECT_SEGMENTS):
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, not {kind!r}")
        self.kind = kind
        self.samples = samples
        self.rebuild_count = 0     # geometry (VBO) rebuilds: edits and zooms only
        self.layer_count = 0       # static layer redraws: geometry or view changes
        self.frame_count = 0       # frames composited (identical inputs are skipped)
        self._key = None
        self._built_for = None
        self._static_key = None
        self._frame_key = None
        self._geo = _Geometry()
        self._ms = self._static = self._out = None
        self._out_layer = -1       # layer_count the output texture was last fully copied from
        self._dirty = []           # output rectangles drawn over by the last frame
        self._layer_rect = None    # the last static redraw was only this rectangle (None: all of it)
        self.partial_layer_count = 0   # static redraws limited to a changed rectangle
        self.in_place_count = 0        # rebuilds done by re-tessellating a few segments in place
        self._sprite = None
        with SavedState():
            self._grid = Program(shaders.GRIDLINE_VS, shaders.GRIDLINE_FS)
            self._rect = Program(shaders.QUAD_VS, shaders.RECT_FS)
            self._copy = Program(shaders.GRID_VS, shaders.COPY_FS)
            self._stroke = Program(shaders.STROKE_VS, shaders.STROKE_FS)
            self._marker = Program(shaders.MARKER_VS, shaders.MARKER_FS)
            self._teapot = Program(shaders.TEAPOT_VS, shaders.TEAPOT_FS)
            self._sprite_prog = Program(shaders.SPRITE_VS, shaders.SPRITE_FS)
            self._quad_prog = Program(shaders.QUAD_VS, shaders.SPRITE_FS)
            self._object_targets = []
            self._strip_vbo = Buffer()
            self._inst_vbo = Buffer()
            self._inst_vbo.upload(np.zeros((1, 2), np.float32))
            self._empty_vao, self._stroke_vao, self._inst_vao = GL.glGenVertexArrays(3)
            GL.glBindVertexArray(self._stroke_vao)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._strip_vbo.id)
            attrib(0, 2, STRIP_FLOATS, 0)
            attrib(1, 2, STRIP_FLOATS, 2)
            attrib(2, 1, STRIP_FLOATS, 4)
            self._meshes = {}
            self._object_segments = int(teapot_segments)
            self._mesh_half_height = float(np.abs(marker_mesh(
                self._object_segments, style.TEAPOT_TILT_DEG, style.TEAPOT_YAW_DEG)[0][:, 1]).max())
            GL.glBindVertexArray(0)

    # -- public API ----------------------------------------------------------
    def render(self, scene, view, width, height, time=None, selected=None, hover=None):
        """Draw ``scene`` as seen through ``view`` (an ``Ortho2D``) into a
        ``width x height`` framebuffer and return the GL texture id (RGBA8,
        origin bottom-left: show it with flipped V).

        ``scene``: a ``Scene`` (or, for ``"path"``, a ``Path``; for
        ``"speed"``, a ``SpeedCurve``).  ``time``: normalized time of the
        animated object (blue teapot on the path, blue dot on the speed
        curve), or None for none.  ``selected`` / ``hover``: control point
        indices (virtual ones included) to ring, or None.  The view is resized
        to ``width x height`` if it differs.  Rebuilds geometry only after an
        edit (curve revision) or a zoom (view scale); see the module docstring.
        """
        width, height = int(width), int(height)
        if width < 1 or height < 1:
            raise ValueError(f"framebuffer size must be positive, not {width}x{height}")
        if view.width != width or view.height != height:
            view.resize(width, height)
        curve = self._curve_of(scene)
        with SavedState():
            self._ensure_targets(width, height)
            if self.kind == "path" and self._sprite is None:
                self._make_sprite()
            old_geo, old_key, old_static = self._geo, self._key, self._static_key
            self._ensure_geometry(curve, view)
            proj = view.projection_matrix() @ _translate(self._geo.origin)
            static_key = (self._key, float(view.center[0]), float(view.center[1]), width, height)
            if static_key != self._static_key:
                rect = None
                if (old_static is not None and old_geo is not self._geo and old_key is not None
                        and old_key[1:] == self._key[1:] and old_static[1:] == static_key[1:]):
                    rect = self._changed_rect(old_geo, self._geo, view, width, height)
                self._draw_static(view, proj, width, height, rect)
                self._layer_rect = rect
                self.partial_layer_count += rect is not None
                self._static_key = static_key
                self.layer_count += 1
                self._frame_key = None
            frame_key = (static_key, self.layer_count, getattr(scene, "revision", None),
                         None if time is None else float(time), selected, hover)
            if frame_key != self._frame_key:
                items = self._dynamic_items(scene, curve, view, time, selected, hover)
                self._compose(items, proj, width, height)
                self._frame_key = frame_key
                self.frame_count += 1
        return self._out.texture

    @property
    def texture(self):
        """The texture of the last render (0 before the first)."""
        return self._out.texture if self._out else 0

    @property
    def output_framebuffer(self) -> int:
        """The framebuffer object holding the last render (its colour
        attachment is :attr:`texture`), for ``glBlitFramebuffer``; 0 before
        the first render."""
        return int(self._out.fbo) if self._out else 0

    def read_pixels(self):
        """The last rendered image as ``(H, W, 4)`` uint8 RGBA, top row first."""
        if self._out is None:
            raise RuntimeError("nothing rendered yet")
        # Only the read binding and pack alignment change here: restore just those.
        read_fbo = int(GL.glGetIntegerv(GL.GL_READ_FRAMEBUFFER_BINDING))
        align = int(GL.glGetIntegerv(GL.GL_PACK_ALIGNMENT))
        try:
            return self._out.read()
        finally:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, read_fbo)
            GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, align)

    def release(self):
        """Free every GL object (call with the same context current)."""
        for t in (self._ms, self._static, self._out, self._sprite, *self._object_targets):
            if t is not None:
                t.delete()
        self._ms = self._static = self._out = self._sprite = None
        self._object_targets = []
        for p in (self._grid, self._rect, self._copy, self._stroke, self._marker, self._teapot, self._sprite_prog,
                  self._quad_prog):
            p.delete()
        for b in (self._strip_vbo, self._inst_vbo):
            b.delete()
        for vao, vbo, ibo, _ in self._meshes.values():
            vbo.delete()
            ibo.delete()
            GL.glDeleteVertexArrays(1, [vao])
        self._meshes = {}
        GL.glDeleteVertexArrays(3, [self._empty_vao, self._stroke_vao, self._inst_vao])
        self._key = self._static_key = self._frame_key = None

    # -- targets -----------------------------------------------------------------
    def _ensure_targets(self, w, h):
        if self._out is not None and (self._out.width, self._out.height) == (w, h):
            return
        for t in (self._ms, self._static, self._out):
            if t is not None:
                t.delete()
        self._ms = MultisampleTarget(w, h, self.samples)
        self._static = TextureTarget(w, h)
        self._out = TextureTarget(w, h, filter=GL.GL_NEAREST)
        self._static_key = self._frame_key = None
        self._out_layer = -1

    def _make_sprite(self):
        """Render the teapot mesh once into a premultiplied-alpha sprite."""
        size = style.TEAPOT_SIZE_PX
        sw = 2 * int(math.ceil(size / 2)) + 4
        sh = 2 * int(math.ceil(size * self._mesh_half_height)) + 4
        ms = MultisampleTarget(sw, sh, max(self.samples, 4))
        self._sprite = TextureTarget(sw, sh)
        GL.glBindTexture(GL.GL_TEXTURE_2D, self._sprite.texture)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, GL.GL_NEAREST)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, GL.GL_NEAREST)
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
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

    # -- geometry cache --------------------------------------------------------
    def _curve_of(self, scene):
        return getattr(scene, "path" if self.kind == "path" else "speed", scene)

    def _ensure_geometry(self, curve, view):
        key = (int(curve.revision), float(view.scale[0]), float(view.scale[1]))
        if self._built_for is curve and self._key == key:
            return
        same_scale = self._built_for is curve and self._key is not None and self._key[1:] == key[1:]
        if same_scale and self._update_in_place(curve, view):
            self.in_place_count += 1
        else:
            self._build(curve, view)
        self._built_for, self._key = curve, key
        self._static_key = None
        self.rebuild_count += 1

    def _build(self, curve, view):
        geo = _Geometry()
        pts = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        b = bounds_of(pts)
        if self.kind == "speed":
            geo.origin = np.array([0.5, 0.5])
        elif b is not None:
            geo.origin = np.array([(b[0] + b[2]) / 2, (b[1] + b[3]) / 2])
            # Keep the previous origin while it is still inside the bounds: a
            # drag then leaves untouched pixels bit-identical to a full redraw.
            prev = self._geo.origin if self._geo.points is not None else None
            if prev is not None and b[0] <= prev[0] <= b[2] and b[1] <= prev[1] <= b[3]:
                geo.origin = prev.copy()
        o = geo.origin
        scale = (float(view.scale[0]), float(view.scale[1]))
        strips = []
        if self.kind == "speed":
            box = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float64) - o
            strips.append((stroke_strip(box, scale, style.BOX_WIDTH_PX, style.FEATHER_PX, closed=True),
                           style.BOX_COLOR, style.BOX_WIDTH_PX))
        if len(pts) >= 3:
            for a, c in ((0, 1), (-2, -1)):
                seg = np.array([pts[a], pts[c]]) - o
                strips.append((stroke_strip(seg, scale, style.HANDLE_WIDTH_PX, style.FEATHER_PX),
                               style.HANDLE_COLOR, style.HANDLE_WIDTH_PX))
            # Non-uniform scales (speed window): subdivide for the denser axis.
            ppu = view.px_per_unit if self.kind == "path" else float(max(scale))
            line_world = np.asarray(curve.polyline(ppu), dtype=np.float64).reshape(-1, 2)
            if self.kind == "path" and len(pts) >= 4:
                geo.line = line_world
                geo.line_counts = np.asarray(curve.subdivision_counts(ppu), dtype=np.int64)
                geo.line_starts = np.cumsum(geo.line_counts) - geo.line_counts
            line = line_world - o
            color, width = ((style.PATH_COLOR, style.PATH_WIDTH_PX) if self.kind == "path"
                            else (style.SPEED_COLOR, style.SPEED_WIDTH_PX))
            arr, vstart = stroke_strip(line, scale, width, style.FEATHER_PX, style.MITER_LIMIT, return_starts=True)
            if geo.line is not None:
                geo.line_vstart = vstart
            strips.append((arr, color, width))
        data, first = [], 0
        for arr, color, width in strips:
            if len(arr):
                geo.strips.append((first, len(arr), color, width))
                data.append(arr)
                first += len(arr)
        if geo.strips:
            geo.line_first = geo.strips[-1][0]
        all_data = np.concatenate(data) if data else np.zeros((0, STRIP_FLOATS), np.float32)
        if geo.line_vstart is not None and geo.strips and geo.strips[-1][1] == int(geo.line_vstart[-1]):
            geo.strip_data = all_data          # kept for in-place updates (the path strip is the last one)
        else:
            geo.line_vstart = None
        self._strip_vbo.upload(all_data)
        geo.points = pts.copy()
        geo.alpha = float(getattr(curve, "alpha", 0.0))
        self._upload_markers(geo, pts, scale)
        self._geo = geo

    def _upload_markers(self, geo, pts, scale):
        o = geo.origin
        inner = pts[1:-1]
        if self.kind == "path" and len(inner) > 1 and style.MARKER_DEDUP_PX > 0:
            inner = _topmost_per_cell(inner, style.MARKER_DEDUP_PX / np.asarray(scale))
        geo.markers_drawn = len(inner)
        inst = [("interior", inner), ("virtual", pts[[0, -1]])] if len(pts) >= 3 else []
        first = 0
        for name, p in inst:
            geo.groups[name] = (first, len(p))
            first += len(p)
        rel = (np.concatenate([p for _, p in inst]) - o) if inst else np.zeros((1, 2))
        self._inst_vbo.upload(rel.astype(np.float32))

    def _update_in_place(self, curve, view) -> bool:
        """A few interior keyframes moved, the view scale did not (a drag):
        re-evaluate only the touched segments' polyline samples, re-tessellate
        just those points of the path strip and splice them into the kept
        vertex array; the VBO gets a ``glBufferSubData`` of that range when
        the vertex count stayed, else one upload of the spliced array (a
        memcpy; the cost was the Python tessellation, not the bytes).  Gives
        exactly the vertices a full build would.  False (nothing changed) when
        not applicable: other point count or alpha, an end or handle
        involved, duplicate points, a wide range."""
        old = self._geo
        if (self.kind != "path" or old.points is None or old.line is None or old.line_vstart is None
                or old.strip_data is None):
            return False
        P = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        n = len(P)
        if len(old.points) != n or float(getattr(curve, "alpha", 0.0)) != old.alpha or n < 8:
            return False
        moved = np.flatnonzero((old.points != P).any(axis=1))
        if len(moved) == 0 or len(moved) > 8 or moved.min() < 2 or moved.max() > n - 3:
            return False
        scale = (float(view.scale[0]), float(view.scale[1]))
        counts = np.asarray(curve.subdivision_counts(view.px_per_unit), dtype=np.int64)
        S = n - 3
        if len(counts) != S or len(old.line_counts) != S:
            return False
        segs = _touched_segments(moved, S)
        j0, j1 = int(segs[0]), int(segs[-1])
        others = np.ones(S, bool)
        others[j0:j1 + 1] = False
        if not np.array_equal(counts[others], old.line_counts[others]):
            return False
        starts = np.cumsum(counts) - counts
        lo = int(starts[j0])                                   # == old start: counts before j0 are unchanged
        hi_old = int(old.line_starts[j1] + old.line_counts[j1])
        hi_new = int(starts[j1] + counts[j1])                  # samples [lo, hi) are new
        if lo < 2 or hi_old + 2 > len(old.line) or hi_new - lo > 4096:
            return False
        c = counts[j0:j1 + 1]
        local = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        fresh = curve.evaluate(np.repeat(np.arange(j0, j1 + 1), c), local / np.repeat(c, c))
        line = np.concatenate([old.line[:lo], fresh, old.line[hi_old:]])
        o = old.origin
        sub, st = stroke_strip(line[lo - 2:hi_new + 2] - o, scale, style.PATH_WIDTH_PX, style.FEATHER_PX,
                               style.MITER_LIMIT, return_starts=True)
        if st is None:
            return False
        # line points lo-1 .. hi_new get new vertices (they or a neighbour moved); sub point q is line point lo-2+q
        part = sub[st[1]:st[hi_new - lo + 3]]
        vs = old.line_vstart
        v0, v1 = int(vs[lo - 1]), int(vs[hi_old + 1])
        f = old.line_first
        data = np.concatenate([old.strip_data[:f + v0], part, old.strip_data[f + v1:]])
        if len(part) == v1 - v0:
            self._strip_vbo.update((f + v0) * STRIP_FLOATS * 4, part)
        else:
            self._strip_vbo.upload(data)
        geo = copy.copy(old)
        geo.strip_data = data
        geo.strips = [*old.strips[:-1], (f, len(data) - f, *old.strips[-1][2:])]
        geo.line, geo.line_counts, geo.line_starts = line, counts, starts
        geo.line_vstart = np.concatenate([vs[:lo - 1], v0 + (st[1:hi_new - lo + 3] - st[1]),
                                          vs[hi_old + 1:] + (len(part) - (v1 - v0))])
        geo.points = P.copy()
        geo.groups = {}
        self._upload_markers(geo, P, scale)
        self._geo = geo
        return True

    # -- static layer ----------------------------------------------------------
    def _begin(self, fbo, w, h):
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
        GL.glViewport(0, 0, w, h)
        for cap in (GL.GL_CULL_FACE, GL.GL_DEPTH_TEST):
            GL.glDisable(cap)
        GL.glEnable(GL.GL_MULTISAMPLE)
        GL.glDepthMask(GL.GL_TRUE)
        self._blend_straight()

    @staticmethod
    def _blend_straight():
        GL.glEnable(GL.GL_BLEND)
        GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)

    def _draw_static(self, view, proj, w, h, rect=None):
        """Redraw the static layer, or only ``rect`` ``(x0, y0, x1, y1)``
        (framebuffer pixels) of it: the same draws under a scissor, so the
        pixels come out exactly as in a full redraw."""
        x0, y0, x1, y1 = rect if rect is not None else (0, 0, w, h)
        self._begin(self._ms.fbo, w, h)
        if rect is None:
            GL.glDisable(GL.GL_SCISSOR_TEST)
        else:
            GL.glEnable(GL.GL_SCISSOR_TEST)
            GL.glScissor(x0, y0, x1 - x0, y1 - y0)
        GL.glClearColor(*(style.OUTSIDE_BOX if self.kind == "speed" else style.BACKGROUND))
        GL.glClearDepth(1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        self._draw_grid(view, w, h)
        self._draw_strips(proj, w, h)
        if self.kind == "path":
            self._draw_markers("virtual", 0, style.VIRTUAL_SIZE_PX, style.VIRTUAL_FILL, style.VIRTUAL_BORDER, proj, w, h)
            # Sprites are pixel-aligned and pre-antialiased: MSAA adds nothing
            # but cost, so they go on top of the resolved layer.
            blit(self._ms.fbo, self._static.fbo, x0, y0, x1, y1)
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._static.fbo)
            self._draw_sprites(proj, w, h)
        else:
            self._draw_markers("virtual", 0, style.VIRTUAL_SIZE_PX, style.VIRTUAL_FILL,
                               style.SPEED_POINT_BORDER, proj, w, h)
            self._draw_markers("interior", 1, style.SPEED_POINT_SIZE_PX, style.SPEED_POINT_FILL,
                               style.SPEED_POINT_BORDER, proj, w, h)
            blit(self._ms.fbo, self._static.fbo, x0, y0, x1, y1)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindVertexArray(0)

    def _changed_rect(self, old, new, view, w, h):
        """Framebuffer rectangle ``(x0, y0, x1, y1)`` that holds every pixel
        the edit from ``old`` to ``new`` geometry can change, or None when a
        full redraw is simpler (other point count, other alpha, many points
        moved, a large area).  Path canvases only.

        Moving ``P[i]`` changes segments ``i-3 .. i`` (each uses four points),
        the handle lines when ``i`` is an end, the marker at ``P[i]`` and, by
        the marker de-duplication, the markers sharing its old or new cell;
        one extra polyline sample on each side covers the joins."""
        if self.kind != "path" or old.points is None or new.points is None:
            return None
        P0, P1 = old.points, new.points
        n = len(P1)
        if len(P0) != n or n < 3 or old.alpha != new.alpha:
            return None
        moved = np.flatnonzero((P0 != P1).any(axis=1))
        if len(moved) == 0 or len(moved) > 64:
            return None if len(moved) else (0, 0, 0, 0)
        groups = []     # (world points, pad in pixels)
        marker_pad = 0.5 * max(style.TEAPOT_SIZE_PX, *getattr(self, "sprite_size", (0, 0)),
                               style.VIRTUAL_SIZE_PX + 2 * style.MARKER_BORDER_PX) + style.MARKER_DEDUP_PX + 2.0
        groups.append((np.vstack([P0[moved], P1[moved]]), marker_pad))
        line_pad = style.MITER_LIMIT * (style.PATH_WIDTH_PX / 2.0 + style.FEATHER_PX) + 2.0
        handle_pad = style.HANDLE_WIDTH_PX / 2.0 + style.FEATHER_PX + 2.0
        for a, b in ((0, 1), (n - 2, n - 1)):
            if np.any((moved == a) | (moved == b)):
                groups.append((np.vstack([P0[[a, b]], P1[[a, b]]]), handle_pad))
        S = n - 3
        if S > 0:
            segs = _touched_segments(moved, S)
            for g in (old, new):
                if g.line is None or g.line_starts is None or len(g.line_starts) != S:
                    return None
                lo = np.maximum(g.line_starts[segs] - 1, 0)
                hi = np.minimum(g.line_starts[segs] + g.line_counts[segs] + 2, len(g.line))
                idx = np.concatenate([np.arange(a, b) for a, b in zip(lo, hi)]) if len(segs) else np.zeros(0, int)
                if len(idx):
                    groups.append((g.line[idx], line_pad))
        box = None
        for world, pad in groups:
            sc = view.world_to_screen(world)
            if not np.isfinite(sc).all():
                return None
            fx0, fx1 = sc[:, 0].min() - pad, sc[:, 0].max() + pad
            fy0, fy1 = h - sc[:, 1].max() - pad, h - sc[:, 1].min() + pad
            box = (fx0, fy0, fx1, fy1) if box is None else (min(box[0], fx0), min(box[1], fy0),
                                                             max(box[2], fx1), max(box[3], fy1))
        x0, y0 = max(0, math.floor(box[0])), max(0, math.floor(box[1]))
        x1, y1 = min(w, math.ceil(box[2])), min(h, math.ceil(box[3]))
        if x1 <= x0 or y1 <= y0:
            return (0, 0, 0, 0)
        if (x1 - x0) * (y1 - y0) > 0.5 * w * h:
            return None
        return (x0, y0, x1, y1)

    # -- dynamic items ---------------------------------------------------------
    def _dynamic_items(self, scene, curve, view, time, selected, hover):
        """``[(draw callable, (x0, y0, x1, y1) framebuffer pixel rect)]``."""
        o = self._geo.origin
        h = view.height
        items = []

        def rect(world_xy, radius):
            sx, sy = view.world_to_screen(np.asarray(world_xy, dtype=np.float64))
            if not (math.isfinite(sx) and math.isfinite(sy)):
                return None
            fy = h - sy
            return (math.floor(sx - radius), math.floor(fy - radius), math.ceil(sx + radius), math.ceil(fy + radius))

        pts = np.asarray(curve.points, dtype=np.float64).reshape(-1, 2)
        n = len(pts)
        for idx, color in ((hover, style.HOVER_COLOR), (selected, style.SELECTED_COLOR)):
            if idx is None or n < 3 or not (-n <= int(idx) < n):
                continue
            i = int(idx) % n
            virtual = i in (0, n - 1)
            if self.kind == "path" and not virtual:
                size, shape = style.TEAPOT_SIZE_PX + 10.0, 1
            else:
                size, shape = style.RING_SIZE_PX, (0 if virtual else 1)
            p = pts[i]
            items.append((lambda proj, w, hh, p=p, shape=shape, size=size, color=color:
                          self._marker_at(p - o, shape, size, (0, 0, 0, 0), color, 2.5, proj, w, hh),
                          rect(p, size * 0.75 + 3)))
        if time is not None:
            if self.kind == "path":
                pos, angle = self._object_pose(scene, curve, time)
                if pos is not None:
                    rot = _rotation(angle) if style.OBJECT_FOLLOWS_HEADING else np.eye(2)
                    sx, sy = view.world_to_screen(pos)
                    p = np.array([sx, h - sy])
                    size = self._object_box()
                    if np.isfinite(p).all() and (np.abs(p) < 1e7).all():
                        lo = np.floor(p).astype(int) - size // 2
                        items.append((lambda proj, w, hh, p=p, lo=lo, rot=rot: self._draw_object(p, lo, rot, w, hh),
                                      (int(lo[0]), int(lo[1]), int(lo[0]) + size, int(lo[1]) + size)))
            elif math.isfinite(float(time)):
                t = float(np.clip(time, 0.0, 1.0))
                p = np.array([t, float(curve.distance(t))])
                items.append((lambda proj, w, hh, p=p:
                              self._marker_at(p - o, 1, style.NOW_POINT_SIZE_PX, style.NOW_POINT_FILL,
                                              (1, 1, 1, 1), 2.0, proj, w, hh),
                              rect(p, style.NOW_POINT_SIZE_PX)))
        return [(fn, r) for fn, r in items if r is not None]

    def _compose(self, items, proj, w, h):
        """Output = static layer + the dynamic items drawn straight on top.

        The output texture persists: after a full copy of a new static layer,
        a frame only restores the rectangles the previous frame drew over
        (``_dirty``) and draws its items again, so a playback frame costs a
        few small rectangles, not a full-screen pass.  Rings and dots are
        antialiased in their shader; the blue teapot is supersampled in a
        small offscreen target (see ``_draw_object``)."""
        if self._out_layer != self.layer_count:
            r = self._layer_rect
            if r is not None and self._out_layer == self.layer_count - 1:
                # only a rectangle of the layer changed: copy it and undo the last frame's items
                for x0, y0, x1, y1 in [r, *self._dirty]:
                    if x1 > x0 and y1 > y0:
                        blit(self._static.fbo, self._out.fbo, x0, y0, x1, y1)
            else:
                blit(self._static.fbo, self._out.fbo, 0, 0, w, h)
            self._out_layer = self.layer_count
        else:
            for x0, y0, x1, y1 in self._dirty:
                blit(self._static.fbo, self._out.fbo, x0, y0, x1, y1)
        self._dirty = _merge_rects([r for _, r in items], w, h)
        if not self._dirty:
            return
        self._begin(self._out.fbo, w, h)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        for fn, _ in items:
            fn(proj, w, h)
        GL.glBindVertexArray(0)

    def _object_box(self):
        """Side in pixels of the square the blue teapot is drawn in (any rotation fits)."""
        return 2 * int(math.ceil(style.OBJECT_SIZE_PX * 0.6)) + 4

    def _draw_object(self, p, lo, rot, w, h):
        """The blue teapot centred on framebuffer pixel ``p`` (subpixel exact):
        drawn from the mesh into a ``OBJECT_SUPERSAMPLE`` x larger single-sample
        target (cheaper than MSAA on llvmpipe), box-filtered down by 2:1
        blits, and blended (premultiplied) into the square at ``lo``."""
        size = self._object_box()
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
        self._draw_mesh(centre, rot, style.OBJECT_COLOR, style.OBJECT_SIZE_PX, np.eye(4), size, size,
                        z0=0.0, zscale=0.5)
        for a, b in zip(self._object_targets[:-1], self._object_targets[1:]):
            blit(a.fbo, b.fbo, 0, 0, a.width, a.height, dst=(0, 0, b.width, b.height), linear=True)
        small = self._object_targets[-1]
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._out.fbo)
        GL.glViewport(0, 0, w, h)
        GL.glEnable(GL.GL_BLEND)
        GL.glBlendFuncSeparate(GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)
        q = self._quad_prog
        q.use()
        q.set_f("u_rect", float(lo[0]), float(lo[1]), float(lo[0] + size), float(lo[1] + size))
        q.set_f("u_viewport", w, h)
        q.set_i("u_tex", 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, small.texture)
        GL.glBindVertexArray(self._empty_vao)
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)
        self._blend_straight()

    # -- primitives ------------------------------------------------------------
    def _draw_grid(self, view, w, h):
        """Background box (speed window), minor / major grid lines and the axes."""
        sx, sy = float(view.scale[0]), float(view.scale[1])
        cx, cy = float(view.center[0]), float(view.center[1])

        def fb_x(x):
            return (x - cx) * sx + w / 2.0

        def fb_y(y):
            return (y - cy) * sy + h / 2.0

        GL.glBindVertexArray(self._empty_vao)
        if self.kind == "speed":
            rp = self._rect
            rp.use()
            rp.set_f("u_viewport", w, h)
            rp.set_f("u_rect", fb_x(0.0), fb_y(0.0), fb_x(1.0), fb_y(1.0))
            rp.set_f("u_color", *style.BACKGROUND)
            GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)
        g = self._grid
        g.use()
        g.set_f("u_viewport", w, h)
        g.set_f("u_minor_color", *style.GRID_MINOR)
        g.set_f("u_major_color", *style.GRID_MAJOR)
        for axis, (s_, c, f, extent) in enumerate(((sx, cx, fb_x, w), (sy, cy, fb_y, h))):
            step, every = grid_steps(s_)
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

    def _draw_strips(self, proj, w, h):
        if not self._geo.strips:
            return
        s = self._stroke
        s.use()
        s.set_mat4("u_proj", proj)
        s.set_f("u_viewport", w, h)
        s.set_f("u_feather", style.FEATHER_PX)
        GL.glBindVertexArray(self._stroke_vao)
        for first, count, color, width in self._geo.strips:
            s.set_f("u_color", *color)
            s.set_f("u_half_width", width / 2.0)
            GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, first, count)

    def _bind_instances(self, first):
        """Point the per-instance centre attribute at instance ``first``."""
        GL.glBindVertexArray(self._inst_vao)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._inst_vbo.id)
        GL.glEnableVertexAttribArray(_LOC_CENTER)
        GL.glVertexAttribPointer(_LOC_CENTER, 2, GL.GL_FLOAT, GL.GL_FALSE, 8, ctypes.c_void_p(8 * first))
        GL.glVertexAttribDivisor(_LOC_CENTER, 1)

    def _marker_uniforms(self, shape, size, fill, border, border_px, proj, w, h):
        m = self._marker
        m.use()
        m.set_mat4("u_proj", proj)
        m.set_f("u_viewport", w, h)
        m.set_f("u_size", size)
        m.set_i("u_shape", shape)
        m.set_f("u_fill", *fill)
        m.set_f("u_border", *border)
        m.set_f("u_border_px", border_px)

    def _draw_markers(self, group, shape, size, fill, border, proj, w, h):
        first, count = self._geo.groups.get(group, (0, 0))
        if count == 0:
            return
        self._marker_uniforms(shape, size, fill, border, style.MARKER_BORDER_PX, proj, w, h)
        self._bind_instances(first)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)

    def _marker_at(self, rel_xy, shape, size, fill, border, border_px, proj, w, h):
        """One marker at a position given as a constant attribute (no VBO change)."""
        self._marker_uniforms(shape, size, fill, border, border_px, proj, w, h)
        GL.glBindVertexArray(self._empty_vao)
        GL.glDisableVertexAttribArray(_LOC_CENTER)
        GL.glVertexAttrib2f(_LOC_CENTER, float(rel_xy[0]), float(rel_xy[1]))
        GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, 0, 4)

    def _draw_sprites(self, proj, w, h):
        first, count = self._geo.groups.get("interior", (0, 0))
        if count == 0:
            return
        sp = self._sprite_prog
        sp.use()
        sp.set_mat4("u_proj", proj)
        sp.set_f("u_viewport", w, h)
        sp.set_f("u_sprite", *self.sprite_size)
        sp.set_i("u_tex", 0)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        GL.glBindTexture(GL.GL_TEXTURE_2D, self._sprite.texture)
        GL.glBlendFuncSeparate(GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)
        self._bind_instances(first)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)
        self._blend_straight()

    def _mesh(self, segments):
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

    def _draw_mesh(self, rel_xy, rot, color, size, proj, w, h, z0, zscale, segments=None):
        """The shaded teapot mesh, ``size`` pixels wide, at a constant-attribute position."""
        vao, _, _, count = self._mesh(self._object_segments if segments is None else segments)
        t = self._teapot
        t.use()
        t.set_mat4("u_proj", proj)
        t.set_f("u_viewport", w, h)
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
        GL.glDisableVertexAttribArray(_LOC_CENTER)
        GL.glVertexAttrib2f(_LOC_CENTER, float(rel_xy[0]), float(rel_xy[1]))
        GL.glDrawElements(GL.GL_TRIANGLES, count, GL.GL_UNSIGNED_INT, None)
        GL.glDisable(GL.GL_DEPTH_TEST)

    def _object_pose(self, scene, curve, time):
        t = float(time)
        if not math.isfinite(t):
            return None, 0.0
        t = min(max(t, 0.0), 1.0)
        if hasattr(scene, "sample") and hasattr(scene, "angle_at"):
            pos = np.asarray(scene.sample([t]), dtype=np.float64).reshape(-1, 2)[0]
            angle = float(np.asarray(scene.angle_at([t])).reshape(-1)[0])
        else:  # a bare Path: time == distance
            pos = np.asarray(curve.position_at_distance([t]), dtype=np.float64).reshape(-1, 2)[0]
            angle = float(np.asarray(curve.angle_at_distance([t])).reshape(-1)[0])
        if not np.isfinite(pos).all():
            return None, 0.0
        return pos, angle


def _topmost_per_cell(points, cell):
    """Keyframe markers that land in the same ``cell``-sized square (world
    units; a couple of pixels) look identical, and the later one is drawn on
    top: keep only the last of each cell, in order.  Dense paths (thousands
    of keyframes) then cost as many sprites as there is room for on screen."""
    keys = np.floor(points / cell).astype(np.int64)
    # one int64 per cell (row-major over the occupied box): a 1-D unique is
    # several times faster than unique(axis=0)
    keys -= keys.min(axis=0)
    span = int(keys[:, 1].max()) + 1
    if (int(keys[:, 0].max()) + 1) * span < 2**62:
        flat = keys[:, 0] * span + keys[:, 1]
        _, first_from_end = np.unique(flat[::-1], return_index=True)
    else:
        _, first_from_end = np.unique(keys[::-1], axis=0, return_index=True)
    keep = np.sort(len(points) - 1 - first_from_end)
    return points[keep]


def _merge_rects(rects, w, h):
    """Clip rectangles to the framebuffer and merge overlapping ones."""
    out = []
    for x0, y0, x1, y1 in rects:
        r = [max(0, x0), max(0, y0), min(w, x1), min(h, y1)]
        if r[2] > r[0] and r[3] > r[1]:
            out.append(r)
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                a, b = out[i], out[j]
                if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                    out[i] = [min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])]
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return [tuple(r) for r in out]
