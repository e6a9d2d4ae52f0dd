"""GL side of the timing marks (:mod:`kfeditor.render.timing_marks`): frame
dots, pin diamonds and curve ticks as instanced antialiased quads, guides as
instanced one-pixel lines across the canvas, ghosts as the object's mesh
(through :class:`~kfeditor.render.markers.MarkerPainter`).  All of it goes
into the renderer's *static layer*, which is redrawn only when the marks'
key (scene revision, thinning step, options) or the view changes: an idle
frame draws none of it.

Order in the layer (bottom first): ghosts, [curves], dots and ticks,
[markers and keyframe sprites], badges; the blue object is drawn over the
layer every frame, so keyframes and the object stay on top of the dots.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np
from OpenGL import GL

from kfeditor.render import style
from kfeditor.render.canvas_kinds import object_rotation
from kfeditor.render.geometry import Rect
from kfeditor.render.gl import Buffer, Program, TextureTarget, blit
from kfeditor.render.markers import MarkerPainter, bind_centres
from kfeditor.render.shaders import marker_fs
from kfeditor.render.timing_marks import Overlay

CIRCLE, DIAMOND, BAR = 0, 1, 2

MARK_VS = """
#version 330 core
layout(location = 3) in vec2 a_center;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform vec2 u_size;          // outer width, height in pixels
uniform vec2 u_offset;        // pixels added to the projected centre
out vec2 v_local;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
    vec2 h = u_size * 0.5 + 1.0;
    vec4 c = u_proj * vec4(a_center, 0.0, 1.0);
    c.xy += (corner * h + u_offset) * 2.0 / u_viewport;
    gl_Position = c;
    v_local = corner * h;
}
"""

MARK_FS = marker_fs("""uniform vec2 u_size;
uniform int u_shape;          // 0 circle, 1 diamond, 2 bar (a filled rectangle)
""", """    vec2 h = u_size * 0.5;
    vec2 a = abs(v_local);
    float d;
    if (u_shape == 0) d = length(v_local) - h.x;
    else if (u_shape == 1) d = (a.x + a.y - h.x) * 0.70710678;
    else d = max(a.x - h.x, a.y - h.y);
