"""CanvasRenderer: draws one editor canvas (the Keyframes path view or the
Speed Curve view) into a multisampled framebuffer and returns the resolved
texture.  The editor shows that texture with ``imgui.image`` (flip the V
coordinate: GL's origin is bottom-left); ``kfeditor render`` and the golden
tests read it back with ``read_pixels``.

This module is the GL side only.  What differs between the two canvases is
one :class:`~kfeditor.render.canvas_kinds.CanvasKind` object; what a canvas
draws is built as arrays in :mod:`kfeditor.render.canvas_geometry`; markers,
the keyframe sprite and the blue teapot are drawn by
:class:`~kfeditor.render.markers.MarkerPainter`.

What is drawn, and on what, is the renderer's ``look``
(:class:`~kfeditor.render.look.Look`: the layers grid / path / keyframes /
objects, the background); the default is the editor's picture.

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
only when the geometry or the view (pan, zoom, size) changes.  Only what
needs multisampling goes through the multisampled buffer: the background,
the grid and the ghost meshes.  The curve strips and the point markers are
antialiased in their own fragment shaders (an alpha ramp inside geometry that
reaches a pixel further), so they are drawn after the resolve, at one sample
per pixel: on the golden scenes that moves no path-canvas pixel by more than
1 level in 255 and 4 pixels of a speed canvas (its box corners) by 9 or 10,
and llvmpipe rasterizes a strip about 3 times faster than into 4 samples.

A frame copies that layer and redraws only the small rectangles around the dynamic items (the
blue teapot, the rings, the speed window's time dot) through the multisampled
buffer, and then the editable markers under the moving object once more
(:mod:`kfeditor.render.draw_order`: nothing the user edits is hidden).
A frame whose inputs are all unchanged does no GL work at all.
Counters: ``rebuild_count`` (VBO rebuilds), ``layer_count`` (static layer
redraws), ``frame_count`` (frames composited).

An edit that moves interior control points (a keyframe or a selection dragged)
and leaves the view alone re-tessellates only the touched segments in place
(``in_place_count``; ``rebuild_count`` counts these too), redraws the static
layer only inside the rectangle the change can reach (under a scissor; all of
it when that is most of the canvas), and copies only that rectangle: a drag frame
on 10,000 keyframes then costs a small rectangle of fill, not the whole
canvas.  When only marks drawn after the resolve change (frame dots, pin
badges, the speed canvas's keyframe guides: a speed-curve edit seen on the
path canvas, a path edit seen on the speed canvas), the multisampled picture
under them is not drawn again at all, only the marks on it.
``partial_layer_count`` counts both; the result equals a full redraw.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from OpenGL import GL

from kfeditor.core.curves.curve import Curve
from kfeditor.core.scene.look import DEFAULT_ORIENT, DEFAULT_SPRITE, ObjectLook
from kfeditor.core.view import Ortho2D
from kfeditor.render import draw_order, shaders, style
from kfeditor.render.canvas_geometry import CanvasGeometry
from kfeditor.render.canvas_kinds import KINDS as _KIND_CLASSES
from kfeditor.render.canvas_kinds import UPRIGHT_TIE, canvas_kind  # noqa: F401 (UPRIGHT_TIE: re-export)
from kfeditor.render.geometry import STRIP_FLOATS, Rect, grid_steps, merge_rects
from kfeditor.render.gl import (
    Buffer,
    MultisampleTarget,
    Program,
    SavedState,
    TextureTarget,
    attrib,
    blend_straight,
    blit,
)
from kfeditor.render.grid import draw_grid
from kfeditor.render.look import DEFAULT_LOOK, Look
from kfeditor.render.markers import MarkerPainter
from kfeditor.render.sprites import SpritePainter
from kfeditor.render.timing_gl import PostLayer, TimingPainter
from kfeditor.render.timing_marks import Overlay, TimingMarks, TimingOptions, frame_dot_size, split_key
from kfeditor.render.underlay import Underlay, UnderlayStrips, underlay_key

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene

KINDS = tuple(_KIND_CLASSES)
__all__ = ["CanvasRenderer", "KINDS", "grid_steps"]

_Item = draw_order.Item


def _translate(origin: np.ndarray) -> np.ndarray:
    m = np.eye(4)
    m[0, 3], m[1, 3] = origin
    return m


class CanvasRenderer:
    """Draw a canvas of ``kind`` ``"path"`` (Keyframes window, headless render)
    or ``"speed"`` (Speed Curve window).  Create and use it only while a GL
    3.3+ core context is current (the editor's, or an ``OffscreenContext``);
    it saves and restores the GL state it changes."""

    def __init__(self, kind: str = "path", samples: int = style.MSAA_SAMPLES,
                 teapot_segments: int = style.OBJECT_SEGMENTS, px_scale: float = 1.0) -> None:
        self._px = float(px_scale)
        self.canvas = canvas_kind(kind, self._px)      # raises ValueError for an unknown kind
        self.kind = kind
        self.samples = samples
        self.rebuild_count = 0     # geometry (VBO) rebuilds: edits and zooms only
        self.layer_count = 0       # static layer redraws: geometry or view changes
        self.frame_count = 0       # frames composited (identical inputs are skipped)
        self.partial_layer_count = 0   # static redraws limited to a changed rectangle
        self.in_place_count = 0        # rebuilds done by re-tessellating a few segments in place
        self._key = None
        self._built_for = None
        self._many_paths: tuple | None = None    # the paths of the last build of several objects
        self._static_key = None
        self._frame_key = None
        self._geo = CanvasGeometry()
        self._ms = self._static = self._out = None
        self._post = PostLayer()   # the path canvas's layer with frame dots (timing_gl.PostLayer)
        self._out_layer = -1       # layer_count the output texture was last fully copied from
        self._dirty: list[Rect] = []   # output rectangles drawn over by the last frame
        self.changed_rects: list[Rect] | None = None   # where the last render changed the output (None: anywhere)
        self.render_calls = 0      # every render() call, idle ones too (changed_rects is relative to the one before)
        self._layer_rect = None    # the last static redraw was only this rectangle (None: all of it)
        self.timing = TimingOptions()  # frame dots, ghosts, pins, guides (all off by default)
        self.look: Look = DEFAULT_LOOK  # which layers, on what background (render --show / --background)
        self.marks = TimingMarks(self._px)     # their arrays, cached per scene revision
        self._overlay: Overlay | None = None
        self.strip_alpha = 1.0     # opacity of the curve strips (the editor's hidden active object: 0)
        self.underlay: Underlay | None = None   # lines under the curve (the editor's other objects)
        with SavedState():
            self._grid = Program(shaders.GRIDLINE_VS, shaders.GRIDLINE_FS)
            self._rect = Program(shaders.QUAD_VS, shaders.RECT_FS)
            self._stroke = Program(shaders.STROKE_VS, shaders.STROKE_FS)
            self._strip_vbo = Buffer()
            self._empty_vao, self._stroke_vao = GL.glGenVertexArrays(2)
            GL.glBindVertexArray(self._stroke_vao)
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._strip_vbo.id)
            attrib(0, 2, STRIP_FLOATS, 0)
            attrib(1, 2, STRIP_FLOATS, 2)
            attrib(2, 1, STRIP_FLOATS, 4)
            GL.glBindVertexArray(0)
            self.markers = MarkerPainter(samples, teapot_segments, self._px)
            self._underlay = UnderlayStrips()
            self.timing_gl = TimingPainter(self._px)
        self.object_look: ObjectLook | None = None   # how every object is drawn; None: each its own look
        self.image_base: str | None = None       # the folder objects' relative image paths are found in
        self._sprites: SpritePainter | None = None

    @property
    def px_scale(self) -> float:
        """Framebuffer pixels per logical pixel (the display's content scale;
        1 for ``render``): every marker, line width and margin of ``style``
        is drawn this many times larger.  Setting it draws everything anew."""
        return self._px

    @px_scale.setter
    def px_scale(self, value: float) -> None:
        value = float(value)
        if not (value > 0 and math.isfinite(value)):
            raise ValueError(f"px_scale must be a positive number, not {value!r}")
        if value == self._px:
            return
        self._px = value
        self.canvas = canvas_kind(self.kind, value)
        self.marks.px = self.markers.px = self.timing_gl.px = value
        with SavedState():
            self.markers.drop_sprite()
        self._key = self._built_for = self._static_key = self._frame_key = None
        self._overlay = None
        self._post.ok = False

    # -- public API ----------------------------------------------------------
    def render(self, scene: Scene | Curve, view: Ortho2D, width: int, height: int, time: float | None = None,
               selected: int | None = None, hover: int | None = None) -> int:
        """Draw ``scene`` as seen through ``view`` (an ``Ortho2D``) into a
        ``width x height`` framebuffer and return the GL texture id (RGBA8,
        origin bottom-left: show it with flipped V).

        ``scene``: a ``Scene`` or a ``SceneObject`` (or, for ``"path"``, a
        ``Path``; for ``"speed"``, a ``SpeedCurve``); on the path canvas also
        a list of objects, drawn in order (see :meth:`_render_many`).  ``time``: normalized time of the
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
        if isinstance(scene, (list, tuple)):
            return self._render_many(list(scene), view, width, height, time)
        kind = self.canvas
        curve = kind.curve_of(scene)
        okey = self.marks.key(self.kind, scene, curve, view, self.timing)
        self.render_calls += 1
        if self._unchanged(scene, curve, view, width, height, time, selected, hover, okey):
            self.changed_rects = []
            return self._out.texture      # an idle frame: no GL state saved, nothing drawn
        self.changed_rects = None
        with SavedState():
            self._ensure_targets(width, height)
            if kind.sprite_group is not None:
                self.markers.ensure_sprite()
            old_geo, old_key, old_static = self._geo, self._key, self._static_key
            same_curve = self._built_for is curve      # (another object's curve: redraw it all)
            self._ensure_geometry(curve, view)
            self._ensure_overlay(scene, okey)
            if self._overlay is not None and len(self._overlay.dots):
                self.timing_gl.dot_size = frame_dot_size(scene.path_length * view.px_per_unit,
                                                         len(self._overlay.dots), self._px)
            ukey = self._underlay.ensure(self.underlay, (float(view.scale[0]), float(view.scale[1])))
            proj = view.projection_matrix() @ _translate(self._geo.origin)
            mkey, dkey = split_key(okey)
            static_key = (self._key, float(view.center[0]), float(view.center[1]), width, height, mkey, dkey,
                          self.look, self.strip_alpha, ukey)
            if static_key != self._static_key:
                rect = None
                post = dkey is not None
                same_rest = old_static is not None and old_static[7:] == static_key[7:]   # look and underlay
                if (same_curve and same_rest and old_key is not None and old_key != self._key
                        and old_key[1:] == self._key[1:] and old_static[1:6] == static_key[1:6]):
                    rect = kind.changed_rect(old_geo, self._geo, view, width, height, self.markers.sprite_size)
                elif same_curve and same_rest and post and old_static[:6] == static_key[:6]:
                    # Only marks drawn after the resolve changed (the speed canvas's guides
                    # in a path drag, the dots in a speed drag): the picture under them stands.
                    rect = (0, 0, 0, 0)
                if not (post and self._post.ok):
                    self._post.ok = False      # a partial redraw needs the full picture it patches
                    rect = None if post else rect
                self._draw_static(view, proj, width, height, rect, post)
                self._layer_rect = None if post else rect
                self.partial_layer_count += rect is not None
                self._static_key = static_key
                self.layer_count += 1
                self._frame_key = None
            frame_key = (static_key, self.layer_count, getattr(scene, "revision", None),
                         None if time is None else float(time), selected, hover, self._look_for(scene),
                         self._px)
            if frame_key == self._frame_key:
                self.changed_rects = []
            else:
                shown_time = time if self.look.shows("objects") else None
                items, covers = draw_order.dynamic_items(kind, self.markers, self._geo, lambda: self._out.fbo,
                                                         scene, curve, view, shown_time, selected, hover,
                                                         look=self._look_for(scene), sprites=self.sprite_painter,
                                                         content_scale=self._px)
                self._compose(items, proj, width, height)
                if self._dirty and covers and self.look.shows("keyframes"):   # the editable points over the object
                    draw_order.points_over(kind, self.markers, self._geo, view, covers, proj, width, height)
                self._frame_key = frame_key
                self.frame_count += 1
        return self._out.texture

    def _render_many(self, objs: list, view: Ortho2D, width: int, height: int, time: float | None) -> int:
        """Several objects (``kfeditor render`` of a scene of many, or of
        none): the static layer holds every object's curve, handle lines and
        keyframe markers, object after object in drawing order (the first
        drawn first, under the others); a frame draws every object's moving
        teapot over it, in the same order, so no path hides a moving object,
        and then each object's keyframes under its own teapot once more (as
        for one object: :mod:`~kfeditor.render.draw_order`).
        No rings and no timing marks; the geometry is rebuilt when a path
        changes or the zoom does, the static layer when the view does."""
        kind = self.canvas
        if kind.name != "path":
            raise ValueError("several objects are drawn on the path canvas only")
        paths = tuple(o.path for o in objs)
        key = ("many", tuple(int(p.revision) for p in paths), float(view.scale[0]), float(view.scale[1]))
        same = (self._many_paths is not None and len(self._many_paths) == len(paths)
                and all(a is b for a, b in zip(self._many_paths, paths)) and self._key == key)
        static_key = (key, float(view.center[0]), float(view.center[1]), width, height, None, None, self.look)
        looks = tuple(self._look_for(o) for o in objs)
        frame_key = (static_key, self.layer_count, tuple(int(o.revision) for o in objs),
                     None if time is None else float(time), None, None, looks, self._px)
        if (same and self._out is not None and (self._out.width, self._out.height) == (width, height)
                and static_key == self._static_key and frame_key == self._frame_key):
            return self._out.texture
        with SavedState():
            self._ensure_targets(width, height)
            self.markers.ensure_sprite()
            if not same:
                self._geo = kind.build_many(list(paths), view)
                self._strip_vbo.upload(self._geo.vertices)
                self.markers.upload_instances(self._geo.instances)
                self._built_for, self._key, self._many_paths = None, key, paths
                self._static_key = None
                self.rebuild_count += 1
            self._overlay = None
            proj = view.projection_matrix() @ _translate(self._geo.origin)
            if static_key != self._static_key:
                self._draw_static(view, proj, width, height)
                self._layer_rect = None
                self._static_key = static_key
                self.layer_count += 1
                self._frame_key = None
            frame_key = (static_key, self.layer_count, *frame_key[2:])
            if frame_key != self._frame_key:
                items: list[_Item] = []
                covered = []
                shown_time = time if self.look.shows("objects") else None
                for o, part, lk in zip(objs, self._geo.parts, looks):
                    its, covers = draw_order.dynamic_items(kind, self.markers, part, lambda: self._out.fbo,
                                                           o, o.path, view, shown_time, None, None, look=lk,
                                                           sprites=self.sprite_painter,
                                                           content_scale=self._px)
                    items += its
                    covered.append((part, covers))
                self._compose(items, proj, width, height)
                for part, covers in covered if self._dirty and self.look.shows("keyframes") else ():
                    if covers:       # each object's keyframes over its own moving teapot, as for one object
                        draw_order.points_over(kind, self.markers, part, view, covers, proj, width, height)
                self._frame_key = frame_key
                self.frame_count += 1
        return self._out.texture

    def _unchanged(self, scene, curve, view: Ortho2D, width: int, height: int, time, selected, hover, okey) -> bool:
        """Would :meth:`render` draw exactly the last picture again?  The same
        keys it compares, computed without touching GL."""
        if self._out is None or (self._out.width, self._out.height) != (width, height):
            return False
        key = (int(curve.revision), float(view.scale[0]), float(view.scale[1]))
        if self._built_for is not curve or self._key != key:
            return False
        static_key = (key, float(view.center[0]), float(view.center[1]), width, height, *split_key(okey),
                      self.look, self.strip_alpha,
                      underlay_key(self.underlay, (float(view.scale[0]), float(view.scale[1]))))
        frame_key = (static_key, self.layer_count, getattr(scene, "revision", None),
                     None if time is None else float(time), selected, hover, self._look_for(scene),
                     self._px)
        return static_key == self._static_key and frame_key == self._frame_key

    def _ensure_overlay(self, scene, okey: tuple | None) -> None:
        if okey is None:
            self._overlay = None
        elif self._overlay is None or self._overlay.key != okey:
            make = self.marks.path_overlay if self.kind == "path" else self.marks.speed_overlay
            self._overlay = make(scene, okey)
        if self._overlay is not None:
            self.timing_gl.upload(self._overlay, self._geo.origin)

    @property
    def timing_stats(self) -> dict:
        """What the last frame's timing marks hold: ``dots`` and ``dot_step``
        (every how many frames), ``ghosts`` and ``ghost_step``, ``badges``,
        ``guides``, and ``evaluations`` (samplings done so far: idle frames add none)."""
        return {**(self._overlay or Overlay(key=())).stats(), "evaluations": self.marks.evaluations}

    def _look_for(self, obj) -> ObjectLook:
        """How ``obj`` is drawn: :attr:`object_look` when set, else the
        object's own sprite and orientation (today's for a bare curve)."""
        if self.object_look is not None:
            return self.object_look
        return ObjectLook(getattr(obj, "sprite", DEFAULT_SPRITE), getattr(obj, "orient", DEFAULT_ORIENT),
                          self.image_base)

    def sprite_painter(self) -> SpritePainter:
        """The painter of sprites other than the teapot (made on first use;
        its ``images`` cache holds every image texture of this renderer)."""
        if self._sprites is None:
            self._sprites = SpritePainter()
        return self._sprites

    @property
    def texture(self) -> int:
        """The texture of the last render (0 before the first)."""
        return self._out.texture if self._out else 0

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` of the last render (``(0, 0)`` before the first)."""
        return (self._out.width, self._out.height) if self._out else (0, 0)

    @property
    def output_framebuffer(self) -> int:
        """The framebuffer object holding the last render (its colour
        attachment is :attr:`texture`), for ``glBlitFramebuffer``; 0 before
        the first render."""
        return int(self._out.fbo) if self._out else 0

    @property
    def geometry(self) -> CanvasGeometry:
        """The arrays of the last build (for tests and benches; do not modify)."""
        return self._geo

    def read_pixels(self) -> np.ndarray:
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

    def release(self) -> None:
        """Free every GL object (call with the same context current)."""
        for t in (self._ms, self._static, self._out):
            if t is not None:
                t.delete()
        self._post.release()
        self._ms = self._static = self._out = None
        for p in (self._grid, self._rect, self._stroke):
            p.delete()
        self._strip_vbo.delete()
        self.markers.release()
        self.timing_gl.release()
        if self._sprites is not None:
            self._sprites.release()
            self._sprites = None
        self._underlay.release()
        GL.glDeleteVertexArrays(2, [self._empty_vao, self._stroke_vao])
        self._key = self._static_key = self._frame_key = None

    # -- targets and geometry --------------------------------------------------
    def _ensure_targets(self, w: int, h: int) -> None:
        if self._out is not None and (self._out.width, self._out.height) == (w, h):
            return
        for t in (self._ms, self._static, self._out):
            if t is not None:
                t.delete()
        self._post.release()
        self._ms = MultisampleTarget(w, h, self.samples)
        self._static = TextureTarget(w, h)
        self._out = TextureTarget(w, h, filter=GL.GL_NEAREST)
        self._static_key = self._frame_key = None
        self._out_layer = -1

    def _ensure_geometry(self, curve: Curve, view: Ortho2D) -> None:
        window = self.canvas.window(curve, view)
        key = (int(curve.revision), float(view.scale[0]), float(view.scale[1]), None if window is None else window.key)
        if self._built_for is curve and self._key == key:
            return
        same_scale = self._built_for is curve and self._key is not None and self._key[1:] == key[1:]
        spliced = self.canvas.update_in_place(self._geo, curve, view) if same_scale else None
        if spliced is not None:
            self._geo, update = spliced
            if update is None:
                self._strip_vbo.upload(self._geo.vertices)
            for first, part in update or ():
                self._strip_vbo.update(first * STRIP_FLOATS * 4, part)
            self.in_place_count += 1
        else:
            self._geo = self.canvas.build(curve, view, self._geo, window)
            self._strip_vbo.upload(self._geo.vertices)
        self.markers.upload_instances(self._geo.instances)
        self._built_for, self._key = curve, key
        self._static_key = None
        self.rebuild_count += 1

    # -- static layer ----------------------------------------------------------
    def _begin(self, fbo: int, w: int, h: int) -> None:
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
        GL.glViewport(0, 0, w, h)
        for cap in (GL.GL_CULL_FACE, GL.GL_DEPTH_TEST):
            GL.glDisable(cap)
        GL.glEnable(GL.GL_MULTISAMPLE)
        GL.glDepthMask(GL.GL_TRUE)
        blend_straight()

    def _draw_static(self, view: Ortho2D, proj: np.ndarray, w: int, h: int, rect: Rect | None = None,
                     post: bool = False) -> None:
        """Redraw the static layer, or only ``rect`` ``(x0, y0, x1, y1)``
        (framebuffer pixels) of it: the same draws under a scissor, so the
        pixels come out exactly as in a full redraw.  With ``post`` (frame
        dots or pin badges) the picture is assembled by ``timing_gl.PostLayer``:
        resolved picture + dots + keyframe sprites + badges."""
        kind, geo, look = self.canvas, self._geo, self.look
        x0, y0, x1, y1 = rect if rect is not None else (0, 0, w, h)
        ov, tg = self._overlay, self.timing_gl
        post = post and ov is not None
        target = (self._post.ensure(w, h) if post else self._static).fbo
        self._begin(self._ms.fbo, w, h)
        if rect is None:
            GL.glDisable(GL.GL_SCISSOR_TEST)
        else:
            GL.glEnable(GL.GL_SCISSOR_TEST)
            GL.glScissor(x0, y0, max(x1 - x0, 0), max(y1 - y0, 0))
        if x1 > x0 and y1 > y0:                # (an empty rectangle: only the post layer changes)
            GL.glClearColor(*look.clear_color(kind.clear_color))
            GL.glClearDepth(1.0)
            GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
            draw_grid(self._grid, self._rect, self._empty_vao, view, w, h, kind.background_box, self._px,
                      lines=look.shows("grid"))
            if ov is not None:                 # under the curves: ghosts
                tg.draw_ghosts(ov, geo.origin, self.markers, proj, w, h)
                GL.glBindVertexArray(0)
            blit(self._ms.fbo, target, x0, y0, x1, y1)
            # Strips and markers antialias themselves: one sample per pixel (module docstring, "Layers").
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, target)
            if self.underlay is not None:
                self._underlay.draw(self._stroke, view.projection_matrix(), w, h, self.underlay)
            for part in geo.parts if geo.parts is not None else (geo,):
                if look.shows("path"):
                    self._draw_strips(proj, w, h, part.strips)
                if look.shows("keyframes"):
                    for first, count, st in kind.static_draws(part):
                        self.markers.draw_group(first, count, st, proj, w, h)
                    if part is not geo and kind.sprite_group is not None:   # several objects: one after another
                        self.markers.draw_sprites(*part.groups.get(kind.sprite_group, (0, 0)), proj, w, h)
        sprites = (lambda: self.markers.draw_sprites(*geo.groups.get(kind.sprite_group, (0, 0)), proj, w, h))
        has_sprites = kind.sprite_group is not None and look.shows("keyframes")
        if post:                               # dots under the keyframe sprites (timing_gl.PostLayer)
            self._post.finish(self._static.fbo, rect, w, h, self.markers,
                              sprites if has_sprites else None,
                              lambda: tg.draw_under(proj, w, h),
                              lambda: tg.draw_path_badges(proj, w, h) if kind.name == "path" else None)
        elif has_sprites and geo.parts is None:
            # Sprites are pixel-aligned and pre-antialiased: MSAA adds nothing
            # but cost, so they go on top of the resolved layer.
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._static.fbo)
            sprites()
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindVertexArray(0)

    def _draw_strips(self, proj: np.ndarray, w: int, h: int, strips: list | None = None) -> None:
        strips = self._geo.strips if strips is None else strips
        if not strips:
            return
        s = self._stroke
        s.use_on_canvas(proj, w, h)
        s.set_f("u_feather", style.FEATHER_PX * self._px)
        GL.glBindVertexArray(self._stroke_vao)
        for first, count, color, width in strips:
            if self.strip_alpha != 1.0:
                color = (*color[:3], (color[3] if len(color) > 3 else 1.0) * self.strip_alpha)
            s.set_f("u_color", *color)
            s.set_f("u_half_width", width / 2.0)
            GL.glDrawArrays(GL.GL_TRIANGLE_STRIP, first, count)

    def read_rect(self, rect: Rect) -> np.ndarray:
        """The rectangle ``(x0, y0, x1, y1)`` (framebuffer pixels, origin
        bottom-left) of the last render as ``(y1 - y0, x1 - x0, 4)`` uint8
        RGBA, top row first."""
        x0, y0, x1, y1 = rect
        read_fbo = int(GL.glGetIntegerv(GL.GL_READ_FRAMEBUFFER_BINDING))
        align = int(GL.glGetIntegerv(GL.GL_PACK_ALIGNMENT))
        try:
            return self._out.read(x0, y0, x1 - x0, y1 - y0)
        finally:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, read_fbo)
            GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, align)

    def _compose(self, items: list[_Item], proj: np.ndarray, w: int, h: int) -> None:
        """Output = static layer + the dynamic items drawn straight on top.

        The output texture persists: after a full copy of a new static layer,
        a frame only restores the rectangles the previous frame drew over
        (``_dirty``) and draws its items again, so a playback frame costs a
        few small rectangles, not a full-screen pass.  Rings and dots are
        antialiased in their shader; the blue teapot is supersampled in a
        small offscreen target (see ``MarkerPainter.draw_object``)."""
        full = self._out_layer != self.layer_count
        self.changed_rects = None if full else list(self._dirty)
        if full:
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
        self._dirty = merge_rects([r for _, r in items], w, h)
        if self.changed_rects is not None:
            self.changed_rects += self._dirty
        if not self._dirty:
            return
        self._begin(self._out.fbo, w, h)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        for fn, _ in items:
            fn(proj, w, h)
        GL.glBindVertexArray(0)
