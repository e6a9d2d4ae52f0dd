"""What both editor windows share (``CurveWindow``): the toolbar's insert
mode, selection, hover, the drag gesture and the status line.

Mouse rules: click to insert (where depends on the insert mode, or a
modifier: Shift = at the start, Ctrl = at the end, Alt = into the nearest
segment), drag a point to move it, right-click it or press Delete to remove
the selected one; the canvas itself zooms and pans.

Neither window changes the scene itself: every edit is an operation handed
to ``EditorApp.edit``, which applies it and records the undo step.  A drag
(or typing in the frames field) is one gesture: ``begin_gesture`` when it
starts, its edits applied live, one undo step when it ends.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.edits import EditResult
from kfeditor.ui import labels as L
from kfeditor.ui.canvas import Canvas
from kfeditor.ui.painter import Painter
from kfeditor.ui.toolbar import button_w, fit_text, flow, radio_w, text_w

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene
    from kfeditor.ui.app import EditorApp

HIT_RADIUS_PX = 10.0

MODE_KEYS = {L.MODE_START: "start", L.MODE_END: "end", L.MODE_NEAREST: "nearest"}
MODE_TIPS = {
    L.MODE_START: "Click inserts a keyframe before the first one (shortcut: Shift+click)",
    L.MODE_END: "Click inserts a keyframe after the last one (shortcut: Ctrl+click)",
    L.MODE_NEAREST: "Click inserts into the nearest segment (shortcut: Alt+click)",
}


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
        flow(text_w("|"))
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