""")

# Horizontal one-line-per-instance guides: world y of instance i (a_center.y)
# snapped to a pixel centre, across u_span (pixels) of the framebuffer.
GUIDE_VS = """
#version 330 core
layout(location = 3) in vec2 a_center;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform vec2 u_span;
uniform float u_width;
void main() {
    vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    vec4 p = u_proj * vec4(0.0, a_center.y, 0.0, 1.0);
    float py = floor((p.y * 0.5 + 0.5) * u_viewport.y) + 0.5;
    vec2 q = vec2(mix(u_span.x, u_span.y, c.x), py + (c.y - 0.5) * u_width);
    gl_Position = vec4(q / u_viewport * 2.0 - 1.0, 0.0, 1.0);
}
"""

GUIDE_FS = """
#version 330 core
uniform vec4 u_color;
out vec4 frag;
void main() { frag = u_color; }
"""


class TimingPainter:
    """GL objects for the timing marks; create, use and release it with the
    renderer's context current (the renderer saves and restores state)."""

    def __init__(self, px: float = 1.0) -> None:
        self.px = float(px)          # framebuffer pixels per logical pixel (the content scale)
        self.dot_size = 0.0          # frame dots' diameter (timing_marks.frame_dot_size; 0: the smallest)
        self._mark = Program(MARK_VS, MARK_FS)
        self._guide = Program(GUIDE_VS, GUIDE_FS)
        self._vbo = Buffer()
        self._vbo.upload(np.zeros((1, 2), np.float32))
        self._vao = GL.glGenVertexArrays(1)
        self._ranges: dict[str, tuple[int, int]] = {}
        self._uploaded = None
        self.dots_drawn = 0
        self.ghosts_drawn = 0

    def release(self) -> None:
        for p in (self._mark, self._guide):
            p.delete()
        self._vbo.delete()
        GL.glDeleteVertexArrays(1, [self._vao])

    def upload(self, ov: Overlay, origin: np.ndarray) -> None:
        """The overlay's points (relative to the geometry ``origin``) into one instance VBO."""
        key = (ov.key, float(origin[0]), float(origin[1]))
        if self._uploaded == key:
            return
        parts = [("dots", ov.dots), ("ticks", ov.ticks), ("badges", ov.badges),
                 ("guides", np.stack([np.zeros(len(ov.guides)), ov.guides], axis=1)),
                 ("pinned_guides", np.stack([np.zeros(len(ov.pinned_guides)), ov.pinned_guides], axis=1))]
        first, data = 0, []
        self._ranges = {}
        for name, p in parts:
            p = np.asarray(p, np.float64).reshape(-1, 2)
            self._ranges[name] = (first, len(p))
            first += len(p)
            data.append(p - origin)
        arr = np.concatenate(data).astype(np.float32) if first else np.zeros((1, 2), np.float32)
        self._vbo.upload(arr)
        self._uploaded = key
        self.dots_drawn = len(ov.dots)
        self.ghosts_drawn = len(ov.ghost_xy)

    def _bind(self, first: int) -> None:
        bind_centres(self._vao, self._vbo, first)

    def _marks(self, name: str, shape: int, size: tuple[float, float], fill, border, border_px: float,
               proj: np.ndarray, w: int, h: int, offset: tuple[float, float] = (0.0, 0.0)) -> None:
        first, count = self._ranges.get(name, (0, 0))
        if count == 0:
            return
        m = self._mark
        m.use_on_canvas(proj, w, h)
        m.set_f("u_size", *size)
        m.set_f("u_offset", *offset)
        m.set_i("u_shape", shape)
        m.set_f("u_fill", *fill)
        m.set_f("u_border", *border)
        m.set_f("u_border_px", border_px)
        self._bind(first)
        GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)

    # -- the path canvas ---------------------------------------------------------
    @staticmethod
    def draw_ghosts(ov: Overlay, origin: np.ndarray, markers: MarkerPainter, proj: np.ndarray, w: int, h: int) -> None:
        """Faded copies of the object (under everything else of the layer)."""
        g = len(ov.ghost_xy)
        if not g:
            return
        poses = [(xy - origin, object_rotation(float(a)) if style.OBJECT_FOLLOWS_HEADING else np.eye(2))
                 for xy, a in zip(ov.ghost_xy, ov.ghost_angle)]
        markers.draw_meshes(poses, style.GHOST_COLOR, style.OBJECT_SIZE_PX * markers.px, proj, w, h)

    def draw_under(self, proj: np.ndarray, w: int, h: int) -> None:
        """What goes on the resolved picture under the keyframe sprites: the
        frame dots (path); the guides, ticks and pinned points (speed)."""
        self.draw_dots(proj, w, h)
        self.draw_guides(proj, w, h)
        self.draw_ticks(proj, w, h)
        self.draw_speed_badges(proj, w, h)

    def draw_dots(self, proj: np.ndarray, w: int, h: int) -> None:
        s = self.dot_size if self.dot_size > 0 else style.FRAME_DOT_SIZE_PX * self.px
        self._marks("dots", CIRCLE, (s, s), style.FRAME_DOT_COLOR, style.FRAME_DOT_COLOR, 0.0, proj, w, h)

    def draw_path_badges(self, proj: np.ndarray, w: int, h: int) -> None:
        k = self.px
        s = style.PIN_BADGE_SIZE_PX * k
        off = (style.PIN_BADGE_OFFSET_PX[0] * k, style.PIN_BADGE_OFFSET_PX[1] * k)
        self._marks("badges", DIAMOND, (s, s), style.PIN_COLOR, (1, 1, 1, 1), 1.5 * k, proj, w, h, offset=off)

    # -- the speed canvas --------------------------------------------------------
    def draw_guides(self, proj: np.ndarray, w: int, h: int) -> None:
        gp = self._guide
        for name, color, width in (("guides", style.GUIDE_COLOR, 1.0),
                                   ("pinned_guides", style.PIN_GUIDE_COLOR, 2.0)):
            first, count = self._ranges.get(name, (0, 0))
            if not count:
                continue
            gp.use_on_canvas(proj, w, h)
            gp.set_f("u_span", 0.0, float(w))
            gp.set_f("u_width", width * self.px)
            gp.set_f("u_color", *color)
            self._bind(first)
            GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, count)

    def draw_ticks(self, proj: np.ndarray, w: int, h: int) -> None:
        size = (style.TICK_SIZE_PX[0] * self.px, style.TICK_SIZE_PX[1] * self.px)
        self._marks("ticks", BAR, size, style.TICK_COLOR, style.TICK_COLOR, 0.0, proj, w, h)

    def draw_speed_badges(self, proj: np.ndarray, w: int, h: int) -> None:
        s = style.PIN_POINT_SIZE_PX * self.px
        self._marks("badges", DIAMOND, (s, s), style.PIN_COLOR, style.PIN_BORDER, 1.5 * self.px, proj, w, h)


