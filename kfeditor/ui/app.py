"""The editor application: one hello_imgui docking host with the Keyframes
and Speed Curve windows side by side, a menu bar, playback, files, undo and
crash safety.

``EditorApp`` holds all state; ``EditorApp.runner_params()`` builds the
hello_imgui parameters, so a test can run the real app under the ImGui
test engine (``imgui_bundle.immapp.testing.run(runner_params=...)``) and
``run_editor`` is just ``EditorApp(...).run()``.  The parts live next door:
files in ``sessions`` (no imgui), pop-ups in ``popups``, the window system
in ``desktop``, the canvases' background in ``compositor``.

Frame order: hello_imgui's ``pre_new_frame`` begins the frame
(``begin_frame``: playback clock, dropped files, recovery file, window
title); the GUI callbacks draw; ``before_imgui_render`` ends it
(``end_frame``).

Edits: every change of the scene goes through :meth:`EditorApp.edit`, which
applies an operation and records the undo step.  A gesture (a drag, typing
in a field) is bracketed by :meth:`begin_gesture` / :meth:`end_gesture`:
its edits make one step, recorded when it ends -- at the latest at the end
of the first frame in which no item is active any more.
"""
from __future__ import annotations

import json
import os
import sys
import time
import traceback
from typing import Callable

from imgui_bundle import hello_imgui, imgui, immapp

from kfeditor.core.allocator import keep_large_blocks
from kfeditor.core.edits import EditResult
from kfeditor.core.scene.model import Scene, SceneObject, load_scene
from kfeditor.core.scene.playback import Playback
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import selection, tools
from kfeditor.ui.compositor import Compositor
from kfeditor.ui.desktop import (
    FileDrops,
    LayoutGuard,
    SplitKeeper,
    WindowTitle,
    display_problem,
    no_window_message,
)
from kfeditor.ui.document import Document, RecentFiles, RecoveryStore
from kfeditor.ui.export_dialog import ExportDialog
from kfeditor.ui.file_dialog import FileDialog
from kfeditor.ui.look_window import LookWindow
from kfeditor.ui.menus import menus, settle_modifiers, shortcuts
from kfeditor.ui.message_log import MessageLog, log_window
from kfeditor.ui.object_list import ObjectList
from kfeditor.ui.popups import Popups
from kfeditor.ui.protocols import CurveWin
from kfeditor.ui.sessions import FileSession
from kfeditor.ui.windows import CurveWindow, KeyframesWindow, SpeedWindow

__all__ = ["EditorApp", "run_editor", "display_problem", "no_window_message"]

Operation = Callable[[Scene], EditResult]
TIMED = ("frame start", "gui", "frame end", "background")
"""Our callbacks, as ``EditorApp.seconds`` times them."""


