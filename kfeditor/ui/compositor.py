"""Puts the canvases' pictures behind the GUI.

Showing a canvas as an ImGui image costs a blended, textured pass over every
pixel of it each frame; a framebuffer blit is a plain copy, which on a
software rasterizer is several times cheaper.  So each frame the painters
hand their pictures to the app's one ``Compositor`` (``add``), and
hello_imgui's ``custom_background`` callback (``draw_background``) clears
the window and copies them in before the GUI is drawn on top.

For that the docking host must not paint over them: its ``WindowBg`` is
transparent from the end of a frame (``end_frame``: the host begins next,
before any of our GUI code) until our own GUI starts (``begin_gui``: popups
and dialogs are opaque).  The window is cleared with the opaque colour, so
the GUI looks the same.
"""
from __future__ import annotations

from dataclasses import dataclass

from imgui_bundle import imgui


@dataclass(frozen=True)
class Blit:
    """One canvas picture: its framebuffer, the canvas's left and bottom edge
    in screen pixels, and the visible part ``(x0, y0, x1, y1)`` (clipped to
    its window).  ``scale``: picture pixels per screen pixel (the framebuffer
    scale where the picture is drawn at framebuffer resolution)."""

    fbo: int
    x0: float
    y1: float
    visible: tuple[float, float, float, float]
    scale: float = 1.0


class Compositor:
    """The frame's background: the clear colour and the canvas blits."""

    def __init__(self) -> None:
        self.clear_color = (0.1, 0.1, 0.1)
        self.blits: list[Blit] = []
        self.drawn = 0            # blits copied by the last draw_background (for tests and the bench)

    # -- the window background -------------------------------------------------
    def _window_bg(self, alpha: float) -> None:
        style = imgui.get_style()
        c = style.color_(imgui.Col_.window_bg)
        if c.w != 0.0:
            self.clear_color = (c.x, c.y, c.z)
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(*self.clear_color, alpha))

    def begin_gui(self) -> None:
        """Our GUI starts: what it opens (popups, dialogs) is opaque."""
        self._window_bg(1.0)

    def end_frame(self) -> None:
        """The next frame's docking host lets the blitted canvases show through."""
        self._window_bg(0.0)

    def opaque_backdrop_if_floating(self) -> None:
        """A floating canvas window (undocked) may overlap another one, whose
        picture is blitted behind the whole GUI: give it an opaque background
        so it does not show through its toolbar and status line."""
        if not imgui.is_window_docked():
            p, sz = imgui.get_window_pos(), imgui.get_window_size()
            imgui.get_window_draw_list().add_rect_filled(
                p, imgui.ImVec2(p.x + sz.x, p.y + sz.y), imgui.get_color_u32(imgui.ImVec4(*self.clear_color, 1.0)))

    # -- the pictures ------------------------------------------------------------
    def add(self, blit: Blit) -> None:
        self.blits.append(blit)

    def draw_background(self) -> None:
        """hello_imgui's ``custom_background``: clear the window and copy this
        frame's canvas pictures into it with ``glBlitFramebuffer``."""
        from OpenGL import GL
        io = imgui.get_io()
        sx, sy = io.display_framebuffer_scale.x or 1.0, io.display_framebuffer_scale.y or 1.0
        fb_h = int(round(io.display_size.y * sy))
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glClearColor(*self.clear_color, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        for b in self.blits:
            vx0, vy0, vx1, vy1 = b.visible
            # the picture's row 0 is the canvas's bottom edge
            k = b.scale
            a0, a1 = int(round((vx0 - b.x0) * k)), int(round((vx1 - b.x0) * k))
            b0, b1 = int(round((b.y1 - vy1) * k)), int(round((b.y1 - vy0) * k))
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, b.fbo)
            GL.glBlitFramebuffer(a0, b0, a1, b1, int(round(vx0 * sx)), fb_h - int(round(vy1 * sy)),
                                 int(round(vx1 * sx)), fb_h - int(round(vy0 * sy)),
                                 GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        self.drawn = len(self.blits)
        self.blits.clear()
