"""What the UI's parts may ask of each other, as ``typing.Protocol`` classes.

The windows hold the app and the helpers (selection, snapping, menus, the
time bar, ...) take a window; annotating them with the concrete classes made
every module of the UI import every other one (``EditorApp`` imports the
windows, the windows import the helpers, the helpers named the windows and
the app back).  A helper annotates with the protocol here instead: it lists
exactly what that side asks for, so the imports point one way (app ->
windows -> helpers -> this module), and a reader sees a helper's whole
reach in one place.  ``tests/test_import_cycles.py`` keeps it so.

This module imports from the UI only modules that import nothing of it
(canvas, document, compositor, message log, sessions), and those only for
annotations.  Structural typing checks the concrete classes against these
where they are passed in (``EditorApp`` for :class:`App`, ``CurveWindow``
for :class:`CurveWin`, ...); nothing here runs.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Iterable, Protocol

if TYPE_CHECKING:
    import numpy as np
    from imgui_bundle import hello_imgui, imgui
    from numpy.typing import ArrayLike

    from kfeditor.core.curves.path import MotionPath
    from kfeditor.core.edits import EditResult
    from kfeditor.core.scene.model import Scene, SceneObject
    from kfeditor.core.scene.playback import Playback
    from kfeditor.core.timing.speed import SpeedCurve
    from kfeditor.render.timing_marks import TimingOptions
    from kfeditor.ui.canvas import Canvas
    from kfeditor.ui.compositor import Compositor
    from kfeditor.ui.document import Document, RecentFiles
    from kfeditor.ui.message_log import MessageLog
    from kfeditor.ui.sessions import FileSession

Operation = Callable[["Scene"], "EditResult"]


# -- what a window's helpers ask of its parts ----------------------------------------
class PainterLike(Protocol):
    """A canvas's painter (``painter.Painter``), as the timing overlay and
    the helpers use it."""

    failure: str | None
    timing: TimingOptions
    show_arrivals: bool

    def ring_texture(self, radius_px: float, width_px: float = 2.0) -> tuple[int, int] | None: ...

    @property
    def timing_stats(self) -> dict: ...


class PreviewLike(Protocol):
    """The ghost of the point a click would insert (``insert_preview.InsertPreview``)."""

    def clear(self) -> None: ...

    def draw(self, win: CurveWin, dl: imgui.ImDrawList) -> None: ...


class CurveWin(Protocol):
    """What a helper may ask of its window (``curve_window.CurveWindow``).
    Its parts (app, painter, preview) are read-only here: a helper never
    replaces them."""

    kind: str
    noun: str
    hint: str
    canvas: Canvas
    insert_mode: str
    tool: str
    selection: set[int]
    primary: int | None
    hover: int | None
    drag: tuple[int, np.ndarray] | None
    pending: dict | None
    box: dict | None
    menu: dict | None
    snap_on: bool
    guides: list
    _snapped_at: np.ndarray | None
    status: str
    status_is_error: bool
    rings_drawn: int

    @property
    def app(self) -> App: ...

    @property
    def painter(self) -> PainterLike: ...

    @property
    def preview(self) -> PreviewLike: ...

    @property
    def selected(self) -> int | None: ...

    @selected.setter
    def selected(self, i: int | None) -> None: ...

    def curve(self) -> MotionPath | SpeedCurve: ...

    def curve_of(self, scene: Scene) -> MotionPath | SpeedCurve: ...

    def fit(self) -> None: ...

    def edit(self, label: str, change: Operation, refused: str | None = None,
             report: bool = True, defer_rows: bool = False) -> EditResult: ...

    def say(self, text: str, error: bool = False, log: bool = True) -> None: ...

    def say_done(self, text: str, r: EditResult) -> None: ...

    def set_selection(self, indices: Iterable[int], primary: int | None = None) -> None: ...

    def reset_interaction(self) -> None: ...

    def insert(self, xy: ArrayLike, mode: str) -> EditResult: ...

    def insert_operation(self, mode: str, xy: ArrayLike) -> Operation: ...

    def click_insert(self, xy: ArrayLike, mode: str) -> EditResult: ...

    def preview_blocked(self) -> bool: ...

    def mode_for_click(self) -> str: ...

    def drag_to(self, i: int, xy: ArrayLike) -> None: ...

    def end_drag(self) -> None: ...

    def remove(self, i: int) -> None: ...

    def clear(self) -> None: ...

    def reset(self) -> None: ...


class KeyframesWin(CurveWin, Protocol):
    """What the Keyframes canvas's text and other objects ask of their window
    (``windows.KeyframesWindow``), with the caches it declares for them."""

    grid_label_rects: list
    empty_hint_shown: bool
    _hud_state: dict
    _label_strips: tuple | None
    _grid_labels: tuple | None


class SpeedWin(CurveWin, Protocol):
    """What the time bar and the velocity strip ask of the Speed Curve window
    (``windows.SpeedWindow``)."""

    time_units: str
    scrubbing: bool
    _velocity_now: tuple | None

    def timeline_x(self) -> float: ...

    def set_span(self, span: tuple[float, float], label: str = "set span") -> EditResult: ...


# -- what a window (or a dialog, a menu) may ask of the app ------------------------
class FileDialogLike(Protocol):
    """``file_dialog.FileDialog``, as the app's parts open and draw it."""

    def open(self, mode: str, callback: Callable[[str], None], start: str | None = None,
             extensions: tuple[str, ...] = (".json",)) -> None: ...

    @property
    def is_open(self) -> bool: ...

    def gui(self) -> None: ...


