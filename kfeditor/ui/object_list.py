"""The object bar: the first line of the Keyframes window's
toolbar names the active object and opens the list of all of them, in
drawing order (the top first), the active one highlighted; from there
add, duplicate, delete, rename inline, reorder, hide / show (the eye) and
lock / unlock (the lock); copy and paste of whole objects.

Why a bar in the Keyframes window, not a dockable window: the objects are
seen and picked on the Keyframes canvas, and the bar sits right above it;
a docked list would take its width (or the Speed Curve's height) from a
canvas for good, while the bar takes one toolbar line and its drop-down
(a scrolled, clipped list: up to 1000 objects) opens only when asked for.
The active object's eye and lock stay on the bar.

Every change is one edit of the whole scene through
``EditorApp.edit_objects`` (one undo step); what a locked object refuses
the core refuses, and the reason is said in the Keyframes status line (and
at the foot of the drop-down).  Picking a row (or Tab / Shift+Tab, or a
click on an object on the canvas) makes that object the active one, which
both canvases edit; that is not an edit.

Copy puts the active object on the clipboard as scene JSON version 2
tagged ``"fragment": "objects"`` (:func:`objects_text`); Paste (here, or
Ctrl+V on a canvas) adds the objects of text so tagged, taken names
becoming "NAME 2", "NAME 3", ... (:func:`paste_operation`).
"""
from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Callable, Iterable

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.edits import EditResult
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.fields import name_key
from kfeditor.core.scene.look import absolute_image, relative_image, with_image
from kfeditor.core.scene.model import MAX_OBJECTS, Scene, SceneObject
from kfeditor.core.scene.scene_json import object_dict
from kfeditor.core.scene.scene_object import unique_name
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.toolbar import button_w, flow

if TYPE_CHECKING:
    from kfeditor.ui.protocols import App, CurveWin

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
            obj.path = MotionPath(np.array(SHORT_PATH) + np.array([0.0, -40.0 * (k % 6)]))
        return scene.add_object(obj, index=None if at is None else at + 1)
    return op


def objects_text(objects: Iterable[SceneObject], scene: Scene, image_base: str | None = None) -> str:
    """Scene JSON (version 2) holding ``objects`` and the scene's timeline,
    tagged with a top-level ``"fragment": "objects"``; relative image paths
    made absolute against ``image_base`` (the scene's folder), so the text
    names the same files wherever it is pasted (docs/looks.md)."""
    dicts = [object_dict(o) for o in objects]
    for d in dicts:
        sprite = d.get("sprite")
        if isinstance(sprite, dict) and isinstance(sprite.get("image"), str):
            sprite["image"] = absolute_image(sprite["image"], image_base)
    doc = {"format": FORMAT, "version": 2, "fragment": FRAGMENT,
           "animation": {"frames": scene.frames, "fps": scene.fps, "loop": scene.loop},
           "objects": dicts}
    return json.dumps(doc, ensure_ascii=False, indent=1)


def _images_for(objs: list[SceneObject], image_base: str | None) -> bool:
    """Pasted objects' absolute image paths made relative to the scene's
    folder (what a save would write); True when some stay absolute because
    the scene has no folder yet (they are then made relative on save)."""
    left = False
    for o in objs:
        if o.sprite.kind == "image" and o.sprite.image and os.path.isabs(o.sprite.image):
            if image_base is None:
                left = True
            else:
                o.sprite = with_image(o.sprite, relative_image(o.sprite.image, image_base))
    return left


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


# -- Clear and Reset of the active object -------------------------------------------------------

def reset_operation(win: CurveWin) -> tuple[Operation, bool]:
    """Reset of ``win``'s curve of the active object: the object's curve as
    the file last saved holds it (matched by name; its pins too, where the
    other curve is also as saved), else the start-up curve; and whether it
    comes from the file."""
    from kfeditor.core.editing import timed_edits as te
    obj = win.app.scene
    saved = win.app.doc.saved_objects.get(obj.key)
    if saved is None:
        return (te.reset_path if win.kind == "path" else te.reset_speed), False

    def op(o: SceneObject) -> EditResult:
        before = len(o.pins)
        if win.kind == "path":
            r = o.path.set_points(saved.path_points, alpha=saved.alpha)
            others_as_saved = np.array_equal(o.speed.points, saved.speed_points)
        else:
            r = o.speed.set_points(saved.speed_points)
            others_as_saved = np.array_equal(o.path.points, saved.path_points)
        if not r.ok:
            return r
        pins = dict(saved.values).get("pins", ())
        try:
            o.pins = pins if others_as_saved else ()
        except ValueError:
            o.pins = ()
        removed = max(before - len(o.pins), 0)
        return EditResult(True, f"{removed} pin{'s' if removed != 1 else ''} removed" if removed else "",
                          None, removed)
    return op, True


