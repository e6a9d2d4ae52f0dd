"""The Objects window (issue 21): the scene's objects in drawing order, the
active one highlighted; add, duplicate, delete, rename inline, reorder,
hide / show (the eye) and lock / unlock (the lock); copy and paste of whole
objects.

Why a dockable window beside the Keyframes window, not a bar in it: a
scene holds up to 1000 objects, and a list needs height and a scroll bar,
which a toolbar row cannot give without taking the canvas's height; docked
on the left it reads like the outliner of other editors, and a user who
wants the canvas wider can float it, tab it or shrink it.

Every change is one edit of the whole scene through
``EditorApp.edit_objects`` (one undo step); what a locked object refuses
the core refuses, and the reason is said in this window's status line.
Selecting a row (or Tab / Shift+Tab anywhere) makes that object the active
one, which both canvases edit; that is not an edit.

Copy puts the active object on the clipboard as scene JSON version 2
tagged ``"fragment": "objects"`` (:func:`objects_text`); Paste (here, or
Ctrl+V on a canvas) adds the objects of text so tagged, taken names
becoming "NAME 2", "NAME 3", ... (:func:`paste_objects`).
"""
from __future__ import annotations

import json
from typing import TYPE_CHECKING, Callable, Iterable

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.edits import EditResult
from kfeditor.core.errors import SceneError
from kfeditor.core.fields import name_key
from kfeditor.core.path import Path
from kfeditor.core.scene import MAX_OBJECTS, Scene, SceneObject
from kfeditor.core.scene_json import object_dict
from kfeditor.core.scene_object import unique_name
from kfeditor.ui import labels as L
from kfeditor.ui.toolbar import button_w, flow

if TYPE_CHECKING:
    from kfeditor.ui.app import EditorApp

FORMAT = "kfeditor-scene"
FRAGMENT = "objects"

#: the short path "+ Path" gives a new object (virtual keyframes included), before its offset
SHORT_PATH = ((-160.0, 20.0), (-120.0, 0.0), (0.0, 50.0), (120.0, 0.0), (160.0, 20.0))

Operation = Callable[[Scene], EditResult]


def _q(name: str) -> str:
    return json.dumps(name, ensure_ascii=False)


# -- the operations (each one edit of the whole scene) ------------------------------------

def add_operation(with_path: bool, at: int | None = None) -> Operation:
    """Add an object above ``at`` (default: on top): empty, or with
    :data:`SHORT_PATH` moved a little for every object already there, so a
    new one does not hide under the last."""
    def op(scene: Scene) -> EditResult:
        obj = SceneObject("object")
        if with_path:
            k = len(scene.objects)
            obj.path = Path(np.array(SHORT_PATH) + np.array([0.0, -40.0 * (k % 6)]))
        return scene.add_object(obj, index=None if at is None else at + 1)
    return op


def objects_text(objects: Iterable[SceneObject], scene: Scene) -> str:
    """Scene JSON (version 2) holding ``objects`` and the scene's timeline,
    tagged with a top-level ``"fragment": "objects"``."""
    doc = {"format": FORMAT, "version": 2, "fragment": FRAGMENT,
           "animation": {"frames": scene.frames, "fps": scene.fps, "loop": scene.loop},
           "objects": [object_dict(o) for o in objects]}
    return json.dumps(doc, ensure_ascii=False, indent=1)


def parse_objects(text: str) -> tuple[list[SceneObject] | None, str]:
    """The objects an ``"objects"`` fragment holds, or ``(None, why not)``;
    ``why`` is empty when the text is simply not such a fragment (it may be
    keyframes, speed points or a scene, for the canvases)."""
    try:
        doc = json.loads(text)
    except (ValueError, TypeError, RecursionError):
        return None, ""
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("fragment") != FRAGMENT:
        return None, ""
    body = {k: v for k, v in doc.items() if k != "fragment"}
    try:
        scene = Scene.from_dict(body, source="the clipboard")
    except SceneError as exc:
        return None, f"the clipboard's objects are not valid: {str(exc).splitlines()[0]}"
    objs = [o.copy() for o in scene.objects]
    for o in objs:
        o.timeline = None
    if not objs:
        return None, "the clipboard's fragment holds no objects"
    return objs, ""


