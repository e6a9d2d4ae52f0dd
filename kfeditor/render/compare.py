"""Rendered frames against golden PNGs: ``render --expect`` and
:mod:`kfeditor.testing`.

A golden is one PNG (a one-frame render) or a folder of PNGs named as a
PNG-sequence render names them (``frame_00000.png`` ...; a GIF, MP4 or
folder render).  A golden without alpha compares as opaque; the frames are
compared as rendered (RGBA, before any encoding).  A pixel differs when
one of its channels differs by more than the tolerance (0 to 255).

Numbers only (no GL): :func:`compare_frames` measures one frame,
:func:`diff_image` draws where two frames differ, :class:`Expectation`
checks a stream of frames against a golden (reading golden frames ahead
on a thread while the next frame is drawn) and writes the diff images.
PNG files are read and written with Pillow.
"""
from __future__ import annotations

import contextlib
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from kfeditor.core.errors import UsageError
from kfeditor.core.output import Target, check_output, open_output, output_folder

FRAME_FILE = re.compile(r"frame_([0-9]+)\.png")
"""A frame of a PNG sequence (as ``kfeditor render`` names them)."""

MARK = (255, 0, 0)
"""The colour of a differing pixel in a diff image; every other pixel is grey."""

MAX_LISTED = 10
"""Differing frames described one by one in a report; the rest are counted."""


def frame_name(k: int, total: int) -> str:
    """The file name of frame ``k`` of a ``total``-frame PNG sequence (at
    least 5 digits, more when ``total - 1`` needs them)."""
    digits = max(5, len(str(max(int(total) - 1, 0))))
    return f"frame_{int(k):0{digits}d}.png"


def parse_tolerance(text: str | int, option: str = "--tolerance") -> int:
    """An integer from 0 to 255, else a one-line ``UsageError``."""
    s = str(text).strip()
    try:
        n = int(s)
    except ValueError:
        n = -1
    if isinstance(text, bool) or not 0 <= n <= 255 or not s.lstrip("+").isdigit():
        raise UsageError(f"{option} {text}: must be an integer from 0 to 255 (the largest per-channel "
                         "difference allowed)")
    return n


