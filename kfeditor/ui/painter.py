"""Puts a canvas's picture on screen.

The picture comes from ``kfeditor.render.renderer.CanvasRenderer`` (VBOs into
a multisampled FBO, shown as an image).  We only ask it for a new picture
when something it draws changed (scene, view, size, time): an idle frame
then costs one ``add_image`` and no GL work at all.  Hover and selection
rings, the timeline and all text are overlays on the window draw list.

When the renderer module is not importable (it is developed in parallel, or
GL is unusable), a plain draw-list fallback draws the same content so the
editor stays usable; ``Painter.backend`` says which one is active.
"""
from __future__ import annotations

import math
import sys
import time
import traceback

import numpy as np
from imgui_bundle import imgui

from kfeditor.render import style
from kfeditor.ui.canvas import Canvas, rgba32

FALLBACK_MAX_MARKERS = 3000   # the draw-list fallback stops drawing markers beyond this

# Canvas pictures to copy straight into the window's framebuffer this frame,
# behind the GUI (see draw_background): (fbo, canvas x0, canvas y1, visible rect).
_BACKGROUND_BLITS: list[tuple] = []


_CLEAR = [0.1, 0.1, 0.1]


def set_window_bg_transparent(transparent: bool) -> None:
    """Let the blitted canvases show through hello_imgui's full-window
    docking host: its background is drawn when it begins, each frame before
    our GUI code, so the app makes ``WindowBg`` transparent at the end of a
    frame (for the next host) and opaque again when its own GUI starts (for
    popups and dialogs).  The window is cleared with the opaque colour, so
    the GUI looks the same."""
    style = imgui.get_style()
    c = style.color_(imgui.Col_.window_bg)
    if c.w != 0.0:
        _CLEAR[:] = [c.x, c.y, c.z]
    style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(*_CLEAR, 0.0 if transparent else 1.0))


def opaque_backdrop_if_floating() -> None:
    """A floating canvas window (undocked) may overlap another one, whose
    picture is blitted behind the whole GUI: give it an opaque background
    so it does not show through its toolbar and status line."""
    if Painter.blit_to_background and not imgui.is_window_docked():
        p, sz = imgui.get_window_pos(), imgui.get_window_size()
        imgui.get_window_draw_list().add_rect_filled(
            p, imgui.ImVec2(p.x + sz.x, p.y + sz.y),
            imgui.get_color_u32(imgui.ImVec4(*_CLEAR, 1.0)))


