"""File > Export animation...: the ``kfeditor render`` choices in a modal
dialog (format, file, size, which layers, background), written through the
same code as the command line (:class:`kfeditor.render.export_job.ExportJob`:
its checks, its frames, its writers), with a progress bar while it runs.

What the user can do here: pick a format (the file name's extension follows
it), type the output name, the size, tick the layers to draw (grid, path,
keyframes, objects), choose the paper, a colour or a transparent background
(MP4 cannot be transparent: the choice is refused with the command line's
message), press Export, watch the bar, Cancel (nothing is left behind), and
Close.  The frames are drawn a few per GUI frame in the editor's own GL
context, so the window stays alive; the dialog is modal, and the job
renders a copy of the scene taken when Export was pressed.
"""
from __future__ import annotations

import os
from typing import TYPE_CHECKING

from imgui_bundle import imgui

from kfeditor.core.errors import SceneError, UsageError
from kfeditor.core.scene.look import ObjectLook
from kfeditor.render.look import LAYERS, Look
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.popups import ERROR_TEXT, opaque_popup_style

if TYPE_CHECKING:
    from kfeditor.render.export_job import ExportJob
    from kfeditor.render.renderer import CanvasRenderer
    from kfeditor.ui.protocols import App

#: (label, output kind, extension or "" for a folder)
FORMATS = (("GIF animation (.gif)", "gif", ".gif"),
           ("MP4 video (.mp4)", "mp4", ".mp4"),
           ("PNG sequence (a folder)", "dir", ""),
           ("PNG image of the current frame (.png)", "png", ".png"))
BACKGROUNDS = ("Paper", "Colour", "Transparent")
LAYER_LABELS = {"grid": L.EXPORT_SHOW_GRID, "path": L.EXPORT_SHOW_PATH,
                "keyframes": L.EXPORT_SHOW_KEYFRAMES, "objects": L.EXPORT_SHOW_OBJECTS}
STEP_BUDGET_S = 0.03                # drawing per GUI frame while exporting


