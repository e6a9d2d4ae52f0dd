"""The animation writers of ``kfeditor render``: one PNG, a GIF, an MP4 and
a folder of numbered PNGs, each from an iterator of RGBA frames, and what
each format can store (:func:`gif_delay_ms`, :func:`check_fps`).

Frames are streamed: GIF frames are encoded and written one at a time (only
the previous frame is kept, to store what changed), MP4 frames are piped to
ffmpeg, which dies with its parent (``PR_SET_PDEATHSIG``), PNG-folder frames
are encoded on a small thread pool.  Every file goes through
``kfeditor.core.output.files`` (nothing half-written is left at the target).
Output bytes are deterministic for the same scene on the same machine (PNG
without timestamps, GIF with a per-frame adaptive palette, MP4 with
bitexact flags).  Each writer takes ``timed(fn, *args)``, which calls
``fn`` and counts its time as encoding.  The command itself is
:mod:`kfeditor.render.command`.
"""
from __future__ import annotations

import errno
import os
import re
import subprocess
import sys
from collections.abc import Callable, Iterable, Sequence
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from kfeditor.core.errors import UsageError
from kfeditor.core.output import Target, open_output, output_folder, output_path

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene

PNG_COMPRESS_LEVEL = 6           # zlib level for single PNGs
SEQ_COMPRESS_LEVEL = 1           # PNG sequences: much faster, ~1.5x larger files


def save_png(rgba: np.ndarray, filename: str | IO[bytes], level: int, alpha: bool = False) -> None:
    """One RGBA frame as an RGB PNG (zlib ``level``, no timestamps) into a
    file name or an open binary file; with ``alpha`` an RGBA PNG (straight
    alpha, a transparent background)."""
    from PIL import Image
    im = Image.fromarray(rgba, "RGBA")
    (im if alpha else im.convert("RGB")).save(filename, format="PNG", compress_level=level)


def _save_png_keeping_bytes(rgba: np.ndarray, filename: str, level: int, alpha: bool) -> bytes:
    """:func:`save_png` to ``filename``, returning the bytes written."""
    import io
    buf = io.BytesIO()
    save_png(rgba, buf, level, alpha)
    data = buf.getvalue()
    with open(filename, "wb") as fh:
        fh.write(data)
    return data


def gif_delay_ms(fps: float) -> int:
    """GIF frame delay: GIF stores 1/100 s and browsers slow delays under
    2/100 s down to 1/10 s, so the delay is rounded to whole centiseconds,
    at least 20 ms (a 60 fps scene plays at 50 fps as a GIF)."""
    # (capped as a float first: 100 / 1e-310 is inf, which int() refuses)
    return int(round(min(max(100.0 / float(fps), 2.0), 65535.0))) * 10   # GIF stores at most 65535 cs


MIN_MP4_FPS = 1.0 / 65535
"""The slowest MP4 frame rate written (the bundled ffmpeg writes 1/65535 fps
and fails on 1e-6 fps; ``-r`` is passed as a fraction)."""


def check_fps(kind: str, fps: float, scene_name: str) -> None:
    """Refuse up front (``UsageError`` naming the scene file and
    ``animation.fps``) a frame rate the output format cannot store.  MP4
    needs at least :data:`MIN_MP4_FPS`; a GIF stores any rate, its delays
    capped at 655.35 s (:func:`gif_delay_ms`, with a note on stderr)."""
    if kind == "mp4" and not float(fps) >= MIN_MP4_FPS:
        raise UsageError(f"{scene_name}: animation.fps: {float(fps)!r} is too slow to encode as MP4 "
                         f"(at least 1/65535 = {MIN_MP4_FPS:.3g} fps)")


def write_gif(scene: Scene, out: Target | str, frames: Iterable[np.ndarray],
              timed: Callable[..., Any], transparent: bool = False) -> None:
    """Stream a GIF: each frame is quantized, compared with the one before
    and written at once (the first in full, the others cropped to what
    changed), so memory does not grow with the number of frames.  The bytes
    are those Pillow's ``save(save_all=True, duration=..., loop=0,
    optimize=False)`` writes for the same frames (tests/render checks it),
    built from Pillow's public GIF helpers ``getheader`` / ``getdata``.

    With ``transparent`` (a transparent background) palette index 255 is
    the transparent colour, given to every pixel whose alpha is below 128,
    and each frame is stored whole with disposal 2 (its area cleared before
    the next frame), since a frame's transparent pixels must not show the
    frame before."""
    from PIL import GifImagePlugin, ImageChops

    if transparent:
        _write_transparent_gif(scene, out, frames, timed)
        return

    delay = gif_delay_ms(scene.fps)
    if abs(delay - 1000.0 / float(scene.fps)) > 0.5:
        print(f"kfeditor render: note: GIF frame delays are whole 1/100 s of at least 2/100 s, "
              f"so {getattr(out, 'name', out)} plays at {1000.0 / delay:.3g} fps instead of the "
              f"scene's {float(scene.fps):g}", file=sys.stderr)
    info = {"duration": delay, "loop": 0, "optimize": False}
    with open_output(out) as fh:
        previous = None
        for frame in _gif_frames(frames, timed):
            if previous is None:
                header, _ = GifImagePlugin.getheader(frame, None, dict(info))
                chunks = header + GifImagePlugin.getdata(frame, (0, 0), **info)
            else:
                # Pillow stores the bounding box of what changed, with a local
                # colour table; a frame never equals the one before (see below).
                bbox = ImageChops.subtract_modulo(frame, previous).getbbox(alpha_only=False)
                part = frame if bbox == (0, 0, *frame.size) else frame.crop(bbox)
                chunks = GifImagePlugin.getdata(part, bbox[:2], include_color_table=True, **info)
            timed(fh.write, b"".join(chunks))
            previous = frame
        fh.write(b";")


