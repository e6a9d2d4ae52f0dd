"""The editor's modal pop-ups: the unsaved-changes question, a file that
could not be opened or saved, an exception caught inside a frame, and the
recovery offer at start-up.

Each pop-up shows a question some other part keeps as plain state (the
file session's ``question`` / ``error_text`` / ``recovery_offer``, the
app's ``exception_text``): a pop-up opens when its question is pending and
nothing else is open, and its buttons hand the answer back.
"""
from __future__ import annotations

import time
from typing import TYPE_CHECKING

from imgui_bundle import imgui

from kfeditor.ui import labels as L

if TYPE_CHECKING:
    from kfeditor.ui.app import EditorApp

BUTTON = (110, 0)


def _centered_modal(name: str) -> bool:
    imgui.set_next_window_pos(imgui.get_main_viewport().get_center(), imgui.Cond_.appearing,
                              imgui.ImVec2(0.5, 0.5))
    return imgui.begin_popup_modal(name, None, imgui.WindowFlags_.always_auto_resize)[0]


def _button(label: str) -> bool:
    return imgui.button(label, imgui.ImVec2(*BUTTON))


class Popups:
    """Draws the pop-ups of one ``EditorApp`` (and its file dialog)."""

    def __init__(self, app: "EditorApp"):
        self.app = app

    def pending(self) -> str | None:
        """The pop-up whose question waits, in order of importance."""
        s = self.app.session
        if s.recovery_offer is not None:
            return L.POPUP_RECOVERY
        if s.question is not None:
            return L.POPUP_UNSAVED
        if s.error_text:
            return L.POPUP_ERROR
        if self.app.exception_text:
            return L.POPUP_EXCEPTION
        return None

    def gui(self) -> None:
        want = self.pending()
        if (want and not self.app.file_dialog.is_open
                and not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)):
            imgui.open_popup(want)
        self.app.file_dialog.gui()
        self._unsaved()
        self._error()
        self._exception()
        self._recovery()

    def _unsaved(self) -> None:
        s = self.app.session
        if not _centered_modal(L.POPUP_UNSAVED):
            return
        what = s.question[0] if s.question else "continue"
        imgui.text(f"{s.doc.display_name} has unsaved changes.")
        imgui.text(f"Save them before you {what}?")
        imgui.spacing()
        choice = None
        if _button(L.BTN_SAVE):
            choice = "save"
        imgui.same_line()
        if _button(L.BTN_DISCARD):
            choice = "discard"
        imgui.same_line()
        if _button(L.BTN_CANCEL) or imgui.is_key_pressed(imgui.Key.escape):
            choice = "cancel"
        if choice:
            imgui.close_current_popup()
        imgui.end_popup()
        if choice:
            s.answer(choice)

    def _error(self) -> None:
        s = self.app.session
        if not _centered_modal(L.POPUP_ERROR):
            return
        imgui.text("The file was not opened; the current scene is unchanged.")
        imgui.separator()
        imgui.text_colored(imgui.ImVec4(0.75, 0.1, 0.1, 1.0), s.error_text)
        if _button(L.BTN_OK) or imgui.is_key_pressed(imgui.Key.enter):
            s.error_text = ""
            imgui.close_current_popup()
        imgui.end_popup()

    def _exception(self) -> None:
        if not _centered_modal(L.POPUP_EXCEPTION):
            return
        imgui.text(self.app.exception_text)
        if _button(L.BTN_OK):
            self.app.exception_text = ""
            imgui.close_current_popup()
        imgui.end_popup()

    def _recovery(self) -> None:
        s = self.app.session
        if not _centered_modal(L.POPUP_RECOVERY):
            return
        offer = s.recovery_offer
        if offer is None:
            imgui.close_current_popup()
        else:
            _, source, when = offer
            imgui.text("kfeditor found unsaved work from an earlier session")
            imgui.text(f"({source or 'untitled'}, {time.strftime('%Y-%m-%d %H:%M', time.localtime(when))}).")
            imgui.text("Restore it?")
            if _button(L.BTN_RESTORE):
                s.restore_recovery()
                imgui.close_current_popup()
            imgui.same_line()
            if _button(L.BTN_DISCARD):
                s.discard_recovery()
                imgui.close_current_popup()
        imgui.end_popup()
