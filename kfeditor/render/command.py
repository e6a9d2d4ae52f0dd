"""``kfeditor render SCENE -o OUT [--time T | --frame K] [--size WxH] [--object NAME ...] [--quiet]
[--show LIST] [--background COLOR] [--expect GOLDEN [--tolerance N] [--diff DIFF]]``

Draws every visible object of the scene in drawing order, or with
``--object NAME`` (repeatable, compared after NFC) only the named ones,
hidden or not; the view fit covers what is drawn.


Output by ``OUT``:
  ``*.png``     one frame (``--time T`` in [0, 1], or ``--frame K`` in
                [0, frames-1]; default t = 0)
  ``*.gif``     the whole animation (Pillow), frame k at t = k/(frames-1),
                shown at the scene's fps
  ``*.mp4``     the same as H.264 yuv420p (imageio-ffmpeg's bundled ffmpeg);
                yuv420p needs even sizes, so an odd width or height is
                rendered one pixel larger
  a directory   numbered PNGs ``frame_00000.png`` ...: an existing directory,
                or a path ending in ``/`` or with no extension

Sizes are capped at ``MAX_SIDE`` pixels per side and ``MAX_PIXELS`` in all
(``kfeditor.core.output.size.parse_size``, shared with ``export``).  Output goes
through ``kfeditor.core.output.files``: nothing half-written is ever left at
``OUT`` (a temporary name in the same folder, renamed into place; a folder
of frames is filled in a temporary folder first; the last of two concurrent
renders wins, whole); a FIFO or device named ``*.png`` / ``*.gif`` is
written in place; the input scene is never overwritten.  This module is the
command (options, up-front checks, the frame loop, progress); the GIF, MP4
and PNG-folder writers, which stream the frames and keep the output bytes
deterministic, are :mod:`kfeditor.render.writers`.

``--show`` / ``--background`` are a :class:`~kfeditor.render.look.Look`
(MP4 refuses a transparent one); ``--expect`` checks every frame, as drawn
and before encoding, against a golden
(:class:`~kfeditor.render.compare.Expectation`), writes the output all the
same and exits :data:`EXIT_DIFFERS` (3) when they differ.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import os
import stat
import sys
import time as _time
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from kfeditor.core.errors import UsageError
from kfeditor.core.output import (  # noqa: F401  (MAX_PIXELS, MAX_SIDE re-exported: the size limits)
    MAX_PIXELS,
    MAX_SIDE,
    Target,
    check_output,
    names_a_descriptor,
    open_output,
    parse_size,
    writer_error,
)
from kfeditor.core.scene.look import check_images, scene_folder
from kfeditor.render.look import DEFAULT_LOOK, Look, parse_background, parse_show

# The writers moved to kfeditor.render.writers; the names below that the
# bench and the tests import from here are re-exported.
from kfeditor.render.writers import (  # noqa: F401
    MIN_MP4_FPS,
    PNG_COMPRESS_LEVEL,
    SEQ_COMPRESS_LEVEL,
    check_fps,
    check_frame_names,
    ffmpeg_command,
    gif_delay_ms,
    save_png,
    start_ffmpeg,
    write_dir,
    write_gif,
    write_mp4,
)

DEFAULT_SIZE = (800, 600)
EXIT_DIFFERS = 3
"""``render --expect``: the render differs from the golden."""
if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.render.compare import Expectation


def output_kind(out: str) -> str:
    """``"png"``, ``"gif"``, ``"mp4"`` or ``"dir"`` for an output path.
    Standard output (``-``), descriptors (``/dev/stdout``, ``/dev/fd/N``,
    even when open on a regular file) and other streams (a FIFO, a device)
    without an extension get one PNG."""
    if out == "-" or names_a_descriptor(out):      # /dev/stdout, /dev/fd/N: a regular file too
        return "png"
    if os.path.isdir(out) or out.endswith(("/", os.sep)):
        return "dir"
    ext = os.path.splitext(os.path.basename(out))[1].lower()
    if ext == "":
        try:
            stream = not stat.S_ISREG(os.stat(out).st_mode)
        except OSError:
            stream = False
        return "png" if stream else "dir"
    if ext in (".png", ".gif", ".mp4"):
        return ext[1:]
    raise UsageError(f"{out}: unknown output extension {ext!r} (use .png, .gif, .mp4 or a directory)")


def _check_writable(out, kind, scene_file=None) -> Target:
    """Refuse a bad ``-o`` before any work (one line, exit 2)."""
    try:
        target = check_output(out, inputs=[scene_file], folder=kind == "dir")
    except UsageError as exc:
        if kind == "dir" and str(exc).endswith("exists and is not a directory"):
            raise UsageError(f"{exc} (a PNG sequence needs a directory; give a .png, .gif or .mp4 "
                             "name for one file)") from None
        raise
    if kind == "mp4" and target.in_place:
        raise UsageError(f"{out}: MP4 needs a regular file (its index is written after the frames); "
                         "give a file name, or render .gif to a pipe")
    return target


def _frame_time(args, scene):
    if args.time is not None and args.frame is not None:
        raise UsageError("give either --time or --frame, not both")
    if args.time is not None:
        t = float(args.time)
        if not math.isfinite(t) or not 0.0 <= t <= 1.0:
            raise UsageError(f"--time must be a number in [0, 1], not {args.time}")
        return t
    if args.frame is not None:
        k, n = int(args.frame), int(scene.frames)
        if not 0 <= k <= n - 1:
            raise UsageError(f"--frame must be in [0, {n - 1}] (the scene has {n} frames), not {k}")
        return k / (n - 1)
    return 0.0


class _Progress:
    """A one-line progress bar on stderr, only on a terminal and without --quiet."""

    def __init__(self, total, enabled):
        self.total = max(int(total), 1)
        self.enabled = bool(enabled)
        self._last = -1

    def update(self, done):
        if not self.enabled:
            return
        pct = int(100 * done / self.total)
        if pct == self._last and done != self.total:
            return
        self._last = pct
        bar = "#" * (pct * 30 // 100)
        sys.stderr.write(f"\rrendering [{bar:<30}] {done}/{self.total}")
        if done >= self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def frame_size(kind: str, size: tuple[int, int]) -> tuple[int, int]:
    """The size frames are drawn at for output ``kind``: ``size``, one pixel
    larger per odd side for MP4 (yuv420p needs even sizes)."""
    w, h = size
    if kind == "mp4":
        w, h = w + (w % 2), h + (h % 2)
    return w, h


def check_look(kind: str, look: Look) -> None:
    """Refuse what output ``kind`` cannot store: MP4 has no alpha."""
    if kind == "mp4" and look.transparent:
        raise UsageError("--background transparent: MP4 (H.264 yuv420p) has no alpha channel; "
                         "render a PNG sequence (a folder) or a .gif, or give a colour #rrggbb")


def write_frames(scene: Scene, out: Target | str, kind: str, frames: Iterable[np.ndarray], size: tuple[int, int],
                 total: int, timed: Callable[..., Any], transparent: bool = False,
                 written: Callable[[int, np.ndarray, bytes], None] | None = None) -> None:
    """Encode ``frames`` (``total`` of them, each ``size = (w, h)`` RGBA as
    :func:`frame_size` gives) to ``out`` as output ``kind``: the one writing
    step of ``kfeditor render`` and of the editor's Export.  ``timed(fn,
    *args)`` calls ``fn`` and counts it as encoding; ``transparent`` keeps
    the alpha channel (PNG, PNG folder; a GIF's transparent index);
    ``written(k, frame, png_bytes)`` (PNG folder only) is called as each
    frame is written."""
    if kind == "png":
        with open_output(out) as fh:
            for img in frames:
                timed(save_png, img, fh, PNG_COMPRESS_LEVEL, transparent)
    elif kind == "gif":
        write_gif(scene, out, frames, timed, transparent=transparent)
    elif kind == "mp4":
        write_mp4(scene, out, frames, size, timed)
    else:
        write_dir(out, frames, total, timed, alpha=transparent, written=written)


def render_to(scene: Scene, out: Target | str, kind: str, size: tuple[int, int], t: float = 0.0,
              progress: _Progress | None = None, look: Look | None = None,
              expect: Expectation | None = None, objects: list | None = None,
              image_base: str | None = None) -> dict[str, float]:
    """Write ``scene`` to ``out`` (a name or the ``Target`` that
    ``check_output`` gave) and return timing stats
    ``{"frames", "draw_s", "compare_s", "encode_s"}`` (used by the bench).
    ``look``: the layers and background (:mod:`kfeditor.render.look`);
    ``expect``: an :class:`~kfeditor.render.compare.Expectation` each frame
    is checked against as it is drawn, before any encoding (its verdict is
    the caller's to read); ``objects``: the objects to draw (default the
    scene's visible ones), each in its own look (sprite and orientation,
    :mod:`kfeditor.core.scene.look`; images found in ``image_base``)."""
    from kfeditor.render.headless import drawn_objects, fit_view, render_frames

    look = DEFAULT_LOOK if look is None else look
    check_look(kind, look)
    w, h = frame_size(kind, size)
    objs = drawn_objects(scene) if objects is None else list(objects)
    view = fit_view(objs, w, h)
    stats = {"frames": 0, "draw_s": 0.0, "compare_s": 0.0, "encode_s": 0.0}
    times = np.array([t]) if kind == "png" else scene.frame_times()
    progress = progress or _Progress(len(times), False)

    def frames():
        it = render_frames(objs, times, w, h, view=view, look=look, image_base=image_base)
        while True:
            t0 = _time.perf_counter()
            try:
                img = next(it)
            except StopIteration:
                return
            t1 = _time.perf_counter()
            stats["draw_s"] += t1 - t0
            if expect is not None and kind != "dir":
                expect.check(stats["frames"], img)
                stats["compare_s"] += _time.perf_counter() - t1
            stats["frames"] += 1
            yield img
            progress.update(stats["frames"])

    def timed(fn, *a, **kw):
        t0 = _time.perf_counter()
        r = fn(*a, **kw)
        stats["encode_s"] += _time.perf_counter() - t0
        return r

    def written(k, img, data):
        # a PNG sequence: its golden is checked against the bytes just written (same bytes:
        # same pixels, no decoding), else pixel by pixel
        t0 = _time.perf_counter()
        expect.check(k, img, data)
        stats["compare_s"] += _time.perf_counter() - t0

    write_frames(scene, out, kind, frames(), (w, h), len(times), timed, transparent=look.transparent,
                 written=written if expect is not None and kind == "dir" else None)
    return stats


def render_command(args: argparse.Namespace) -> int:
    """Entry point from ``kfeditor.cli``.  Bad input raises ``UsageError`` /
    ``SceneError`` (exit 2); a missing GL context prints how to run headless
    (exit 1)."""
    from kfeditor.core.scene.model import load_scene

    out = str(args.output)
    if not out:
        raise UsageError("-o/--output must not be empty")
    look, golden, tolerance, diff = _look_and_expect(args)
    kind = output_kind(out)
    check_look(kind, look)
    size = parse_size(args.size, DEFAULT_SIZE)
    multi = kind != "png"
    if multi and (args.time is not None or args.frame is not None):
        raise UsageError("--time / --frame select one frame and apply to .png output only")
    target = _check_writable(out, kind, args.scene)
    scene = load_scene(args.scene)
    check_images(scene, args.scene)               # image headers, before any decoding (docs/looks.md)
    from kfeditor.core.scene.trace import drawn_option
    objects = drawn_option(scene, getattr(args, "objects", None), "render")
    from kfeditor.core.scene.model import display_name
    check_fps(kind, scene.fps, display_name(args.scene))
    t = _frame_time(args, scene)
    n = 1 if not multi else int(scene.frames)
    if kind == "dir" and target.exists:       # every frame's name checked before the first is drawn
        try:
            check_frame_names(target.path, n, out)
        except OSError as exc:
            raise writer_error(out, exc) from None
    progress = _Progress(n, multi and not getattr(args, "quiet", False) and sys.stderr.isatty())

    from kfeditor.render.context import ContextError
    expect = None
    if golden is not None:
        from kfeditor.render.compare import Expectation
        _check_diff_apart(diff, golden, out, args.scene)
        expect = Expectation(golden, n, tolerance, diff, inputs=(args.scene, golden, out))
    try:
        with expect if expect is not None else contextlib.nullcontext():
            render_to(scene, target, kind, size, t=t, progress=progress, look=look, expect=expect,
                      objects=objects, image_base=scene_folder(args.scene))
    except ContextError as exc:
        print(f"kfeditor render: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # a GIF into `| head -c`: not an error
        raise
    except OSError as exc:  # the disk filled up, the folder went away, ffmpeg failed ...
        failed = diff if diff is not None and exc.filename is not None and os.fsdecode(exc.filename) == diff else out
        raise writer_error(failed, exc) from None
    if expect is not None and not expect.ok:
        for line in expect.report(out):
            print(f"kfeditor render: {line}", file=sys.stderr)
        return EXIT_DIFFERS
    return 0


def _look_and_expect(args: argparse.Namespace) -> tuple[Look, str | None, int, str | None]:
    """``--show``, ``--background``, ``--expect``, ``--tolerance``, ``--diff``
    checked before anything is read (each a one-line ``UsageError``)."""
    show = getattr(args, "show", None)
    if isinstance(show, list):           # --show may be repeated: --show grid --show path
        show = ",".join(show)
    background = getattr(args, "background", None)
    look = Look(parse_show(show) if show is not None else DEFAULT_LOOK.show,
                parse_background(background) if background is not None else None)
    golden = getattr(args, "expect", None)
    tol_text = getattr(args, "tolerance", None)
    diff = getattr(args, "diff", None)
    from kfeditor.render.compare import parse_tolerance
    tolerance = parse_tolerance(tol_text) if tol_text is not None else 0
    if golden is None:
        if diff is not None:
            raise UsageError(f"--diff {diff}: needs --expect GOLDEN (a diff image shows where the render "
                             "differs from a golden)")
        if tol_text is not None:
            raise UsageError(f"--tolerance {tol_text}: needs --expect GOLDEN")
    elif str(golden) == "":
        raise UsageError("--expect: must not be empty (give a golden PNG, or a folder of them)")
    if diff is not None and str(diff) == "":
        raise UsageError("--diff: must not be empty (give a file or folder name)")
    return look, golden, tolerance, diff


def _check_diff_apart(diff: str | None, golden: str, out: str, scene_file: str) -> None:
    """The diff must not land on the golden, the output or the scene."""
    if diff is None:
        return
    real = os.path.realpath(diff)
    for other, what in ((golden, "the golden"), (out, "the output"), (scene_file, "the input scene")):
        if other and os.path.realpath(other) == real:
            raise UsageError(f"--diff {diff}: is {what}; writing there would destroy it, choose another name")