def paste_operation(objs: list[SceneObject], at: int | None = None) -> Operation:
    """Add copies of ``objs`` above ``at`` (default: on top), each taken
    name made "NAME 2", "NAME 3", ...; all or nothing (a scene holds at
    most 1000 objects).  ``result.index`` is the last one added."""
    def op(scene: Scene) -> EditResult:
        n = len(scene.objects)
        if n + len(objs) > MAX_OBJECTS:
            return EditResult.refused(f"paste refused: {len(objs)} more object{'s' if len(objs) != 1 else ''} "
                                      f"would make {n + len(objs)}, and a scene holds at most {MAX_OBJECTS}")
        where = n if at is None else at + 1
        taken = scene.taken_names()
        names = []
        for k, o in enumerate(objs):
            name = unique_name(o.name, taken)
            taken.add(name_key(name))
            names.append(name)
            r = scene.add_object(o.copy(), name=name, index=where + k)
            if not r.ok:                 # cannot happen after the checks above; leave nothing half done
                for _ in range(k):
                    scene.delete_object(where)
                return r
        shown = ", ".join(_q(s) for s in names[:5]) + (", ..." if len(names) > 5 else "")
        return EditResult(True, f"pasted {len(names)} object{'s' if len(names) != 1 else ''}: {shown}",
                          where + len(objs) - 1)
    return op


# -- the window ------------------------------------------------------------------------------

