"""Scene -> RGBA images without an editor: one process-wide hidden context
and one path renderer, reused across calls (``kfeditor render``, goldens).

What is drawn: a ``Scene``'s visible objects (:func:`drawn_objects`), one
``SceneObject``, or a list of objects (``kfeditor render --object``), in
drawing order; the view fit covers what is drawn."""
from __future__ import annotations

import atexit
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Union

import numpy as np

from kfeditor.core.scene.look import ObjectLook
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.geometry import bounds_of
from kfeditor.render.look import DEFAULT_LOOK, Look, unpremultiply
from kfeditor.render.timing_marks import TimingOptions

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene, SceneObject
    from kfeditor.render.renderer import CanvasRenderer

Drawable = Union["Scene", "SceneObject", Sequence["SceneObject"]]

_state = {"ctx": None, "renderer": None}


def _renderer() -> CanvasRenderer:
    if _state["ctx"] is not None and not _state["ctx"].alive():
        # glfw was terminated (an editor window closed in this process): the
        # context and every GL object in it are gone; start afresh.
        _state["ctx"] = _state["renderer"] = None
    if _state["renderer"] is None:
        from kfeditor.render.context import OffscreenContext
        from kfeditor.render.renderer import CanvasRenderer
        if _state["ctx"] is None:
            _state["ctx"] = OffscreenContext()
            atexit.register(shutdown)
        _state["ctx"].make_current()
        _state["renderer"] = CanvasRenderer(kind="path")
    else:
        _state["ctx"].make_current()
    return _state["renderer"]


def shutdown() -> None:
    """Free the shared renderer and context (registered with atexit)."""
    r, ctx = _state["renderer"], _state["ctx"]
    _state["renderer"] = _state["ctx"] = None
    if ctx is not None and ctx.alive():
        ctx.make_current()
        if r is not None:
            r.release()
        ctx.close()


def drawn_objects(scene: Drawable) -> list[SceneObject]:
    """The objects drawn of ``scene``: a ``Scene``'s visible ones, a list as
    it is, one object alone."""
    if isinstance(scene, (list, tuple)):
        return list(scene)
    if hasattr(scene, "objects"):
        from kfeditor.core.scene.trace import drawn
        return drawn(scene)
    return [scene]


def _target(objs: list[SceneObject]):
    """What the renderer is given: one object as itself (the single-object
    picture, bit for bit the editor's), else the list (grid only for none)."""
    return objs[0] if len(objs) == 1 else objs


def fit_view(scene: Drawable, width: int, height: int, margin_px: float = style.FIT_MARGIN_PX) -> Ortho2D:
    """An ``Ortho2D`` of ``width x height`` showing every drawn object's whole
    path (the curve, which may overshoot its control points, and the virtual
    keyframes; hidden objects of a ``Scene`` left out) with ``margin_px``
    pixels of margin, however small the paths; when there is only one point
    or none, a 100-unit box around it (the origin for none)."""
    view = Ortho2D(width, height)
    paths = [o.path for o in drawn_objects(scene)]
    pts = np.concatenate([np.asarray(p.points, dtype=np.float64).reshape(-1, 2) for p in paths]
                         ) if paths else np.zeros((0, 2))
    # A path smaller than the default 100-unit box is zoomed to fit too (only
    # an empty or one-point path has nothing to fit); a flat one gets 5% of
    # its length across.
    extent = float(np.ptp(pts, axis=0).max()) if len(pts) else 0.0
    min_extent = 100.0 if extent == 0.0 else min(100.0, max(0.05 * extent, 1e-9))
    view.fit_points(pts, margin_px=margin_px, min_extent=min_extent)
    lines = [p.polyline(view.px_per_unit) for p in paths if len(p.points) >= 4]
    if lines:
        b = bounds_of(np.vstack([pts, *lines]))
        if b is not None:
            view.fit_points(np.array([[b[0], b[1]], [b[2], b[3]]]), margin_px=margin_px, min_extent=min_extent)
    return view


