"""What a frame draws over the static layer, and in which order.

Bottom first: the hover and selection rings, then what shows the current
time (the blue teapot on the path, the blue dot on the speed curve), then
the *editable points again*, inside the time item's rectangle only.  The
moving object is the one thing drawn every frame, and it used to cover the
keyframe (or the fixed ``(0, 0)`` point) it passes over: nothing the user
edits may be hidden, so the markers under it are drawn once more on top,
under a scissor, exactly as the static layer draws them.  Where more than
``MAX_UNDER`` markers crowd under it (thousands of keyframes on screen, none
of them one click away) the object stays on top, or it could not be seen.

Pure bookkeeping around :class:`~kfeditor.render.markers.MarkerPainter`:
the renderer calls :func:`dynamic_items` to get the frame's draws and
:func:`points_over` after drawing them.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, Callable

import numpy as np
from OpenGL import GL

from kfeditor.core.scene.look import orientation_matrix
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.canvas_kinds import CanvasKind, MarkerStyle, ObjectPose, Spot
from kfeditor.render.geometry import Rect, pixel_rect
from kfeditor.render.markers import MarkerPainter, object_box
from kfeditor.render.sprites import ObjectLook, SpriteItem, SpritePainter, size_px

if TYPE_CHECKING:
    from kfeditor.core.curves.curve import Curve
    from kfeditor.core.scene.model import Scene
    from kfeditor.render.canvas_geometry import CanvasGeometry

Item = tuple[Callable[[np.ndarray, int, int], None], Rect]
MAX_UNDER = 6            # more markers than this under the object (a dense path): the object stays on top


def dynamic_items(kind: CanvasKind, markers: MarkerPainter, geo: CanvasGeometry, out_fbo: Callable[[], int],
                  scene: Scene | Curve, curve: Curve, view: Ortho2D, time: float | None,
                  selected: int | None, hover: int | None, look: ObjectLook | None = None,
                  sprites: Callable[[], SpritePainter] | None = None,
                  content_scale: float = 1.0) -> tuple[list[Item], list[Rect]]:
    """``([(draw callable, framebuffer rect)], [rects the points are drawn again in])``.
    The animated object is drawn with ``look`` (None: today's blue teapot);
    ``sprites`` gives the painter of the sprites that are no teapot."""
    o = geo.origin
    h = view.height
    items: list[Item] = []
    covers: list[Rect] = []
    all_items = kind.dynamic_items(scene, curve, time, selected, hover)
    for n, it in enumerate(all_items):
        is_time = time is not None and n == len(all_items) - 1
        item = None
        if isinstance(it, Spot):
            r = pixel_rect(view, it.world, it.radius)
            if r is not None:
                item = (lambda proj, w, hh, it=it: markers.draw_at(it.world - o, it.shape, it.size, it.fill,
                                                                   it.border, it.border_px, proj, w, hh), r)
        elif isinstance(it, ObjectPose) and look is not None and not look.is_default:
            item = _object_item(it, look, markers, sprites, out_fbo, o, view, content_scale)
        elif isinstance(it, ObjectPose):
            sx, sy = view.world_to_screen(it.world)
            p = np.array([sx, h - sy])
            size = object_box(kind.px)
            if np.isfinite(p).all() and (np.abs(p) < 1e7).all():
                lo = np.floor(p).astype(int) - size // 2
                item = (lambda proj, w, hh, p=p, lo=lo, rot=it.rotation:
                        markers.draw_object(p, lo, rot, out_fbo(), w, hh),
                        (int(lo[0]), int(lo[1]), int(lo[0]) + size, int(lo[1]) + size))
        if item is not None:
            items.append(item)
            if is_time:
                covers.append(item[1])
    return items, covers


def _object_item(it: ObjectPose, look: ObjectLook, markers: MarkerPainter, sprites: Callable[[], SpritePainter] | None,
                 out_fbo: Callable[[], int], origin: np.ndarray, view: Ortho2D, content_scale: float) -> Item | None:
    """The draw of the animated object in a look other than today's: a
    teapot of another size or colour through the mesh, any other kind
    through the sprite painter."""
    sprite = look.sprite
    rot = orientation_matrix(it.angle, look.orient) if style.OBJECT_FOLLOWS_HEADING else np.eye(2)
    px = size_px(sprite, view, content_scale)
    if sprite.kind == "teapot":
        sx, sy = view.world_to_screen(it.world)
        p = np.array([sx, view.height - sy])
        half = int(math.ceil(px * 0.6)) + 2
        if not (np.isfinite(p).all() and (np.abs(p) < 1e7).all()):
            return None
        lo = np.floor(p).astype(int) - half
        x0, y0 = max(int(lo[0]), 0), max(int(lo[1]), 0)
        x1, y1 = min(int(lo[0]) + 2 * half, view.width), min(int(lo[1]) + 2 * half, view.height)
        if x1 <= x0 or y1 <= y0:
            return None
        rect = (x0, y0, x1, y1)
        return (lambda proj, w, hh: markers.draw_teapot(p, rect, rot, px, sprite.rgb, out_fbo(), w, hh), rect)
    if sprites is None:
        return None
    painter = sprites()
    si = SpriteItem(np.asarray(it.world, np.float64), rot, px, sprite, look.image_file())
    r = painter.pixel_rect(si, view)
    if r is None:
        return None
    return (lambda proj, w, hh: painter.draw([si], origin, proj, w, hh), r)


def _fb_centres(geo: CanvasGeometry, view: Ortho2D, first: int, count: int) -> np.ndarray:
    """Framebuffer pixel centres (origin bottom-left) of instances ``first .. first + count``."""
    rel = np.asarray(geo.instances[first:first + count], np.float64)
    c = rel + geo.origin - np.asarray(view.center, np.float64)
    return c * np.asarray(view.scale, np.float64) + np.array([view.width, view.height]) / 2.0


def points_over(kind: CanvasKind, markers: MarkerPainter, geo: CanvasGeometry, view: Ortho2D,
                rects: list[Rect], proj: np.ndarray, w: int, h: int) -> int:
    """Draw the editable markers again inside each of ``rects``: the static
    layer's marker groups and the keyframe sprites, each under a scissor so
    no pixel outside a rectangle changes.  Returns the markers drawn."""
    draws: list[tuple[int, int, MarkerStyle | None, float]] = [
        (first, count, st, st.size / 2 + (style.MARKER_BORDER_PX + 2.0) * kind.px)
        for first, count, st in kind.static_draws(geo)]
    if kind.sprite_group is not None:
        first, count = geo.groups.get(kind.sprite_group, (0, 0))
        draws.append((first, count, None, max(markers.sprite_size) / 2 + 1.0))
    drawn = 0
    for x0, y0, x1, y1 in rects:
        x0, y0 = max(int(math.floor(x0)), 0), max(int(math.floor(y0)), 0)     # whole pixels (a sprite's
        x1, y1 = min(int(math.ceil(x1)), w), min(int(math.ceil(y1)), h)         # box may be fractional)
        if x1 <= x0 or y1 <= y0:
            continue
        under = []
        for first, count, st, pad in draws:
            if count:
                c = _fb_centres(geo, view, first, count)
                near = np.flatnonzero((c[:, 0] > x0 - pad) & (c[:, 0] < x1 + pad)
                                      & (c[:, 1] > y0 - pad) & (c[:, 1] < y1 + pad))
                under += [(first + int(k), st) for k in near]
        if not under or len(under) > MAX_UNDER:
            continue
        GL.glEnable(GL.GL_SCISSOR_TEST)
        GL.glScissor(x0, y0, x1 - x0, y1 - y0)
        for i, st in under:
            if st is None:
                markers.draw_sprites(i, 1, proj, w, h)
            else:
                markers.draw_group(i, 1, st, proj, w, h)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        drawn += len(under)
    return drawn
