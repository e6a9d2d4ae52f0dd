"""The two editor windows.

Keyframes window: the motion path.  Click to place a keyframe (where it goes
depends on the insert mode on the toolbar, or on a modifier: Shift = at the
start, Ctrl = at the end, Alt = into the nearest segment), drag a keyframe
(virtual ones too) to move it, right-click it or press Delete to remove the
selected one; wheel zooms about the cursor, middle or right drag pans.  The
blue teapot shows the animated object at the current time.

Speed Curve window: time (x) against normalized distance (y) on
[0, 1] x [0, 1].  The same mouse and keyboard editing, but every edit is
checked: a refused edit says why in the status line, and a dragged point
stops at the last position that keeps the curve valid.  The vertical line
is the current time: drag it (or drag anywhere in the strip under the time
axis) to scrub.  The toolbar has play / pause / stop, the loop mode and the
number of frames per timeline.

Neither window changes the scene itself: every edit is an operation handed
to ``EditorApp.edit``, which applies it and records the undo step.  A drag
(or typing in the frames field) is one gesture: ``begin_gesture`` when it
starts, its edits applied live, one undo step when it ends.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.defaults import LOOP_MODES
from kfeditor.core.edits import EditResult
from kfeditor.render import style
from kfeditor.ui import labels as L
from kfeditor.ui.canvas import Canvas, rgba32
from kfeditor.ui.painter import Painter, hud

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene
    from kfeditor.ui.app import EditorApp

HIT_RADIUS_PX = 10.0
TEAPOT_HIT_RADIUS_PX = 15.0
TIMELINE_GRAB_PX = 6.0
SPEED_MARGIN_PX = 56.0

MODE_KEYS = {L.MODE_START: "start", L.MODE_END: "end", L.MODE_NEAREST: "nearest"}
MODE_TIPS = {
    L.MODE_START: "Click inserts a keyframe before the first one (shortcut: Shift+click)",
    L.MODE_END: "Click inserts a keyframe after the last one (shortcut: Ctrl+click)",
    L.MODE_NEAREST: "Click inserts into the nearest segment (shortcut: Alt+click)",
}
ALPHAS = (("uniform (0)", 0.0), ("centripetal (0.5)", 0.5), ("chordal (1)", 1.0))
LOOP_NAMES = {"once": "once", "loop": "loop", "pingpong": "ping-pong"}


def scene_setting(name: str, value) -> Callable[["Scene"], EditResult]:
    """An edit operation that sets one animation setting of the scene
    (``frames``, ``fps``, ``loop``); a value the scene refuses is a refusal."""
    def operation(scene: "Scene") -> EditResult:
        try:
            setattr(scene, name, value)
        except (TypeError, ValueError) as exc:
            return EditResult.refused(str(exc))
        return EditResult(True)
    return operation


def speed_fit_box(points) -> tuple[float, float, float, float]:
    """World box the Speed Curve view fits: [0, 1] x [0, 1] (always framed)
    grown to every control point, the virtual ones too (they usually sit
    outside the unit box, e.g. at time -0.3 and 1.3, and a user must see
    them to drag them).  Non-finite rows are ignored."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    lo = np.minimum(p.min(axis=0), 0.0) if len(p) else np.zeros(2)
    hi = np.maximum(p.max(axis=0), 1.0) if len(p) else np.ones(2)
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


# -- toolbar layout: items flow left to right and wrap when the window is narrow --
def _text_w(text: str) -> float:
    return imgui.calc_text_size(text.split("##")[0]).x


def button_w(label: str) -> float:
    return _text_w(label) + 2 * imgui.get_style().frame_padding.x


def radio_w(label: str) -> float:
    return imgui.get_frame_height() + imgui.get_style().item_inner_spacing.x + _text_w(label)


def flow(width: float) -> None:
    """Put the next toolbar item (or group of ``width`` pixels) on the same
    line as the previous one if it fits, else at the start of the next line,
    so a narrow window wraps its toolbar instead of cutting it off."""
    imgui.same_line()
    if imgui.get_content_region_avail().x < width:
        imgui.new_line()


def fit_text(text: str, width: float) -> str:
    """``text``, or its start with "..." when it is wider than ``width`` pixels."""
    full_w = _text_w(text)
    if full_w <= width or not text:
        return text
    n = max(int(len(text) * width / full_w) - 2, 0)
    while n > 0 and _text_w(text[:n] + "...") > width:
        n -= 1
    return text[:n].rstrip() + "..."


