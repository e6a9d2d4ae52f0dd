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

from kfeditor.ui import imgui_ids as L

if TYPE_CHECKING:
    from kfeditor.ui.protocols import App

BUTTON = (110, 0)
DIM_BACKDROP = (0.0, 0.0, 0.0, 0.45)     # over everything behind a modal, the blitted canvases too
ERROR_TEXT = (1.0, 0.48, 0.45, 1.0)      # light red: readable on the dark pop-up background
WRAP_PX = 560.0                          # long messages wrap at this width (or 80 % of the window)


def opaque_popup_style() -> None:
    """Pop-ups and modals get an opaque background and a dark backdrop.

    The canvases are copied into the window *behind* the whole GUI (see
    ``compositor``), so a translucent ``PopupBg`` (the theme's is) lets the
    curves and their labels show through a dialog's text.  ImGui reads the
    dim colour when it renders, after our code: it is set in the style, not
    pushed.  Called every frame (a theme change cannot undo it)."""
    style = imgui.get_style()
    c = style.color_(imgui.Col_.popup_bg)
    style.set_color_(imgui.Col_.popup_bg, imgui.ImVec4(c.x, c.y, c.z, 1.0))
    style.set_color_(imgui.Col_.modal_window_dim_bg, imgui.ImVec4(*DIM_BACKDROP))


def dim_canvases_behind_modal() -> None:
    """While a modal is open, darken the canvases too: their pictures lie
    behind every window, where ImGui's own backdrop (drawn with the windows)
    does not reach, so it goes on the background draw list, over the blits."""
    if imgui.internal.get_top_most_popup_modal() is None:
        return
    vp = imgui.get_main_viewport()
    lo, size = vp.pos, vp.size
    imgui.get_background_draw_list().add_rect_filled(
        lo, imgui.ImVec2(lo.x + size.x, lo.y + size.y), imgui.get_color_u32(imgui.ImVec4(*DIM_BACKDROP)))


def wrapped(text: str, color: tuple[float, float, float, float] | None = None) -> None:
    """``text`` wrapped to the pop-up's width (``WRAP_PX`` or 80 % of the window)."""
    width = min(WRAP_PX, imgui.get_main_viewport().size.x * 0.8)
    imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + width)
    if color is not None:
        imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*color))
    imgui.text_unformatted(text)
    if color is not None:
        imgui.pop_style_color()
    imgui.pop_text_wrap_pos()


def _centered_modal(name: str) -> bool:
    imgui.set_next_window_pos(imgui.get_main_viewport().get_center(), imgui.Cond_.appearing,
                              imgui.ImVec2(0.5, 0.5))
    return imgui.begin_popup_modal(name, None, imgui.WindowFlags_.always_auto_resize)[0]


def _button(label: str) -> bool:
    return imgui.button(label, imgui.ImVec2(*BUTTON))


class Popups:
    """Draws the pop-ups of one ``EditorApp`` (and its file dialog)."""

    def __init__(self, app: App):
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
        opaque_popup_style()
        want = self.pending()
        if (want and not self.app.file_dialog.is_open and not self.app.export_dialog.is_open
                and not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id)):
            imgui.open_popup(want)
        self.app.file_dialog.gui()
        self.app.export_dialog.gui()
        self._unsaved()
        self._error()
        self._exception()
        self._recovery()
        dim_canvases_behind_modal()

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
        wrapped(s.error_text, ERROR_TEXT)
        if _button(L.BTN_OK) or imgui.is_key_pressed(imgui.Key.enter):
            s.error_text = ""
            imgui.close_current_popup()
        imgui.end_popup()

    def _exception(self) -> None:
        if not _centered_modal(L.POPUP_EXCEPTION):
            return
        wrapped(self.app.exception_text)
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
            more = len(s.recovery_offers) - 1
            imgui.text("kfeditor found unsaved work of an editor that is no longer running"
                       + (f" ({more} more after this one)" if more > 0 else "") + ":")
            imgui.text(f"{offer.source or 'an untitled scene'}, "
                       f"{time.strftime('%Y-%m-%d %H:%M', time.localtime(offer.written_at))}")
            imgui.text_disabled(f"(recovery file {offer.file})")
            imgui.text("Restore it?")
            if _button(L.BTN_RESTORE):
                s.restore_recovery()
                imgui.close_current_popup()
            imgui.same_line()
            if _button(L.BTN_DISCARD):
                s.discard_recovery()
                imgui.close_current_popup()
        imgui.end_popup()
