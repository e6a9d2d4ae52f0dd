"""The two editor windows.

Keyframes window: the motion path.  Click to place a keyframe (where it goes
depends on the insert mode on the toolbar, or on a modifier: Shift = at the
start, Ctrl = at the end, Alt = into the nearest segment), drag a keyframe
(virtual ones too) to move it, press Delete to remove the selected one,
right-click for the context menu (``context_menu``), P to pin a keyframe at
the current time; wheel zooms about the cursor, middle or right drag pans.  The
blue teapot shows the animated object at the current time.

Speed Curve window: time (x) against normalized distance (y) on
[0, 1] x [0, 1].  The same mouse and keyboard editing, but every edit is
checked: a refused edit says why in the status line, and a dragged point
stops at the last position that keeps the curve valid.  The vertical line
is the current time: drag it (or drag anywhere in the strip under the time
axis) to scrub.  The toolbar has play / pause / stop, the loop mode and the
number of frames per timeline.

What they share (mouse rules, the edit and gesture calls) is
``kfeditor.ui.curve_window.CurveWindow``.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.core import timed_edits as te
from kfeditor.core.defaults import LOOP_MODES
from kfeditor.render import style
from kfeditor.ui import canvas_labels, context_menu, timebar, timing_overlay
from kfeditor.ui import labels as L
from kfeditor.ui.canvas import rgba32
from kfeditor.ui.curve_window import HIT_RADIUS_PX, CurveWindow
from kfeditor.ui.painter import hud
from kfeditor.ui.timebar import scene_setting
from kfeditor.ui.toolbar import button_w, flow, text_w
from kfeditor.ui.velocity_strip import HEIGHT_PX as VELOCITY_STRIP_PX
from kfeditor.ui.velocity_strip import VelocityStrip

if TYPE_CHECKING:
    from kfeditor.core.path import Path
    from kfeditor.core.scene import Scene
    from kfeditor.core.speed import SpeedCurve
    from kfeditor.ui.app import EditorApp

__all__ = ["CurveWindow", "KeyframesWindow", "SpeedWindow", "scene_setting", "speed_fit_box"]

TEAPOT_HIT_RADIUS_PX = 15.0
TIMELINE_GRAB_PX = 6.0
SPEED_MARGIN_PX = 56.0

ALPHAS = (("uniform (0)", 0.0), ("centripetal (0.5)", 0.5), ("chordal (1)", 1.0))
LOOP_NAMES = {"once": "once", "loop": "loop", "pingpong": "ping-pong"}


def speed_fit_box(points: ArrayLike) -> tuple[float, float, float, float]:
    """World box the Speed Curve view fits: [0, 1] x [0, 1] (always framed)
    grown to every control point, the virtual ones too (they usually sit
    outside the unit box, e.g. at time -0.3 and 1.3, and a user must see
    them to drag them).  Non-finite rows are ignored."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    lo = np.minimum(p.min(axis=0), 0.0) if len(p) else np.zeros(2)
    hi = np.maximum(p.max(axis=0), 1.0) if len(p) else np.ones(2)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