class CurveWindow:
    """What both windows share: toolbar insert mode, selection, hover,
    the drag gesture, the status line."""

    title = ""
    kind = ""
    canvas_id = ""
    hit_radius_px = HIT_RADIUS_PX

    def __init__(self, app: "EditorApp"):
        self.app = app
        self.canvas = Canvas(self.canvas_id, uniform=(self.kind == "path"))
        self.painter = Painter(self.kind, app.compositor, on_error=app.report_exception)
        self.insert_mode = L.MODE_END if self.kind == "path" else L.MODE_NEAREST
        self.selected: int | None = None
        self.hover: int | None = None
        self.drag: tuple[int, np.ndarray] | None = None   # (index, grab offset in world units)
        self.status = ""
        self.status_is_error = False
        self._hover_key = None
        self._hud_cache = (None, None)

    # -- what the subclass provides -------------------------------------------
    def curve_of(self, scene: "Scene"):
        """The curve of ``scene`` this window edits."""
        raise NotImplementedError

    def fit(self) -> None:
        raise NotImplementedError

    def curve(self):
        return self.curve_of(self.app.scene)

    def edit(self, label: str, change: Callable[..., EditResult], refused: str | None = None,
             report: bool = True) -> EditResult:
        """``change(curve)`` as an edit of the app (refusals said here when ``report``)."""
        return self.app.edit(label, lambda scene: change(self.curve_of(scene)),
                             window=self if report else None, refused=refused)

    def marker_radius(self, i) -> float:
        return self.hit_radius_px

    # -- helpers ---------------------------------------------------------------
    def say(self, text: str, error: bool = False) -> None:
        self.status, self.status_is_error = text, error

    def reset_interaction(self) -> None:
        self.selected = self.hover = None
        self.drag = None
        self._hover_key = None

    def hit_test(self, screen_local) -> int | None:
        """Index of the control point under ``screen_local`` (pixels from
        the canvas corner), nearest first; measured in pixels so a stretched
        speed view hits as it looks."""
        P = self.curve().points
        if len(P) == 0:
            return None
        S = self.canvas.view.world_to_screen(P)
        d2 = np.einsum("ij,ij->i", S - screen_local, S - screen_local)
        i = int(np.argmin(d2))
        return i if d2[i] <= self.marker_radius(i) ** 2 else None

    def insert(self, xy, mode: str) -> EditResult:
        """Insert a point at ``xy`` (``mode``: start, end or nearest) as the
        first edit of a gesture: a drag that follows places it."""
        self.app.begin_gesture(f"insert {self.noun} ({mode})")
        method = {"start": "insert_start", "end": "insert_end", "nearest": "insert_nearest"}[mode]
        r = self.edit(f"insert {self.noun}", lambda c: getattr(c, method)(xy), refused=f"cannot insert ({mode})")
        if not r.ok:
            self.app.end_gesture()
        return r

    def mode_for_click(self) -> str:
        io = imgui.get_io()
        if io.key_shift:
            return "start"
        if io.key_ctrl:
            return "end"
        if io.key_alt:
            return "nearest"
        return MODE_KEYS[self.insert_mode]

    def end_drag(self) -> None:
        if self.drag is not None:
            self.drag = None
            self.app.end_gesture()

    def remove(self, i: int) -> None:
        self.end_drag()                # a point's index is about to move
        if self.edit(f"remove {self.noun}", lambda c: c.remove(i), refused="cannot remove"):
            self.reset_interaction()
            self.say(f"removed {self.noun} {i}")

    def _whole_curve_edit(self, label: str, change: Callable[..., EditResult], done: str) -> None:
        """An edit of the whole curve (clear, reset): one undo step."""
        self.end_drag()
        self.reset_interaction()
        if self.edit(f"{label} {self.kind}", change):
            self.say(done)

    def clear(self) -> None:
        self._whole_curve_edit("clear", lambda c: c.clear(), "cleared")

    def reset(self) -> None:
        self._whole_curve_edit("reset", lambda c: c.reset(), "reset to the default")

    noun = "point"

    # -- the frame -----------------------------------------------------------
    def toolbar_edit_tools(self, first_on_line: bool = True) -> None:
        """Insert mode, Clear, Reset, Fit; wraps (``flow``) in narrow windows."""
        for k, name in enumerate(L.INSERT_MODES):
            if k or not first_on_line:
                flow(radio_w(name))
            if imgui.radio_button(f"{name}##{self.kind}", self.insert_mode == name):
                self.insert_mode = name
            imgui.set_item_tooltip(MODE_TIPS[name])
        flow(_text_w("|"))
        imgui.text_disabled("|")
        flow(button_w(L.BTN_CLEAR))
        if imgui.button(f"{L.BTN_CLEAR}##{self.kind}"):
            self.clear()
        imgui.set_item_tooltip(f"Remove every {self.noun}")
        flow(button_w(L.BTN_RESET))
        if imgui.button(f"{L.BTN_RESET}##{self.kind}"):
            self.reset()
        imgui.set_item_tooltip("Back to the default")
        flow(button_w(L.BTN_FIT))
        if imgui.button(f"{L.BTN_FIT}##{self.kind}"):
            self.fit()
        imgui.set_item_tooltip("Fit the view (Home)")

    def gui(self) -> None:
        self.app.compositor.opaque_backdrop_if_floating()
        self.toolbar()
        avail = imgui.get_content_region_avail()
        status_h = imgui.get_frame_height_with_spacing()
        self.canvas.begin(avail.x, max(avail.y - status_h, 16.0))
        if self.canvas.needs_fit:
            self.fit()
            self.canvas.needs_fit = False
        self.handle_input()
        self.paint()
        self.status_line()

    def handle_input(self) -> None:
        cv = self.canvas
        focused = imgui.is_window_focused(imgui.FocusedFlags_.root_and_child_windows)
        io = imgui.get_io()
        hover_key = (self.app.scene_key(), cv.view_key())   # a zoom or pan moves points too
        if cv.hovered and (cv.mouse_moved or self._hover_key != hover_key):
            self.hover = self.hit_test(cv.mouse_local)
            self._hover_key = hover_key
        elif not cv.hovered:
            self.hover = None
        if self.handle_press_special():
            pass
        elif cv.left_pressed:
            i = self.hit_test(cv.mouse_local)
            if i is not None:
                self.selected = i
                self.app.begin_gesture(f"move {self.noun}")
                self.drag = (i, self.curve().points[i] - cv.mouse_world)
                self.say(f"{self.noun} {i}: drag to move, right-click or Delete to remove")
            else:
                mode = self.mode_for_click()
                r = self.insert(cv.mouse_world, mode)
                if r.ok:
                    self.selected = r.index
                    self.drag = (r.index, np.zeros(2)) if r.index is not None else None
                    if self.drag is None:
                        self.app.end_gesture()
                    self.say(f"inserted {self.noun} {r.index} ({mode})")
                else:
                    self.selected = None
        if self.drag is not None:
            if cv.left_down:
                i, off = self.drag
                if cv.mouse_moved:
                    self.drag_to(i, cv.mouse_world + off)
            else:
                self.end_drag()
        self.handle_drag_special()
        if cv.right_clicked:
            i = self.hit_test(cv.mouse_local)
            if i is not None:
                self.remove(i)
        if focused and not io.want_text_input and self.selected is not None and (
                imgui.is_key_pressed(imgui.Key.delete) or imgui.is_key_pressed(imgui.Key.backspace)):
            if self.selected < len(self.curve().points):
                self.remove(self.selected)
        # Home fits the canvas under the mouse (giving a window focus means a
        # click, which would insert a point), else the focused one.
        others_hovered = any(w is not self and w.canvas.hovered for w in self.app.windows())
        if not io.want_text_input and (cv.hovered or (focused and not others_hovered)):
            if imgui.is_key_pressed(imgui.Key.home):
                self.fit()
        if focused and not io.want_text_input:
            if imgui.is_key_pressed(imgui.Key.escape):
                self.selected = None
        if self.selected is not None and self.selected >= len(self.curve().points):
            self.selected = None

    def drag_to(self, i: int, xy) -> None:
        self.edit(f"move {self.noun}", lambda c: c.move(i, xy), refused="cannot move")

    def handle_press_special(self) -> bool:
        return False

    def handle_drag_special(self) -> None:
        pass

    def paint_scene(self) -> None:
        app = self.app
        hover = self.hover if self.hover != self.selected else None
        self.painter.paint(self.canvas, app.scene, app.time, self.selected, hover)

    def status_line(self) -> None:
        full = self.status or self.hint
        text = fit_text(full, imgui.get_content_region_avail().x)
        if self.status:
            col = imgui.ImVec4(0.80, 0.12, 0.12, 1.0) if self.status_is_error else imgui.ImVec4(0.35, 0.35, 0.38, 1.0)
            imgui.text_colored(col, text)
        else:
            imgui.text_disabled(text)
        if text != full:
            imgui.set_item_tooltip(full)           # a narrow window shows the whole message on hover
        if self.canvas.hovered:
            w = self.canvas.mouse_world
            s = f"({w[0]:.3f}, {w[1]:.3f})" if self.kind == "speed" else f"({w[0]:.1f}, {w[1]:.1f})"
            x = imgui.get_window_width() - imgui.calc_text_size(s).x - 16
            if x > imgui.calc_text_size(text).x + 40:     # only where it does not cover the message
                imgui.same_line(x)
                imgui.text_disabled(s)

    hint = ""