def whole_message(win: CurveWin, what: str, from_file: bool = False) -> str:
    """What Clear / Reset say: what they did, naming the object in a scene of several."""
    base = L.WHOLE_EDITS[win.kind][what][1]
    if what == "reset" and from_file:
        base = f"reset to {win.app.doc.display_name} as last saved"
    if len(win.app.doc.scene.objects) < 2:
        return base
    return f"{_q(win.app.scene.name)} {base} (only this object; the others are unchanged)"


# -- the window ------------------------------------------------------------------------------

class ObjectList:
    """The Objects window's state: the row being renamed and the status line."""

    title = L.KEYFRAMES_WINDOW        # (its messages go to that window's status line and log)

    def __init__(self, app: App):
        self.app = app
        self.renaming: int | None = None      # the row whose name is being typed
        self.rename_text = ""
        self._focus_rename = False
        self.status = ""
        self.status_is_error = False
        self.row_rects: list[tuple[float, float, float, float]] = []   # last frame's rows (tests)

    # -- messages ------------------------------------------------------------------------------
    def say(self, text: str, error: bool = False) -> None:
        """In the Keyframes window's status line (and the drop-down's foot)."""
        self.status, self.status_is_error = text, error
        self.app.keyframes.say(text, error)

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
            self.say(f"{refused or 'cannot ' + label}: {r.why}", error=True)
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
        text = objects_text([objs[i]], self.app.doc.scene, self.app.doc.image_base)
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
        doc = self.app.doc
        absolute_left = _images_for(objs, doc.image_base)
        r = self._do("paste objects", paste_operation(objs, doc.active_index), refused="cannot paste")
        if r and absolute_left:
            doc.relative_on_save = True
        return r

    def _index(self, index: int | None) -> int:
        if index is not None:
            return index
        k = self.app.doc.active_index
        return 0 if k is None else k

    # -- the bar ------------------------------------------------------------------------------------
    def bar(self) -> None:
        """The Keyframes window's first toolbar line: the active object (a
        drop-down list of all of them, with their eyes and locks, and the
        list's buttons), its eye and lock, and "+" to add one."""
        app = self.app
        objs = app.doc.scene.objects
        active = app.doc.active_index
        obj = app.scene
        imgui.text_disabled("Object")
        imgui.same_line()
        w = min(max(imgui.calc_text_size(obj.name).x + 40, 110.0), 220.0)
        imgui.set_next_item_width(w)
        shown = obj.name if objs else "(no objects)"
        if imgui.begin_combo(L.OBJ_COMBO, shown, imgui.ComboFlags_.height_largest):
            self.list_popup()
            imgui.end_combo()
        elif self.renaming is not None and not imgui.is_popup_open(L.OBJ_COMBO):
            self.renaming = None
        imgui.set_item_tooltip("The object both canvases edit: open for the list of all of them "
                               "(Tab / Shift+Tab: next / previous)")
        if objs and active is not None:
            flow(2 * imgui.get_text_line_height() + 12)
            self._eye_lock(active, obj)
        flow(button_w(L.OBJ_ADD_PATH) + button_w(L.OBJ_ADD) + 8)
        if imgui.button(L.OBJ_ADD_PATH):
            self.add(True)
        imgui.set_item_tooltip("Add an object with a short path, above the active one (one undo step)")
        imgui.same_line()
        if imgui.button(L.OBJ_ADD):
            self.add(False)
        imgui.set_item_tooltip("Add an empty object (click in Keyframes to give it keyframes)")

    def list_popup(self) -> None:
        """Inside the drop-down: every object, the top of the drawing order
        first, the active one highlighted; double-click renames; the buttons."""
        app = self.app
        objs = app.doc.scene.objects
        active = app.doc.active_index
        self.row_rects = []
        row_h = imgui.get_frame_height_with_spacing()
        list_h = min(len(objs), 14) * row_h + 4
        if objs and imgui.begin_child("##object_rows", imgui.ImVec2(max(imgui.calc_text_size("M" * 24).x, 260.0),
                                                                     list_h)):
            clip = imgui.ListClipper()
            clip.begin(len(objs), row_h)
            while clip.step():
                for r in range(clip.display_start, clip.display_end):
                    i = len(objs) - 1 - r
                    self._row(i, objs[i], i == active)
            imgui.end_child()
        elif objs:
            imgui.end_child()
        if not objs:
            imgui.text_disabled("no objects yet")
        imgui.separator()
        has = bool(objs) and active is not None
        buttons = (
            (L.OBJ_DUPLICATE, has, lambda: self.duplicate(), 'Duplicate the active object (named "NAME 2")'),
            (L.OBJ_DELETE, has, lambda: self.delete(), "Delete the active object (Ctrl+Z brings it back)"),
            (L.OBJ_RENAME, has, lambda: self.start_rename(active), "Rename the active object (or double-click it)"),
            (L.OBJ_UP, has, lambda: self.move(active, active + 1), "Up the list: drawn later, over the one above"),
            (L.OBJ_DOWN, has, lambda: self.move(active, active - 1),
             "Down the list: drawn earlier, under the one below"),
            (L.OBJ_COPY, has, lambda: self.copy(), 'Copy the active object as scene JSON ("fragment": "objects")'),
            (L.OBJ_PASTE, True, lambda: self.paste(), 'Paste copied objects (taken names get "NAME 2", ...)'),
            (L.OBJ_LOOK, has, lambda: self._open_look(), "The active object's look: sprite, size, colour, image, "
                                                           "orientation (View > Object Look...)"),
        )
        for k, (label, enabled, action, tip) in enumerate(buttons):
            if k:
                flow(button_w(label))
            imgui.begin_disabled(not enabled)
            if imgui.button(label):
                action()
            imgui.end_disabled()
            imgui.set_item_tooltip(tip)
        if self.status:
            col = imgui.ImVec4(0.80, 0.12, 0.12, 1.0) if self.status_is_error else imgui.ImVec4(0.35, 0.35, 0.38, 1)
            imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + max(imgui.calc_text_size("M" * 24).x, 260.0))
            imgui.text_colored(col, self.status)
            imgui.pop_text_wrap_pos()

    def _open_look(self) -> None:
        """The Look window of the active object (kfeditor.ui.look_window)."""
        self.app.look_window.open = True

    def _eye_lock(self, i: int, obj: SceneObject) -> None:
        if _icon_button("eye", obj.visible, _draw_eye):
            self.set_visible(i, not obj.visible)
        imgui.set_item_tooltip("Visible (click: hide)" if obj.visible else
                               "Hidden: drawn only while active, as a dashed outline (click: show)")
        imgui.same_line()
        if _icon_button("lock", obj.locked, _draw_lock):
            self.set_locked(i, not obj.locked)
        imgui.set_item_tooltip("Locked: every change is refused (click: unlock)" if obj.locked else
                               "Unlocked (click: lock)")

    def _row(self, i: int, obj: SceneObject, is_active: bool) -> None:
        imgui.push_id(f"obj{obj.uid}")
        self._eye_lock(i, obj)
        imgui.same_line()
        if self.renaming == i:
            if self._focus_rename:
                imgui.set_keyboard_focus_here()
                self._focus_rename = False
            imgui.set_next_item_width(-1)
            flags = imgui.InputTextFlags_.enter_returns_true | imgui.InputTextFlags_.auto_select_all
            entered, self.rename_text = imgui.input_text(L.OBJ_RENAME_FIELD, self.rename_text, flags)
            if entered:
                if self.rename(i, self.rename_text).ok:
                    self.renaming = None
                else:
                    self._focus_rename = True        # type again, or Esc
            elif imgui.is_key_pressed(imgui.Key.escape):
                self.renaming = None
        else:
            a, b = obj.span
            label = obj.name + ("" if (a, b) == (0.0, 1.0) else f"   [{a:.3g}, {b:.3g}]")
            flags = imgui.SelectableFlags_.allow_double_click | imgui.SelectableFlags_.no_auto_close_popups
            clicked, _ = imgui.selectable(f"{label}##row", is_active, flags)
            if clicked:
                self.app.set_active(i)
                if imgui.is_mouse_double_clicked(0):
                    self.start_rename(i)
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