class EditorApp:
    """All editor state.  ``data_dir`` overrides the user data folder
    (recovery file, recent files); tests pass a temporary one."""

    def __init__(self, scene: Scene | None = None, filename: str | None = None, *,
                 data_dir: str | None = None, offer_recovery: bool = True,
                 window_size: tuple[int, int] = (1500, 860)):
        keep_large_blocks()             # per-frame numpy temporaries without page faults (core/allocator.py)
        self.log = MessageLog()         # everything the status lines and pop-ups said (View > Messages)
        self.doc = Document(scene if scene is not None else Scene.default(), filename)
        self.playback = Playback(self.doc.scene)
        self.compositor = Compositor()
        self.keyframes = KeyframesWindow(self)
        self.speed = SpeedWindow(self)
        self.objects = ObjectList(self)     # the object bar of the Keyframes window
        self.file_dialog = FileDialog()
        self.session = FileSession(self.doc, RecoveryStore(data_dir), RecentFiles(data_dir),
                                   choose_file=self.file_dialog.open, on_replace=self._after_replace,
                                   note=self.keyframes.say, offer_recovery=offer_recovery,
                                   on_error=lambda text: self.log.add("File", text, error=True))
        self.popups = Popups(self)
        self.look_window = LookWindow()    # View > Object Look...
        self.export_dialog = ExportDialog(self)    # File > Export animation...
        self.title_bar = WindowTitle()
        self.drops = FileDrops()
        self.window_size = window_size
        self.params: hello_imgui.RunnerParams | None = None

        self.gesture: str | None = None     # label of the open gesture's undo step
        self.gesture_id = 0                 # counts gestures (the message log groups a drag's messages)
        self.frame_index = 0                # frames begun (for tests and the bench)
        self.modifiers_last_frame = (False, False, False)   # io.key_ctrl / shift / alt (settle_modifiers)
        self.seconds = dict.fromkeys(TIMED, 0.0)   # time spent in each of our callbacks (for the bench)
        self.exceptions: list[str] = []     # every exception caught inside a frame
        self.exception_text = ""            # what the exception pop-up says
        self._last_clock: float | None = None
        self.layout_guard = LayoutGuard()   # a too narrow canvas window gets the default layout back
        self.split_keeper = SplitKeeper()   # the split keeps its proportion when the window is resized
        self._quit_asked = False

    # -- small accessors ---------------------------------------------------------
    @property
    def scene(self) -> SceneObject:
        """The object being edited (the scene's first one, for now): it has
        the path, the speed curve, the pins, and reads and sets the shared
        timeline's frames, fps and loop.  The whole scene is ``doc.scene``."""
        return self.doc.active

    @property
    def time(self) -> float:
        return self.playback.time

    @property
    def recovery(self) -> RecoveryStore:
        return self.session.recovery

    @property
    def recent(self) -> RecentFiles:
        return self.session.recent

    @property
    def messages(self) -> list[str]:
        return self.session.messages

    @property
    def title(self) -> str:
        return self.title_bar.text

    def scene_key(self) -> tuple[int, int, int]:
        """Changes with the active object's every change, a switch to another
        object, and a New / Open."""
        obj = self.scene
        return (self.doc.generation, obj.uid, obj.revision)

    def windows(self) -> tuple[CurveWindow, CurveWindow]:
        return (self.keyframes, self.speed)

    # -- edits and history -----------------------------------------------------
    def edit(self, label: str, operation: Operation, *, window: CurveWin | None = None,
             refused: str | None = None, defer_rows: bool = False) -> EditResult:
        """Apply ``operation(scene)``, the one way the scene changes.

        Outside a gesture an applied edit is one undo step (``label``) at
        once; inside one it joins the gesture's step.  A refusal changes
        nothing; with ``window`` it is said in that window's status line as
        ``"<refused>: <reason>"`` (``refused`` defaults to "cannot <label>").

        ``defer_rows`` (a frame of a group drag): the path's arc-table rows
        may wait for queries (``MotionPath.defer_rows``), unless the scene has pins,
        which are checked against complete lengths; any other edit (a pin
        set mid-drag, a typed value) completes the table first."""
        obj = self.scene
        if obj.locked and not getattr(operation, "timeline_only", False):
            result = EditResult.refused(f"{json.dumps(obj.name, ensure_ascii=False)} is locked: "
                                        f"unlock it to change it")
            if window is not None:
                window.say(f"{refused or 'cannot ' + label}: {result.reason}", error=True)
            return result
        path = obj.path
        if defer_rows and not obj.pins:
            path.defer_rows = True
        elif path.defer_rows:
            path.settle()
        result = operation(obj)
        if result.ok:
            self.doc.adopt(obj)
            if self.gesture is None:
                self.doc.commit(label)
        elif window is not None:
            # The core says "insert refused: <why>"; the window's own prefix
            # already says what was refused, so say it once.
            window.say(f"{refused or 'cannot ' + label}: {result.why}", error=True)
        return result

    def edit_objects(self, label: str, operation: Callable[[Scene], EditResult], *,
                     window: CurveWin | None = None, refused: str | None = None,
                     activate: bool = True) -> EditResult:
        """Apply ``operation(doc.scene)``, an edit of the whole scene (the
        object list: add, delete, rename, reorder, span, visible, locked):
        one undo step like :meth:`edit` (or part of the open gesture).  The
        core refuses what a locked object does not allow.  With ``activate``
        the object the result names (``result.index``) becomes the active one."""
        self.doc.remember_active()
        result = operation(self.doc.scene)
        if result.ok:
            if activate and result.index is not None:
                self.doc.set_active(result.index)
            if self.gesture is None:
                self.doc.commit(label)
        elif window is not None:
            window.say(f"{refused or 'cannot ' + label}: {result.reason}", error=True)
        return result

    def set_active(self, index: int) -> None:
        """Make object ``index`` the one the windows edit (not an edit: no undo step)."""
        before = self.scene
        if self.doc.set_active(index) is not before:
            self._active_changed()

    def cycle_active(self, step: int = 1) -> None:
        """Tab / Shift+Tab."""
        before = self.scene
        if self.doc.cycle_active(step) is not before:
            self._active_changed()
            self.keyframes.say(f"editing {json.dumps(self.scene.name, ensure_ascii=False)}")

    def _active_changed(self) -> None:
        self.end_gesture()
        for w in self.windows():
            w.reset_interaction()
        self.speed.canvas.needs_fit = True      # each object has its own speed curve and span

    def begin_gesture(self, label: str) -> None:
        """Edits from now on make one undo step, ``label``, when the gesture ends."""
        if self.gesture is not None:
            self.end_gesture()
        self.gesture = label
        self.gesture_id += 1

    def end_gesture(self) -> None:
        if self.scene.path.defer_rows:
            self.scene.path.settle()      # the arc-table rows a group drag left for later
        if self.gesture is not None:
            label, self.gesture = self.gesture, None
            self.doc.commit(label)

    def undo(self) -> None:
        self._cancel_gestures()
        label = self.doc.history.undo_label
        kept = [selection.remember(w) for w in self.windows()]
        if self.doc.undo():
            self._after_restore(f"undid {label}", kept)

    def redo(self) -> None:
        self._cancel_gestures()
        label = self.doc.history.redo_label
        kept = [selection.remember(w) for w in self.windows()]
        if self.doc.redo():
            self._after_restore(f"redid {label}", kept)

    def _after_restore(self, note: str, kept: list | None = None) -> None:
        """After an undo / redo: each window keeps the selection whose points
        still exist; the note is said by both status lines, logged once."""
        self.objects.reset_interaction()
        self.log.add(L.BOTH_WINDOWS, note)
        for k, w in enumerate(self.windows()):
            w.hover = None
            if kept is None:
                w.selected = None
            else:
                selection.restore(w, kept[k])
            w.say(note, log=False)

    def _cancel_gestures(self) -> None:
        self.end_gesture()        # what a half-finished gesture changed becomes its step
        for w in self.windows():
            w.drag = None
        self.speed.scrubbing = False

    # -- playback ------------------------------------------------------------------
    def toggle_play(self) -> None:
        self.playback.toggle()
        self._update_idling()

    def stop(self) -> None:
        self.playback.stop()
        self._update_idling()

    def scrub(self, t: float) -> None:
        self.playback.scrub(t)

    def stop_idling_override(self) -> None:
        """An export ended: idle again unless playing."""
        self._update_idling()

    def _update_idling(self) -> None:
        if self.params is not None:
            # Playback must run at full rate; idle at a few fps otherwise.
            self.params.fps_idling.enable_idling = not self.playback.playing

    # -- files (the session decides; these are the menu's and the tests' entry points)
    def new(self) -> None:
        self.session.new()

    def open_dialog(self) -> None:
        self.session.open_dialog()

    def open_file(self, filename: str) -> bool:
        return self.session.open_file(filename)

    def request_open(self, filename: str) -> None:
        self.session.request_open(filename)

    def save(self) -> None:
        self.session.save()

    def save_as(self) -> None:
        self.session.save_as()

    def _after_replace(self) -> None:
        self.gesture = None
        self.objects.reset_interaction()
        self.playback = Playback(self.doc.scene)
        self._update_idling()
        for w in self.windows():
            w.reset_interaction()
            w.tool = tools.default_tool(w)          # a scene of two keyframes or more opens in Select
            w.canvas.needs_fit = True
            w.say("")

    # -- quitting ------------------------------------------------------------------
    def quit(self) -> None:
        self.session.ask_unsaved("quit", lambda: self.exit_now())

    def exit_now(self) -> None:
        self.session.exit_now()
        if self.params is not None:
            self.params.app_shall_exit = True

    def confirm_exit(self) -> bool:
        # Called by hello_imgui during event polling (no imgui calls allowed).
        if self.session.may_exit():
            return True
        self._quit_asked = True
        return False

    def before_exit(self) -> None:
        self.session.before_exit()
        self.export_dialog.release()
        for w in self.windows():
            w.painter.release()

    # -- crash safety -------------------------------------------------------------
    def report_exception(self, where: str, exc: BaseException) -> None:
        text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        print(f"kfeditor: error in {where}:\n{text}", file=sys.stderr)
        self.exceptions.append(text)
        self._cancel_gestures()
        self.session.write_recovery()
        self.log.add("Editor", f"{type(exc).__name__} in {where}: {exc}", error=True)
        if not self.exception_text:
            self.exception_text = (f"{type(exc).__name__} in {where}: {exc}\n\n"
                                   f"Your scene is kept. A recovery copy was written to\n{self.recovery.file}")

    def guarded(self, where: str, fn: Callable[[], None]) -> None:
        """Run one part of the GUI; an exception is shown, never fatal."""
        t0 = time.perf_counter()
        state = imgui.internal.ErrorRecoveryState()
        imgui.internal.error_recovery_store_state(state)
        try:
            fn()
        except Exception as exc:  # noqa: BLE001 - that is the point
            try:
                imgui.internal.error_recovery_try_to_recover_window_state(state)
            except Exception:  # noqa: BLE001
                pass
            self.report_exception(where, exc)
        self.seconds["gui"] += time.perf_counter() - t0

    def _safe(self, part: str, fn: Callable[[], None]) -> None:
        """A callback outside any ImGui window (``part``: one of ``TIMED``)."""
        t0 = time.perf_counter()
        try:
            fn()
        except Exception as exc:  # noqa: BLE001
            self.report_exception(f"the {part}", exc)
        self.seconds[part] += time.perf_counter() - t0

    # -- the frame -------------------------------------------------------------------
    def begin_frame(self) -> None:
        """hello_imgui's ``pre_new_frame``: before ImGui's NewFrame, so no
        drawing here -- the clock, dropped files, the recovery file, the title."""
        self.frame_index += 1
        now = time.perf_counter()
        dt = 0.0 if self._last_clock is None else now - self._last_clock
        self._last_clock = now
        if not self.speed.scrubbing:
            self.playback.advance(dt)
        self._update_idling()
        dropped = self.drops.take_scene()
        if dropped:
            self.request_open(dropped)
        if self._quit_asked:
            self._quit_asked = False
            self.quit()
        self.session.tick()
        doc = self.doc
        self.title_bar.set(f"{doc.display_name}{' *' if doc.dirty else ''} - {L.APP_TITLE}")

    def end_frame(self) -> None:
        """``before_imgui_render``: a gesture ends with the frame in which no
        item is active any more (the mouse is up, no field is typed in)."""
        if not imgui.is_any_item_active():
            self.end_gesture()
            if self.doc.uncommitted:      # a change made around edit(): still one step
                self.doc.commit("edit")
        self.compositor.end_frame()

    def _post_init(self) -> None:
        self.compositor.end_frame()       # the first frame's docking host lets the canvases through
        self.drops.install()

    def _show_gui(self) -> None:
        self.compositor.begin_gui()       # popups and dialogs are opaque
        self.layout_guard.check(self.params, [w.title for w in self.windows()])
        settle_modifiers(self)
        self.split_keeper.update([w.title for w in self.windows()])
        shortcuts(self)
        self.look_window.gui(self)
        self.popups.gui()
        log_window(self.log)

    # -- hello_imgui wiring ------------------------------------------------------------
    def runner_params(self, *, ini_disable: bool = False) -> hello_imgui.RunnerParams:
        p = hello_imgui.RunnerParams()
        p.app_window_params.window_title = L.APP_TITLE
        p.app_window_params.window_geometry.size = tuple(self.window_size)
        p.imgui_window_params.default_imgui_window_type = \
            hello_imgui.DefaultImGuiWindowType.provide_full_screen_dock_space
        p.imgui_window_params.show_menu_bar = True
        p.imgui_window_params.show_menu_app = False
        p.imgui_window_params.show_menu_view = False
        p.imgui_window_params.show_status_bar = False

        split = hello_imgui.DockingSplit()
        split.initial_dock = L.DOCK_MAIN
        split.new_dock = L.DOCK_RIGHT
        split.direction = imgui.Dir.right
        split.ratio = 0.5
        p.docking_params.docking_splits = [split]
        # No window background: the canvas picture covers it anyway, and on a
        # software rasterizer every full-window layer costs real time.
        flags = (imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_scroll_with_mouse
                 | imgui.WindowFlags_.no_background)
        wins = []
        for w, dock in ((self.keyframes, L.DOCK_MAIN), (self.speed, L.DOCK_RIGHT)):
            dw = hello_imgui.DockableWindow()
            dw.label = w.title
            dw.dock_space_name = dock
            dw.gui_function = (lambda w=w: self.guarded(w.title, w.gui))
            dw.imgui_window_flags = flags
            dw.can_be_closed = False
            wins.append(dw)
        p.docking_params.dockable_windows = wins
        p.docking_params.layout_condition = hello_imgui.DockingLayoutCondition.first_use_ever

        p.callbacks.pre_new_frame = lambda: self._safe("frame start", self.begin_frame)
        p.callbacks.show_gui = lambda: self.guarded("the main window", self._show_gui)
        p.callbacks.show_menus = lambda: self.guarded("the menus", lambda: menus(self))
        p.callbacks.before_imgui_render = lambda: self._safe("frame end", self.end_frame)
        p.callbacks.post_init = self._post_init
        p.callbacks.before_exit = self.before_exit
        p.callbacks.confirm_exit = self.confirm_exit
        # Canvas pictures are copied into the window behind the GUI (a
        # framebuffer blit) instead of drawn as ImGui images: see compositor.
        p.callbacks.custom_background = lambda: self._safe("background", self.compositor.draw_background)

        # The window itself needs no multisampling: ImGui antialiases its
        # shapes and text itself, and the canvases are drawn into their own
        # multisampled framebuffers.  Without it the window costs about half
        # as much per frame on a software rasterizer (llvmpipe: idle frame
        # 30 ms -> 13 ms at 1500x860).
        p.renderer_backend_options.open_gl_options.anti_aliasing_samples = 0
        p.fps_idling.fps_idle = 10.0
        p.ini_disable = ini_disable
        if not ini_disable:
            p.ini_folder_type = hello_imgui.IniFolderType.app_user_config_folder
            p.ini_filename = "kfeditor/imgui_layout.ini"
        self.params = p
        return p

    def run(self) -> int:
        immapp.run(self.runner_params())
        return 0


def run_editor(scene_file: str | None = None) -> int:
    """``kfeditor [SCENE]``: open the editor on a file or the demo scene.

    A bad file raises ``SceneError`` (the CLI prints it and exits 2).  With
    no display to open a window on it prints why and how to run it
    (``xvfb-run``) and returns 1: the input is fine, the environment is not,
    so this is not the "bad input" exit 2.  The scene is loaded first, so a
    bad file is reported as such even without a display."""
    scene = load_scene(scene_file) if scene_file else Scene.default()
    reason = display_problem()
    if reason:
        print(no_window_message(reason), file=sys.stderr)
        return 1
    app = EditorApp(scene, os.path.abspath(scene_file) if scene_file else None)
    if scene_file:
        app.recent.add(scene_file)
    try:
        return app.run()
    except RuntimeError as exc:
        if "glfwInit" in str(exc):      # the probe passed but hello_imgui's own init failed
            print(no_window_message("the window system could not be initialised (glfwInit failed)"),
                  file=sys.stderr)
            return 1
        raise
