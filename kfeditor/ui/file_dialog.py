"""A small in-app file browser (a modal popup): no desktop portal, no
zenity, works the same under Xvfb and in tests.

Lists folders first, then ``*.json`` files (the extensions ``open`` was
given: ``.png``, ``.jpg``, ``.jpeg`` for a sprite's image), or every file
with "All files".
Click a file to take its name, double-click to accept; double-click a
folder (or "Up") to move.  The name field also accepts a full path.
"""
from __future__ import annotations

import os
from typing import Callable

from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.popups import ERROR_TEXT, opaque_popup_style


class FileDialog:
    def __init__(self):
        self.title = L.FILE_DIALOG_OPEN
        self.mode = "open"
        self.folder = os.getcwd()
        self.name = ""
        self.show_all = False
        self.extensions: tuple[str, ...] = (".json",)    # the files listed (unless "All files")
        self.error = ""
        self._callback: Callable[[str], None] | None = None
        self._want_open = False
        self._entries: list[tuple[str, bool]] = []
        self._listed_for = None
        self._accepted: str | None = None

    def open(self, mode: str, callback: Callable[[str], None], start: str | None = None,
             extensions: tuple[str, ...] = (".json",)) -> None:
        """Show the dialog; ``callback(path)`` runs when the user accepts.
        ``extensions``: the files listed (scenes by default; images for a sprite)."""
        self.mode = mode
        self.extensions = tuple(e.lower() for e in extensions)
        self.title = L.FILE_DIALOG_OPEN if mode == "open" else L.FILE_DIALOG_SAVE
        self._callback = callback
        if start:
            start = os.path.abspath(start)
            if os.path.isdir(start):
                self.folder, self.name = start, ""
            else:
                self.folder, self.name = os.path.dirname(start), os.path.basename(start) if mode == "save" else ""
        self.error = ""
        self._want_open = True
        self._listed_for = None

    @property
    def is_open(self) -> bool:
        return self._want_open or imgui.is_popup_open(self.title)

    def _list(self) -> None:
        key = (self.folder, self.show_all, self.extensions)
        if self._listed_for == key:
            return
        entries = []
        try:
            with os.scandir(self.folder) as it:
                for e in it:
                    if e.name.startswith("."):
                        continue
                    try:
                        is_dir = e.is_dir()
                    except OSError:
                        continue
                    if is_dir or self.show_all or e.name.lower().endswith(self.extensions):
                        entries.append((e.name, is_dir))
            self.error = ""
        except OSError as exc:
            self.error = f"cannot list {self.folder}: {exc.strerror or exc}"
        entries.sort(key=lambda x: (not x[1], x[0].lower()))
        self._entries = entries
        self._listed_for = key

    def _accept(self) -> None:
        name = self.name.strip()
        if not name:
            self.error = "type or pick a file name"
            return
        name = os.path.expanduser(name)   # "~/walk.json" before deciding it is relative
        path = name if os.path.isabs(name) else os.path.join(self.folder, name)
        if os.path.isdir(path):
            self.folder, self.name = os.path.abspath(path), ""
            return
        if self.mode == "save" and not os.path.splitext(path)[1] and ".json" in self.extensions:
            path += ".json"
        if self.mode == "open" and not os.path.isfile(path):
            self.error = f"no such file: {path}"
            return
        if self.mode == "save" and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
            self.error = f"no such folder: {os.path.dirname(path)}"
            return
        imgui.close_current_popup()
        self._accepted = os.path.abspath(path)

    def gui(self) -> None:
        """Call every frame at the same ID-stack level (the app's popups)."""
        opaque_popup_style()
        if self._want_open:
            imgui.open_popup(self.title)
            self._want_open = False
        vp = imgui.get_main_viewport()
        imgui.set_next_window_size(imgui.ImVec2(min(720, vp.size.x * 0.9), min(520, vp.size.y * 0.85)),
                                   imgui.Cond_.appearing)
        imgui.set_next_window_pos(vp.get_center(), imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        opened, _ = imgui.begin_popup_modal(self.title, None, imgui.WindowFlags_.no_saved_settings)
        if not opened:
            return
        if imgui.button(L.FD_UP):
            self.folder = os.path.dirname(self.folder.rstrip(os.sep)) or os.sep
        imgui.same_line()
        imgui.set_next_item_width(-1)
        changed, folder = imgui.input_text(L.FD_PATH_INPUT, self.folder, imgui.InputTextFlags_.enter_returns_true)
        if changed and os.path.isdir(os.path.expanduser(folder)):
            self.folder = os.path.abspath(os.path.expanduser(folder))
        self._list()
        wide = self.error and imgui.calc_text_size(self.error).x > imgui.get_content_region_avail().x
        rows = 3 + (1 if self.error else 0) + (1 if wide else 0)      # below the list: error, All files, name, buttons
        list_h = imgui.get_content_region_avail().y - rows * imgui.get_frame_height_with_spacing()
        if imgui.begin_child(L.FD_LIST, imgui.ImVec2(0, max(list_h, 60)), imgui.ChildFlags_.borders):
            for name, is_dir in self._entries:
                label = f"[{name}]" if is_dir else name
                clicked, _ = imgui.selectable(label + "##e", (not is_dir) and name == self.name,
                                              imgui.SelectableFlags_.allow_double_click)
                if clicked:
                    if is_dir:
                        if imgui.is_mouse_double_clicked(imgui.MouseButton_.left):
                            self.folder = os.path.join(self.folder, name)
                    else:
                        self.name = name
                        if imgui.is_mouse_double_clicked(imgui.MouseButton_.left):
                            self._accept()
        imgui.end_child()
        _, self.show_all = imgui.checkbox(L.FD_SHOW_ALL, self.show_all)
        imgui.set_next_item_width(-imgui.calc_text_size(L.FD_NAME_INPUT).x - 12)
        entered, self.name = imgui.input_text(L.FD_NAME_INPUT, self.name, imgui.InputTextFlags_.enter_returns_true)
        if self.error:
            imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*ERROR_TEXT))
            imgui.text_wrapped(self.error)
            imgui.pop_style_color()
        ok_label = L.FD_OK_OPEN if self.mode == "open" else L.FD_OK_SAVE
        if imgui.button(ok_label, imgui.ImVec2(100, 0)) or entered:
            self._accept()
        imgui.same_line()
        if imgui.button(L.FD_CANCEL, imgui.ImVec2(100, 0)) or imgui.is_key_pressed(imgui.Key.escape):
            self._callback = None
            imgui.close_current_popup()
        imgui.end_popup()
        if self._accepted is not None:
            # outside the popup, so the callback may open popups of its own
            path, self._accepted = self._accepted, None
            cb, self._callback = self._callback, None
            if cb is not None:
                cb(path)
