"""Puts a canvas's picture on screen.

The picture comes from ``kfeditor.render.renderer.CanvasRenderer`` (VBOs into
a multisampled FBO).  The painter asks it for the picture every frame; the
renderer's own revision-stamped keys decide what, if anything, is drawn
again (an idle frame composes nothing: ``render_calls`` counts the pictures
it actually made).  A docked canvas's picture goes to the app's
``Compositor`` (blitted behind the GUI); a floating one, which may overlap
another window, is an ImGui image in its own z-order.  Hover and selection
rings are part of the picture; the HUD (``canvas_text.hud``), the
timeline and all text are overlays on the window draw list.

There is no second renderer: hello_imgui's window is an OpenGL 3.3 core
context (its default on every desktop), which is all ``CanvasRenderer``
needs.  Should it still fail (a driver bug), the painter reports the error
once through ``on_error`` and the canvas shows why instead of a picture;
the rest of the editor keeps working.
"""
from __future__ import annotations

import time
from typing import TYPE_CHECKING, Callable

from imgui_bundle import imgui

from kfeditor.core.scene.look import DEFAULT_ORIENT, DEFAULT_SPRITE, ObjectLook
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.ring_sprite import RingSprites
from kfeditor.render.timing_marks import TimingOptions
from kfeditor.ui import timing_overlay as tov
from kfeditor.ui.canvas import Canvas, rgba32
from kfeditor.ui.compositor import Blit, Compositor

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.render.renderer import CanvasRenderer