class ObjectList:
    """The Objects window's state: the row being renamed and the status line."""

    title = L.OBJECTS_WINDOW

    def __init__(self, app: "EditorApp"):
        self.app = app
        self.renaming: int | None = None      # the row whose name is being typed
        self.rename_text = ""
        self._focus_rename = False
        self.status = ""
        self.status_is_error = False
        self.row_rects: list[tuple[float, float, float, float]] = []   # last frame's rows (tests)

    # -- messages ------------------------------------------------------------------------------
    def say(self, text: str, error: bool = False) -> None:
        self.status, self.status_is_error = text, error
        self.app.log.add(self.title, text, error)

    def reset_interaction(self) -> None:
        self.renaming = None

    # -- actions (the buttons call these; so do tests) ---------------------------------------------
    def _do(self, label: str, op: Operation, refused: str | None = None, activate: bool = True) -> EditResult:
        r = self.app.edit_objects(label, op, refused=refused, activate=activate)
        if r.ok:
            if r.reason:
                self.say(r.reason)
            if activate:
                self.app._active_changed()
        else:
            self.say(f"{refused or 'cannot ' + label}: {r.reason}", error=True)
        return r

    def add(self, with_path: bool = False) -> EditResult:
        return self._do("add object", add_operation(with_path, self.app.doc.active_index))

    def duplicate(self, index: int | None = None) -> EditResult:
        i = self._index(index)
        return self._do("duplicate object", lambda s: s.duplicate_object(i))

    def delete(self, index: int | None = None) -> EditResult:
        i = self._index(index)
        return self._do("delete object", lambda s: s.delete_object(i))

    def move(self, index: int | None, to: int) -> EditResult:
        i = self._index(index)
        n = len(self.app.doc.scene.objects)
        if not 0 <= to < n:
            self.say(f"cannot move: already {'at the bottom' if to < 0 else 'on top'}", error=True)
            return EditResult.refused("out of the list")
        return self._do("reorder objects", lambda s: s.move_object(i, to), refused="cannot move")

    def rename(self, index: int, name: str) -> EditResult:
        old = self.app.doc.scene.objects[index].name
        r = self._do("rename object", lambda s: s.rename_object(index, name), refused=f"cannot rename {_q(old)}",
                     activate=False)
        return r

    def set_visible(self, index: int, visible: bool) -> EditResult:
        name = self.app.doc.scene.objects[index].name
        r = self._do("show object" if visible else "hide object", lambda s: s.set_visible(index, visible),
                     activate=False)
        if r:
            self.say(f"{_q(name)} {'shown' if visible else 'hidden (drawn as an outline while it is active)'}")
        return r

    def set_locked(self, index: int, locked: bool) -> EditResult:
        name = self.app.doc.scene.objects[index].name
        r = self._do("lock object" if locked else "unlock object", lambda s: s.set_locked(index, locked),
                     activate=False)
        if r:
            self.say(f"{_q(name)} {'locked: every change to it is refused' if locked else 'unlocked'}")
        return r

    def copy(self, index: int | None = None) -> str | None:
        """The object (default: the active one) onto the clipboard; allowed while locked."""
        i = self._index(index)
        objs = self.app.doc.scene.objects
        if i is None or not objs:
            self.say("nothing to copy: the scene has no objects", error=True)
            return None
        text = objects_text([objs[i]], self.app.doc.scene)
        imgui.set_clipboard_text(text)
        self.say(f"copied object {_q(objs[i].name)}")
        return text

    def paste(self, text: str | None = None) -> EditResult:
        """Add the objects the clipboard's (or ``text``'s) ``"objects"`` fragment holds."""
        if text is None:
            text = imgui.get_clipboard_text() or ""
        objs, why = parse_objects(text)
        if objs is None:
            why = why or 'the clipboard holds no objects (copy one with Copy in this window: a "fragment": "objects")'
            self.say(f"cannot paste: {why}", error=True)
            return EditResult.refused(why)
        return self._do("paste objects", paste_operation(objs, self.app.doc.active_index), refused="cannot paste")

    def _index(self, index: int | None) -> int:
        if index is not None:
            return index
        k = self.app.doc.active_index
        return 0 if k is None else k

    # -- the frame ------------------------------------------------------------------------------------
    def gui(self) -> None:
        app = self.app
        app.compositor.opaque_backdrop_if_floating()
        scene = app.doc.scene
        objs = scene.objects
        active = app.doc.active_index
        buttons = (
            (L.OBJ_ADD, True, lambda: self.add(False),
             "Add an empty object above the active one (click in Keyframes to give it keyframes)"),
            (L.OBJ_ADD_PATH, True, lambda: self.add(True), "Add an object with a short path"),
            (L.OBJ_DUPLICATE, bool(objs), lambda: self.duplicate(), 'Duplicate the active object (named "NAME 2")'),
            (L.OBJ_DELETE, bool(objs), lambda: self.delete(), "Delete the active object (Ctrl+Z brings it back)"),
            (L.OBJ_UP, active is not None, lambda: self.move(active, active + 1),
             "Up the list: drawn later, over the object above"),
            (L.OBJ_DOWN, active is not None, lambda: self.move(active, active - 1),
             "Down the list: drawn earlier, under the object below"),
            (L.OBJ_COPY, bool(objs), lambda: self.copy(),
             'Copy the active object as scene JSON ("fragment": "objects")'),
            (L.OBJ_PASTE, True, lambda: self.paste(), 'Paste copied objects (taken names get "NAME 2", ...)'),
        )
        for k, (label, enabled, action, tip) in enumerate(buttons):
            if k:
                flow(button_w(label))
            if imgui.button(label) and enabled:
                action()
            imgui.set_item_tooltip(tip)
        imgui.separator()
        status_h = imgui.get_text_line_height_with_spacing() * 2
        avail = imgui.get_content_region_avail()
        self.row_rects = []
        if imgui.begin_child("##object_rows", imgui.ImVec2(avail.x, max(avail.y - status_h, 40.0))):
            if not objs:
                imgui.text_disabled("no objects: + Add, or click in Keyframes")
            # the top of the list is drawn last (over the others), as in other editors' layer lists
            for i in range(len(objs) - 1, -1, -1):
                self._row(i, objs[i], i == active)
        imgui.end_child()
        if self.status:
            col = imgui.ImVec4(0.80, 0.12, 0.12, 1.0) if self.status_is_error else imgui.ImVec4(0.35, 0.35, 0.38, 1)
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(col, self.status)
            imgui.pop_text_wrap_pos()
        else:
            imgui.text_disabled("Tab / Shift+Tab: next / previous object")

    def _row(self, i: int, obj: SceneObject, is_active: bool) -> None:
        imgui.push_id(f"obj{obj.uid}")
        if _icon_button("eye", obj.visible, _draw_eye):
            self.set_visible(i, not obj.visible)
        imgui.set_item_tooltip("Visible (click: hide)" if obj.visible else "Hidden (click: show)")
        imgui.same_line()
        if _icon_button("lock", obj.locked, _draw_lock):
            self.set_locked(i, not obj.locked)
        imgui.set_item_tooltip("Locked (click: unlock)" if obj.locked else "Unlocked (click: lock)")
        imgui.same_line()
        if self.renaming == i:
            if self._focus_rename:
                imgui.set_keyboard_focus_here()
                self._focus_rename = False
            imgui.set_next_item_width(-1)
            flags = imgui.InputTextFlags_.enter_returns_true | imgui.InputTextFlags_.auto_select_all
            entered, self.rename_text = imgui.input_text(L.OBJ_RENAME_FIELD, self.rename_text, flags)
            if entered:
                r = self.rename(i, self.rename_text)
                if r.ok:
                    self.renaming = None
                else:
                    self._focus_rename = True        # typed again, or Esc
            elif imgui.is_key_pressed(imgui.Key.escape) or (not imgui.is_item_active() and not self._focus_rename
                                                            and imgui.is_mouse_clicked(0)
                                                            and not imgui.is_item_hovered()):
                self.renaming = None
        else:
            a, b = obj.span
            label = obj.name + ("" if (a, b) == (0.0, 1.0) else f"  [{a:.3g}, {b:.3g}]")
            clicked, _ = imgui.selectable(f"{label}##row", is_active, imgui.SelectableFlags_.allow_double_click)
            if clicked:
                if imgui.is_mouse_double_clicked(0):
                    self.start_rename(i)
                self.app.set_active(i)
            imgui.set_item_tooltip("click: make active (Tab cycles) · double-click: rename")
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.row_rects.append((mn.x, mn.y, mx.x, mx.y))
        imgui.pop_id()

    def start_rename(self, i: int) -> None:
        objs = self.app.doc.scene.objects
        if 0 <= i < len(objs):
            self.renaming, self.rename_text, self._focus_rename = i, objs[i].name, True


