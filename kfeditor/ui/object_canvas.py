"""The other objects on the Keyframes canvas.

The canvas picture (``render.renderer.CanvasRenderer``) is the active
object's, in full: path, keyframes, selection, frame dots, labels, ghosts.
Every other *visible* object is drawn dimmed: its path thinner and lighter,
no keyframes, and its object as a small disc where it is at the current
time, so all of them move together during playback, scrubbing and frame
stepping.  A hidden active object is drawn as a dashed outline
(docs/scene-format.md, "Objects": drawn only while it is active, and
still editable).

Cost: the dimmed paths are the renderer's *underlay*
(``render.underlay``): tessellated once per (revision, zoom), drawn into
the canvas's static layer in one draw call, so an idle frame, a pan,
playback and a drag of the active object cost them nothing (the other
objects' geometry stays cached: ``tessellations`` counts the builds).  The
discs are the window's draw list, which ImGui submits as one draw call
however many objects there are.  :meth:`OtherObjects.pick` finds the object
under the pointer on screen points cached per (revision, view).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.render import style
from kfeditor.render.underlay import Underlay
from kfeditor.ui.canvas import rgba32

if TYPE_CHECKING:
    from kfeditor.core.scene.scene_object import SceneObject
    from kfeditor.ui.protocols import KeyframesWin

STEP_PX = 2.5               #: screen points of a dimmed path are about this far apart
PICK_PX = 6.0               #: a click this close to another object's path or keyframe makes it active
DIM_COLOR = (0.35, 0.38, 0.45)
DIM_ALPHA = 0.45
DIM_WIDTH_PX = 1.5
DISC_PX = 6.0
DASH_PX = (8.0, 6.0)        #: a hidden active object's outline: dash, gap


class OtherObjects:
    """One per Keyframes window: the cached screen points of every object."""

    def __init__(self) -> None:
        self._world: dict[int, tuple[tuple, np.ndarray]] = {}     # uid -> ((revision, zoom), world polyline)
        self._screen: dict[int, tuple[tuple, np.ndarray, list]] = {}   # uid -> (key, (M,2) local px, ImVec2s)
        self.tessellations = 0        # world polylines built (the bench counts rebuilds)
        self.drawn = 0                # paths drawn by the last frame (tests)
        self.discs: list[tuple[str, np.ndarray]] = []   # (name, screen position) of the last frame's discs
        self._underlay: Underlay | None = None
        self._discs_key = None
        self._disc_world: list[tuple[str, np.ndarray]] = []

    def underlay(self, win: KeyframesWin) -> Underlay | None:
        """The dimmed paths for the renderer (None: none to draw)."""
        app = win.app
        active = app.scene
        ppu = float(win.canvas.view.px_per_unit)
        objs = [o for o in app.doc.scene.objects if o is not active and o.visible and o.path.n_keyframes]
        if not objs:
            return None
        key = (ppu, *((o.uid, o.revision) for o in objs))
        if self._underlay is None or self._underlay.key != key:
            self._underlay = Underlay(key, [self._world_line(o, ppu) for o in objs], (*DIM_COLOR, DIM_ALPHA),
                                      DIM_WIDTH_PX)
        return self._underlay

    # -- geometry ---------------------------------------------------------------------
    def _world_line(self, obj: "SceneObject", px_per_unit: float) -> np.ndarray:
        path = obj.path
        key = (obj.revision, float(px_per_unit))
        hit = self._world.get(obj.uid)
        if hit is not None and hit[0] == key:
            return hit[1]
        if path.n_segments:
            line = np.asarray(path.polyline(px_per_unit / STEP_PX, cap=64), dtype=np.float64).reshape(-1, 2)
        else:
            line = np.asarray(path.keyframes, dtype=np.float64).reshape(-1, 2)
        self._world[obj.uid] = (key, line)
        self.tessellations += 1
        return line

    def screen_points(self, win: KeyframesWin, obj: "SceneObject") -> tuple[np.ndarray, list]:
        """``(local pixel points (M, 2), the same as absolute ImVec2s)`` of ``obj``'s path."""
        cv = win.canvas
        key = (obj.revision, cv.view_key(), float(cv.origin[0]), float(cv.origin[1]))
        hit = self._screen.get(obj.uid)
        if hit is not None and hit[0] == key:
            return hit[1], hit[2]
        world = self._world_line(obj, cv.view.px_per_unit)
        local = cv.view.world_to_screen(world) if len(world) else np.zeros((0, 2))
        if len(local) > 2:                    # about one point per STEP_PX pixels (the ends kept)
            keep = np.ones(len(local), bool)
            d = np.cumsum(np.r_[0.0, np.hypot(*np.diff(local, axis=0).T)])
            cell = np.floor(d / STEP_PX)
            keep[1:-1] = cell[1:-1] != cell[:-2]
            local = local[keep]
        absolute = local + cv.origin
        vecs = [imgui.ImVec2(float(x), float(y)) for x, y in absolute]
        self._screen[obj.uid] = (key, local, vecs)
        return local, vecs

    def forget_gone(self, alive: set[int]) -> None:
        for cache in (self._world, self._screen):
            for uid in [u for u in cache if u not in alive]:
                del cache[uid]

    # -- drawing ------------------------------------------------------------------------
    def paint(self, win: KeyframesWin, dl: imgui.ImDrawList) -> None:
        """The dimmed objects, their discs at the current time, the hidden active one's outline."""
        app = win.app
        objs = app.doc.scene.objects
        active = app.scene
        t = app.time
        col = rgba32(DIM_COLOR, DIM_ALPHA)
        disc_fill = rgba32(style.OBJECT_COLOR, 0.55)
        disc_edge = rgba32((1, 1, 1), 0.9)
        self.drawn = 0
        self.discs = []
        if len(self._world) > 2 * len(objs) + 8:
            self.forget_gone({o.uid for o in objs})
        lines_here = win.painter.failure is not None      # no GL picture: the paths on the draw list
        shown = [o for o in objs if o is not active and o.visible and o.path.n_keyframes]
        key = (t, *((o.uid, o.revision) for o in shown))
        if key != self._discs_key:           # where each object is now (playback: every frame)
            self._discs_key = key
            self._disc_world = [(o.name, np.asarray(o.sample([t]), dtype=np.float64).reshape(-1, 2)[0])
                                for o in shown]
        for obj in shown:
            if lines_here:
                _, vecs = self.screen_points(win, obj)
                if len(vecs) >= 2:
                    dl.add_polyline(vecs, col, DIM_WIDTH_PX, 0)
            self.drawn += 1
        for name, at in self._disc_world:
            if np.isfinite(at).all():
                p = win.canvas.to_screen(at)
                c = imgui.ImVec2(float(p[0]), float(p[1]))
                dl.add_circle_filled(c, DISC_PX, disc_fill, 12)
                dl.add_circle(c, DISC_PX, disc_edge, 12, 1.0)
                self.discs.append((name, p))
        if not active.visible and active.member and active.path.n_keyframes:
            self._dashed(dl, self.screen_points(win, active)[0] + win.canvas.origin)

    @staticmethod
    def _dashed(dl: imgui.ImDrawList, pts: np.ndarray) -> None:
        """A dashed line along ``pts`` (absolute pixels), dashes measured along it."""
        if len(pts) < 2:
            return
        col = rgba32((0.15, 0.15, 0.2), 0.9)
        d = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
        period = DASH_PX[0] + DASH_PX[1]
        on = (d % period) < DASH_PX[0]
        for k in range(len(pts) - 1):
            if on[k]:
                dl.add_line(imgui.ImVec2(*map(float, pts[k])), imgui.ImVec2(*map(float, pts[k + 1])), col, 2.0)

    # -- picking --------------------------------------------------------------------------------
    def pick(self, win: KeyframesWin, local: np.ndarray) -> int | None:
        """Index of the topmost visible inactive object whose path or
        keyframe is within :data:`PICK_PX` of ``local`` (canvas pixels)."""
        app = win.app
        objs = app.doc.scene.objects
        active = app.scene
        q = np.asarray(local, dtype=np.float64)
        for k in range(len(objs) - 1, -1, -1):        # the one drawn last is on top
            obj = objs[k]
            if obj is active or not obj.visible or obj.path.n_keyframes == 0:
                continue
            pts, _ = self.screen_points(win, obj)
            kf = win.canvas.view.world_to_screen(np.asarray(obj.path.keyframes, dtype=np.float64).reshape(-1, 2))
            if len(kf) and np.min(np.hypot(*(kf - q).T)) <= PICK_PX + 2:
                return k
            if _distance_to_polyline(pts, q) <= PICK_PX:
                return k
        return None


def _distance_to_polyline(pts: np.ndarray, q: np.ndarray) -> float:
    if len(pts) == 0:
        return float("inf")
    if len(pts) == 1:
        return float(np.hypot(*(pts[0] - q)))
    a, b = pts[:-1], pts[1:]
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    u = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    c = a + ab * u[:, None]
    return float(np.min(np.hypot(*(c - q).T)))