class Painter:
    """One per canvas: ``kind`` is ``"path"`` or ``"speed"``."""

    def __init__(self, kind: str, compositor: Compositor | None = None,
                 on_error: Callable[[str, BaseException], None] | None = None):
        self.kind = kind
        self.compositor = compositor
        self.on_error = on_error
        self._renderer = None
        self.failure: str | None = None   # why there is no picture (the renderer failed)
        self.render_seconds = 0.0         # time spent inside the renderer (for the bench)
        self.image_base: str | None = None  # the folder relative image paths are found in (the document's)
        self._released: dict[str, int] = {}   # the counters of a renderer already released
        # Timing marks: the path canvas shows frame dots, pins and arrival
        # labels by default, ghosts on request; the speed canvas its keyframe guides.
        self.timing = (TimingOptions(frame_dots=True, pins=True) if kind == "path"
                       else TimingOptions(guides=True, pins=True))
        self.show_arrivals = kind == "path"
        self.labels: list[tov.Label] = []     # arrival labels drawn by the last frame
        self.guide_numbers: list[tuple[int, float, bool]] = []   # speed guides' numbers, last frame
        self._text_key = None
        self._released_timing = {"dots": 0, "dot_step": 0, "ghosts": 0, "ghost_step": 0, "badges": 0,
                                 "guides": 0, "evaluations": 0}
        self.strip_alpha = 1.0                # the curve's opacity (0: a hidden active object, drawn dashed)
        self.underlay = None                  # lines under the curve (render.underlay: the other objects)
        self.rings = RingSprites()            # selection-ring textures (selection.draw_rings)
        self.px_scale = 1.0                   # framebuffer pixels per logical pixel of the last picture
        self._rings_failed = False

    def ring_texture(self, radius_px: float, width_px: float = 2.0) -> tuple[int, int] | None:
        """``(texture, size)`` of a selection ring, or None where there is no
        GL picture or making the texture failed (then rings are drawn as
        ImGui circles)."""
        if self.failure is not None or self._rings_failed:
            return None
        try:
            return self.rings.get(radius_px, width_px)
        except Exception:  # noqa: BLE001 - a GL error: the circles still show the selection
            self._rings_failed = True
            return None

    @property
    def renderer(self) -> CanvasRenderer | None:
        return self._renderer

    @property
    def backend(self) -> str:
        return "gl" if self.failure is None else "none"

    def _count(self, name: str) -> int:
        r = self._renderer
        return int(getattr(r, name)) if r is not None else self._released.get(name, 0)

    @property
    def render_calls(self) -> int:
        """Pictures the renderer actually composed (identical frames are skipped)."""
        return self._count("frame_count")

    @property
    def rebuild_count(self) -> int:
        """Geometry rebuilds of the renderer."""
        return self._count("rebuild_count")

    @property
    def timing_stats(self) -> dict:
        """The renderer's timing-mark counts (``dots``, ``dot_step``, ``ghosts``, ...)."""
        r = self._renderer
        if r is None:
            return dict(self._released_timing)
        return r.timing_stats

    def _timing_text(self, canvas: Canvas, scene) -> None:
        """Arrival labels (path) or guide numbers (speed) over the picture,
        recomputed only when the scene, the view or the toggles change."""
        r = self._renderer
        v = canvas.view
        want = self.show_arrivals if self.kind == "path" else self.timing.guides
        key = (id(scene), scene.revision, want, float(v.center[0]), float(v.center[1]), float(v.scale[0]),
               float(v.scale[1]), v.width, v.height, canvas.px)
        if key != self._text_key:
            self._text_key = key
            self.labels, self.guide_numbers = [], []
            if want and r is not None and scene.path.n_points >= 3:
                kt = r.marks.keyframes(scene)
                if self.kind == "path":
                    self.labels = tov.arrival_labels(kt, scene.path.points, v, scene.frames, scene.fps,
                                                     px=canvas.px)
                else:
                    self.guide_numbers = tov.guide_numbers(kt, v, imgui.get_text_line_height() + 2 * canvas.px)
        if self.labels or self.guide_numbers:
            dl = imgui.get_window_draw_list()
            x0, y0, x1, y1 = canvas.rect
            dl.push_clip_rect(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), True)
            tov.draw_labels(dl, (x0, y0), self.labels)
            tov.draw_guide_numbers(dl, (x0, y0), self.guide_numbers)
            dl.pop_clip_rect()

    def _fail(self, exc: BaseException) -> None:
        self.failure = f"{type(exc).__name__}: {exc}"
        self._renderer = None
        if self.on_error is not None:
            self.on_error(f"the {self.kind} canvas renderer", exc)

    def _picture(self, scene, view, w: int, h: int, t: float, selected, hover) -> int | None:
        """The renderer's texture for this frame, or None once it has failed."""
        if self.failure is not None:
            return None
        t0 = time.perf_counter()
        try:
            if self._renderer is None:
                from kfeditor.render.renderer import CanvasRenderer
                self._renderer = CanvasRenderer(kind=self.kind, px_scale=self.px_scale)
            self._renderer.px_scale = self.px_scale
            self._renderer.timing = self.timing
            self._renderer.strip_alpha = self.strip_alpha
            self._renderer.underlay = self.underlay
            if self.kind == "path":         # the object in its own look (docs/looks.md)
                self._renderer.object_look = ObjectLook(getattr(scene, "sprite", DEFAULT_SPRITE),
                                           getattr(scene, "orient", DEFAULT_ORIENT), self.image_base)
            return self._renderer.render(scene, view, w, h, time=float(t), selected=selected, hover=hover)
        except Exception as exc:  # noqa: BLE001 - a broken renderer must not take the editor down
            self._fail(exc)
            return None
        finally:
            self.render_seconds += time.perf_counter() - t0

    def paint(self, canvas: Canvas, scene: Scene, t: float, selected: int | None = None,
              hover: int | None = None) -> None:
        """Draw the scene into the canvas rectangle."""
        dl = imgui.get_window_draw_list()
        x0, y0, x1, y1 = canvas.rect
        w, h = int(round(canvas.view.width)), int(round(canvas.view.height))
        # HiDPI: the content scale (hello_imgui's DPI factor, 2 on a 2x X11 or
        # Windows screen) sizes every marker and line; where the framebuffer is
        # larger than the window (macOS, Wayland) the picture is drawn at
        # framebuffer resolution through a view scaled by that factor.
        fb = float(imgui.get_io().display_framebuffer_scale.x or 1.0)
        fb = fb if fb > 1.0 else 1.0
        self.px_scale = canvas.px * fb
        view = canvas.view
        if fb != 1.0:
            view = Ortho2D(view.width * fb, view.height * fb, view.center, view.scale * fb)
            w, h = int(round(w * fb)), int(round(h * fb))
        tex = self._picture(scene, view, w, h, t, selected, hover)
        if tex is None:
            dl.add_rect_filled(imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1), rgba32(style.BACKGROUND))
            dl.add_text(imgui.ImVec2(x0 + 12, y0 + 12), rgba32((0.7, 0.1, 0.1, 1.0)),
                        f"cannot draw this canvas: {self.failure}")
            return
        # Docked windows never overlap, so their pictures can go behind the
        # whole GUI; a floating window may sit over another one and keeps
        # the ImGui image (drawn in its own z-order).
        if (self.compositor is not None and imgui.is_window_docked()
                and abs(x1 - x0 - w / fb) < 1 and abs(y1 - y0 - h / fb) < 1):
            c0, c1 = dl.get_clip_rect_min(), dl.get_clip_rect_max()
            vis = (max(x0, c0.x), max(y0, c0.y), min(x1, c1.x), min(y1, c1.y))
            if vis[2] > vis[0] and vis[3] > vis[1]:
                self.compositor.add(Blit(self._renderer.output_framebuffer, x0, y1, vis, fb))
        else:
            dl.add_image(imgui.ImTextureRef(int(tex)), imgui.ImVec2(x0, y0), imgui.ImVec2(x1, y1),
                         imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
        if hasattr(scene, "revision") and hasattr(scene, "frames"):
            self._timing_text(canvas, scene)

    def release(self) -> None:
        """Free the renderer's GL objects (the context is about to go)."""
        if self._renderer is not None:
            self._released = {k: int(getattr(self._renderer, k)) for k in ("frame_count", "rebuild_count")}
            self._released_timing = self._renderer.timing_stats
            try:
                self._renderer.release()
            except Exception:  # noqa: BLE001 - the context is going away anyway
                pass
            self._renderer = None
        try:
            self.rings.release()
        except Exception:  # noqa: BLE001 - likewise
            pass

