"""The editor application: one hello_imgui docking host with the Keyframes
and Speed Curve windows side by side, a menu bar, playback, files, undo and
crash safety.

``EditorApp`` holds all state; ``EditorApp.runner_params()`` builds the
hello_imgui parameters, so a test can run the real app under the ImGui
test engine (``imgui_bundle.immapp.testing.run(runner_params=...)``) and
``run_editor`` is just ``EditorApp(...).run()``.

Frame order: whichever GUI callback runs first in a frame calls
``begin_frame`` (playback clock, dropped files, recovery file, window
title); ``before_imgui_render`` ends the frame: when no item is active any
more (the mouse is up, no text field is being typed in), changes made to the
scene since the last undo step become one step.  That is the whole gesture
rule: snapshot at the start (the previous step), commit at the end.
"""
from __future__ import annotations

import os
import sys
import time
import traceback

from imgui_bundle import hello_imgui, imgui, immapp

from kfeditor.core.errors import SceneError
from kfeditor.core.playback import Playback
from kfeditor.core.scene import Scene, load_scene
from kfeditor.ui import labels as L
from kfeditor.ui import painter
from kfeditor.ui.document import Document, RecentFiles, RecoveryStore
from kfeditor.ui.file_dialog import FileDialog
from kfeditor.ui.windows import KeyframesWindow, SpeedWindow

NEW_SCENE = {"format": "kfeditor-scene", "version": 1}


