"""Screenshot regression tests of your own animations, for pytest.

.. code-block:: python

    from kfeditor.testing import assert_frame_matches

    def test_walk_looks_right():
        assert_frame_matches("walk.json", "goldens/walk_f30.png", frame=30, tolerance=2)

:func:`assert_frame_matches` renders one frame exactly as ``kfeditor render
SCENE -o X.png [--frame K | --time T] [--size WxH]`` does and compares it
with a golden PNG as ``render --expect`` does (same pixels, same rules);
it raises ``AssertionError`` saying where and by how much the frame
differs.  With ``KFEDITOR_UPDATE_GOLDENS=1`` in the environment a golden
that does not exist yet is written instead (an existing one is never
replaced: delete it to make a new one).

Importing this module imports no GL: the GL platform is chosen, and the
offscreen context made, when the first frame is rendered.
"""
from __future__ import annotations

import os
from typing import TYPE_CHECKING

from kfeditor.core.errors import UsageError

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene

UPDATE_ENV = "KFEDITOR_UPDATE_GOLDENS"
"""Set to ``1`` to write goldens that are missing instead of failing."""

__all__ = ["UPDATE_ENV", "assert_frame_matches"]


def _updating() -> bool:
    return os.environ.get(UPDATE_ENV, "").strip().lower() not in ("", "0", "false", "no")


def assert_frame_matches(scene: str | os.PathLike | Scene, golden: str | os.PathLike, *,
                         frame: int | None = None, time: float | None = None,
                         size: tuple[int, int] | str | None = None, tolerance: int = 0,
                         diff: str | os.PathLike | None = None, show: str | None = None,
                         background: str | None = None) -> None:
    """Render one frame of ``scene`` (a scene file's path, or a ``Scene``)
    and assert that it matches the PNG ``golden``.

    ``frame`` (an index in ``[0, frames - 1]``) or ``time`` (normalized, in
    ``[0, 1]``) picks the frame, default ``t = 0``; ``size`` ``(w, h)`` or
    ``"WxH"``, default 800x600; ``tolerance`` the largest per-channel
    difference allowed (0 to 255); ``diff``: where to write an image of the
    differences when they differ (red marks on a grey picture); ``show`` and
    ``background`` as ``render --show`` / ``--background``.  A golden
    without alpha compares as opaque.

    Raises ``AssertionError`` naming the golden and saying how many pixels
    differ, by how much, where, and the largest difference's values (or the
    two sizes); also when ``golden`` does not exist, unless
    ``KFEDITOR_UPDATE_GOLDENS=1``, which writes it from this render and
    passes.  ``ValueError`` for bad arguments (an unreadable golden, a
    frame out of range, a bad size or tolerance)."""
    from kfeditor.core.output.size import parse_size
    from kfeditor.core.scene.model import Scene, display_name, load_scene

    try:
        if isinstance(scene, Scene):
            sc, name = scene, "the scene"
        else:
            sc, name = load_scene(os.fspath(scene)), display_name(os.fspath(scene))
        default = (800, 600)
        if size is None:
            wh = default
        elif isinstance(size, str):
            wh = parse_size(size, default)
        else:
            wh = parse_size(f"{int(size[0])}x{int(size[1])}", default)
        t = _time_of(sc, frame, time)
        from kfeditor.render.compare import parse_tolerance
        tol = parse_tolerance(tolerance)
        from kfeditor.render.look import DEFAULT_LOOK, Look, parse_background, parse_show
        look = Look(parse_show(show) if show is not None else DEFAULT_LOOK.show,
                    parse_background(background) if background is not None else None)
    except UsageError as exc:
        raise ValueError(str(exc)) from None

    golden = os.fspath(golden)
    if not os.path.exists(golden) and _updating():
        img = _render(sc, wh, t, look)
        from kfeditor.render.writers import PNG_COMPRESS_LEVEL, save_png
        parent = os.path.dirname(golden)
        if parent:
            os.makedirs(parent, exist_ok=True)
        from kfeditor.core.output import open_output
        with open_output(golden) as fh:
            save_png(img, fh, PNG_COMPRESS_LEVEL, alpha=look.transparent)
        return

    if not os.path.exists(golden):
        raise AssertionError(f"golden {golden} does not exist (run with {UPDATE_ENV}=1 to write it "
                             "from this render)")
    from kfeditor.render.compare import compare_frames, diff_image, read_png, save_diff
    try:
        expected = read_png(golden, what="golden")
    except UsageError as exc:
        raise ValueError(str(exc)) from None
    img = _render(sc, wh, t, look)
    d = compare_frames(img, expected, tol)
    if d is None:
        return
    where = ""
    if diff is not None and not d.size_differs:
        save_diff(diff_image(img, expected, tol), os.fspath(diff))
        where = f"; diff image {os.fspath(diff)}"
    at = f"frame {frame}" if frame is not None else f"t = {t:g}"
    raise AssertionError(f"{name} at {at} differs from {golden}: {d.describe()}{where}")


def _time_of(scene: Scene, frame: int | None, time: float | None) -> float:
    import math
    if frame is not None and time is not None:
        raise UsageError("give either frame or time, not both")
    if time is not None:
        t = float(time)
        if not math.isfinite(t) or not 0.0 <= t <= 1.0:
            raise UsageError(f"time must be a number in [0, 1], not {time}")
        return t
    if frame is not None:
        if isinstance(frame, bool) or int(frame) != frame:
            raise UsageError(f"frame must be an integer, not {frame!r}")
        k, n = int(frame), int(scene.frames)
        if not 0 <= k <= n - 1:
            raise UsageError(f"frame must be in [0, {n - 1}] (the scene has {n} frames), not {k}")
        return k / (n - 1)
    return 0.0


def _render(scene: Scene, size: tuple[int, int], t: float, look):
    # Here, and only here, GL is imported (kfeditor.render chooses its platform first).
    from kfeditor.render.headless import render_frame
    return render_frame(scene, size[0], size[1], t, look=look)