def _gif_frames(frames, timed):
    """The animation's frames as palette images, one shared palette.

    The palette comes from the first frame (which shows the path, every
    keyframe teapot and the blue teapot): identical backgrounds then stay
    identical, and only what changed is stored.  GIF players (and Pillow)
    merge a frame identical to the one before, which would leave fewer
    frames than the scene has (a pause in the speed curve, an empty path).
    The palette keeps one spare entry, a copy of the colour of pixel (0, 0);
    a repeated frame gets that index at (0, 0): a different frame, the same
    picture."""
    from PIL import Image

    palette = None
    previous = None
    first = spare = 0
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
            frame.putpixel((0, 0), spare if frame.getpixel((0, 0)) != spare else first)
            data = frame.tobytes()
        elif previous is None:
            first = frame.getpixel((0, 0))
        previous = data
        yield frame


GIF_TRANSPARENT = 255
"""The palette index of the transparent colour in a transparent GIF."""


def _write_transparent_gif(scene, out, frames, timed):
    from PIL import GifImagePlugin, Image

    info = {"duration": gif_delay_ms(scene.fps), "loop": 0, "optimize": False, "disposal": 2,
            "transparency": GIF_TRANSPARENT, "background": GIF_TRANSPARENT}
    with open_output(out) as fh:
        palette = full = None
        first = True
        for img in frames:
            rgb = Image.fromarray(np.ascontiguousarray(img[..., :3]), "RGB")
            if palette is None:
                # 255 colours from the first frame; the mapping palette has exactly
                # those, so no opaque pixel can land on the transparent index.
                palette = timed(rgb.quantize, colors=255, method=Image.Quantize.MEDIANCUT,
                                dither=Image.Dither.NONE)
                pal = palette.getpalette()[:255 * 3]
                pal += [0] * (255 * 3 - len(pal))
                palette.putpalette(pal)
                full = pal + [0, 0, 0]
            mapped = timed(rgb.quantize, palette=palette, dither=Image.Dither.NONE)
            idx = np.array(mapped, dtype=np.uint8)
            idx[img[..., 3] < 128] = GIF_TRANSPARENT
            frame = Image.fromarray(idx, "P")
            frame.putpalette(full)
            if first:
                header, _ = GifImagePlugin.getheader(frame, None, dict(info))
                chunks = header + GifImagePlugin.getdata(frame, (0, 0), **info)
                first = False
            else:
                chunks = GifImagePlugin.getdata(frame, (0, 0), **info)
            timed(fh.write, b"".join(chunks))
        fh.write(b";")


def ffmpeg_command(size: Sequence[int], fps: float, path: str) -> list[str]:
    """The ffmpeg command line for the MP4 (what imageio-ffmpeg's
    ``write_frames`` builds for these options, so the bytes stay the same)."""
    from fractions import Fraction

    import imageio_ffmpeg

    crf = int((1 - 8 / 10.0) * 51)            # imageio-ffmpeg's quality=8
    return [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-f", "rawvideo", "-vcodec", "rawvideo",
            "-s", f"{size[0]:d}x{size[1]:d}", "-pix_fmt", "rgb24",
            "-r", str(Fraction(float(fps)).limit_denominator()), "-i", "-", "-an",
            "-vcodec", "libx264", "-pix_fmt", "yuv420p", "-crf", str(crf), "-v", "error",
            "-map_metadata", "-1", "-fflags", "+bitexact", "-flags:v", "+bitexact",
            "-movflags", "+faststart", "-f", "mp4", path]