class KeyframesWindow(CurveWindow):
    title = L.KEYFRAMES_WINDOW
    kind = "path"
    canvas_id = L.KEYFRAMES_CANVAS
    noun = "keyframe"
    hint = ("click: insert · Shift/Ctrl/Alt+click: at start/end/nearest · drag: move · Del: remove"
            " · P: pin at the current time · right-click: menu · wheel: zoom · right/middle drag: pan · F: fit"
            " · PgUp/PgDn, ←/→: frame · Home/End")

    def curve_of(self, scene: "Scene") -> "Path":
        return scene.path

    def marker_radius(self, i: int) -> float:
        n = len(self.curve().points)
        return HIT_RADIUS_PX if i in (0, n - 1) else TEAPOT_HIT_RADIUS_PX

    def fit(self) -> None:
        self.canvas.fit_points(self.curve().points, margin_px=style.FIT_MARGIN_PX + 10, min_extent=200.0)

    def toolbar(self) -> None:
        self.toolbar_edit_tools()
        flow(text_w("|"))
        imgui.text_disabled("|")
        path = self.curve()
        current = next((n for n, a in ALPHAS if a == path.alpha), f"alpha {path.alpha:g}")
        combo_w = imgui.calc_text_size("centripetal (0.5)").x + 30
        flow(combo_w)
        imgui.set_next_item_width(combo_w)
        if imgui.begin_combo(L.ALPHA_COMBO, current):
            for name, a in ALPHAS:
                if imgui.selectable(name, a == path.alpha)[0] and a != path.alpha:
                    self.edit("change alpha", lambda s, a=a: te.set_alpha(s, a))
            imgui.end_combo()
        imgui.set_item_tooltip("Catmull-Rom knot spacing (alpha)")
        timing_overlay.timing_toolbar(self.painter)      # frame dots, times, ghosts
        self.numeric.gui(self)                           # x, y, arrival frame of the selection

    def paint(self) -> None:
        self.paint_scene()
        dl = imgui.get_window_draw_list()
        dl.push_clip_rect(imgui.ImVec2(*self.canvas.rect[:2]), imgui.ImVec2(*self.canvas.rect[2:]), True)
        # the HUD clear of the points, grid coordinates, "click to add a keyframe"
        self.hud_rect = canvas_labels.keyframes_overlays(self, dl, self.hud_lines())
        dl.pop_clip_rect()

    def hud_lines(self) -> list[str]:
        path = self.curve()
        key = (self.app.scene_key(), self.canvas.view.px_per_unit)   # scene_key: also a New / Open
        if self._hud_cache[0] != key:
            drawn = int(np.sum(path.subdivision_counts(self.canvas.view.px_per_unit))) if path.n_segments else 0
            self._hud_cache = (key, drawn)
        drawn = self._hud_cache[1]
        r = self.painter.renderer
        geo = r.geometry if r is not None else None
        if geo is not None and geo.line is None and geo.lines_drawn:
            drawn = geo.lines_drawn          # a deep zoom draws what is in view (CanvasKind.window)
        lines = [f"path length {path.length:.1f}",
                 f"keyframes {path.n_keyframes}   curve segments {path.n_segments}   lines drawn {drawn}"]
        # the keyframe under the pointer (else the selected one): where it is
        i = self.hover if self.hover is not None else self.selected
        if i is not None and path.n_keyframes == 1:
            i = 1                    # one keyframe: its virtual ones lie on it and are not shown
        if i is not None and 0 <= i < path.n_points:
            x, y = path.points[i]
            what = "virtual keyframe" if i in (0, path.n_points - 1) else f"keyframe {i}"
            digits = max(1, min(6, int(np.ceil(-np.log10(max(1.0 / self.canvas.view.px_per_unit, 1e-9)))) + 1))
            lines.append(f"{what}: ({x:.{digits}f}, {y:.{digits}f})")
        return [*lines, *timing_overlay.hud_lines(self.painter, self.app.scene.frames, path.length)]