class PostLayer:
    """How the path canvas's static layer is put together when it has frame
    dots or pin badges: the resolved multisampled picture with the curves and
    point markers drawn on it (``base``), the keyframe sprites in a
    transparent layer of their own (``sprites``), then ``base`` + dots +
    ``sprites`` + badges.  A keyframe drag moves every dot but only a
    rectangle of the rest, so it redraws only that rectangle of
    ``base`` and ``sprites`` and pays three full-canvas copies, not a full
    multisampled redraw and every sprite again."""

    def __init__(self) -> None:
        self.base: TextureTarget | None = None
        self.sprites: TextureTarget | None = None
        self.ok = False             # base and sprites hold a complete picture

    def release(self) -> None:
        for t in (self.base, self.sprites):
            if t is not None:
                t.delete()
        self.base = self.sprites = None
        self.ok = False

    def ensure(self, w: int, h: int) -> TextureTarget:
        """``base``, at ``w x h`` (made on first use or after a resize)."""
        if self.base is None or (self.base.width, self.base.height) != (w, h):
            self.release()
            self.base = TextureTarget(w, h, filter=GL.GL_NEAREST)
        return self.base

    def _ensure_sprites(self, w: int, h: int) -> TextureTarget:
        if self.sprites is None or (self.sprites.width, self.sprites.height) != (w, h):
            if self.sprites is not None:
                self.sprites.delete()
            self.sprites = TextureTarget(w, h, filter=GL.GL_NEAREST)
            self.ok = False
        return self.sprites

    def finish(self, static_fbo: int, rect: Rect | None, w: int, h: int, markers: MarkerPainter,
               draw_sprites: Callable[[], object] | None, draw_under: Callable[[], object],
               draw_over: Callable[[], object]) -> None:
        """Sprites redrawn inside ``rect`` (all of them when None), then the whole layer."""
        if draw_sprites is not None:
            if self.sprites is None or not self.ok:
                rect = None
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._ensure_sprites(w, h).fbo)
            if rect is None:
                GL.glDisable(GL.GL_SCISSOR_TEST)
            else:
                GL.glEnable(GL.GL_SCISSOR_TEST)
                GL.glScissor(rect[0], rect[1], rect[2] - rect[0], rect[3] - rect[1])
            GL.glClearColor(0.0, 0.0, 0.0, 0.0)
            GL.glClear(GL.GL_COLOR_BUFFER_BIT)
            draw_sprites()
        GL.glDisable(GL.GL_SCISSOR_TEST)
        blit(self.base.fbo, static_fbo, 0, 0, w, h)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, static_fbo)
        draw_under()
        if draw_sprites is not None:
            markers.draw_texture(self.sprites.texture, w, h)
        draw_over()
        self.ok = True