def read_png(path: str, what: str = "--expect") -> np.ndarray:
    """The PNG at ``path`` as ``(H, W, 4)`` uint8 RGBA (opaque where it has
    no alpha).  A missing, unreadable or non-PNG file is a ``UsageError``
    naming it."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            if im.format != "PNG":
                raise UsageError(f"{what} {path}: is a {im.format or 'non-PNG'} image, not a PNG")
            return np.asarray(im.convert("RGBA"))
    except UsageError:
        raise
    except FileNotFoundError:
        raise UsageError(f"{what} {path}: no such golden image") from None
    except (UnidentifiedImageError, SyntaxError, ValueError, EOFError) as exc:
        raise UsageError(f"{what} {path}: not a readable PNG ({exc})") from None
    except OSError as exc:
        raise UsageError(f"{what} {path}: cannot read: {exc.strerror or exc}") from None


def golden_frames(folder: str, what: str = "--expect") -> dict[int, str]:
    """``frame number -> path`` of the PNG-sequence frames in ``folder``
    (``frame_<digits>.png``; other files are ignored).  Refused
    (``UsageError``): a missing folder, one that cannot be listed, two files
    for one frame number (``frame_1.png`` and ``frame_00001.png``)."""
    try:
        names = os.listdir(folder)
    except FileNotFoundError:
        raise UsageError(f"{what} {folder}: no such golden folder") from None
    except OSError as exc:
        raise UsageError(f"{what} {folder}: cannot read: {exc.strerror or exc}") from None
    frames: dict[int, str] = {}
    for name in sorted(names):
        m = FRAME_FILE.fullmatch(name)
        if m is None:
            continue
        k = int(m.group(1))
        if k in frames:
            raise UsageError(f"{what} {folder}: {os.path.basename(frames[k])} and {name} are both frame {k}")
        frames[k] = os.path.join(folder, name)
    return frames


@dataclass(frozen=True)
class FrameDiff:
    """How a rendered frame differs from its golden.  ``size`` /
    ``golden_size`` are ``(width, height)``; when they differ nothing else
    is measured (``count`` 0).  Otherwise ``count`` pixels differ by more
    than ``tolerance``, by at most ``worst`` in one channel, inside the box
    ``(x0, y0, x1, y1)`` (pixels, inclusive, top-left origin); the largest
    difference is at pixel ``at`` = ``(x, y)``, whose RGBA values are
    ``rendered`` and ``expected``."""

    size: tuple[int, int]
    golden_size: tuple[int, int]
    tolerance: int
    count: int = 0
    worst: int = 0
    box: tuple[int, int, int, int] = (0, 0, 0, 0)
    at: tuple[int, int] = (0, 0)
    rendered: tuple[int, int, int, int] = (0, 0, 0, 0)
    expected: tuple[int, int, int, int] = (0, 0, 0, 0)

    @property
    def size_differs(self) -> bool:
        return self.size != self.golden_size

    def describe(self) -> str:
        """One line: where and by how much (no frame number, no file names)."""
        if self.size_differs:
            return (f"size differs: rendered {self.size[0]}x{self.size[1]}, golden "
                    f"{self.golden_size[0]}x{self.golden_size[1]}")
        w, h = self.size
        x0, y0, x1, y1 = self.box
        pixels = "1 pixel differs" if self.count == 1 else f"{self.count} pixels differ"
        return (f"{pixels} (of {w * h}) by up to {self.worst} (tolerance {self.tolerance}), "
                f"in x {x0}..{x1}, y {y0}..{y1}; the largest at ({self.at[0]}, {self.at[1]}): "
                f"rendered RGBA {self.rendered}, golden {self.expected}")


def _channel_diff(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """``|actual - expected|`` per channel, uint8 (no widening)."""
    hi = np.maximum(actual, expected)
    hi -= np.minimum(actual, expected)
    return hi


def compare_frames(actual: np.ndarray, expected: np.ndarray, tolerance: int = 0) -> FrameDiff | None:
    """None when ``actual`` and ``expected`` (``(H, W, 4)`` uint8 RGBA) have
    the same size and no channel differs by more than ``tolerance``; else
    the :class:`FrameDiff`.  Equal frames cost one ``memcmp``."""
    ah, aw = actual.shape[:2]
    eh, ew = expected.shape[:2]
    if (aw, ah) != (ew, eh):
        return FrameDiff((aw, ah), (ew, eh), int(tolerance))
    if np.array_equal(actual, expected):
        return None
    d = _channel_diff(actual, expected).max(axis=2)
    worst = int(d.max())
    if worst <= tolerance:
        return None
    bad = d > tolerance
    ys, xs = np.nonzero(bad)
    k = int(np.argmax(d))
    y, x = divmod(k, aw)
    return FrameDiff((aw, ah), (ew, eh), int(tolerance), count=int(ys.size), worst=worst,
                     box=(int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())), at=(int(x), int(y)),
                     rendered=tuple(int(v) for v in actual[y, x]), expected=tuple(int(v) for v in expected[y, x]))


def diff_image(actual: np.ndarray, expected: np.ndarray, tolerance: int = 0) -> np.ndarray:
    """An ``(H, W, 3)`` uint8 picture of where two same-sized RGBA frames
    differ: every pixel that differs by more than ``tolerance`` in some
    channel is :data:`MARK` (pure red); every other pixel is a light grey
    (r == g == b, 191 to 255) of the rendered frame over white, so the
    marks can be read against the picture and counted exactly."""
    a = actual.astype(np.float32)
    alpha = a[..., 3:4] / 255.0
    over_white = a[..., :3] * alpha + 255.0 * (1.0 - alpha)
    lum = over_white @ np.array([0.299, 0.587, 0.114], np.float32)
    grey = (191.0 + lum * (64.0 / 255.0) + 0.5).astype(np.uint8)
    out = np.repeat(grey[..., None], 3, axis=2)
    bad = _channel_diff(actual, expected).max(axis=2) > tolerance
    out[bad] = MARK
    return out


def save_diff(img: np.ndarray, where: Target | str) -> None:
    """A diff picture (``(H, W, 3)`` uint8) as a PNG file (atomically)."""
    from PIL import Image

    with open_output(where) as fh:
        Image.fromarray(img, "RGB").save(fh, format="PNG", compress_level=1)


class Expectation:
    """Check the frames of one render against a golden, as they are drawn.

    ``golden``: a PNG (``frames == 1``, a one-frame render) or a folder of
    PNG-sequence frames; ``frames``: how many the render draws; ``diff``:
    where to write the picture of the differences (a PNG for one frame, a
    folder of ``frame_*.png`` for several, only frames that differ; nothing
    is written when every frame matches), or None.  Bad input (a missing
    or unreadable golden, one of the wrong kind, an unwritable ``diff``) is
    a ``UsageError`` from the constructor, before any drawing.

    Use as a context manager: :meth:`check` each frame in order, then
    :meth:`report`.  Golden frames are decoded ahead on one thread, so
    checking costs about one ``memcmp`` per matching frame."""

    AHEAD = 3

    def __init__(self, golden: str, frames: int, tolerance: int = 0, diff: str | None = None,
                 inputs: tuple = ()) -> None:
        self.golden = str(golden)
        self.frames = int(frames)
        self.tolerance = int(tolerance)
        self.single = self.frames == 1
        self.diffs: dict[int, FrameDiff] = {}    # the first MAX_LISTED differing frames (memory stays bounded)
        self.diff_count = 0                       # all differing frames
        self._worst: tuple[int, FrameDiff] | None = None
        self.checked = 0
        is_folder = os.path.isdir(self.golden)
        self._first: np.ndarray | None = None
        if self.single:
            if is_folder:
                raise UsageError(f"--expect {self.golden}: is a folder, but this render draws one frame: "
                                 "give a PNG file")
            self._first = read_png(self.golden)          # read now: an unreadable golden is bad input
            self._paths: dict[int, str] = {0: self.golden}
        else:
            if os.path.exists(self.golden) and not is_folder:
                raise UsageError(f"--expect {self.golden}: is a file, but this render draws {self.frames} "
                                 "frames: give a folder of PNGs named frame_00000.png, ... (as a PNG-sequence "
                                 "render writes them)")
            self._paths = golden_frames(self.golden)
            self._check_headers()
        self.golden_count = len(self._paths)
        self._diff_name = diff
        self._diff_target = None
        if diff is not None:
            if self.single:
                self._diff_target = check_output(diff, inputs=inputs, what="--diff ")
            else:
                try:
                    self._diff_target = check_output(diff, inputs=inputs, folder=True, what="--diff ")
                except UsageError as exc:
                    raise UsageError(f"{exc} (a render of several frames writes its diff images into a "
                                     "folder)") from None
        self._stack = contextlib.ExitStack()
        self._diff_dir: str | None = None
        self._diff_pic: np.ndarray | None = None      # a one-frame render's diff, written at the end
        self._pool = None
        self._ahead: dict[int, object] = {}

    def _check_headers(self) -> None:
        """Every golden frame must at least be a PNG (headers only: cheap)."""
        from PIL import Image, UnidentifiedImageError

        for _, path in sorted(self._paths.items()):
            try:
                with Image.open(path) as im:
                    kind = im.format
            except (UnidentifiedImageError, SyntaxError, ValueError, EOFError) as exc:
                raise UsageError(f"--expect {path}: not a readable PNG ({exc})") from None
            except OSError as exc:
                raise UsageError(f"--expect {path}: cannot read: {exc.strerror or exc}") from None
            if kind != "PNG":
                raise UsageError(f"--expect {path}: is a {kind} image, not a PNG")

    # -- the stream ------------------------------------------------------------
    def __enter__(self) -> Expectation:
        return self

    def __exit__(self, *exc: object) -> bool:
        """Diff images are committed only when the render itself succeeded
        (an interrupted render leaves none)."""
        if self._pool is not None:
            for fut in self._ahead.values():
                fut.cancel()
            self._pool.shutdown(wait=True)
            self._pool = None
        if exc[0] is None and self._diff_pic is not None:
            pic, self._diff_pic = self._diff_pic, None
            try:
                save_diff(pic, self._diff_target)
            except BaseException:
                self._stack.close()
                raise
        return bool(self._stack.__exit__(*exc))

    def _golden(self, k: int) -> np.ndarray | None:
        if self._first is not None:
            return self._first if k == 0 else None
        if self._pool is None:
            from concurrent.futures import ThreadPoolExecutor
            self._pool = ThreadPoolExecutor(max_workers=1)
        for j in range(k, k + self.AHEAD):
            if j in self._paths and j not in self._ahead:
                self._ahead[j] = self._pool.submit(read_png, self._paths[j])
        fut = self._ahead.pop(k, None)
        return None if fut is None else fut.result()

    def check(self, k: int, img: np.ndarray, encoded: bytes | None = None) -> None:
        """Compare frame ``k`` (``(H, W, 4)`` uint8 RGBA as rendered) with
        its golden frame; a missing golden frame is a frame-count mismatch,
        reported at the end.  ``encoded``: the PNG bytes this frame was just
        written as, when it was (a PNG-sequence render): a golden file with
        the very same bytes holds the very same pixels, so it matches
        without being decoded (a golden made by the same kind of render);
        any other is decoded and compared pixel by pixel."""
        self.checked += 1
        if encoded is not None:
            if k not in self._paths:
                return
            try:
                with open(self._paths[k], "rb") as fh:
                    if fh.read(len(encoded) + 1) == encoded:
                        return
            except OSError as exc:
                raise UsageError(f"--expect {self._paths[k]}: cannot read: {exc.strerror or exc}") from None
            expected = read_png(self._paths[k])
        else:
            expected = self._golden(k)
        if expected is None:
            return
        d = compare_frames(img, expected, self.tolerance)
        if d is None:
            return
        self.diff_count += 1
        if len(self.diffs) < MAX_LISTED:
            self.diffs[k] = d
        if self._worst is None or (d.size_differs, d.worst) > (self._worst[1].size_differs, self._worst[1].worst):
            self._worst = (k, d)
        if self._diff_target is not None and not d.size_differs:
            pic = diff_image(img, expected, self.tolerance)
            if self.single:
                self._diff_pic = pic
            else:
                if self._diff_dir is None:
                    self._diff_dir = self._stack.enter_context(
                        output_folder(self._diff_target, owned=FRAME_FILE))
                save_diff(pic, os.path.join(self._diff_dir, frame_name(k, self.frames)))

    # -- the verdict -----------------------------------------------------------
    @property
    def count_differs(self) -> bool:
        """The golden's frame numbers are not exactly ``0 .. checked - 1``."""
        n = self.checked
        return not self.single and not (len(self._paths) == n and (n == 0 or max(self._paths) == n - 1))

    @property
    def ok(self) -> bool:
        """Every frame within the tolerance and the frame counts equal."""
        return not self.diff_count and not self.count_differs

    def report(self, output: str) -> list[str]:
        """The lines that say how ``output`` differs from the golden (none when it matches)."""
        if self.ok:
            return []
        lines = []
        if self.single:
            d = self.diffs[0]
            where = f"; diff image {self._diff_name}" if self._diff_name and not d.size_differs else ""
            return [f"{output} differs from {self.golden}: {d.describe()}{where}"]
        head = f"{output} differs from {self.golden}:"
        parts = []
        if self.count_differs:
            s = f"the render has {self.checked} frames, the golden {self.golden_count}"
            missing = [k for k in range(self.checked) if k not in self._paths]
            if missing and self.golden_count:
                s += f" (none for frame {_ranges(missing)})"
            parts.append(s)
        if self._worst is not None:
            worst_k, wd = self._worst
            s = f"{self.diff_count} of {self.checked} frames differ (tolerance {self.tolerance})"
            if not wd.size_differs:
                s += f", by up to {wd.worst} at frame {worst_k} pixel ({wd.at[0]}, {wd.at[1]})"
            parts.append(s)
        if self._diff_dir is not None:
            parts.append(f"diff images in {self._diff_name}")
        lines.append(f"{head} {'; '.join(parts)}")
        for k, d in sorted(self.diffs.items()):
            lines.append(f"  frame {k}: {d.describe()}")
        if self.diff_count > len(self.diffs):
            lines.append(f"  ... and {self.diff_count - len(self.diffs)} more frames")
        return lines


def _ranges(ks: list[int]) -> str:
    """``[3, 4, 5, 9]`` -> ``"3-5, 9"``."""
    out: list[tuple[int, int]] = []
    for k in ks:
        if out and out[-1][1] == k - 1:
            out[-1] = (out[-1][0], k)
        else:
            out.append((k, k))
    return ", ".join(f"{a}" if a == b else f"{a}-{b}" for a, b in out)


def iter_checked(frames: Iterator[np.ndarray], expectation: Expectation | None) -> Iterator[np.ndarray]:
    """``frames`` passed through unchanged, each checked on the way."""
    for k, img in enumerate(frames):
        if expectation is not None:
            expectation.check(k, img)
        yield img
