"""A render that runs while a GUI keeps drawing: the editor's File > Export
animation.

It is ``kfeditor render`` in two halves, through the same functions: the
up-front checks (:func:`~kfeditor.render.command.output_kind`, the output
check, :func:`~kfeditor.render.command.check_look`, the frame-rate check),
the frames (:func:`~kfeditor.render.headless.render_frames`, with the
caller's renderer in the caller's GL context) and the encoding
(:func:`~kfeditor.render.command.write_frames`, so the files are the very
bytes the command line writes).  The frames are drawn on the caller's
thread, a few per :meth:`ExportJob.step` (GL belongs to that thread), and
handed through a small queue to a worker thread that encodes them.  The job
renders a copy of the scene taken when it starts, so edits made meanwhile
do not mix into the file.  No imgui here.
"""
from __future__ import annotations

import queue
import threading
import time as _time
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.errors import UsageError
from kfeditor.core.output import parse_size, writer_error
from kfeditor.core.scene.look import ObjectLook
from kfeditor.render.look import Look

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.render.renderer import CanvasRenderer

_END = object()
_CANCEL = object()
QUEUE_FRAMES = 4                    # frames drawn ahead of the encoder at most


class ExportCancelled(Exception):
    """The user stopped the export (nothing was written)."""


class ExportJob:
    """Render ``scene`` to ``out`` (a ``.png`` of the frame at ``time``, a
    ``.gif``, an ``.mp4`` or a PNG-sequence folder, as ``kfeditor render``
    decides by the name) at ``size`` ``(w, h)`` with ``look``.

    Bad input (an unwritable output, transparent MP4, a size over the
    limits, a frame rate MP4 cannot store) raises ``UsageError`` from the
    constructor, with the command line's one-line message, before anything
    is drawn.  Then call :meth:`step` once per GUI frame until :attr:`done`;
    :attr:`error` holds the message if writing failed, :attr:`cancelled`
    tells whether :meth:`cancel` stopped it (either way nothing is left at
    ``out``).  ``object_look``: the object's sprite and orientation
    (:mod:`kfeditor.core.scene.look`; default today's teapot)."""

    def __init__(self, scene: Scene, out: str, size: tuple[int, int], look: Look | None = None,
                 time: float = 0.0, scene_file: str | None = None, renderer: CanvasRenderer | None = None,
                 object_look: ObjectLook | None = None) -> None:
        from kfeditor.core.scene.model import display_name
        from kfeditor.render.command import _check_writable, check_fps, check_look, frame_size, output_kind
        from kfeditor.render.headless import fit_view, render_frames

        out = str(out).strip()
        if not out:
            raise UsageError("give an output file name (.png, .gif, .mp4, or a folder for a PNG sequence)")
        self.out = out
        self.kind = output_kind(out)
        self.look = look if look is not None else Look()
        check_look(self.kind, self.look)
        size = parse_size(f"{int(size[0])}x{int(size[1])}", (800, 600))
        self.target = _check_writable(out, self.kind, scene_file)
        check_fps(self.kind, scene.fps, display_name(scene_file) if scene_file else "the scene")
        self.scene = scene.copy()
        times = np.array([float(time)]) if self.kind == "png" else self.scene.frame_times()
        self.total = len(times)
        self.size = frame_size(self.kind, size)
        w, h = self.size
        self._frames = render_frames(self.scene, times, w, h, view=fit_view(self.scene, w, h), look=self.look,
                                     renderer=renderer, object_look=object_look)
        self.drawn = 0
        self.written = 0
        self.error: str | None = None
        self.cancelled = False
        self.seconds = 0.0
        self._start = _time.perf_counter()
        self._queue: queue.Queue = queue.Queue(maxsize=QUEUE_FRAMES)
        self._all_drawn = False
        self._thread = threading.Thread(target=self._write, name="kfeditor-export", daemon=True)
        self._thread.start()

    # -- the worker ---------------------------------------------------------------
    def _incoming(self):
        while True:
            item = self._queue.get()
            if item is _END:
                return
            if item is _CANCEL:
                raise ExportCancelled()
            yield item
            self.written += 1

    def _write(self) -> None:
        from kfeditor.render.command import write_frames
        try:
            write_frames(self.scene, self.target, self.kind, self._incoming(), self.size, self.total,
                         lambda fn, *a, **kw: fn(*a, **kw), transparent=self.look.transparent)
        except ExportCancelled:
            self.cancelled = True
        except OSError as exc:
            self.error = str(writer_error(self.out, exc))
        except Exception as exc:       # an internal error: said, not raised into the GUI thread
            self.error = f"{self.out}: export failed: {type(exc).__name__}: {exc}"
        finally:
            self.seconds = _time.perf_counter() - self._start

    # -- the GUI thread -------------------------------------------------------------
    @property
    def done(self) -> bool:
        """The worker has finished (written, failed or cancelled)."""
        return not self._thread.is_alive()

    @property
    def progress(self) -> float:
        """Drawn and written, in [0, 1] (drawing is half of it, encoding the other half)."""
        return 0.5 * (self.drawn + self.written) / max(self.total, 1)

    def step(self, budget_s: float = 0.03) -> None:
        """Draw frames for at most about ``budget_s`` seconds (at least one,
        when the encoder has room for it) and hand them to the encoder.
        Call with the renderer's GL context current."""
        if self._all_drawn or self.done:
            return
        t0 = _time.perf_counter()
        first = True
        while not self._queue.full() and (first or _time.perf_counter() - t0 < budget_s):
            first = False
            try:
                img = next(self._frames)
            except StopIteration:
                self._queue.put(_END)
                self._all_drawn = True
                return
            self._queue.put(img)
            self.drawn += 1

    def cancel(self) -> None:
        """Stop: the worker removes what it had written so far."""
        if self.done:
            return
        if not self._all_drawn:
            self._all_drawn = True
            self._frames.close()
        while True:                    # make room, so the worker sees the request now
            try:
                self._queue.get_nowait()
            except queue.Empty:
                break
        self._queue.put(_CANCEL)

    @property
    def all_drawn(self) -> bool:
        """Every frame is drawn (the encoder may still be busy)."""
        return self._all_drawn

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the worker (tests, quitting); True when it finished."""
        self._thread.join(timeout)
        return self.done
