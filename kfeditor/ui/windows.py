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

import json
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.core.defaults import LOOP_MODES
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.edits import EditResult
from kfeditor.render import style
from kfeditor.ui import canvas_text, context_menu, timebar, timing_overlay, tools
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import span_axis as sa
from kfeditor.ui.canvas import rgba32
from kfeditor.ui.curve_window import HIT_RADIUS_PX, CurveWindow
from kfeditor.ui.object_canvas import OtherObjects
from kfeditor.ui.timebar import scene_setting
from kfeditor.ui.toolbar import button_w, flow, text_w
from kfeditor.ui.velocity_strip import HEIGHT_PX as VELOCITY_STRIP_PX
from kfeditor.ui.velocity_strip import VelocityStrip

if TYPE_CHECKING:
    from kfeditor.core.curves.path import MotionPath
    from kfeditor.core.scene.model import Scene
    from kfeditor.core.scene.scene_object import SceneObject
    from kfeditor.core.timing.speed import SpeedCurve
    from kfeditor.ui.protocols import App

__all__ = ["CurveWindow", "KeyframesWindow", "SpeedWindow", "scene_setting", "speed_fit_box"]

TEAPOT_HIT_RADIUS_PX = 15.0
SPAN_GRAB_PX = 6.0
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
    hint = ("drag: move · Del: remove"
            " · P: pin at the current time · right-click: menu · wheel: zoom · right/middle drag: pan · F: fit"
            " · PgUp/PgDn, ←/→: frame · Home/End")

    def __init__(self, app: App):
        super().__init__(app)
        self.others = OtherObjects()        # the scene's other objects, dimmed
        # The canvas's text (canvas_text.keyframes_overlays) keeps these between frames:
        self._hud_state: dict = {}              # the HUD's corner
        self._label_strips: tuple | None = None  # (view key, the tick label strips' widths)
        self._grid_labels: tuple | None = None   # (scene, view and HUD key, the grid labels placed)
        self.grid_label_rects: list = []        # the grid labels drawn last frame (the insert preview avoids them)
        self.empty_hint_shown = False           # the empty path's "what to do" line was drawn

    def curve_of(self, scene: "Scene") -> "MotionPath":
        return scene.path

    def handle_press_special(self) -> bool:
        """In the Select tool, a press on another object's path or keyframe
        (none of the active one's points under it) makes that object the
        active one (in Add a click inserts into the active object)."""
        cv = self.canvas
        if (not cv.left_pressed or self.tool != tools.SELECT or len(self.app.doc.scene.objects) < 2
                or self.hit_test(cv.mouse_local) is not None):
            return False
        k = self.others.pick(self, cv.mouse_local)
        if k is None:
            return False
        self.app.set_active(k)
        self.say(f"editing {canvas_text.object_label(self.app.scene)}")
        return True

    def marker_radius(self, i: int) -> float:
        n = len(self.curve().points)
        return (HIT_RADIUS_PX if i in (0, n - 1) else TEAPOT_HIT_RADIUS_PX) * self.canvas.px

    def fit(self) -> None:
        """The active object's points (virtual ones too) and every visible object's keyframes."""
        pts = self.curve().points
        others = [o.path.keyframes for o in self.app.doc.scene.objects
                  if o is not self.app.scene and o.visible and o.path.n_keyframes]
        if others:
            pts = np.concatenate([np.asarray(pts, dtype=np.float64).reshape(-1, 2), *others])
        self.canvas.fit_points(pts, margin_px=(style.FIT_MARGIN_PX + 10) * self.canvas.px, min_extent=200.0)

    def toolbar(self) -> None:
        self.app.objects.bar()                  # the active object, the list of all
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
        obj = self.app.scene
        self.painter.strip_alpha = 1.0 if obj.visible or not obj.member else 0.0   # hidden: its dashed outline
        self.painter.underlay = self.others.underlay(self)    # the other objects' paths, dimmed, under it
        self.paint_scene()
        dl = imgui.get_window_draw_list()
        dl.push_clip_rect(imgui.ImVec2(*self.canvas.rect[:2]), imgui.ImVec2(*self.canvas.rect[2:]), True)
        self.others.paint(self, dl)                      # the other objects, dimmed, moving with the time
        # the HUD clear of the points, grid coordinates, "click to add a keyframe"
        self.hud_rect = canvas_text.keyframes_overlays(self, dl, self.hud_lines())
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
        lines = [*canvas_text.active_lines(self.app),
                 f"path length {path.length:.1f}",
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


def locked_reason(obj: "SceneObject") -> str:
    """Why a locked object refuses a change."""
    return f"{json.dumps(obj.name, ensure_ascii=False)} is locked: unlock it to change it"


class SpanFields:
    """The toolbar's two fields for the active object's span (global time)."""

    def gui(self, win: "SpeedWindow") -> None:
        obj = win.app.scene
        a, b = sa.span_of(obj)
        w = imgui.calc_text_size("0.00000").x + 16
        for k, (name, value) in enumerate((("in", a), ("out", b))):
            flow(text_w(f"t_{name}") + imgui.get_style().item_spacing.x + w)
            imgui.text(f"t_{name}")
            imgui.same_line()
            imgui.set_next_item_width(w)
            changed, v = imgui.input_double(f"##span_{name}", value, 0.0, 0.0, "%.6g",
                                           imgui.InputTextFlags_.enter_returns_true)
            imgui.set_item_tooltip(f"When {obj.name!r} {'starts' if k == 0 else 'stops'} moving (global time; "
                                   f"drag the span's handles under the time axis)")
            if changed and v != value:
                span = (float(v), b) if k == 0 else (a, float(v))
                r = win.set_span(span)
                if r.ok:
                    win.say(f"span [{span[0]:.4g}, {span[1]:.4g}]")


class SpeedWindow(CurveWindow):
    title = L.SPEED_WINDOW
    kind = "speed"
    canvas_id = L.SPEED_CANVAS
    noun = "point"
    hint = ("drag: move · Del: remove · P: pin / unpin · right-click: menu"
            " · drag the blue line or under the time axis: scrub (Alt: between frames)"
            " · PgUp/PgDn (Shift: 10), ←/→: frame · Home/End · Space: play · F: fit")

    def __init__(self, app: App):
        super().__init__(app)
        self.scrubbing = False
        self.time_units = "normalized"      # how the time axis is labelled (timebar.UNITS)
        self.show_velocity = True           # the velocity strip under the canvas
        self.time_fields = timebar.TimeFields()
        self.velocity = VelocityStrip()
        self._hud_state: dict = {}              # the HUD's corner, kept between frames
        self._clock: sa.LocalClock | None = None   # the active object in local time, for the renderer
        self.span_drag: dict | None = None      # a span handle being dragged (``span_press``)
        self.span_fields = SpanFields()
        self._free_labels: tuple = (None, [])   # the axis labels with no HUD (which the HUD keeps off)
        self._velocity_now: tuple | None = None  # (scene and time key, velocity) for the HUD (timebar)

    # -- the span on the global axis ----------------------------
    def painted_scene(self) -> sa.LocalClock:
        obj = self.app.scene
        if self._clock is None or self._clock.obj is not obj:
            self._clock = sa.LocalClock(obj)
        return self._clock

    def painted_time(self) -> float:
        return min(max(sa.to_local(self.app.scene, self.app.time), 0.0), 1.0)

    def global_at_mouse(self) -> float:
        return sa.to_global(self.app.scene, float(self.canvas.mouse_world[0]))

    def handle_x(self, which: int) -> float:
        """Screen x of the span's start (0) or end (1) handle."""
        return float(self.canvas.to_screen((float(which), 0.0))[0])

    def shows_span(self) -> bool:
        """The span's band, handles and fields show on a timeline of several
        objects, or when the object's span is not the whole timeline (a
        scene of one object looks and works as in version 1)."""
        return len(self.app.doc.scene.objects) > 1 or tuple(self.app.scene.span) != (0.0, 1.0)

    def span_handle_at(self) -> int | None:
        """The span handle under the pointer: 0 (t_in), 1 (t_out) or None; the
        handles are the span's edges in the strip under the time axis."""
        cv = self.canvas
        if not self.shows_span():
            return None
        m = cv.mouse_local + cv.origin
        if m[1] <= cv.to_screen((0.0, 0.0))[1] + 2.0:
            return None
        for which in (0, 1):
            if abs(m[0] - self.handle_x(which)) <= SPAN_GRAB_PX:
                return which
        return None

    def set_span(self, span: tuple[float, float], label: str = "set span") -> EditResult:
        """The active object's span, as one edit (its pins move with it:
        they are local); the global axis stays where it is on screen."""
        app = self.app
        obj = app.scene
        k = app.doc.active_index
        old = sa.span_of(obj)
        if k is None:
            return EditResult.refused("no object")
        r = app.edit_objects(label, lambda s: s.set_span(k, span), window=self, refused="cannot move the span",
                             activate=False)
        if r.ok:
            sa.keep_global_view(self.canvas.view, old, sa.span_of(obj))
            self.canvas.navigated = True
        return r

    def span_step(self) -> None:
        """One frame of a span handle drag: snapped to frames (Alt: between frames)."""
        d = self.span_drag
        obj = self.app.scene
        a, b = sa.span_of(obj)
        g = min(max(sa.to_global(obj, float(self.canvas.mouse_world[0])), 0.0), 1.0)
        if not imgui.get_io().key_alt:
            g = sa.snap_to_frame(g, obj.frames)
        new = (g, b) if d["which"] == 0 else (a, g)
        if new == (a, b):
            return
        if not new[0] < new[1]:
            self.say("the span's start stays before its end", error=True)
            return
        r = self.set_span(new, "move span")
        if r.ok:
            self.say(f"span [{new[0]:.4g}, {new[1]:.4g}] (frames {new[0] * (obj.frames - 1):.4g} to "
                     f"{new[1] * (obj.frames - 1):.4g})")

    def curve_of(self, scene: "Scene") -> "SpeedCurve":
        return scene.speed

    def fit(self) -> None:
        # Room at the top for the HUD (top-right corner, three lines) above the highest point.
        lh = imgui.get_text_line_height_with_spacing()
        # (a short canvas, as on a small window at a content scale of 2, keeps
        # at least half its height for the curve)
        hgt = self.canvas.view.height
        m = min(SPEED_MARGIN_PX * self.canvas.px, 0.15 * hgt)
        top = min(max(m, 8 + 3 * lh + 12 + 12), 0.25 * hgt)
        x0, y0, x1, y1 = speed_fit_box(self.curve().points)
        obj = self.app.scene
        x0, x1 = min(x0, sa.to_local(obj, 0.0)), max(x1, sa.to_local(obj, 1.0))   # the whole global timeline
        self.canvas.fit_box(x0, y0, x1, y1, margin_px=(m, top, m, m))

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
        return float(self.canvas.to_screen((sa.to_local(self.app.scene, self.app.time), 0.0))[0])

    def in_scrub_zone(self) -> bool:
        cv = self.canvas
        m = cv.mouse_local + cv.origin
        axis_y = cv.to_screen((0.0, 0.0))[1]
        if m[1] > axis_y + 2.0 * cv.px:
            return True
        return abs(m[0] - self.timeline_x()) <= TIMELINE_GRAB_PX * cv.px

    def preview_blocked(self) -> bool:
        return self.in_scrub_zone()

    def handle_press_special(self) -> bool:
        cv = self.canvas
        if cv.left_pressed and self.hit_test(cv.mouse_local) is None:
            which = self.span_handle_at()
            if which is not None:
                if self.app.scene.locked:
                    self.say(f"cannot move the span: {locked_reason(self.app.scene)}", error=True)
                    return True
                self.app.begin_gesture("move span")
                self.span_drag = {"which": which}
                return True
        if cv.left_pressed and self.hit_test(cv.mouse_local) is None and self.in_scrub_zone():
            self.scrubbing = True
            timebar.scrub(self.app, self.global_at_mouse())
            return True
        return False

    def handle_drag_special(self) -> None:
        if self.span_drag is not None:
            if self.canvas.left_down:
                self.span_step()
            else:
                self.span_drag = None
                self.app.end_gesture()
        if self.scrubbing:
            if self.canvas.left_down:
                timebar.scrub(self.app, self.global_at_mouse())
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
        if self.shows_span():
            self.span_fields.gui(self)      # the active object's t_in, t_out (a timeline of several objects)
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
        # the HUD keeps off the tick labels (where they would go without it) as it keeps off points
        sc = self.app.scene
        key = (cv.view_key(), self.time_units, sc.frames, sc.fps, tuple(sc.span), self.timeline_x(),
               imgui.get_text_line_height())
        if self._free_labels[0] != key:        # worked out again only when the view or the axis changes
            self._free_labels = (key, [lab.rect for lab in self._axes_layout([]).labels])
        labels = self._free_labels[1]
        self.hud_rect = canvas_text.hud(dl, cv, timebar.hud_lines(self), corner="top-right",
                            avoid=cv.to_screen(self.curve().points), state=self._hud_state, avoid_rects=labels)
        self.axes(dl)                           # the playhead and both axes' labels (clear of the HUD)
        dl.pop_clip_rect()

    def axes(self, dl: imgui.ImDrawList) -> None:
        """The playhead, then tick labels along both unit-box edges and the axis
        names (``canvas_text.speed_axes``: nice steps, none overlapping, the
        playhead's handle kept clear), on chips so they read over the playhead."""
        x = self.timeline_x()
        ax = self._axes_layout([getattr(self, "hud_rect", (0, 0, 0, 0))])
        if self.shows_span():
            self._span_marks(dl, ax.handle)
        self._playhead(dl, x, ax.handle)
        canvas_text.draw_labels(dl, ax.labels)
        self.axis_label_rects = [lab.rect for lab in ax.labels]
        self.axis_label_texts = [lab.text for lab in ax.labels]
        self.axis_handle_rect = ax.handle

    def _axes_layout(self, keep_off: list) -> "canvas_text.SpeedAxes":
        """Where the tick labels and the playhead's handle go (``keep_off``: rectangles they avoid)."""
        cv = self.canvas
        sc = self.app.scene
        xmin, _, xmax, _ = cv.view.world_bounds()
        a, b = sa.span_of(sc)
        ticks = [(sa.to_local(sc, g), text) for g, text in
                 timebar.time_ticks(self.time_units, sc.frames, sc.fps, cv.view.scale[0] / (b - a),
                                    sa.to_global(sc, xmin), sa.to_global(sc, xmax))]
        name = "time" if self.time_units == "normalized" else f"time ({self.time_units})"
        return canvas_text.speed_axes(cv.rect, cv.view, cv.origin, ticks, name, self.timeline_x(),
                                        lambda s: imgui.calc_text_size(s).x, imgui.get_text_line_height(),
                                        keep_off=keep_off)

    def _span_marks(self, dl, handle) -> None:
        """The global timeline [0, 1] as a band under the axis, the span on it
        and its two handles (dragged: ``span_step``)."""
        cv = self.canvas
        y = float(handle[1])
        y1 = min(float(handle[3]) + 4.0, cv.rect[3] - 1)
        g0, g1 = self.canvas.to_screen((sa.to_local(self.app.scene, 0.0), 0.0))[0], self.handle_x(1)
        s0 = self.handle_x(0)
        g1_all = self.canvas.to_screen((sa.to_local(self.app.scene, 1.0), 0.0))[0]
        dl.add_rect_filled(imgui.ImVec2(float(g0), y), imgui.ImVec2(float(g1_all), y1), rgba32((0.5, 0.5, 0.55), 0.18))
        dl.add_rect_filled(imgui.ImVec2(s0, y), imgui.ImVec2(float(g1), y1), rgba32(style.SPEED_COLOR, 0.25))
        hot = self.span_drag["which"] if self.span_drag is not None else (
            self.span_handle_at() if cv.hovered else None)
        for which, x in ((0, s0), (1, float(g1))):
            strong = hot == which
            col = rgba32(style.SPEED_COLOR, 0.95 if strong else 0.7)
            dl.add_line(imgui.ImVec2(x, cv.to_screen((0.0, 1.0))[1]), imgui.ImVec2(x, y1), col, 3.0 if strong else 2.0)
            dl.add_rect_filled(imgui.ImVec2(x - 4, y1 - 10), imgui.ImVec2(x + 4, y1), col, 2.0)

    def _playhead(self, dl, x: float, handle) -> None:
        """The current time: a line over the unit box down to its handle (a
        triangle under the time labels, where the scrub zone is)."""
        cv = self.canvas
        top = cv.to_screen((0.0, 1.0))[1]
        strong = self.scrubbing or (cv.hovered and self.hover is None and self.in_scrub_zone())
        dl.add_line(imgui.ImVec2(x, max(top - 6 * cv.px, cv.rect[1])), imgui.ImVec2(x, handle[1]),
                    rgba32(style.OBJECT_COLOR, 0.95 if strong else 0.7), (3.0 if strong else 2.0) * cv.px)
        dl.add_triangle_filled(imgui.ImVec2(handle[0], handle[3]), imgui.ImVec2(handle[2], handle[3]),
                               imgui.ImVec2(x, handle[1]), rgba32(style.OBJECT_COLOR))

    def below_canvas_height(self) -> float:
        return VELOCITY_STRIP_PX * self.canvas.px if self.show_velocity else 0.0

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