class ExportDialog:
    """The dialog's choices and the running job of one ``EditorApp``."""

    def __init__(self, app: App) -> None:
        self.app = app
        self.format = 0
        self.path = ""
        self.width, self.height = 800, 600
        self.show = {layer: True for layer in LAYERS}
        self.background = 0
        self.color = [1.0, 1.0, 1.0]
        self.error = ""
        self.result = ""             # what the last export did (shown under the buttons)
        self.job: ExportJob | None = None
        self._renderer: CanvasRenderer | None = None
        self._want_open = False
        self._visible = False        # the modal was drawn in the last frame

    # -- the choices ------------------------------------------------------------
    @property
    def kind(self) -> str:
        return FORMATS[self.format][1]

    def look(self) -> Look:
        """The layers and background chosen (as ``--show`` / ``--background`` give them)."""
        show = frozenset(layer for layer in LAYERS if self.show[layer])
        if self.background == 1:
            r, g, b = (round(min(max(c, 0.0), 1.0) * 255) / 255.0 for c in self.color)
            return Look(show, (r, g, b, 1.0))
        return Look(show, (0.0, 0.0, 0.0, 0.0) if self.background == 2 else None)

    def _default_path(self) -> str:
        name = self.app.doc.filename
        base = os.path.splitext(name)[0] if name else os.path.join(os.getcwd(), "untitled")
        return base + FORMATS[self.format][2] if FORMATS[self.format][2] else base + "_frames"

    def set_format(self, index: int) -> None:
        """Choose a format; the output name's extension follows."""
        old_ext = FORMATS[self.format][2]
        self.format = int(index)
        ext = FORMATS[self.format][2]
        stem = self.path
        if old_ext and stem.lower().endswith(old_ext):
            stem = stem[:-len(old_ext)]
        elif not old_ext and stem.endswith("_frames"):
            stem = stem[:-len("_frames")]
        stem = stem.rstrip("/" + os.sep)
        self.path = stem + (ext if ext else "_frames")

    def open(self) -> None:
        """File > Export animation...: show the dialog."""
        if not self.path:
            self.path = self._default_path()
        self.error = ""
        self._want_open = True

    @property
    def is_open(self) -> bool:
        return self._want_open or self._visible

    # -- the job ------------------------------------------------------------------
    def start(self) -> bool:
        """Export with the current choices; False (and ``error`` says why) when refused."""
        from kfeditor.render.export_job import ExportJob
        from kfeditor.render.renderer import CanvasRenderer

        self.error = self.result = ""
        if self._renderer is None:
            self._renderer = CanvasRenderer(kind="path")      # in the editor's GL context, current now
        try:
            obj = self.app.scene
            self.job = ExportJob(obj, self.path, (self.width, self.height), self.look(),
                                 time=self.app.time, scene_file=self.app.doc.filename, renderer=self._renderer,
                                 object_look=ObjectLook(obj.sprite, obj.orient, self.app.doc.image_base))
        except (UsageError, SceneError) as exc:
            self.error = str(exc)
            return False
        return True

    def tick(self) -> None:
        """Once per GUI frame: draw the next frames, notice the end."""
        job = self.job
        if job is None:
            return
        params = self.app.params
        if params is not None:
            params.fps_idling.enable_idling = False      # full speed while exporting
        job.step(STEP_BUDGET_S)
        if not job.done:
            return
        self.job = None
        self.app.stop_idling_override()
        if job.cancelled:
            self.result = "export cancelled: nothing written"
        elif job.error:
            self.error = job.error
            self.app.log.add("Export", job.error, error=True)
        else:
            n = job.total
            self.result = (f"exported {n} frame{'s' if n != 1 else ''} ({job.size[0]}x{job.size[1]}) "
                           f"to {job.out} in {job.seconds:.1f} s")
            self.app.keyframes.say(self.result)

    def cancel(self) -> None:
        if self.job is not None:
            self.job.cancel()

    def release(self) -> None:
        """Stop a running export and free the GL objects (the editor is closing)."""
        if self.job is not None:
            self.job.cancel()
            self.job.wait(5.0)
            self.job = None
        if self._renderer is not None:
            self._renderer.release()
            self._renderer = None

    # -- the window ---------------------------------------------------------------------
    def gui(self) -> None:
        """Call every frame at the app's pop-up level."""
        self.tick()
        opaque_popup_style()
        if self._want_open:
            imgui.open_popup(L.EXPORT_DIALOG)
            self._want_open = False
        imgui.set_next_window_pos(imgui.get_main_viewport().get_center(), imgui.Cond_.appearing,
                                  imgui.ImVec2(0.5, 0.5))
        self._visible = imgui.begin_popup_modal(L.EXPORT_DIALOG, None, imgui.WindowFlags_.always_auto_resize)[0]
        if not self._visible:
            return
        running = self.job is not None
        imgui.begin_disabled(running)
        em = imgui.get_font_size()             # sizes follow the font (a HiDPI screen's too)
        width = 32.0 * em
        button = imgui.ImVec2(7.5 * em, 0)
        imgui.set_next_item_width(width)
        if imgui.begin_combo(L.EXPORT_FORMAT, FORMATS[self.format][0]):
            for i, (label, _, _) in enumerate(FORMATS):
                if imgui.selectable(label, i == self.format)[0]:
                    self.set_format(i)
            imgui.end_combo()
        imgui.set_next_item_width(width)
        _, self.path = imgui.input_text(L.EXPORT_PATH, self.path)
        imgui.set_next_item_width(width / 2 - 4)
        _, self.width = imgui.input_int(L.EXPORT_WIDTH, self.width, 16, 100)
        imgui.set_next_item_width(width / 2 - 4)
        _, self.height = imgui.input_int(L.EXPORT_HEIGHT, self.height, 16, 100)
        imgui.text("Show:")
        for layer in LAYERS:
            imgui.same_line()
            _, self.show[layer] = imgui.checkbox(LAYER_LABELS[layer], self.show[layer])
        imgui.text("Background:")
        for i, label in enumerate(BACKGROUNDS):
            imgui.same_line()
            if imgui.radio_button(label + L.EXPORT_BACKGROUND.format(index=i), self.background == i):
                self.background = i
        if self.background == 1:
            imgui.same_line()
            _, self.color = imgui.color_edit3(L.EXPORT_COLOR, self.color,
                                              imgui.ColorEditFlags_.no_inputs | imgui.ColorEditFlags_.display_hex)
        if self.kind == "png":
            imgui.text_disabled(f"the frame at t = {self.app.time:.4f} (the playhead)")
        else:
            imgui.text_disabled(f"{int(self.app.scene.frames)} frames at {float(self.app.scene.fps):g} fps")
        imgui.end_disabled()
        imgui.separator()
        if running:
            job = self.job
            imgui.progress_bar(job.progress, imgui.ImVec2(width, 0),
                               f"{job.drawn}/{job.total} drawn, {job.written} encoded")
        else:
            imgui.progress_bar(1.0 if self.result.startswith("exported") else 0.0, imgui.ImVec2(width, 0),
                               "done" if self.result.startswith("exported") else "")
        if self.error:
            imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + width)
            imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*ERROR_TEXT))
            imgui.text_unformatted(self.error)
            imgui.pop_style_color()
            imgui.pop_text_wrap_pos()
        elif self.result:
            imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + width)
            imgui.text_unformatted(self.result)
            imgui.pop_text_wrap_pos()
        if running:
            if imgui.button(L.BTN_EXPORT_CANCEL, button) or imgui.is_key_pressed(imgui.Key.escape):
                self.cancel()
        else:
            if imgui.button(L.BTN_EXPORT, button):
                self.start()
            imgui.same_line()
            if imgui.button(L.BTN_EXPORT_CLOSE, button) or imgui.is_key_pressed(imgui.Key.escape):
                imgui.close_current_popup()
        imgui.end_popup()