# -- the eye and the lock ------------------------------------------------------------------------

def _icon_button(name: str, on: bool, draw: Callable) -> bool:
    """A square button of the line's height with a drawn icon (bright when ``on``)."""
    h = imgui.get_text_line_height() + 2
    clicked = imgui.invisible_button(f"##{name}", imgui.ImVec2(h, h))
    mn = imgui.get_item_rect_min()
    dl = imgui.get_window_draw_list()
    if imgui.is_item_hovered():
        dl.add_rect_filled(mn, imgui.ImVec2(mn.x + h, mn.y + h), imgui.get_color_u32(imgui.Col_.button_hovered), 3)
    col = imgui.get_color_u32(imgui.Col_.text) if on else imgui.get_color_u32(imgui.Col_.text_disabled)
    draw(dl, mn.x + h / 2, mn.y + h / 2, h / 2 - 2, col, on)
    return bool(clicked)


def _draw_eye(dl, cx: float, cy: float, r: float, col: int, on: bool) -> None:
    pts = [imgui.ImVec2(cx + r * np.cos(a), cy + 0.55 * r * np.sin(a)) for a in np.linspace(0, 2 * np.pi, 17)]
    dl.add_polyline(pts, col, 1.5, imgui.ImDrawFlags_.closed)
    if on:
        dl.add_circle_filled(imgui.ImVec2(cx, cy), 0.3 * r, col)
    else:
        dl.add_line(imgui.ImVec2(cx - r, cy + r * 0.8), imgui.ImVec2(cx + r, cy - r * 0.8), col, 1.5)


def _draw_lock(dl, cx: float, cy: float, r: float, col: int, on: bool) -> None:
    dl.add_rect_filled(imgui.ImVec2(cx - 0.7 * r, cy - 0.1 * r), imgui.ImVec2(cx + 0.7 * r, cy + 0.9 * r), col, 1.5)
    lift = 0.0 if on else 0.35 * r            # an open shackle stands up, off to one side
    dl.path_arc_to(imgui.ImVec2(cx, cy - 0.15 * r - lift), 0.45 * r, np.pi, 2 * np.pi, 8)
    dl.path_stroke(col, 1.5)
    dl.add_line(imgui.ImVec2(cx - 0.45 * r, cy - 0.15 * r - lift), imgui.ImVec2(cx - 0.45 * r, cy - 0.1 * r),
                col, 1.5)