def draw_background() -> None:
    """hello_imgui's ``custom_background`` callback: clear the window and copy
    this frame's canvas pictures into it with ``glBlitFramebuffer``.

    Showing a canvas as an ImGui image costs a blended, textured pass over
    every pixel of it each frame; a framebuffer blit is a plain copy, which
    on a software rasterizer is several times cheaper.  The canvas windows
    have no background, so the GUI draws its overlays on top.
    """
    from OpenGL import GL
    io = imgui.get_io()
    sx, sy = io.display_framebuffer_scale.x or 1.0, io.display_framebuffer_scale.y or 1.0
    fb_h = int(round(io.display_size.y * sy))
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
    GL.glDisable(GL.GL_SCISSOR_TEST)
    GL.glClearColor(*_CLEAR, 1.0)
    GL.glClear(GL.GL_COLOR_BUFFER_BIT)
    for fbo, x0, y1, (vx0, vy0, vx1, vy1) in _BACKGROUND_BLITS:
        # The visible part of the canvas (clipped to its window); the
        # picture's row 0 is the canvas's bottom edge.
        a0, a1 = int(round(vx0 - x0)), int(round(vx1 - x0))
        b0, b1 = int(round(y1 - vy1)), int(round(y1 - vy0))
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fbo)
        GL.glBlitFramebuffer(a0, b0, a1, b1, int(round(vx0 * sx)), fb_h - int(round(vy1 * sy)),
                             int(round(vx1 * sx)), fb_h - int(round(vy0 * sy)), GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
    _BACKGROUND_BLITS.clear()


def _load_renderer_class():
    try:
        from kfeditor.render.renderer import CanvasRenderer  # noqa: WPS433 (optional at run time)
        return CanvasRenderer
    except Exception as exc:  # ImportError, or GL trouble while importing
        print(f"kfeditor: GL canvas renderer unavailable, using the draw-list fallback ({exc})", file=sys.stderr)
        return None


class Painter:
    """One per canvas: ``kind`` is ``"path"`` or ``"speed"``."""

    # True when the app installed draw_background as hello_imgui's
    # custom_background: pictures are then blitted behind the GUI instead of
    # drawn as ImGui images.
    blit_to_background = False

    def __init__(self, kind: str, use_renderer: bool = True):
        self.kind = kind
        self._use_renderer = use_renderer
        self._renderer = None
        self._renderer_failed = False
        self._key = None
        self._tex = None
        self.render_calls = 0        # how often we asked the renderer for a new picture
        self.render_seconds = 0.0    # time spent inside the renderer (for the bench)

    @property
    def backend(self) -> str:
        return "gl" if self._renderer is not None else "drawlist"

    @property
    def rebuild_count(self) -> int:
        """Geometry rebuilds of the GL renderer (0 for the fallback)."""
        return int(getattr(self._renderer, "rebuild_count", 0)) if self._renderer is not None else 0

    def invalidate(self) -> None:
        self._key = None

    def _ensure_renderer(self):
        if self._renderer is None and self._use_renderer and not self._renderer_failed:
            cls = _load_renderer_class()
            if cls is None:
                self._renderer_failed = True
            else:
                try:
                    self._renderer = cls(kind=self.kind)
                except Exception:
                    traceback.print_exc()
                    self._renderer_failed = True
        return self._renderer

    def paint(self, canvas: Canvas, scene, t: float, scene_key, selected=None, hover=None) -> None:
        """Draw the scene into the canvas rectangle."""
        dl = imgui.get_window_draw_list()
        x0, y0, x1, y1 = canvas.rect
        r = self._ensure_renderer()
        if r is not None:
            w, h = int(round(canvas.view.width)), int(round(canvas.view.height))
            key = (scene_key, canvas.view_key(), w, h, float(t), selected, hover)
            if key != self._key or self._tex is None:
                t0 = time.perf_counter()
                try:
                    self._tex = r.render(scene, canvas.view, w, h, time=float(t), selected=selected, hover=hover)
                    self.render_calls += 1
                    self._key = key
                except Exception:
                    # A broken renderer must not take the editor down: fall back for good.
                    traceback.print_exc()
                    self._renderer = None
                    self._renderer_failed = True
                    self._tex = None
                self.render_seconds += time.perf_counter() - t0
            # Docked windows never overlap, so their pictures can go behind the
            # whole GUI; a floating window may sit over another one and keeps
            # the ImGui image (drawn in its own z-order).
            if (self._tex is not None and Painter.blit_to_background and imgui.is_window_docked()
                    and abs(x1 - x0 - w) < 1 and abs(y1 - y0 - h) < 1):
                c0, c1 = dl.get_clip_rect_min(), dl.get_clip_rect_max()
                vis = (max(x0, c0.x), max(y0, c0.y), min(x1, c1.x), min(y1, c1.y))
                if vis[2] > vis[0] and vis[3] > vis[1]:
                    _BACKGROUND_BLITS.append((r.output_framebuffer, x0, y1, vis))
                return
            if self._tex is not None:
                dl.add_image(imgui.ImTextureRef(int(self._tex)), imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1),
                             imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
                return
        if self.kind == "path":
            _fallback_path(dl, canvas, scene, t)
        else:
            _fallback_speed(dl, canvas, scene, t)
        _fallback_rings(dl, canvas, scene.path.points if self.kind == "path" else scene.speed.points,
                        selected, hover, self.kind)


# -- draw-list fallback -------------------------------------------------------
def _v(p):
    return imgui.ImVec2(float(p[0]), float(p[1]))


def _grid(dl, canvas: Canvas):
    x0, y0, x1, y1 = canvas.rect
    xs, ys, mx, my = canvas.grid_lines(style.GRID_MIN_SPACING_PX, style.GRID_MAJOR_EVERY)
    minor, major, axis = rgba32(style.GRID_MINOR), rgba32(style.GRID_MAJOR), rgba32(style.GRID_AXIS)
    for x in xs:
        sx = canvas.to_screen((x, 0.0))[0]
        col = axis if abs(x) < 1e-12 else (major if abs(math.remainder(x, mx)) < 1e-9 * max(1, abs(x)) else minor)
        dl.add_line(imgui.ImVec2(sx, y0), imgui.ImVec2(sx, y1), col, 1.0)
    for y in ys:
        sy = canvas.to_screen((0.0, y))[1]
        col = axis if abs(y) < 1e-12 else (major if abs(math.remainder(y, my)) < 1e-9 * max(1, abs(y)) else minor)
        dl.add_line(imgui.ImVec2(x0, sy), imgui.ImVec2(x1, sy), col, 1.0)


def _polyline(dl, pts_screen, col, width):
    if len(pts_screen) >= 2:
        dl.add_polyline([imgui.ImVec2(float(x), float(y)) for x, y in pts_screen], col, width, 0)


def _square(dl, c, size, fill, border):
    h = size / 2
    dl.add_rect_filled(imgui.ImVec2(c[0] - h, c[1] - h), imgui.ImVec2(c[0] + h, c[1] + h), fill)
    dl.add_rect(imgui.ImVec2(c[0] - h, c[1] - h), imgui.ImVec2(c[0] + h, c[1] + h), border, 0.0, style.MARKER_BORDER_PX)


def _fallback_path(dl, canvas: Canvas, scene, t):
    x0, y0, x1, y1 = canvas.rect
    dl.add_rect_filled(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), rgba32(style.BACKGROUND))
    _grid(dl, canvas)
    path = scene.path
    P = path.points
    if len(P) == 0:
        return
    S = canvas.to_screen(P)
    handle = rgba32(style.HANDLE_COLOR)
    dl.add_line(_v(S[0]), _v(S[1]), handle, style.HANDLE_WIDTH_PX)
    dl.add_line(_v(S[-1]), _v(S[-2]), handle, style.HANDLE_WIDTH_PX)
    if path.n_segments > 0:
        _polyline(dl, canvas.to_screen(path.polyline(canvas.view.px_per_unit)), rgba32(style.PATH_COLOR), style.PATH_WIDTH_PX)
    if len(P) <= FALLBACK_MAX_MARKERS:
        fill, border = rgba32(style.TEAPOT_COLOR), rgba32(style.PATH_COLOR)
        r = style.TEAPOT_SIZE_PX * 0.22
        for p in S[1:-1]:
            dl.add_circle_filled(_v(p), r, fill)
            dl.add_circle(_v(p), r, border, 0, 1.0)
        _square(dl, S[0], style.VIRTUAL_SIZE_PX, rgba32(style.VIRTUAL_FILL), rgba32(style.VIRTUAL_BORDER))
        _square(dl, S[-1], style.VIRTUAL_SIZE_PX, rgba32(style.VIRTUAL_FILL), rgba32(style.VIRTUAL_BORDER))
    pos = scene.sample([t])[0]
    if np.all(np.isfinite(pos)):
        c = canvas.to_screen(pos)
        a = float(scene.angle_at([t])[0])
        blue = rgba32(style.OBJECT_COLOR)
        dl.add_circle_filled(_v(c), style.OBJECT_SIZE_PX * 0.3, blue)
        tip = c + np.array([math.cos(a), -math.sin(a)]) * style.OBJECT_SIZE_PX * 0.5
        dl.add_line(_v(c), _v(tip), blue, 3.0)


