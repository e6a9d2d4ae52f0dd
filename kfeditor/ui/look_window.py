"""The Look window (View > Object Look...): how the object being edited is
drawn and how it turns (docs/looks.md).

What the user can do here: pick the sprite's kind (teapot, circle, square,
triangle, arrow, image); keep the fixed screen size or give a size in scene
units; pick a colour (ImGui's colour edit; "Default" brings back today's
blue); choose an image file (the project's file dialog, PNG and JPEG only)
and see it, setting its anchor by clicking on the preview or by numbers;
turn the orientation along the path and upright on or off and set the
offset in degrees.  Every change is one undo step through ``EditorApp.edit``
(a locked object refuses it, as every edit); a typed or dragged value
applies when the field is left.
"""
from __future__ import annotations

import os
from typing import TYPE_CHECKING

from imgui_bundle import imgui

from kfeditor.core.edits import EditResult
from kfeditor.core.scene import look
from kfeditor.core.scene.look import ImageError, Orient, Sprite
from kfeditor.ui import imgui_ids as L

if TYPE_CHECKING:
    from kfeditor.ui.protocols import App

IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg")
PREVIEW_PX = 160.0


class LookWindow:
    """The window's state: open or not, the values being typed, and the
    image previews (GL textures, one per file)."""

    def __init__(self) -> None:
        self.open = False
        self._drafts: dict[str, object] = {}
        self._previews: dict[str, tuple[int, int, int] | None] = {}
        self.last_error = ""

    # -- edits -------------------------------------------------------------------
    def apply(self, app: App, label: str, sprite: Sprite | None = None,
              orient: Orient | None = None) -> EditResult:
        """Set the object's sprite and/or orient as the undo step ``label``."""
        obj = app.scene
        if (sprite is None or sprite == obj.sprite) and (orient is None or orient == obj.orient):
            return EditResult.refused("no change")           # nothing to undo: no step, nothing said

        def op(obj) -> EditResult:
            try:
                if sprite is not None:
                    obj.sprite = sprite
                if orient is not None:
                    obj.orient = orient
            except ValueError as exc:
                return EditResult.refused(str(exc))
            return EditResult(True)
        r = app.edit(label, op, window=app.keyframes)
        self.last_error = "" if r else r.reason
        return r

    def choose_image(self, app: App) -> None:
        """Open the file dialog on PNG and JPEG files; the chosen file becomes the sprite's image."""
        s = app.scene.sprite
        current = look.resolve_image(s.image, app.doc.image_base) if s.kind == "image" and s.image else None
        start = os.path.dirname(current) if current else app.doc.image_base
        app.file_dialog.open("open", lambda path: self.set_image(app, path), start, extensions=IMAGE_EXTENSIONS)

    def set_image(self, app: App, path: str) -> EditResult:
        """The sprite shows the image at ``path`` (its header checked first);
        stored relative to the scene's folder when there is one."""
        try:
            look.image_header(path)
        except ImageError as exc:
            app.keyframes.say(f"cannot use the image: {exc}", error=True)
            self.last_error = str(exc)
            return EditResult.refused(str(exc))
        value = look.relative_image(os.path.abspath(path), app.doc.image_base)
        s = app.scene.sprite
        anchor = s.anchor if s.kind == "image" else look.DEFAULT_ANCHOR
        return self.apply(app, "choose an image", Sprite("image", s.size, s.color, value, anchor))

    # -- the window --------------------------------------------------------------
    def gui(self, app: App) -> None:
        if not self.open:
            return
        vp = imgui.get_main_viewport()
        imgui.set_next_window_pos(imgui.ImVec2(vp.pos.x + vp.size.x * 0.5, vp.pos.y + vp.size.y * 0.25),
                                  imgui.Cond_.first_use_ever, imgui.ImVec2(0.5, 0.0))
        imgui.set_next_window_bg_alpha(1.0)
        flags = imgui.WindowFlags_.no_docking | imgui.WindowFlags_.always_auto_resize
        visible, self.open = imgui.begin(L.WINDOW_LOOK, True, flags)
        if visible:
            self._body(app)
            if imgui.is_window_focused(imgui.FocusedFlags_.root_and_child_windows) and \
                    imgui.is_key_pressed(imgui.Key.escape, False):
                self.open = False
        imgui.end()

    def _draft(self, key: str, value):
        return self._drafts.get(key, value)

    def _settled(self, key: str, changed: bool, value) -> bool:
        """Keep a typed / dragged value until its field is left: True then."""
        if changed:
            self._drafts[key] = value
        if imgui.is_item_deactivated_after_edit():
            return True
        if not imgui.is_item_active():
            self._drafts.pop(key, None)
        return False

    def _body(self, app: App) -> None:
        obj = app.scene
        s, o = obj.sprite, obj.orient
        imgui.push_item_width(220)
        imgui.text(f"object: {obj.name}")
        if obj.locked:
            imgui.same_line()
            imgui.text_disabled("(locked)")
        # kind
        kinds = list(look.KINDS)
        changed, idx = imgui.combo(L.LOOK_KIND, kinds.index(s.kind), kinds)
        if changed and kinds[idx] != s.kind:
            kind = kinds[idx]
            if kind == "image":
                self.choose_image(app)
            else:
                self.apply(app, f"make the object a {kind}", Sprite(kind, s.size, s.color))
        # size
        screen = s.size is None
        changed, screen_now = imgui.checkbox(L.LOOK_SCREEN_SIZE, screen)
        imgui.set_item_tooltip(f"{look.SCREEN_SIZE_PX:g} px on screen whatever the zoom")
        if changed and screen_now != screen:
            size = None if screen_now else round(look.SCREEN_SIZE_PX / app.keyframes.canvas.view.px_per_unit, 6)
            self.apply(app, "change the sprite's size", _with(s, size=size))
        if s.size is not None:
            value = float(self._draft("size", s.size))
            changed, value = imgui.input_float(L.LOOK_SIZE, value, 1.0, 10.0, "%.4g")
            if self._settled("size", changed, value):
                self._drafts.pop("size", None)
                if not 0.0 < value <= look.MAX_SIZE:
                    app.keyframes.say(f"cannot change the sprite's size: must be in (0, 1e6], not {value:g}",
                                      error=True)
                else:
                    self.apply(app, "change the sprite's size", _with(s, size=float(value)))
        # colour
        if s.kind != "image":
            rgb = list(self._draft("color", s.rgb))
            changed, rgb = imgui.color_edit3(L.LOOK_COLOR, rgb)
            if self._settled("color", changed, tuple(rgb)) or (changed and not imgui.is_item_active()):
                self._drafts.pop("color", None)
                picked = look.parse_color(look.format_color(tuple(rgb)))
                self.apply(app, "change the sprite's colour", _with(s, color=picked))
            imgui.same_line()
            if imgui.small_button(L.LOOK_DEFAULT_COLOR) and s.color is not None:
                self.apply(app, "use the default colour", _with(s, color=None))
        # image and anchor
        if s.kind == "image":
            imgui.text_wrapped(f"image: {s.image}")
            if imgui.button(L.LOOK_CHOOSE_IMAGE):
                self.choose_image(app)
            self._preview(app, s)
            anchor = list(self._draft("anchor", s.anchor))
            changed, anchor = imgui.drag_float2(L.LOOK_ANCHOR, anchor, 0.005, 0.0, 1.0, "%.3f")
            if self._settled("anchor", changed, tuple(anchor)):
                self._drafts.pop("anchor", None)
                a = (min(max(float(anchor[0]), 0.0), 1.0), min(max(float(anchor[1]), 0.0), 1.0))
                self.apply(app, "move the image's anchor", _with(s, anchor=a))
        imgui.separator()
        # orientation
        changed, along = imgui.checkbox(L.LOOK_ALONG, o.along_path)
        if changed:
            self.apply(app, "turn along the path" if along else "stop turning along the path",
                       orient=Orient(along, o.upright, o.offset))
        changed, upright = imgui.checkbox(L.LOOK_UPRIGHT, o.upright)
        imgui.set_item_tooltip("heading left: mirrored instead of upside down")
        if changed:
            self.apply(app, "keep upright" if upright else "stop keeping upright",
                       orient=Orient(o.along_path, upright, o.offset))
        offset = float(self._draft("offset", o.offset))
        changed, offset = imgui.drag_float(L.LOOK_OFFSET, offset, 1.0, -360.0, 360.0, "%.1f deg")
        if self._settled("offset", changed, offset):
            self._drafts.pop("offset", None)
            self.apply(app, "change the sprite's turn", orient=Orient(o.along_path, o.upright, float(offset)))
        if self.last_error:
            imgui.text_wrapped(self.last_error)
        imgui.pop_item_width()

    def _preview(self, app: App, s: Sprite) -> None:
        """The image, at most PREVIEW_PX on its larger side, with its anchor:
        a click on it moves the anchor there."""
        path = os.path.abspath(look.resolve_image(s.image, app.doc.image_base))
        if path not in self._previews:
            self._previews[path] = _load_preview(path)
        tex = self._previews[path]
        if tex is None:
            imgui.text_disabled("(the image cannot be shown: drawn as a crossed box)")
            return
        tid, w, h = tex
        k = PREVIEW_PX / max(w, h)
        size = imgui.ImVec2(w * k, h * k)
        p0 = imgui.get_cursor_screen_pos()
        imgui.image(imgui.ImTextureRef(tid), size)
        if imgui.is_item_clicked(imgui.MouseButton_.left):
            m = imgui.get_mouse_pos()
            a = (min(max((m.x - p0.x) / size.x, 0.0), 1.0), min(max((m.y - p0.y) / size.y, 0.0), 1.0))
            self.apply(app, "move the image's anchor", _with(s, anchor=a))
        ax, ay = s.anchor
        c = imgui.ImVec2(p0.x + ax * size.x, p0.y + ay * size.y)
        dl = imgui.get_window_draw_list()
        red = imgui.get_color_u32(imgui.ImVec4(0.9, 0.1, 0.1, 1.0))
        dl.add_line(imgui.ImVec2(c.x - 6, c.y), imgui.ImVec2(c.x + 6, c.y), red, 2.0)
        dl.add_line(imgui.ImVec2(c.x, c.y - 6), imgui.ImVec2(c.x, c.y + 6), red, 2.0)

    def release(self) -> None:
        """Free the preview textures (with the editor's context current)."""
        from OpenGL import GL
        for tex in self._previews.values():
            if tex is not None:
                GL.glDeleteTextures(1, [tex[0]])
        self._previews = {}


def _with(s: Sprite, **changes) -> Sprite:
    """``s`` with some of its fields changed (an image's own fields kept)."""
    fields = {"kind": s.kind, "size": s.size, "color": s.color, "image": s.image, "anchor": s.anchor}
    fields.update(changes)
    if fields["kind"] != "image":
        fields["image"], fields["anchor"] = None, look.DEFAULT_ANCHOR
    return Sprite(**fields)


def _load_preview(path: str) -> tuple[int, int, int] | None:
    """``(texture, width, height)`` of an image file, its header checked
    before decoding; None when it cannot be shown."""
    from kfeditor.render.sprites import decode_image, upload_texture
    try:
        look.image_header(path)
        rgba = decode_image(path)
    except ImageError:
        return None
    h, w = rgba.shape[:2]
    return upload_texture(rgba), w, h
