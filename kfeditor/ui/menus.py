"""The menu bar and the keyboard shortcuts: each entry calls one method of
the ``EditorApp`` (or of a window), nothing more."""
from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.timebar import frame_keys

if TYPE_CHECKING:
    from kfeditor.ui.protocols import App


_MODIFIER_KEYS = {imgui.Key.left_ctrl, imgui.Key.right_ctrl, imgui.Key.left_shift, imgui.Key.right_shift,
                  imgui.Key.left_alt, imgui.Key.right_alt, imgui.Key.left_super, imgui.Key.right_super}
_KEYS = tuple(k for k in (imgui.Key(v) for v in range(int(imgui.Key.named_key_begin), int(imgui.Key.named_key_end)))
              if k not in _MODIFIER_KEYS)


def settle_modifiers(app: App) -> None:
    """A shortcut typed quickly (``xdotool key ctrl+z``: Ctrl down, Z down,
    Z up, Ctrl up within a few milliseconds) reaches ImGui's trickled input
    queue split over frames, and the frame in which Z goes down can be the
    one in which Ctrl already went up: Z alone.  So in a frame where a
    modifier went up and another key went down, that modifier still counts
    as held (``io.key_ctrl`` etc., for every reader this frame).  Call once
    a frame, before anything reads keys."""
    io = imgui.get_io()
    now = (io.key_ctrl, io.key_shift, io.key_alt)
    prev, app.modifiers_last_frame = app.modifiers_last_frame, now
    released = [p and not n for p, n in zip(prev, now)]
    if not any(released) or not any(imgui.is_key_pressed(k, False) for k in _KEYS):
        return
    if released[0]:
        io.key_ctrl = True
    if released[1]:
        io.key_shift = True
    if released[2]:
        io.key_alt = True


def shortcuts(app: App) -> None:
    io = imgui.get_io()
    _claim_tab(io)
    # Not while typing, and not behind a modal (the unsaved-changes
    # question, the file dialog): the question is about this scene.  A
    # context menu is no modal: the keys it does not show still act.
    if io.want_text_input or imgui.internal.get_top_most_popup_modal() is not None:
        return
    ctrl = io.key_ctrl
    if ctrl and imgui.is_key_pressed(imgui.Key.z, False):
        app.redo() if io.key_shift else app.undo()
    elif ctrl and imgui.is_key_pressed(imgui.Key.y, False):
        app.redo()
    elif ctrl and imgui.is_key_pressed(imgui.Key.s, False):
        app.save_as() if io.key_shift else app.save()
    elif ctrl and imgui.is_key_pressed(imgui.Key.o, False):
        app.open_dialog()
    elif ctrl and imgui.is_key_pressed(imgui.Key.n, False):
        app.new()
    elif ctrl and imgui.is_key_pressed(imgui.Key.q, False):
        app.quit()
    elif not ctrl and imgui.is_key_pressed(imgui.Key.space, False) and not imgui.is_any_item_active():
        app.toggle_play()
    elif not ctrl and imgui.is_key_pressed(imgui.Key.tab, False) and not imgui.is_any_item_active():
        app.cycle_active(-1 if io.key_shift else 1)       # the next / previous object
    else:
        frame_keys(app)


TAB_OWNER = 0x6B664F62                # an owner id of our own (any but 0 and NO_OWNER)
NO_OWNER = 0xFFFFFFFF              # ImGuiKeyOwner_NoOwner


def _claim_tab(io) -> None:
    """Tab cycles the active object: while no text is typed the
    editor owns the key, so ImGui's own tabbing (which would put the focus
    into the first text field of the window) leaves it alone; while a field
    is typed in, Tab goes from field to field as usual."""
    imgui.internal.set_key_owner(imgui.Key.tab, NO_OWNER if io.want_text_input else TAB_OWNER)


def _item(label: str, shortcut: str = "", enabled: bool = True) -> bool:
    return imgui.menu_item(label, shortcut, False, enabled)[0]


def menus(app: App) -> None:
    doc = app.doc
    if imgui.begin_menu(L.MENU_FILE):
        if _item(L.MENU_NEW, "Ctrl+N"):
            app.new()
        if _item(L.MENU_OPEN, "Ctrl+O"):
            app.open_dialog()
        if imgui.begin_menu(L.MENU_RECENT, bool(app.recent.items)):
            for f in app.recent.items:
                if _item(f):
                    app.request_open(f)
            imgui.end_menu()
        imgui.separator()
        if _item(L.MENU_SAVE, "Ctrl+S"):
            app.save()
        if _item(L.MENU_SAVE_AS, "Ctrl+Shift+S"):
            app.save_as()
        imgui.separator()
        if _item(L.MENU_EXPORT):
            app.export_dialog.open()
        imgui.separator()
        if _item(L.MENU_QUIT, "Ctrl+Q"):
            app.quit()
        imgui.end_menu()
    if imgui.begin_menu(L.MENU_EDIT):
        u = doc.history.undo_label
        if _item(L.MENU_UNDO, "Ctrl+Z", doc.history.can_undo or doc.uncommitted):
            app.undo()
        if u:
            imgui.set_item_tooltip(f"undo {u}")
        if _item(L.MENU_REDO, "Ctrl+Shift+Z / Ctrl+Y", doc.history.can_redo):
            app.redo()
        imgui.separator()
        if _item(L.MENU_CLEAR_PATH):
            app.keyframes.clear()
        if _item(L.MENU_RESET_PATH):
            app.keyframes.reset()
        if _item(L.MENU_CLEAR_SPEED):
            app.speed.clear()
        if _item(L.MENU_RESET_SPEED):
            app.speed.reset()
        imgui.end_menu()
    if imgui.begin_menu(L.MENU_VIEW):
        if _item(L.MENU_FIT_ALL):
            app.keyframes.fit()
            app.speed.fit()
        if _item(L.MENU_FIT_PATH, "F"):
            app.keyframes.fit()
        if _item(L.MENU_FIT_SPEED):
            app.speed.fit()
        imgui.separator()
        if imgui.menu_item(L.MENU_MESSAGES, "", app.log.open)[0]:
            app.log.open = not app.log.open
        imgui.set_item_tooltip("every message and refusal of this session, with Copy and Clear")
        if imgui.menu_item(L.MENU_LOOK, "", app.look_window.open)[0]:
            app.look_window.open = not app.look_window.open
        imgui.set_item_tooltip("how the object is drawn: shape or image, size, colour, orientation")
        imgui.separator()
        if _item(L.MENU_RESTORE_LAYOUT) and app.params is not None:
            app.params.docking_params.layout_reset = True
        imgui.end_menu()