def _fallback_speed(dl, canvas: Canvas, scene, t):
    x0, y0, x1, y1 = canvas.rect
    dl.add_rect_filled(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), rgba32(style.OUTSIDE_BOX))
    b0, b1 = canvas.to_screen((0.0, 1.0)), canvas.to_screen((1.0, 0.0))
    dl.add_rect_filled(_v(b0), _v(b1), rgba32(style.BACKGROUND))
    _grid(dl, canvas)
    dl.add_rect(_v(b0), _v(b1), rgba32(style.BOX_COLOR), 0.0, style.BOX_WIDTH_PX)
    sp = scene.speed
    ppu = float(max(canvas.view.scale))
    _polyline(dl, canvas.to_screen(sp.polyline(ppu)), rgba32(style.SPEED_COLOR), style.SPEED_WIDTH_PX)
    S = canvas.to_screen(sp.points)
    handle = rgba32(style.HANDLE_COLOR)
    dl.add_line(_v(S[0]), _v(S[1]), handle, style.HANDLE_WIDTH_PX)
    dl.add_line(_v(S[-1]), _v(S[-2]), handle, style.HANDLE_WIDTH_PX)
    fill, border = rgba32(style.SPEED_POINT_FILL), rgba32(style.SPEED_POINT_BORDER)
    for p in S[1:-1]:
        dl.add_circle_filled(_v(p), style.SPEED_POINT_SIZE_PX / 2, fill)
        dl.add_circle(_v(p), style.SPEED_POINT_SIZE_PX / 2, border, 0, style.MARKER_BORDER_PX)
    _square(dl, S[0], style.VIRTUAL_SIZE_PX, rgba32(style.VIRTUAL_FILL), rgba32(style.VIRTUAL_BORDER))
    _square(dl, S[-1], style.VIRTUAL_SIZE_PX, rgba32(style.VIRTUAL_FILL), rgba32(style.VIRTUAL_BORDER))
    now = canvas.to_screen((t, sp.distance(t)))
    dl.add_circle_filled(_v(now), style.NOW_POINT_SIZE_PX / 2, rgba32(style.NOW_POINT_FILL))


