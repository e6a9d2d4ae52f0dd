"""What both editor windows share (``CurveWindow``): the toolbar's insert
mode, selection, hover, the drag gesture and the status line.

Mouse rules (``tools``): in Add, click on empty canvas to insert (where
depends on the insert mode, or a modifier: Shift = at the start, Ctrl = at
the end, Alt = into the nearest segment); in Select a click there
deselects and a double-click inserts into the nearest segment; in both,
click a point to select it (Shift: toggle), drag on
empty canvas to box-select (Shift: add), drag a point to move the
selection (Ctrl or the Snap toggle: snap), arrows nudge it, Delete removes
it, Ctrl+A / Esc select all / none, Ctrl+C / Ctrl+V copy and paste
(``selection``, ``snapping``, ``clipboard``); right-click (without
dragging) opens the context menu (``context_menu``), P pins / unpins; the
canvas itself zooms and pans (right drag too), F fits.  Hovering empty
canvas previews the insert (``insert_preview``); the toolbar has typed
values for the selected point (``numeric_entry``).

Neither window changes the scene itself: every edit is an operation handed
to ``EditorApp.edit``, which applies it and records the undo step.  The
operations are :mod:`kfeditor.core.editing.timed_edits`, so every pin holds; an
edit that removed pins says how many in the status line.  A drag
(or typing in the frames field) is one gesture: ``begin_gesture`` when it
starts, its edits applied live, one undo step when it ends.
"""
from __future__ import annotations

import json
import time
from typing import TYPE_CHECKING, Callable, Iterable

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.core.editing import group_edits as ge
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.edits import EditResult
from kfeditor.core.view import resolvable_max_scale
from kfeditor.ui import canvas_text, clipboard, context_menu, tools
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import selection as sel
from kfeditor.ui.canvas import Canvas
from kfeditor.ui.imgui_ids import MODE_KEYS, mode_name
from kfeditor.ui.insert_preview import InsertPreview
from kfeditor.ui.numeric_entry import NumericFields
from kfeditor.ui.object_list import reset_operation, whole_message
from kfeditor.ui.painter import Painter
from kfeditor.ui.toolbar import button_w, fit_text, flow, radio_w, text_w, wrap_text

if TYPE_CHECKING:
    from kfeditor.core.curves.path import MotionPath
    from kfeditor.core.scene.model import Scene
    from kfeditor.core.timing.speed import SpeedCurve
    from kfeditor.ui.protocols import App

HIT_RADIUS_PX = 10.0

# The scene-level edits (pins held) of each window kind.
OPS = {
    "path": {"insert": te.insert_keyframe, "remove": te.remove_keyframe,
             "clear": te.clear_path, "reset": te.reset_path},
    # "Nearest" on the speed curve: the segment whose time span holds the click's time
    "speed": {"insert": lambda s, mode, xy: (ge.insert_speed_point_by_time(s, xy) if mode == "nearest"
                                             else te.insert_speed_point(s, mode, xy)),
              "remove": te.remove_speed_point,
              "clear": te.clear_speed, "reset": te.reset_speed},
}