def render_frame(scene: Drawable, width: int = 800, height: int = 600, time: float | None = 0.0,
                 view: Ortho2D | None = None, selected: int | None = None, hover: int | None = None,
                 timing: TimingOptions | None = None, look: Look | None = None,
                 object_look: ObjectLook | None = None, image_base: str | None = None) -> np.ndarray:
    """Render ``scene`` at normalized ``time`` (None: no animated object) into a
    ``(height, width, 4)`` uint8 RGBA array, top row first.  ``view`` defaults
    to ``fit_view(scene, width, height)``; ``timing``: which timing marks
    (frame dots, ghosts, pins) to draw, none by default; ``look``: which
    layers on which background (``render --show`` / ``--background``),
    today's picture by default.  A transparent background gives straight
    (not premultiplied) alpha.  ``selected``, ``hover`` and ``timing``
    apply when one object is drawn.  Each object is drawn in its own look
    (sprite and orientation; images found in ``image_base``, the scene
    file's folder), or every one in ``object_look`` when given."""
    target = _target(drawn_objects(scene))
    r = _renderer()
    view = view if view is not None else fit_view(scene, width, height)
    look = DEFAULT_LOOK if look is None else look
    saved = r.timing, r.look, r.object_look, r.image_base
    r.timing = timing if timing is not None else TimingOptions()
    r.look, r.object_look, r.image_base = look, object_look, image_base
    try:
        r.render(target, view, width, height, time=time, selected=selected, hover=hover)
        img = r.read_pixels()
    finally:
        r.timing, r.look, r.object_look, r.image_base = saved
    return unpremultiply(img) if look.transparent else img


class StraightFrames:
    """Transparent frames read back with straight alpha, frame after frame
    of one renderer.  Un-premultiplying a whole frame costs more than
    drawing it, so after the first frame only the rectangles the renderer
    says it changed (``changed_rects``: where the moving object was and
    is) are read back and converted; the rest is the previous frame's.
    Falls back to the whole frame whenever the renderer was used in
    between, resized or redrew its static layer."""

    def __init__(self) -> None:
        self._prev: np.ndarray | None = None
        self._calls = -1

    def read(self, r: CanvasRenderer) -> np.ndarray:
        """The last render of ``r`` as straight-alpha RGBA (a new array)."""
        rects = r.changed_rects
        prev = self._prev
        if prev is None or rects is None or r.render_calls != self._calls + 1 \
                or prev.shape[1::-1] != r.size:
            prev = unpremultiply(r.read_pixels())
        else:
            h = prev.shape[0]
            if len(rects) > 1:
                # where the object was and is usually overlap: one read of both is cheaper
                box = (min(r[0] for r in rects), min(r[1] for r in rects),
                       max(r[2] for r in rects), max(r[3] for r in rects))
                if (box[2] - box[0]) * (box[3] - box[1]) <= 2 * sum((r[2] - r[0]) * (r[3] - r[1]) for r in rects):
                    rects = [box]
            for x0, y0, x1, y1 in rects:
                prev[h - y1:h - y0, x0:x1] = unpremultiply(r.read_rect((x0, y0, x1, y1)))
        self._prev, self._calls = prev, r.render_calls
        return prev.copy()


def render_frames(scene: Drawable, times: Iterable[float] | None = None, width: int = 800, height: int = 600,
                  view: Ortho2D | None = None, look: Look | None = None,
                  renderer: CanvasRenderer | None = None, object_look: ObjectLook | None = None,
                  image_base: str | None = None) -> Iterator[np.ndarray]:
    """Yield one ``(H, W, 4)`` uint8 frame per time in ``times`` (default the
    scene's frame times ``k / (frames - 1)``), all with the same fitted view
    and ``look`` (as :func:`render_frame`).  A generator, so long animations
    are never all in memory.  ``renderer``: a ``"path"`` renderer of the
    caller's own, in the GL context current when each frame is drawn (the
    editor's Export), instead of the shared offscreen one.  ``object_look``
    and ``image_base``: as :func:`render_frame`."""
    objs = drawn_objects(scene)
    if times is None:
        if isinstance(scene, (list, tuple)) and not objs:
            raise ValueError("render_frames of no objects needs the times")
        times = (objs[0] if isinstance(scene, (list, tuple)) else scene).frame_times()
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    view = view if view is not None else fit_view(objs, width, height)
    target = _target(objs)
    look = DEFAULT_LOOK if look is None else look
    own = renderer is None
    r = _renderer() if own else renderer
    saved = r.look, r.object_look, r.image_base
    straight = StraightFrames() if look.transparent else None
    try:
        for t in times:
            if own:
                _state["ctx"].make_current()
            r.look, r.object_look, r.image_base = look, object_look, image_base
            r.render(target, view, width, height, time=float(t))
            yield r.read_pixels() if straight is None else straight.read(r)
    finally:
        r.look, r.object_look, r.image_base = saved