class KeyframesWindow(CurveWindow):
    title = L.KEYFRAMES_WINDOW
    kind = "path"
    canvas_id = L.KEYFRAMES_CANVAS
    noun = "keyframe"
    hint = "click: insert · Shift/Ctrl/Alt+click: at start/end/nearest · drag: move · right-click, Del: remove · wheel: zoom · right/middle drag: pan"

    def curve_of(self, scene: "Scene"):
        return scene.path

    def marker_radius(self, i) -> float:
        n = len(self.curve().points)
        return HIT_RADIUS_PX if i in (0, n - 1) else TEAPOT_HIT_RADIUS_PX

    def fit(self) -> None:
        self.canvas.fit_points(self.curve().points, margin_px=style.FIT_MARGIN_PX + 10, min_extent=200.0)

    def toolbar(self) -> None:
        self.toolbar_edit_tools()
        flow(_text_w("|"))
        imgui.text_disabled("|")
        path = self.curve()
        current = next((n for n, a in ALPHAS if a == path.alpha), f"alpha {path.alpha:g}")
        combo_w = imgui.calc_text_size("centripetal (0.5)").x + 30
        flow(combo_w)
        imgui.set_next_item_width(combo_w)
        if imgui.begin_combo(L.ALPHA_COMBO, current):
            for name, a in ALPHAS:
                if imgui.selectable(name, a == path.alpha)[0] and a != path.alpha:
                    self.edit("change alpha", lambda c, a=a: c.set_alpha(a))
            imgui.end_combo()
        imgui.set_item_tooltip("Catmull-Rom knot spacing (alpha)")

    def paint(self) -> None:
        self.paint_scene()
        dl = imgui.get_window_draw_list()
        dl.push_clip_rect(imgui.ImVec2(*self.canvas.rect[:2]), imgui.ImVec2(*self.canvas.rect[2:]), True)
        hud(dl, self.canvas, self.hud_lines())
        dl.pop_clip_rect()

    def hud_lines(self) -> list[str]:
        path = self.curve()
        key = (self.app.scene_key(), self.canvas.view.px_per_unit)   # scene_key: also a New / Open
        if self._hud_cache[0] != key:
            drawn = int(np.sum(path.subdivision_counts(self.canvas.view.px_per_unit))) if path.n_segments else 0
            self._hud_cache = (key, drawn)
        drawn = self._hud_cache[1]
        return [f"path length {path.length:.1f}", f"keyframes {path.n_keyframes}   drawn segments {drawn}"]