def _fallback_rings(dl, canvas, P, selected, hover, kind):
    n = len(P)
    for idx, color in ((hover, style.HOVER_COLOR), (selected, style.SELECTED_COLOR)):
        if idx is None or not (0 <= idx < n):
            continue
        size = style.TEAPOT_SIZE_PX + 10 if kind == "path" and 0 < idx < n - 1 else style.RING_SIZE_PX
        dl.add_circle(_v(canvas.to_screen(P[idx])), size / 2, rgba32(color), 0, 2.5)


# -- overlays (always the draw list) -------------------------------------------

def hud(dl, canvas: Canvas, lines: list[str], corner: str = "top-left") -> None:
    """Small text block with a translucent backing in a corner of the canvas."""
    x0, y0, x1, y1 = canvas.rect
    pad = 6.0
    sizes = [imgui.calc_text_size(s) for s in lines]
    w = max((s.x for s in sizes), default=0.0) + 2 * pad
    lh = imgui.get_text_line_height_with_spacing()
    h = lh * len(lines) + 2 * pad - (lh - imgui.get_text_line_height())
    px = x0 + 8 if corner.endswith("left") else x1 - 8 - w
    py = y0 + 8 if corner.startswith("top") else y1 - 8 - h
    dl.add_rect_filled(imgui.ImVec2(px, py), imgui.ImVec2(px + w, py + h), rgba32((1, 1, 1, 0.78)), 4.0)
    col = rgba32((0.1, 0.1, 0.12, 1.0))
    for i, s in enumerate(lines):
        dl.add_text(imgui.ImVec2(px + pad, py + pad + i * lh), col, s)
