"""``kfeditor render SCENE -o OUT [--time T | --frame K] [--size WxH] [--quiet]``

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

Sizes are capped at ``MAX_SIDE`` pixels per side and ``MAX_PIXELS`` in all.
Nothing half-written is ever left at ``OUT``: files are written to a
temporary name in the same directory and renamed into place; a directory of
frames is filled in a temporary directory first.  Output bytes are
deterministic for the same scene on the same machine (PNG without
timestamps, GIF with a per-frame adaptive palette, MP4 with bitexact flags).
"""
from __future__ import annotations

import math
import os
import re
import shutil
import sys
import tempfile
import time as _time

import numpy as np

from kfeditor.core.files import require_writable_dir
from kfeditor.core.errors import UsageError

MAX_SIDE = 8192
MAX_PIXELS = 16_777_216          # 16 Mpx, e.g. 4096x4096 or 8192x2048
DEFAULT_SIZE = (800, 600)
PNG_COMPRESS_LEVEL = 6           # zlib level for single PNGs
SEQ_COMPRESS_LEVEL = 1           # PNG sequences: much faster, ~1.5x larger files


def parse_size(text):
    """``"WxH"`` -> ``(W, H)``; raises ``UsageError`` for malformed, zero or too large sizes."""
    m = re.fullmatch(r"\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*", str(text))
    if not m:
        raise UsageError(f"--size: expected WxH such as 800x600, not {text!r}")
    w, h = int(m.group(1)), int(m.group(2))
    if w < 1 or h < 1:
        raise UsageError(f"--size: width and height must be at least 1, not {w}x{h}")
    if w > MAX_SIDE or h > MAX_SIDE or w * h > MAX_PIXELS:
        raise UsageError(f"--size: {w}x{h} is too large (at most {MAX_SIDE} per side and "
                         f"{MAX_PIXELS:,} pixels in all)")
    return w, h


def output_kind(out):
    """``"png"``, ``"gif"``, ``"mp4"`` or ``"dir"`` for an output path."""
    if os.path.isdir(out) or out.endswith(("/", os.sep)):
        return "dir"
    ext = os.path.splitext(os.path.basename(out))[1].lower()
    if ext == "":
        return "dir"
    if ext in (".png", ".gif", ".mp4"):
        return ext[1:]
    raise UsageError(f"{out}: unknown output extension {ext!r} (use .png, .gif, .mp4 or a directory)")


def _check_writable(out, kind):
    target = os.path.abspath(out.rstrip("/" + os.sep) or out)
    if kind == "dir" and os.path.isdir(target):
        parent = target
    else:
        if os.path.exists(target) and os.path.isdir(target):
            raise UsageError(f"{out}: is a directory")
        if kind == "dir" and os.path.exists(target):
            raise UsageError(f"{out}: exists and is not a directory (a PNG sequence needs a directory; "
                             "give a .png, .gif or .mp4 name for one file)")
        parent = os.path.dirname(target)
    if not os.path.isdir(parent):
        raise UsageError(f"{out}: cannot write there: directory {parent} does not exist")
    require_writable_dir(out, parent)
    if kind != "dir" and os.path.exists(target) and not os.access(target, os.W_OK):
        raise UsageError(f"{out}: cannot overwrite (file is not writable)")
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


def _tmp_name(target, suffix):
    d, base = os.path.split(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=f".tmp{suffix}", dir=d)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600; outputs get the usual mode
    return tmp


def _save_png(rgba, filename, level):
    from PIL import Image
    Image.fromarray(rgba, "RGBA").convert("RGB").save(filename, format="PNG", compress_level=level)