class CurveWindow:
    """What both windows share: toolbar insert mode, selection, hover,
    the drag gesture, the status line."""

    title = ""
    kind = ""
    canvas_id = ""
    hit_radius_px = HIT_RADIUS_PX

    def __init__(self, app: App):
        self.app = app
        self.canvas = Canvas(self.canvas_id, uniform=(self.kind == "path"))
        self.painter = Painter(self.kind, app.compositor, on_error=app.report_exception)
        self.insert_mode = L.MODE_END if self.kind == "path" else L.MODE_NEAREST
        self.selection: set[int] = set()  # selected control points (``selection``)
        self.primary: int | None = None   # the one last clicked: ringed by the renderer, typed into
        self.hover: int | None = None
        self.drag: tuple[int, np.ndarray] | None = None   # (index, grab offset in world units)
        self.pending: dict | None = None  # a press on empty canvas: a click (insert) or a box
        self.box: dict | None = None      # the rubber band being drawn
        self.snap_on = False              # the toolbar's Snap toggle
        self.guides: list = []            # snapping guides of the drag (``snapping``)
        self._snapped_at: np.ndarray | None = None
        self.numeric = NumericFields()
        self.preview = InsertPreview()
        self.tool = tools.default_tool(self)   # Select or Add (``tools``)
        self.status = ""
        self.status_is_error = False
        self._status_at = 0.0
        self.clock: Callable[[], float] = time.monotonic   # (tests step it)
        self._hover_key = None
        self._hud_cache = (None, None)
        self.menu: dict | None = None     # what the open context menu is about (context_menu)

    # -- what the subclass provides -------------------------------------------
    def curve_of(self, scene: "Scene") -> "MotionPath | SpeedCurve":
        """The curve of ``scene`` this window edits."""
        raise NotImplementedError

    def fit(self) -> None:
        raise NotImplementedError

    def curve(self) -> "MotionPath | SpeedCurve":
        return self.curve_of(self.app.scene)

    def edit(self, label: str, change: Callable[["Scene"], EditResult], refused: str | None = None,
             report: bool = True, defer_rows: bool = False) -> EditResult:
        """``change(scene)`` (a :mod:`~kfeditor.core.editing.timed_edits` operation)
        as an edit of the app; refusals are said here when ``report``, and
        so are the pins an applied edit removed (``defer_rows``: ``App.edit``)."""
        r = self.app.edit(label, change, window=self if report else None, refused=refused, defer_rows=defer_rows)
        if r.ok and r.removed_pins and report:
            self.say(r.reason)
        return r

    def say_done(self, text: str, r: EditResult) -> None:
        """``text`` in the status line, with the pins ``r`` removed."""
        self.say(f"{text}; {r.removed_pins} pin{'s' if r.removed_pins != 1 else ''} removed"
                 if r.removed_pins else text)

    def marker_radius(self, i: int) -> float:
        """Hit radius of point ``i`` in screen pixels (logical ones times the content scale)."""
        return self.hit_radius_px * self.canvas.px

    # -- the selection -------------------------------------------------------
    @property
    def selected(self) -> int | None:
        """The primary selected point (None: nothing selected)."""
        return self.primary if self.selection else None

    @selected.setter
    def selected(self, i: int | None) -> None:
        sel.set_selection(self, [] if i is None else [i], i)

    def set_selection(self, indices: Iterable[int], primary: int | None = None) -> None:
        sel.set_selection(self, indices, primary)

    # -- helpers ---------------------------------------------------------------
    MESSAGE_SECONDS = 4.0
    """A message gives the status line back to the hint after this long ..."""
    ERROR_SECONDS = 12.0
    """... and a refusal after this long (or at the next message)."""

    def say(self, text: str, error: bool = False, log: bool = True) -> None:
        """``text`` in the status line (``log``: and in View > Messages; a
        message both windows show is logged once by the app)."""
        self.status, self.status_is_error = text, error
        self._status_at = self.clock()
        # kept after the line gives way (View > Messages); a drag's messages as one entry
        if log:
            self.app.log.add(self.title, text, error, self.app.gesture_id if self.app.gesture is not None else None)

    def _expire_status(self) -> None:
        """Once a message has been up long enough, the hint returns."""
        if self.status and self.clock() - self._status_at > (
                self.ERROR_SECONDS if self.status_is_error else self.MESSAGE_SECONDS):
            self.status, self.status_is_error = "", False

    def reset_interaction(self) -> None:
        self.selected = self.hover = None
        self.drag = self.pending = self.box = None
        self.guides = []
        self._hover_key = None
        self.preview.clear()

    def hit_test(self, screen_local: ArrayLike) -> int | None:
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

    def insert(self, xy: ArrayLike, mode: str) -> EditResult:
        """Insert a point at ``xy`` (``mode``: start, end or nearest) as the
        first edit of a gesture: a drag that follows places it."""
        self.app.begin_gesture(f"insert {self.noun} ({mode_name(self.kind, mode)})")
        r = self.edit(f"insert {self.noun}", self.insert_operation(mode, xy),
                      refused=f"cannot insert ({mode_name(self.kind, mode)})")
        if not r.ok:
            self.app.end_gesture()
        return r

    def insert_operation(self, mode: str, xy: ArrayLike) -> Callable[["Scene"], EditResult]:
        """The scene edit a click at ``xy`` makes in ``mode`` (also tried by the preview)."""
        op = OPS[self.kind]["insert"]
        p = np.array(xy, dtype=np.float64)
        if self.kind == "path" and mode == "nearest":
            # no segment yet: a click on an empty or one-keyframe path adds one whatever the mode
            return lambda s: op(s, "end" if s.path.n_keyframes < 2 else mode, p)
        return lambda s: op(s, mode, p)

    def click_insert(self, xy: ArrayLike, mode: str) -> EditResult:
        """A click on empty canvas: insert there (one undo step) and select the new point."""
        had = self.curve().n_keyframes if self.kind == "path" else None
        r = self.insert(xy, mode)
        self.app.end_gesture()
        if r.ok:
            self.selected = r.index
            shown = "end" if had == 1 and mode == "nearest" else mode      # see insert_operation
            self.say_done(f"added keyframe {r.index}" if had == 0      # a first keyframe: no mode to speak of
                          else f"inserted {self.noun} {r.index} ({mode_name(self.kind, shown)})", r)
            curve = self.curve()
            # A path's second keyframe places both virtual ones by reflection:
            # keep them in view, so they can be seen and dragged.
            if self.kind == "path" and curve.n_points == 4 and not self.canvas.shows(curve.points[[0, 3]]):
                self.fit()
        else:
            self.selected = None
            self.preview.refused_click()     # its note turns red (hovering alone never shows red)
        return r

    def preview_blocked(self) -> bool:
        """Where a click does something else than insert (the speed window's scrub zone)."""
        return False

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
        self.guides, self._snapped_at = [], None
        if self.drag is not None:
            self.drag = None
            self.app.end_gesture()

    def remove(self, i: int) -> None:
        self.end_drag()                # a point's index is about to move
        op = OPS[self.kind]["remove"]
        r = self.edit(f"remove {self.noun}", lambda s: op(s, i), refused="cannot remove")
        if r:
            self.reset_interaction()
            self.say_done(f"removed {self.noun} {i}", r)

    def _whole_curve_edit(self, label: str, change: Callable[..., EditResult], done: str) -> None:
        """An edit of the whole curve (clear, reset): one undo step."""
        self.end_drag()
        self.reset_interaction()
        r = self.edit(f"{label} {self.kind}", change)
        if r:
            self.say_done(done, r)

    def clear(self) -> None:
        """Clear the active object's curve (only that object's: said so in a scene of several)."""
        self._whole_curve_edit("clear", OPS[self.kind]["clear"], whole_message(self, "clear"))
        self.fit()

    def reset(self) -> None:
        """The active object's curve as the file last saved holds it (that
        object matched by name), else the start-up one (``object_list.reset_operation``)."""
        op, from_file = reset_operation(self)
        self._whole_curve_edit("reset", op, whole_message(self, "reset", from_file))
        self.fit()          # the restored points (virtual ones too) in view

    def reset_tip(self) -> str:
        """Reset's tooltip: where it goes back to (the file as last saved, or the start-up curve)."""
        doc = self.app.doc
        if doc.saved_objects.get(self.app.scene.key) is not None:
            what = "keyframes" if self.kind == "path" else "speed curve"
            who = (f" of {json.dumps(self.app.scene.name, ensure_ascii=False)}"
                   if len(doc.scene.objects) > 1 else "")
            return f"Back to the {what}{who} in {doc.display_name} as last saved"
        return L.WHOLE_EDITS[self.kind]["reset"][0]

    def toggle_pin(self, i: int) -> None:
        """P on point / keyframe ``i``: unpin it, or pin it (see ``context_menu``)."""
        context_menu.toggle_pin(self, i)

    noun = "point"

    # -- the frame -----------------------------------------------------------
    def toolbar_edit_tools(self, first_on_line: bool = True) -> None:
        """Tools, insert mode, Clear, Reset, Fit; wraps (``flow``) in narrow windows."""
        tools.toolbar(self, first_on_line)
        for name in L.INSERT_MODES:
            shown = L.SPEED_MODE_NAMES[name] if self.kind == "speed" else name
            flow(radio_w(shown))
            if imgui.radio_button(f"{shown}##{self.kind}", self.insert_mode == name):
                self.insert_mode = name
            imgui.set_item_tooltip((L.SPEED_MODE_TIPS if self.kind == "speed" else L.MODE_TIPS)[name])
        flow(text_w("|"))
        imgui.text_disabled("|")
        flow(button_w(L.BTN_CLEAR))
        if imgui.button(f"{L.BTN_CLEAR}##{self.kind}"):
            self.clear()
        imgui.set_item_tooltip(L.WHOLE_EDITS[self.kind]["clear"][0])
        flow(button_w(L.BTN_RESET))
        if imgui.button(f"{L.BTN_RESET}##{self.kind}"):
            self.reset()
        imgui.set_item_tooltip(self.reset_tip())
        flow(button_w(L.BTN_FIT))
        if imgui.button(f"{L.BTN_FIT}##{self.kind}"):
            self.fit()
        imgui.set_item_tooltip("Fit the view (F)")
        flow(imgui.get_frame_height() + text_w("Snap") + 8)
        self.snap_on = imgui.checkbox(L.SNAP_TOGGLE.format(kind=self.kind), self.snap_on)[1]
        imgui.set_item_tooltip("Snap drags to the grid and to other points' x / y"
                               + (", time to frames" if self.kind == "speed" else "") + " (or hold Ctrl)")

    def gui(self) -> None:
        self.app.compositor.opaque_backdrop_if_floating()
        self.toolbar()
        avail = imgui.get_content_region_avail()
        self._expire_status()
        self._status_lines = self.status_lines(avail.x)
        # One status row whatever the message: a longer message's first lines
        # go over the canvas's bottom edge (status_line), so the canvas, and
        # the fit, never depend on what is said.
        status_h = imgui.get_frame_height_with_spacing()
        extra_h = self.below_canvas_height()
        self.canvas.view.MAX_SCALE = self.zoom_limit()
        self.canvas.begin(avail.x, max(avail.y - status_h - extra_h, 16.0))
        if self.canvas.needs_fit and not self.in_gesture():
            self.fit()                      # a size change during a gesture fits after it
            self.canvas.needs_fit = False
        self.handle_input()
        self.paint()
        context_menu.gui(self)
        if extra_h:
            self.below_canvas()
        self.status_line()

    def in_gesture(self) -> bool:
        """A drag, box selection, pan or held button is going on here."""
        cv = self.canvas
        return bool(self.drag is not None or self.pending is not None or self.box is not None
                    or cv.left_down or cv.panning or cv.active)

    def zoom_limit(self) -> float:
        """The deepest zoom that float64 resolves for this curve and view
        (:func:`~kfeditor.core.view.resolvable_max_scale`)."""
        P = np.asarray(self.curve().points)
        m = float(np.abs(P).max()) if len(P) else 0.0
        return resolvable_max_scale(max(m, float(np.abs(self.canvas.view.center).max())))

    def below_canvas_height(self) -> float:
        """Pixels a panel under the canvas takes (the Speed Curve's velocity strip)."""
        return 0.0

    def below_canvas(self) -> None:
        pass

    def keys_target(self) -> bool:
        """Keys go to this window: its canvas is hovered, or it is focused
        and no other canvas is hovered (giving a window focus means a
        click, which would insert a point)."""
        focused = imgui.is_window_focused(imgui.FocusedFlags_.root_and_child_windows)
        others_hovered = any(w is not self and w.canvas.hovered for w in self.app.windows())
        return bool(self.canvas.hovered or (focused and not others_hovered))

    def handle_input(self) -> None:
        cv = self.canvas
        io = imgui.get_io()
        hover_key = (self.app.scene_key(), cv.view_key())   # a zoom or pan moves points too
        if cv.hovered and (cv.mouse_moved or self._hover_key != hover_key):
            self.hover = self.hit_test(cv.mouse_local)
            self._hover_key = hover_key
        elif not cv.hovered:
            self.hover = None
        sel.prune(self)
        tools.follow_curve(self)
        if self.handle_press_special():
            pass
        elif cv.left_pressed:
            i = self.hit_test(cv.mouse_local)
            if i is not None:
                sel.press_point(self, i, toggle=io.key_shift)
            elif self.tool == tools.SELECT and imgui.is_mouse_double_clicked(imgui.MouseButton_.left):
                self.click_insert(cv.mouse_world.copy(), "nearest")     # Select: double-click inserts
            else:
                self.pending = {"local": cv.mouse_local.copy(), "world": cv.mouse_world.copy(),
                                "mode": self.mode_for_click(), "add": io.key_shift, "tool": self.tool}
        sel.track_press_on_canvas(self)
        if self.drag is not None:
            if cv.left_down:
                self.drag_step()
            else:
                self.end_drag()
        self.handle_drag_special()
        if cv.right_clicked:
            self.end_drag()
            context_menu.open_at(self, self.hit_test(cv.mouse_local), cv.mouse_world)
        if not io.want_text_input and self.keys_target():
            sel.keys(self)
            tools.keys(self)
            if io.key_ctrl and imgui.is_key_pressed(imgui.Key.c, False):
                clipboard.copy(self)
            if io.key_ctrl and imgui.is_key_pressed(imgui.Key.v, False):
                clipboard.paste(self)
            if not io.key_ctrl and imgui.is_key_pressed(imgui.Key.f, False):
                self.fit()
            if not io.key_ctrl and imgui.is_key_pressed(imgui.Key.p, False):
                target = self.hover if self.hover is not None else self.selected
                if target is not None and target < len(self.curve().points):
                    self.toggle_pin(target)
        sel.prune(self)
        self.preview.update(self)

    def drag_step(self) -> None:
        """One frame of a held drag (``selection.drag_step``)."""
        sel.drag_step(self)

    def drag_to(self, i: int, xy: ArrayLike) -> None:
        """Keyframe drags: as far toward ``xy`` as every pin holds, found to
        one screen pixel (``drag_keyframe``); where it stopped is said."""
        precision = 1.0 / float(max(self.canvas.view.scale))
        r = self.edit(f"move {self.noun}", lambda s: te.drag_keyframe(s, i, xy, precision), report=False)
        if not r.ok:
            self.say(r.reason if r.reason.startswith("move refused") else f"cannot move: {r.reason}", error=True)
        elif r.reason:
            self.say(r.reason, error=True)
        elif self.status_is_error:
            self.say(f"{self.noun} {i}")

    def handle_press_special(self) -> bool:
        return False

    def handle_drag_special(self) -> None:
        pass

    def paint_scene(self) -> None:
        hover = self.hover if self.hover != self.selected else None
        self.painter.image_base = self.app.doc.image_base
        self.painter.paint(self.canvas, self.painted_scene(), self.painted_time(), self.selected, hover)
        self.paint_editing_overlays()

    def painted_scene(self) -> object:
        """What the canvas picture shows (the Speed Curve: the object in its local time)."""
        return self.app.scene

    def painted_time(self) -> float:
        """The time the picture shows the object at (the Speed Curve: local time)."""
        return self.app.time

    def paint_editing_overlays(self) -> None:
        """Rings of the rest of the selection, rubber band, guides, insert preview."""
        sel.paint_overlays(self)

    rings_drawn = 0

    def status_lines(self, width: float) -> list[str]:
        """The status as it is shown: a message (a refusal's reason above all)
        wraps onto up to three lines, so the reason is never cut off; the
        hint stays one line."""
        if not self.status:
            return [fit_text(self.hint_text(), width)]
        lines = wrap_text(self.status, width)
        if len(lines) > 3:
            lines = lines[:2] + [fit_text(" ".join(lines[2:]), width)]
        return lines

    def status_line(self) -> None:
        full = self.status or self.hint_text()
        lines = getattr(self, "_status_lines", None) or self.status_lines(imgui.get_content_region_avail().x)
        text = lines[-1]
        col = imgui.ImVec4(0.80, 0.12, 0.12, 1.0) if self.status_is_error else imgui.ImVec4(0.35, 0.35, 0.38, 1.0)
        if len(lines) > 1:
            self._status_overlay(lines[:-1], col)
        if self.status:
            imgui.text_colored(col, text)
        else:
            imgui.text_disabled(text)
        if " ".join(lines) != " ".join(full.split()):
            imgui.set_item_tooltip(full)           # what still did not fit shows on hover
        if self.canvas.hovered:
            w = self.canvas.mouse_world
            s = canvas_text.readout(w, self.canvas.view)     # one pixel changes the last digit
            x = imgui.get_window_width() - imgui.calc_text_size(s).x - 16
            if x > imgui.calc_text_size(text).x + 40:     # only where it does not cover the message
                imgui.same_line(x)
                imgui.text_disabled(s)

    def _status_overlay(self, lines: list[str], col: imgui.ImVec4) -> None:
        """The first lines of a wrapped message, on an opaque band along the
        canvas's bottom edge, just above the status row that shows its last."""
        x0, _, x1, y1 = self.canvas.rect
        lh = imgui.get_text_line_height()
        top = y1 - len(lines) * lh - 4
        dl = imgui.get_window_draw_list()
        bg = imgui.get_style().color_(imgui.Col_.window_bg)
        band = imgui.get_color_u32(imgui.ImVec4(bg.x, bg.y, bg.z, 0.94))
        dl.add_rect_filled(imgui.ImVec2(x0, top), imgui.ImVec2(x1, y1), band)
        for k, line in enumerate(lines):
            dl.add_text(imgui.ImVec2(x0, top + 2 + k * lh), imgui.get_color_u32(col), line)

    hint = ""

    def hint_text(self) -> str:
        """What the mouse and keys do where the pointer is (``selection.hint``)."""
        return sel.hint(self)