class EditorApp:
    """All editor state.  ``data_dir`` overrides the user data folder
    (recovery file, recent files); tests pass a temporary one."""

    def __init__(self, scene: Scene | None = None, filename: str | None = None, *,
                 data_dir: str | None = None, use_renderer: bool = True,
                 offer_recovery: bool = True, window_size=(1500, 860)):
        self.doc = Document(scene if scene is not None else Scene.default(), filename)
        self.playback = Playback(self.scene.frames, self.scene.fps, self.scene.loop)
        self.keyframes = KeyframesWindow(self, use_renderer)
        self.speed = SpeedWindow(self, use_renderer)
        self.recovery = RecoveryStore(data_dir)
        self.recent = RecentFiles(data_dir)
        self.file_dialog = FileDialog()
        self.window_size = window_size
        self.params: hello_imgui.RunnerParams | None = None

        self.edit_label = "edit"
        self.frame_index = 0              # frames begun (for tests and the bench)
        self.gui_seconds = 0.0            # time spent in our GUI callbacks (for the bench)
        self.exceptions: list[str] = []   # every exception caught inside a frame
        self.messages: list[str] = []     # status notes of file operations (for tests)
        self._frame_seen = -1
        self._last_clock = None
        self._title = None
        self._drops: list[str] = []
        self._pending = None              # (what, action) waiting for the unsaved-changes answer
        self._want_popup: str | None = None
        self._error_text = ""
        self._exception_text = ""
        self._recovery_offer = None
        self._quit_asked = False
        self._allow_exit = False
        if offer_recovery:
            self._recovery_offer = self.recovery.read()
            if self._recovery_offer is not None:
                self._want_popup = L.POPUP_RECOVERY

    # -- small accessors ---------------------------------------------------------
    @property
    def scene(self) -> Scene:
        return self.doc.scene

    @property
    def time(self) -> float:
        return self.playback.time

    def scene_key(self):
        return (self.doc.generation, self.scene.revision)

    def windows(self):
        return (self.keyframes, self.speed)

    # -- edits and history -----------------------------------------------------
    def note_edit(self, label: str) -> None:
        """Name the step the current gesture will become."""
        self.edit_label = label

    def commit_now(self) -> None:
        self.doc.commit(self.edit_label)

    def undo(self) -> None:
        self._cancel_gestures()
        label = self.doc.history.undo_label
        if self.doc.undo():
            self._after_restore(f"undid {label}")

    def redo(self) -> None:
        self._cancel_gestures()
        label = self.doc.history.redo_label
        if self.doc.redo():
            self._after_restore(f"redid {label}")

    def _after_restore(self, note: str) -> None:
        for w in self.windows():
            w.selected = w.hover = None
            w.say(note)

    def _cancel_gestures(self) -> None:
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

    def _update_idling(self) -> None:
        if self.params is not None:
            # Playback must run at full rate; idle at a few fps otherwise.
            self.params.fps_idling.enable_idling = not self.playback.playing

    def _sync_playback(self) -> None:
        pb, sc = self.playback, self.scene
        if pb.frames != sc.frames:
            pb.frames = sc.frames
        if pb.fps != sc.fps:
            pb.fps = sc.fps
        if pb.loop != sc.loop:
            pb.loop = sc.loop

    # -- files -------------------------------------------------------------------
    def ask_unsaved(self, what: str, action) -> None:
        """Run ``action`` now, or after the user answered the unsaved-changes
        question (Save / Discard / Cancel)."""
        if self.doc.dirty:
            self._pending = (what, action)
            self._want_popup = L.POPUP_UNSAVED
        else:
            action()

    def new(self) -> None:
        self.ask_unsaved("start a new scene", self._do_new)

    def _do_new(self) -> None:
        self._replace(Scene.from_dict(dict(NEW_SCENE)), None)
        self.note("new scene")

    def open_dialog(self) -> None:
        start = os.path.dirname(self.doc.filename) if self.doc.filename else None
        self.ask_unsaved("open another scene", lambda: self.file_dialog.open("open", self.open_file, start))

    def open_file(self, filename: str) -> bool:
        """Load ``filename``; on a bad file show why and keep the current scene."""
        try:
            scene = load_scene(filename)
        except SceneError as exc:
            self._show_error(str(exc))
            return False
        except Exception as exc:  # noqa: BLE001 - anything else unreadable
            self._show_error(f"{filename}: {type(exc).__name__}: {exc}")
            return False
        self._replace(scene, os.path.abspath(filename))
        self.recent.add(filename)
        self.note(f"opened {filename}")
        return True

    def request_open(self, filename: str) -> None:
        """Open after asking about unsaved changes (drag and drop, Recent)."""
        self.ask_unsaved(f"open {os.path.basename(filename)}", lambda: self.open_file(filename))

    def save(self, then=None) -> None:
        if self.doc.filename:
            if self._save_to(self.doc.filename) and then:
                then()
        else:
            self.save_as(then)

    def save_as(self, then=None) -> None:
        start = self.doc.filename or os.path.join(os.getcwd(), "scene.json")

        def done(path):
            if self._save_to(path) and then:
                then()
        self.file_dialog.open("save", done, start)

    def _save_to(self, filename: str) -> bool:
        try:
            self.doc.save(filename)
        except Exception as exc:  # noqa: BLE001 - disk full, permissions...
            self._show_error(f"could not save {filename}: {exc}")
            return False
        self.recent.add(filename)
        self.recovery.clear()
        self.note(f"saved {filename}")
        return True

    def _replace(self, scene: Scene, filename: str | None, dirty: bool = False) -> None:
        self.doc.replace(scene, filename, dirty=dirty)
        self.playback = Playback(scene.frames, scene.fps, scene.loop)
        self._update_idling()
        for w in self.windows():
            w.reset_interaction()
            w.canvas.needs_fit = True
            w.painter.invalidate()
            w.say("")

    def note(self, text: str) -> None:
        self.messages.append(text)
        self.keyframes.say(text)

    def _show_error(self, text: str) -> None:
        self._error_text = text
        self._want_popup = L.POPUP_ERROR
        self.messages.append("error: " + text)

    # -- quitting ------------------------------------------------------------------
    def quit(self) -> None:
        self.ask_unsaved("quit", self._exit_now)

    def _exit_now(self) -> None:
        self._allow_exit = True
        # The user chose to leave without saving: this session's recovery copy
        # goes -- but not one from an earlier session still waiting for its
        # Restore / Discard answer.
        if self._recovery_offer is None:
            self.recovery.clear()
        if self.params is not None:
            self.params.app_shall_exit = True

    def _confirm_exit(self) -> bool:
        # Called by hello_imgui during event polling (no imgui calls allowed).
        if self._allow_exit or not self.doc.dirty:
            return True
        self._quit_asked = True
        return False

    def _before_exit(self) -> None:
        if self.doc.dirty and not self._allow_exit:
            self._write_recovery()  # a forced exit still leaves the work behind
        elif not self.doc.dirty and self._recovery_offer is None:
            self.recovery.clear()   # e.g. undone back to the saved state, then closed
        for w in self.windows():
            r = w.painter._renderer
            if r is not None:
                try:
                    r.release()
                except Exception:  # noqa: BLE001 - the context is going away anyway
                    pass

    # -- crash safety -------------------------------------------------------------
    def _write_recovery(self) -> None:
        try:
            self.recovery.write(self.scene, self.doc.filename)
            self.doc.mark_recovery_written()
        except Exception as exc:  # noqa: BLE001
            print(f"kfeditor: could not write the recovery file: {exc}", file=sys.stderr)

    def report_exception(self, where: str, exc: BaseException) -> None:
        text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        print(f"kfeditor: error in {where}:\n{text}", file=sys.stderr)
        self.exceptions.append(text)
        self._cancel_gestures()
        self._write_recovery()
        if not self._exception_text:
            self._exception_text = (f"{type(exc).__name__} in {where}: {exc}\n\n"
                                    f"Your scene is kept. A recovery copy was written to\n{self.recovery.file}")
            self._want_popup = self._want_popup or L.POPUP_EXCEPTION

    def guarded(self, where: str, fn) -> None:
        """Run one part of the GUI; an exception is shown, never fatal."""
        t0 = time.perf_counter()
        state = imgui.internal.ErrorRecoveryState()
        imgui.internal.error_recovery_store_state(state)
        try:
            self.begin_frame()
            fn()
        except Exception as exc:  # noqa: BLE001 - that is the point
            try:
                imgui.internal.error_recovery_try_to_recover_window_state(state)
            except Exception:  # noqa: BLE001
                pass
            self.report_exception(where, exc)
        self.gui_seconds += time.perf_counter() - t0

    # -- the frame -------------------------------------------------------------------
    def begin_frame(self) -> None:
        fc = imgui.get_frame_count()
        if fc == self._frame_seen:
            return
        self._frame_seen = fc
        self.frame_index += 1
        now = time.perf_counter()
        dt = 0.0 if self._last_clock is None else now - self._last_clock
        self._last_clock = now
        self._sync_playback()
        if not self.speed.scrubbing:
            self.playback.advance(dt)
        self._update_idling()
        if self._drops:
            drops, self._drops = self._drops, []
            scenes = [d for d in drops if d.lower().endswith(".json")] or drops
            self.request_open(scenes[0])
        if self._quit_asked:
            self._quit_asked = False
            self.quit()
        if self.doc.recovery_due():
            self._write_recovery()
        elif not self.doc.dirty and self.doc.recovery_written_for is not None and self._recovery_offer is None:
            # Back to the saved state (undo, save): the recovery copy is stale.
            self.recovery.clear()
            self.doc.recovery_written_for = None
        self._update_title()

    def end_frame(self) -> None:
        if self.doc.uncommitted and not imgui.is_any_item_active():
            self.doc.commit(self.edit_label)
            self.edit_label = "edit"

    def _update_title(self) -> None:
        title = f"{self.doc.display_name}{' *' if self.doc.dirty else ''} - {L.APP_TITLE}"
        if title == self._title:
            return
        self._title = title
        try:
            import glfw
            from imgui_bundle import glfw_utils
            glfw.set_window_title(glfw_utils.glfw_window_hello_imgui(), title)
        except Exception:  # noqa: BLE001 - no glfw window (another backend): the title just does not change
            pass

    @property
    def title(self) -> str:
        return self._title or ""

    def _on_drop(self, _window, paths) -> None:
        self._drops.extend(os.fsdecode(p) for p in paths)

    def _post_init(self) -> None:
        if painter.Painter.blit_to_background:
            painter.set_window_bg_transparent(True)
        try:
            import glfw
            from imgui_bundle import glfw_utils
            self._drop_cb = self._on_drop  # keep a reference for the C side
            glfw.set_drop_callback(glfw_utils.glfw_window_hello_imgui(), self._drop_cb)
        except Exception as exc:  # noqa: BLE001
            print(f"kfeditor: drag and drop unavailable: {exc}", file=sys.stderr)

    # -- GUI callbacks ---------------------------------------------------------
    def _shortcuts(self) -> None:
        io = imgui.get_io()
        # Not while typing, and not behind a modal (the unsaved-changes
        # question, the file dialog): the question is about this scene.
        if io.want_text_input or imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id):
            return
        ctrl = io.key_ctrl
        if ctrl and imgui.is_key_pressed(imgui.Key.z, False):
            self.redo() if io.key_shift else self.undo()
        elif ctrl and imgui.is_key_pressed(imgui.Key.y, False):
            self.redo()
        elif ctrl and imgui.is_key_pressed(imgui.Key.s, False):
            self.save_as() if io.key_shift else self.save()
        elif ctrl and imgui.is_key_pressed(imgui.Key.o, False):
            self.open_dialog()
        elif ctrl and imgui.is_key_pressed(imgui.Key.n, False):
            self.new()
        elif ctrl and imgui.is_key_pressed(imgui.Key.q, False):
            self.quit()
        elif not ctrl and imgui.is_key_pressed(imgui.Key.space, False) and not imgui.is_any_item_active():
            self.toggle_play()

    def _menus(self) -> None:
        doc = self.doc
        if imgui.begin_menu(L.MENU_FILE):
            if imgui.menu_item(L.MENU_NEW, "Ctrl+N", False)[0]:
                self.new()
            if imgui.menu_item(L.MENU_OPEN, "Ctrl+O", False)[0]:
                self.open_dialog()
            if imgui.begin_menu(L.MENU_RECENT, bool(self.recent.items)):
                for f in self.recent.items:
                    if imgui.menu_item(f, "", False)[0]:
                        self.request_open(f)
                imgui.end_menu()
            imgui.separator()
            if imgui.menu_item(L.MENU_SAVE, "Ctrl+S", False)[0]:
                self.save()
            if imgui.menu_item(L.MENU_SAVE_AS, "Ctrl+Shift+S", False)[0]:
                self.save_as()
            imgui.separator()
            if imgui.menu_item(L.MENU_QUIT, "Ctrl+Q", False)[0]:
                self.quit()
            imgui.end_menu()
        if imgui.begin_menu(L.MENU_EDIT):
            u = doc.history.undo_label
            if imgui.menu_item(L.MENU_UNDO, "Ctrl+Z", False, doc.history.can_undo or doc.uncommitted)[0]:
                self.undo()
            if u:
                imgui.set_item_tooltip(f"undo {u}")
            if imgui.menu_item(L.MENU_REDO, "Ctrl+Shift+Z / Ctrl+Y", False, doc.history.can_redo)[0]:
                self.redo()
            imgui.separator()
            if imgui.menu_item(L.MENU_CLEAR_PATH, "", False)[0]:
                self.keyframes.clear()
            if imgui.menu_item(L.MENU_RESET_PATH, "", False)[0]:
                self.keyframes.reset()
            if imgui.menu_item(L.MENU_CLEAR_SPEED, "", False)[0]:
                self.speed.clear()
            if imgui.menu_item(L.MENU_RESET_SPEED, "", False)[0]:
                self.speed.reset()
            imgui.end_menu()
        if imgui.begin_menu(L.MENU_VIEW):
            if imgui.menu_item(L.MENU_FIT_ALL, "", False)[0]:
                self.keyframes.fit()
                self.speed.fit()
            if imgui.menu_item(L.MENU_FIT_PATH, "Home", False)[0]:
                self.keyframes.fit()
            if imgui.menu_item(L.MENU_FIT_SPEED, "", False)[0]:
                self.speed.fit()
            imgui.separator()
            if imgui.menu_item(L.MENU_RESTORE_LAYOUT, "", False)[0] and self.params is not None:
                self.params.docking_params.layout_reset = True
            imgui.end_menu()

    def _show_gui(self) -> None:
        if painter.Painter.blit_to_background:
            painter.set_window_bg_transparent(False)  # popups and dialogs are opaque
        self._shortcuts()
        self._popups()

    def _popups(self) -> None:
        if self._want_popup and not self.file_dialog.is_open:
            imgui.open_popup(self._want_popup)
            self._want_popup = None
        self.file_dialog.gui()
        center = imgui.get_main_viewport().get_center()
        auto = imgui.WindowFlags_.always_auto_resize

        imgui.set_next_window_pos(center, imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(L.POPUP_UNSAVED, None, auto)[0]:
            what = self._pending[0] if self._pending else "continue"
            imgui.text(f"{self.doc.display_name} has unsaved changes.")
            imgui.text(f"Save them before you {what}?")
            imgui.spacing()
            choice = None
            if imgui.button(L.BTN_SAVE, imgui.ImVec2(110, 0)):
                choice = "save"
            imgui.same_line()
            if imgui.button(L.BTN_DISCARD, imgui.ImVec2(110, 0)):
                choice = "discard"
            imgui.same_line()
            if imgui.button(L.BTN_CANCEL, imgui.ImVec2(110, 0)) or imgui.is_key_pressed(imgui.Key.escape):
                choice = "cancel"
            if choice:
                imgui.close_current_popup()
            imgui.end_popup()
            if choice:
                pending, self._pending = self._pending, None
                action = pending[1] if pending else None
                if choice == "save" and action:
                    self.save(then=action)
                elif choice == "discard" and action:
                    self.recovery.clear()
                    action()

        imgui.set_next_window_pos(center, imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(L.POPUP_ERROR, None, auto)[0]:
            imgui.text("The file was not opened; the current scene is unchanged.")
            imgui.separator()
            imgui.text_colored(imgui.ImVec4(0.75, 0.1, 0.1, 1.0), self._error_text)
            if imgui.button(L.BTN_OK, imgui.ImVec2(110, 0)) or imgui.is_key_pressed(imgui.Key.enter):
                imgui.close_current_popup()
            imgui.end_popup()

        imgui.set_next_window_pos(center, imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(L.POPUP_EXCEPTION, None, auto)[0]:
            imgui.text(self._exception_text)
            if imgui.button(L.BTN_OK, imgui.ImVec2(110, 0)):
                self._exception_text = ""
                imgui.close_current_popup()
            imgui.end_popup()

        imgui.set_next_window_pos(center, imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(L.POPUP_RECOVERY, None, auto)[0]:
            offer = self._recovery_offer
            if offer is None:
                imgui.close_current_popup()
            else:
                _, source, when = offer
                imgui.text("kfeditor found unsaved work from an earlier session")
                imgui.text(f"({source or 'untitled'}, {time.strftime('%Y-%m-%d %H:%M', time.localtime(when))}).")
                imgui.text("Restore it?")
                if imgui.button(L.BTN_RESTORE, imgui.ImVec2(110, 0)):
                    self._replace(offer[0], source, dirty=True)
                    self.note("restored unsaved work from the recovery file")
                    self._recovery_offer = None
                    imgui.close_current_popup()
                imgui.same_line()
                if imgui.button(L.BTN_DISCARD, imgui.ImVec2(110, 0)):
                    self.recovery.clear()
                    self._recovery_offer = None
                    imgui.close_current_popup()
            imgui.end_popup()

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
        # No window background: the canvas image covers it anyway, and on a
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

        p.callbacks.show_gui = lambda: self.guarded("the main window", self._show_gui)
        p.callbacks.show_menus = lambda: self.guarded("the menus", self._menus)
        p.callbacks.before_imgui_render = self._before_imgui_render
        p.callbacks.post_init = self._post_init
        p.callbacks.before_exit = self._before_exit
        p.callbacks.confirm_exit = self._confirm_exit
        # Canvas pictures are copied into the window behind the GUI (a
        # framebuffer blit) instead of drawn as ImGui images: see
        # painter.draw_background.
        painter.Painter.blit_to_background = True
        p.callbacks.custom_background = lambda: self._safe(painter.draw_background)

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

    def _before_imgui_render(self) -> None:
        self._safe(self.end_frame)
        if painter.Painter.blit_to_background:
            painter.set_window_bg_transparent(True)  # for the next frame's docking host

    def _safe(self, fn) -> None:
        try:
            fn()
        except Exception as exc:  # noqa: BLE001
            self.report_exception("the end of a frame", exc)

    def run(self) -> int:
        immapp.run(self.runner_params())
        return 0


NO_WINDOW_HINT = "Run it on a desktop, or under a virtual screen: xvfb-run -a -s \"-screen 0 1600x1000x24 -noreset\" kfeditor [SCENE]"


def display_problem(env=None, probe: bool = True) -> str | None:
    """Why no window can be opened here, or None when one probably can.

    On X11 / Wayland systems a missing ``DISPLAY`` and ``WAYLAND_DISPLAY``
    is answered without touching glfw.  Otherwise (``probe``) glfw is
    initialised once and terminated again, which catches a ``DISPLAY`` that
    names no running server; hello_imgui initialises it again for real.
    """
    env = os.environ if env is None else env
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")) \
            and not env.get("DISPLAY") and not env.get("WAYLAND_DISPLAY"):
        return "no display (DISPLAY is not set)"
    if not probe:
        return None
    try:
        import glfw
    except Exception:  # noqa: BLE001 - no pyglfw: let hello_imgui try (and fail loudly) itself
        return None
    errors: list[str] = []
    previous = glfw.set_error_callback(lambda _code, text: errors.append(os.fsdecode(text)))
    try:
        ok = glfw.init()
        if ok:
            glfw.terminate()
    finally:
        glfw.set_error_callback(previous)
    if ok:
        return None
    return errors[-1] if errors else "the window system could not be initialised (glfwInit failed)"


def no_window_message(reason: str) -> str:
    return f"kfeditor: cannot open a window: {reason}. {NO_WINDOW_HINT}"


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