class ExportDialogLike(Protocol):
    """``export_dialog.ExportDialog``, as the menus and pop-ups use it."""

    def open(self) -> None: ...

    @property
    def is_open(self) -> bool: ...

    def gui(self) -> None: ...


class LookWindowLike(Protocol):
    """``look_window.LookWindow``: only whether it is open."""

    open: bool


class ObjectBarLike(Protocol):
    """``object_list.ObjectList``, as the windows and the clipboard use it."""

    def paste(self, text: str | None = None) -> EditResult: ...

    def bar(self) -> None: ...


class App(Protocol):
    """What a window, a helper, a dialog or the menus may ask of the app
    (``app.EditorApp``)."""

    log: MessageLog
    doc: Document
    playback: Playback
    compositor: Compositor
    session: FileSession
    params: hello_imgui.RunnerParams | None
    gesture: str | None
    gesture_id: int
    modifiers_last_frame: tuple[bool, bool, bool]
    exception_text: str

    @property
    def keyframes(self) -> KeyframesWin: ...

    @property
    def speed(self) -> SpeedWin: ...

    @property
    def objects(self) -> ObjectBarLike: ...

    @property
    def file_dialog(self) -> FileDialogLike: ...

    @property
    def export_dialog(self) -> ExportDialogLike: ...

    @property
    def look_window(self) -> LookWindowLike: ...

    @property
    def scene(self) -> SceneObject: ...

    @property
    def time(self) -> float: ...

    @property
    def recent(self) -> RecentFiles: ...

    def scene_key(self) -> tuple[int, int, int]: ...

    def windows(self) -> tuple[CurveWin, CurveWin]: ...

    def edit(self, label: str, operation: Operation, *, window: CurveWin | None = None,
             refused: str | None = None, defer_rows: bool = False) -> EditResult: ...

    def edit_objects(self, label: str, operation: Callable[[Scene], EditResult], *,
                     window: CurveWin | None = None, refused: str | None = None,
                     activate: bool = True) -> EditResult: ...

    def set_active(self, index: int) -> None: ...

    def cycle_active(self, step: int = 1) -> None: ...

    def _active_changed(self) -> None: ...

    def begin_gesture(self, label: str) -> None: ...

    def end_gesture(self) -> None: ...

    def undo(self) -> None: ...

    def redo(self) -> None: ...

    def toggle_play(self) -> None: ...

    def stop(self) -> None: ...

    def scrub(self, t: float) -> None: ...

    def stop_idling_override(self) -> None: ...

    def new(self) -> None: ...

    def open_dialog(self) -> None: ...

    def request_open(self, filename: str) -> None: ...

    def save(self) -> None: ...

    def save_as(self) -> None: ...

    def quit(self) -> None: ...

    def report_exception(self, where: str, exc: BaseException) -> None: ...