def render_to(scene, out, kind, size, t=0.0, progress=None):
    """Write ``scene`` to ``out`` (already validated) and return timing stats
    ``{"frames", "draw_s", "encode_s"}`` (used by the bench)."""
    from kfeditor.render.headless import fit_view, render_frames

    w, h = size
    if kind == "mp4":
        w, h = w + (w % 2), h + (h % 2)
    view = fit_view(scene, w, h)
    stats = {"frames": 0, "draw_s": 0.0, "encode_s": 0.0}
    times = np.array([t]) if kind == "png" else scene.frame_times()
    progress = progress or _Progress(len(times), False)

    def frames():
        it = render_frames(scene, times, w, h, view=view)
        while True:
            t0 = _time.perf_counter()
            try:
                img = next(it)
            except StopIteration:
                return
            stats["draw_s"] += _time.perf_counter() - t0
            stats["frames"] += 1
            yield img
            progress.update(stats["frames"])

    def timed(fn, *a, **kw):
        t0 = _time.perf_counter()
        r = fn(*a, **kw)
        stats["encode_s"] += _time.perf_counter() - t0
        return r

    if kind == "png":
        tmp = _tmp_name(out, ".png")
        try:
            for img in frames():
                timed(_save_png, img, tmp, PNG_COMPRESS_LEVEL)
            os.replace(tmp, out)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
    elif kind == "gif":
        _write_gif(scene, out, frames(), timed)
    elif kind == "mp4":
        _write_mp4(scene, out, frames(), (w, h), timed)
    else:
        _write_dir(out, frames(), len(times), timed)
    return stats


def gif_delay_ms(fps):
    """GIF frame delay: GIF stores 1/100 s and browsers slow delays under
    2/100 s down to 1/10 s, so the delay is rounded to whole centiseconds,
    at least 20 ms (a 60 fps scene plays at 50 fps as a GIF)."""
    return min(max(2, int(round(100.0 / float(fps)))), 65535) * 10   # GIF stores at most 65535 cs