def _tie_to_parent():
    """``preexec_fn`` for ffmpeg: its own process group (a terminal's Ctrl+C
    reaches kfeditor, which stops it), and on Linux SIGKILL when kfeditor
    dies, however it dies (``kill -9`` included), so it never keeps writing
    a temporary file nobody will rename."""
    parent = os.getppid()
    os.setpgrp()
    if _PRCTL is not None:
        _PRCTL(1, 9, 0, 0, 0)                   # PR_SET_PDEATHSIG, SIGKILL
        if os.getppid() != parent:              # the parent died before prctl
            os._exit(1)


def _load_prctl():
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


_PRCTL = _load_prctl()


def start_ffmpeg(cmd: Sequence[str]) -> tuple[subprocess.Popen, IO[bytes]]:
    """Launch ffmpeg reading raw frames on stdin, tied to this process; its
    messages go to an anonymous temporary file (read when it fails)."""
    import tempfile
    err = tempfile.TemporaryFile()
    try:
        return subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=err,
                                preexec_fn=_tie_to_parent, close_fds=True), err
    except BaseException:
        err.close()
        raise


def _ffmpeg_error(err) -> str:
    err.seek(0)
    lines = [ln.strip() for ln in err.read().decode("utf-8", "replace").splitlines() if ln.strip()]
    return lines[-1] if lines else "no message"


def write_mp4(scene: Scene, out: Target | str, frames: Iterable[np.ndarray], size: Sequence[int],
              timed: Callable[..., Any]) -> None:
    """Pipe the frames (RGB, ``size`` px) to ffmpeg, which writes a temporary
    file in the target's folder (``output_path``), renamed into place when
    ffmpeg succeeds; otherwise ``OSError`` with ffmpeg's last message."""
    with output_path(out) as tmp:
        proc, err = start_ffmpeg(ffmpeg_command(size, scene.fps, tmp))
        try:
            try:
                for img in frames:
                    timed(proc.stdin.write, np.ascontiguousarray(img[..., :3]))
            except BrokenPipeError:
                proc.wait()
                raise OSError(errno.EPIPE, f"ffmpeg stopped: {_ffmpeg_error(err)}") from None
            timed(proc.stdin.close)
            rc = timed(proc.wait)
            if rc != 0:
                raise OSError(errno.EIO, f"ffmpeg failed (exit {rc}): {_ffmpeg_error(err)}")
            if os.path.getsize(tmp) == 0:
                raise OSError(errno.EIO, "ffmpeg wrote an empty file")
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            err.close()


FRAME_NAME = re.compile(r"frame_[0-9]+\.png")
"""The files a PNG sequence owns in its folder (older ones are removed)."""


def frame_digits(total: int) -> int:
    """Digits of the frame numbers in a sequence of ``total`` frames (at least 5)."""
    return max(5, len(str(max(total - 1, 0))))


def check_frame_names(folder: str, total: int, shown: str) -> None:
    """Before any frame is drawn: refuse (``IsADirectoryError`` naming
    ``shown``) an existing ``folder`` holding a folder under the name of one
    of the ``total`` frames, which could not be replaced."""
    digits = frame_digits(total)
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for e in entries:
        m = re.fullmatch(r"frame_([0-9]+)\.png", e.name)
        if (m and len(m.group(1)) == digits and int(m.group(1)) < total
                and e.is_dir(follow_symlinks=False)):
            raise IsADirectoryError(errno.EISDIR, f"{e.name} there is a folder, not a file", shown)


def write_dir(out: Target | str, frames: Iterable[np.ndarray], total: int,
              timed: Callable[..., Any], alpha: bool = False,
              written: Callable[[int, np.ndarray, bytes], None] | None = None) -> None:
    """Numbered PNGs, filled into a temporary folder and moved into place
    (``output_folder``: a new folder by one rename, an existing one keeps
    files that are not frames).  Encoding (zlib, which releases the GIL)
    runs on a small thread pool while the next frames are drawn; at most a
    few frames are in flight, so memory stays bounded.  With ``alpha`` the
    PNGs keep the frames' alpha channel (a transparent background).
    ``written(k, frame, png_bytes)``, when given, is called in frame order
    once frame ``k`` is written (``render --expect`` compares those bytes)."""
    from concurrent.futures import ThreadPoolExecutor

    digits = frame_digits(total)
    workers = max(1, min(4, (os.cpu_count() or 1)))
    with output_folder(out, owned=FRAME_NAME) as tmpdir:
        pending = []
        with ThreadPoolExecutor(max_workers=workers) as pool:
            def done(item):
                k, img, fut = item
                data = timed(fut.result)
                if written is not None:
                    written(k, img, data)

            for k, img in enumerate(frames):
                name = f"frame_{k:0{digits}d}.png"
                task = _save_png_keeping_bytes if written is not None else save_png
                pending.append((k, img, pool.submit(task, img, os.path.join(tmpdir, name), SEQ_COMPRESS_LEVEL,
                                                    alpha)))
                if len(pending) > 2 * workers:
                    done(pending.pop(0))
            for item in pending:
                done(item)