class SpeedWindow(CurveWindow):
    title = L.SPEED_WINDOW
    kind = "speed"
    canvas_id = L.SPEED_CANVAS
    noun = "point"
    hint = ("click: insert · drag: move · Del: remove · P: pin / unpin · right-click: menu"
            " · drag the blue line or under the time axis: scrub (Alt: between frames)"
            " · PgUp/PgDn (Shift: 10), ←/→: frame · Home/End · Space: play · F: fit")

    def __init__(self, app: "EditorApp"):
        super().__init__(app)
        self.scrubbing = False
        self.time_units = "normalized"      # how the time axis is labelled (timebar.UNITS)
        self.show_velocity = True           # the velocity strip under the canvas
        self.time_fields = timebar.TimeFields()
        self.velocity = VelocityStrip()
        self._hud_state: dict = {}              # the HUD's corner, kept between frames

    def curve_of(self, scene: "Scene") -> "SpeedCurve":
        return scene.speed

    def fit(self) -> None:
        # Room at the top for the HUD (top-right corner, three lines) above the highest point.
        lh = imgui.get_text_line_height_with_spacing()
        top = max(SPEED_MARGIN_PX, 8 + 3 * lh + 12 + 12)
        self.canvas.fit_box(*speed_fit_box(self.curve().points),
                            margin_px=(SPEED_MARGIN_PX, top, SPEED_MARGIN_PX, SPEED_MARGIN_PX))

    def drag_to(self, i: int, xy: ArrayLike) -> None:
        # A drag stops at the last valid position; what it says depends on how.
        r = self.edit("move point", lambda s: te.drag_speed_point(s, i, xy), report=False)
        if not r.ok and i in (1, len(self.curve().points) - 2):
            self.say(f"cannot move: {r.reason}", error=True)           # the fixed (0, 0) / (1, 1)
        elif not r.ok or r.reason:
            # stuck at (or stopped on the way to) the last valid position
            why = r.reason.replace("move refused: ", "")
            self.say(why if "stopped" in why else f"stopped at the last valid position: {why}", error=True)
        else:
            p = self.curve().points[i]
            self.say(f"point {i} at time {p[0]:.3f}, distance {p[1]:.3f}")

    def timeline_x(self) -> float:
        return float(self.canvas.to_screen((self.app.time, 0.0))[0])

    def in_scrub_zone(self) -> bool:
        cv = self.canvas
        m = cv.mouse_local + cv.origin
        axis_y = cv.to_screen((0.0, 0.0))[1]
        if m[1] > axis_y + 2.0:
            return True
        return abs(m[0] - self.timeline_x()) <= TIMELINE_GRAB_PX

    def preview_blocked(self) -> bool:
        return self.in_scrub_zone()

    def handle_press_special(self) -> bool:
        cv = self.canvas
        if cv.left_pressed and self.hit_test(cv.mouse_local) is None and self.in_scrub_zone():
            self.scrubbing = True
            timebar.scrub(self.app, float(cv.mouse_world[0]))
            return True
        return False

    def handle_drag_special(self) -> None:
        if self.scrubbing:
            if self.canvas.left_down:
                timebar.scrub(self.app, float(self.canvas.mouse_world[0]))
            else:
                self.scrubbing = False

    def toolbar(self) -> None:
        app = self.app
        pb = app.playback
        label = (L.BTN_PAUSE if pb.playing else L.BTN_PLAY) + L.BTN_PLAY_PAUSE
        if imgui.button(label, imgui.ImVec2(imgui.calc_text_size("Pause").x + 16, 0)):
            app.toggle_play()
        imgui.set_item_tooltip("Play / pause (Space)")
        flow(button_w(L.BTN_STOP))
        if imgui.button(L.BTN_STOP):
            app.stop()
        imgui.set_item_tooltip("Stop and go back to frame 0")
        scene = app.scene
        sp = imgui.get_style().item_spacing.x
        loop_w = imgui.calc_text_size("ping-pong").x + 36
        flow(text_w("Loop") + sp + loop_w)               # the label stays with its combo
        imgui.text("Loop")
        imgui.same_line()
        imgui.set_next_item_width(loop_w)
        if imgui.begin_combo(L.LOOP_COMBO, LOOP_NAMES.get(scene.loop, scene.loop)):
            for mode in LOOP_MODES:
                if imgui.selectable(LOOP_NAMES[mode], mode == scene.loop)[0] and mode != scene.loop:
                    app.edit("loop mode", scene_setting("loop", mode), window=self)
            imgui.end_combo()
        self.time_fields.gui(self)          # Frames, fps, frame and seconds
        timebar.units_combo(self)
        flow(imgui.get_frame_height() + text_w("Velocity") + 8)
        self.show_velocity = imgui.checkbox(L.VELOCITY_TOGGLE, self.show_velocity)[1]
        imgui.set_item_tooltip("The velocity plot (units/s) under the curve, on the same time axis")
        self.preset_combo()
        self.toolbar_edit_tools()               # a line of its own
        self.numeric.gui(self)                  # time, distance of the selected point

    def paint(self) -> None:
        cv = self.canvas
        self.paint_scene()
        dl = imgui.get_window_draw_list()
        dl.push_clip_rect(imgui.ImVec2(*cv.rect[:2]), imgui.ImVec2(*cv.rect[2:]), True)
        self.hud_rect = hud(dl, cv, timebar.hud_lines(self), corner="top-right",
                            avoid=cv.to_screen(self.curve().points), state=self._hud_state)
        self.axes(dl)                           # the playhead and both axes' labels (clear of the HUD)
        dl.pop_clip_rect()

    def axes(self, dl: imgui.ImDrawList) -> None:
        """The playhead, then tick labels along both unit-box edges and the axis
        names (``canvas_labels.speed_axes``: nice steps, none overlapping, the
        playhead's handle kept clear), on chips so they read over the playhead."""
        cv = self.canvas
        sc = self.app.scene
        xmin, _, xmax, _ = cv.view.world_bounds()
        ticks = timebar.time_ticks(self.time_units, sc.frames, sc.fps, cv.view.scale[0], xmin, xmax)
        name = "time" if self.time_units == "normalized" else f"time ({self.time_units})"
        x = self.timeline_x()
        ax = canvas_labels.speed_axes(cv.rect, cv.view, cv.origin, ticks, name, x,
                                      lambda s: imgui.calc_text_size(s).x, imgui.get_text_line_height(),
                                      keep_off=[getattr(self, "hud_rect", (0, 0, 0, 0))])
        self._playhead(dl, x, ax.handle)
        canvas_labels.draw_labels(dl, ax.labels)
        self.axis_label_rects = [lab.rect for lab in ax.labels]
        self.axis_label_texts = [lab.text for lab in ax.labels]
        self.axis_handle_rect = ax.handle

    def _playhead(self, dl, x: float, handle) -> None:
        """The current time: a line over the unit box down to its handle (a
        triangle under the time labels, where the scrub zone is)."""
        cv = self.canvas
        top = cv.to_screen((0.0, 1.0))[1]
        strong = self.scrubbing or (cv.hovered and self.hover is None and self.in_scrub_zone())
        dl.add_line(imgui.ImVec2(x, max(top - 6, cv.rect[1])), imgui.ImVec2(x, handle[1]),
                    rgba32(style.OBJECT_COLOR, 0.95 if strong else 0.7), 3.0 if strong else 2.0)
        dl.add_triangle_filled(imgui.ImVec2(handle[0], handle[3]), imgui.ImVec2(handle[2], handle[3]),
                               imgui.ImVec2(x, handle[1]), rgba32(style.OBJECT_COLOR))

    def below_canvas_height(self) -> float:
        return VELOCITY_STRIP_PX if self.show_velocity else 0.0

    def below_canvas(self) -> None:
        self.velocity.gui(self)

    def preset_combo(self) -> None:
        """Easing presets: one undoable edit each (``context_menu.apply_preset``)."""
        w = imgui.calc_text_size("ease in-out (strong)").x + 30
        flow(w)
        imgui.set_next_item_width(w)
        if imgui.begin_combo(L.PRESET_COMBO, "preset...", imgui.ComboFlags_.height_large):
            for name in context_menu.PRESETS:
                if imgui.selectable(name, False)[0]:
                    context_menu.apply_preset(self, name)
            imgui.end_combo()
        imgui.set_item_tooltip("Replace the speed curve by an easing preset (removes its pins; Ctrl+Z undoes)")