class SpeedWindow(CurveWindow):
    title = L.SPEED_WINDOW
    kind = "speed"
    canvas_id = L.SPEED_CANVAS
    noun = "point"
    hint = "click: insert · drag: move · right-click, Del: remove · drag the blue line or under the time axis: scrub · Space: play"

    def __init__(self, app: "EditorApp"):
        super().__init__(app)
        self.scrubbing = False

    def curve_of(self, scene: "Scene"):
        return scene.speed

    def fit(self) -> None:
        # Room at the top for the HUD (top-right corner) above the highest point.
        lh = imgui.get_text_line_height_with_spacing()
        top = max(SPEED_MARGIN_PX, 8 + 2 * lh + 12 + 12)
        self.canvas.fit_box(*speed_fit_box(self.curve().points),
                            margin_px=(SPEED_MARGIN_PX, top, SPEED_MARGIN_PX, SPEED_MARGIN_PX))

    def drag_to(self, i: int, xy) -> None:
        # A drag stops at the last valid position; what it says depends on how.
        r = self.edit("move point", lambda c: c.drag(i, xy), report=False)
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

    def handle_press_special(self) -> bool:
        cv = self.canvas
        if cv.left_pressed and self.hit_test(cv.mouse_local) is None and self.in_scrub_zone():
            self.scrubbing = True
            self.app.scrub(float(cv.mouse_world[0]))
            return True
        return False

    def handle_drag_special(self) -> None:
        if self.scrubbing:
            if self.canvas.left_down:
                self.app.scrub(float(self.canvas.mouse_world[0]))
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
        flow(_text_w("Loop") + sp + loop_w)               # the label stays with its combo
        imgui.text("Loop")
        imgui.same_line()
        imgui.set_next_item_width(loop_w)
        if imgui.begin_combo(L.LOOP_COMBO, LOOP_NAMES.get(scene.loop, scene.loop)):
            for mode in LOOP_MODES:
                if imgui.selectable(LOOP_NAMES[mode], mode == scene.loop)[0] and mode != scene.loop:
                    app.edit("loop mode", scene_setting("loop", mode), window=self)
            imgui.end_combo()
        frames_w = imgui.calc_text_size("0000000").x + 2 * imgui.get_frame_height() + 24
        flow(_text_w("Frames") + sp + frames_w)
        imgui.text("Frames")
        imgui.same_line()
        imgui.set_next_item_width(frames_w)
        changed, n = imgui.input_int(L.FRAMES_INPUT, int(scene.frames), 1, 10)
        if changed:
            n = int(min(max(n, 2), 10_000_000))
            if n != scene.frames:
                if app.gesture != "frames":
                    app.begin_gesture("frames")     # typing (or +/-) is one step, ended with the field
                app.edit("frames", scene_setting("frames", n), window=self)
        if imgui.is_item_deactivated_after_edit() and app.gesture == "frames":
            app.end_gesture()
        imgui.set_item_tooltip(f"Frames per timeline: fewer frames, faster motion (shown at {scene.fps:g} fps)")
        info = f"frame {pb.frame}/{pb.frames - 1} @ {scene.fps:g} fps"
        flow(_text_w(info))
        imgui.text_disabled(info)
        self.toolbar_edit_tools()               # a line of its own

    def paint(self) -> None:
        app = self.app
        cv = self.canvas
        self.paint_scene()
        dl = imgui.get_window_draw_list()
        dl.push_clip_rect(imgui.ImVec2(*cv.rect[:2]), imgui.ImVec2(*cv.rect[2:]), True)
        self.axes(dl)
        # the timeline: current time, full height of the unit box
        x = self.timeline_x()
        top, bottom = cv.to_screen((0.0, 1.0))[1], cv.to_screen((0.0, 0.0))[1]
        strong = self.scrubbing or (cv.hovered and self.hover is None and self.in_scrub_zone())
        dl.add_line(imgui.ImVec2(x, top - 6), imgui.ImVec2(x, bottom + 20), rgba32(style.OBJECT_COLOR, 0.95 if strong else 0.7),
                    3.0 if strong else 2.0)
        dl.add_triangle_filled(imgui.ImVec2(x - 6, bottom + 26), imgui.ImVec2(x + 6, bottom + 26),
                               imgui.ImVec2(x, bottom + 18), rgba32(style.OBJECT_COLOR))
        sp = self.curve()
        t = app.time
        hud(dl, cv, [f"time {t:.3f}   distance {sp.distance(t):.3f}", f"segments {sp.n_segments}"], corner="top-right")
        dl.pop_clip_rect()

    def axes(self, dl) -> None:
        """Tick labels along both unit-box edges and the axis names."""
        cv = self.canvas
        col = rgba32((0.2, 0.2, 0.22, 1.0))
        step = 0.1 if cv.view.scale[0] > 400 else (0.25 if cv.view.scale[0] > 160 else 0.5)
        for v in np.arange(0.0, 1.0 + 1e-9, step):
            p = cv.to_screen((v, 0.0))
            s = f"{v:g}"
            dl.add_text(imgui.ImVec2(p[0] - imgui.calc_text_size(s).x / 2, p[1] + 4), col, s)
        step_y = 0.1 if cv.view.scale[1] > 400 else (0.25 if cv.view.scale[1] > 160 else 0.5)
        for v in np.arange(0.0, 1.0 + 1e-9, step_y):
            p = cv.to_screen((0.0, v))
            s = f"{v:g}"
            sz = imgui.calc_text_size(s)
            dl.add_text(imgui.ImVec2(p[0] - sz.x - 6, p[1] - sz.y / 2), col, s)
        p = cv.to_screen((1.0, 0.0))
        dl.add_text(imgui.ImVec2(p[0] - imgui.calc_text_size("time").x, p[1] + 4 + imgui.get_text_line_height()), col, "time")
        p = cv.to_screen((0.0, 1.0))
        dl.add_text(imgui.ImVec2(p[0] + 6, p[1] - imgui.get_text_line_height() - 4), col, "distance")