def _write_gif(scene, out, frames, timed):
    from PIL import Image

    # One palette for the whole animation (from the first frame, which shows
    # the path, every keyframe teapot and the blue teapot): identical
    # backgrounds then stay identical, and Pillow stores only what changed.
    #
    # Pillow merges a frame identical to the one before into it (adding the
    # delays), which would leave fewer frames than the scene has (a pause
    # in the speed curve, an empty path).  The palette keeps one spare
    # entry, a copy of the colour of pixel (0, 0); a repeated frame gets
    # that index at (0, 0): a different frame to Pillow, the same picture.
    palette = None
    images = []
    previous = None
    for img in frames:
        rgb = Image.fromarray(np.ascontiguousarray(img[..., :3]), "RGB")
        if palette is None:
            palette = timed(rgb.quantize, colors=255, method=Image.Quantize.MEDIANCUT,
                            dither=Image.Dither.NONE)
            pal = palette.getpalette()[:255 * 3]
            pal += [0] * (255 * 3 - len(pal))
            first = palette.getpixel((0, 0))
            palette.putpalette(pal + pal[3 * first:3 * first + 3])
            spare = 255
        # Every frame, the first too, is mapped to the palette the same way
        # (nearest colour), so a still picture stays bit-identical.
        frame = timed(rgb.quantize, palette=palette, dither=Image.Dither.NONE)
        data = frame.tobytes()
        if previous is not None and data == previous:
            frame = frame.copy()
            frame.putpixel((0, 0), spare if frame.getpixel((0, 0)) != spare else first)
            data = frame.tobytes()
        elif previous is None:
            first = frame.getpixel((0, 0))
        previous = data
        images.append(frame)
    delay = gif_delay_ms(scene.fps)
    if abs(delay - 1000.0 / float(scene.fps)) > 0.5:
        print(f"kfeditor render: note: GIF frame delays are whole 1/100 s of at least 2/100 s, "
              f"so {out} plays at {1000.0 / delay:.3g} fps instead of the scene's {float(scene.fps):g}",
              file=sys.stderr)
    tmp = _tmp_name(out, ".gif")
    try:
        timed(images[0].save, tmp, format="GIF", save_all=True, append_images=images[1:],
              duration=delay, loop=0, optimize=False)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _write_mp4(scene, out, frames, size, timed):
    import imageio_ffmpeg

    tmp = _tmp_name(out, ".mp4")
    try:
        writer = imageio_ffmpeg.write_frames(
            tmp, size, fps=float(scene.fps), codec="libx264", pix_fmt_in="rgb24", pix_fmt_out="yuv420p",
            quality=8, macro_block_size=1, ffmpeg_log_level="error",
            output_params=["-map_metadata", "-1", "-fflags", "+bitexact", "-flags:v", "+bitexact",
                           "-movflags", "+faststart", "-f", "mp4"])
        timed(writer.send, None)
        try:
            for img in frames:
                timed(writer.send, np.ascontiguousarray(img[..., :3]))
        finally:
            timed(writer.close)
        if os.path.getsize(tmp) == 0:
            raise RuntimeError("ffmpeg wrote an empty file")
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _write_dir(out, frames, total, timed):
    """Numbered PNGs.  Encoding (zlib, which releases the GIL) runs on a
    small thread pool while the next frames are drawn; at most a few frames
    are in flight, so memory stays bounded."""
    from concurrent.futures import ThreadPoolExecutor

    digits = max(5, len(str(max(total - 1, 0))))
    existed = os.path.isdir(out)
    parent = out if existed else os.path.dirname(out)
    tmpdir = tempfile.mkdtemp(prefix=".kfeditor-frames.", dir=parent)
    workers = max(1, min(4, (os.cpu_count() or 1)))
    try:
        names, pending = [], []
        with ThreadPoolExecutor(max_workers=workers) as pool:
            for k, img in enumerate(frames):
                name = f"frame_{k:0{digits}d}.png"
                pending.append(pool.submit(_save_png, img, os.path.join(tmpdir, name), SEQ_COMPRESS_LEVEL))
                names.append(name)
                if len(pending) > 2 * workers:
                    timed(pending.pop(0).result)
            for fut in pending:
                timed(fut.result)
        if existed:
            for name in names:
                os.replace(os.path.join(tmpdir, name), os.path.join(out, name))
            os.rmdir(tmpdir)
            # The directory now holds this sequence: frames left over from a
            # longer earlier render would silently join it.
            keep = set(names)
            for old in os.listdir(out):
                if old.startswith("frame_") and old.endswith(".png") and old not in keep:
                    os.unlink(os.path.join(out, old))
        else:
            os.chmod(tmpdir, 0o777 & ~_umask())
            os.rename(tmpdir, out)
    finally:
        if os.path.isdir(tmpdir):
            shutil.rmtree(tmpdir, ignore_errors=True)


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


def render_command(args) -> int:
    """Entry point from ``kfeditor.cli``.  Bad input raises ``UsageError`` /
    ``SceneError`` (exit 2); a missing GL context prints how to run headless
    (exit 1)."""
    from kfeditor.core.scene import load_scene

    out = str(args.output)
    if not out:
        raise UsageError("-o/--output must not be empty")
    kind = output_kind(out)
    size = parse_size(args.size if args.size is not None else "800x600")
    multi = kind != "png"
    if multi and (args.time is not None or args.frame is not None):
        raise UsageError("--time / --frame select one frame and apply to .png output only")
    target = _check_writable(out, kind)
    scene = load_scene(args.scene)
    t = _frame_time(args, scene)
    n = 1 if not multi else int(scene.frames)
    progress = _Progress(n, multi and not getattr(args, "quiet", False) and sys.stderr.isatty())

    from kfeditor.render.context import ContextError
    try:
        render_to(scene, target, kind, size, t=t, progress=progress)
    except ContextError as exc:
        print(f"kfeditor render: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:  # the disk filled up, the folder went away, ...
        raise UsageError(f"{out}: cannot write: {exc.strerror or exc}") from None
    return 0
