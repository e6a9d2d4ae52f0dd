"""The paths as SVG: every Catmull-Rom segment as its exact cubic Bezier,
one group per drawn object.

Coordinates are scene units written verbatim (full precision, ``repr``),
with no transform anywhere.  SVG's y axis points down while kfeditor's
points up, so the drawing appears mirrored top-to-bottom compared with the
editor; flipping it would need a transform, which would break "the numbers
in the file are the scene's numbers".  The ``viewBox`` is the bounding box
of every drawn curve's control points and all keyframes plus a margin.

Document structure (ids are stable, for tools; ``K`` is the object's index
in the scene's ``objects``, ``NAME`` its name, XML-escaped)::

    <svg viewBox=...>
      <g id="obj-K" data-name="NAME">         one per drawn object, drawing order
        <path id="obj-K-path" d="M x y C ... C ..."/>
        <g id="obj-K-markers">
          <g id="obj-K-guides">  dashed lines virtual keyframe -> neighbour </g>
          <g id="obj-K-keyframes"> <circle id="obj-K-kf-i"/> per interpolated keyframe </g>
          <g id="obj-K-virtual-keyframes"> <rect id="obj-K-kf-i"/> per virtual keyframe </g>
        </g>
      </g>
    </svg>

An object with an empty path has no group (an SVG of no such object has
no ``<path>``); a one-keyframe path has ``d="M x y"`` (a degenerate path of
length 0).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Union
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from kfeditor.core.curves.bezier import cubic_points
from kfeditor.core.view import fit_box
from kfeditor.export.bezier import path_bounds

if TYPE_CHECKING:
    from kfeditor.core.curves.path import MotionPath
    from kfeditor.core.scene.model import Scene, SceneObject

Source = Union["MotionPath", "SceneObject", "Scene", Sequence["SceneObject"]]


def num(v: float) -> str:
    """A float with full precision (shortest repr that round-trips)."""
    r = repr(float(v))
    return "0.0" if r == "-0.0" else r


def path_data(path: MotionPath) -> str:
    """The ``d`` attribute: ``M`` to the first keyframe then one ``C`` per
    segment with ``MotionPath.bezier_segments()``'s control points.  ``""`` for
    an empty path."""
    if path.n_points == 0:
        return ""
    pts = np.asarray(path.points, dtype=np.float64)
    if path.n_segments == 0:
        return f"M {num(pts[1, 0])} {num(pts[1, 1])}"
    ctrl = np.asarray(path.bezier_segments(), dtype=np.float64)
    out = [f"M {num(ctrl[0, 0, 0])} {num(ctrl[0, 0, 1])}"]
    for c in ctrl:
        out.append("C " + " ".join(f"{num(x)} {num(y)}" for x, y in c[1:]))
    return " ".join(out)


def view_box(path: MotionPath | Sequence[MotionPath], pad_fraction: float = 0.05) -> tuple[float, float, float, float]:
    """``(x, y, w, h)``: bounds of the control points (virtual keyframes
    included) and all Bezier control points of ``path`` (or of every path
    of a list), plus a margin of ``pad_fraction`` of the larger side (50
    units for a point; no points is the point at the origin).  The view's
    fit (:func:`fit_box`) with the viewport sized to the box at one px per
    scene unit."""
    boxes = [path_bounds(p) for p in ((path,) if hasattr(path, "n_points") else path) if p.n_points]
    if boxes:
        b = np.asarray(boxes, dtype=np.float64)
        box = (float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()), float(b[:, 3].max()))
    else:
        box = (0.0, 0.0, 0.0, 0.0)
    extent = float(max(box[2] - box[0], box[3] - box[1]))
    pad = pad_fraction * extent if extent > 0 else 50.0
    return fit_box(box, margins=pad, scale=1.0).rect


_TINIEST = float(np.nextafter(0.0, 1.0))


def display_size(vw: float, vh: float) -> tuple[float, float]:
    """The ``width`` / ``height`` attributes for a ``vw x vh`` view box: scene
    units as pixels when the larger side is between 100 and 4000 units,
    otherwise scaled so that the larger side is 1000 px.  Written as a ratio
    of the sides (never ``1000 / big``, which overflows to ``inf`` for a
    subnormal-sized drawing), so the result is always finite and positive."""
    big = max(vw, vh)
    if 100.0 <= big <= 4000.0:
        return float(vw), float(vh)
    return 1000.0 * (vw / big), 1000.0 * (vh / big)


def svg_objects(source: Source) -> list[tuple[int, str, MotionPath]]:
    """``(index in objects, name, path)`` of what an SVG of ``source`` draws:
    a ``Scene``'s visible objects, a list of objects, one object, or a bare
    ``Path`` (one object ``"object"`` at index 0); objects with an empty
    path left out.  An object of no scene takes its place in the list."""
    if hasattr(source, "n_points"):                   # a Path
        items = [(0, "object", source)]
    else:
        from kfeditor.core.scene.trace import drawn, object_index
        if hasattr(source, "objects"):                # a Scene
            source = drawn(source)
        objs = [source] if hasattr(source, "span") else list(source)
        items = [(object_index(o, j), o.name, o.path) for j, o in enumerate(objs)]
    return [it for it in items if it[2].n_points]


def svg_document(source: Source, title: str = "kfeditor path") -> str:
    """The SVG text for ``source``: a ``Scene`` (its visible objects), a list
    of objects (``export --object``), one ``SceneObject``, or a
    ``kfeditor.core.curves.path.MotionPath`` (as one object ``"object"``, index 0)."""
    items = svg_objects(source)
    vx, vy, vw, vh = view_box([p for _, _, p in items])
    big = max(vw, vh)
    unit = big / 110.0          # marker and stroke sizes follow the drawing's size
    # (kept positive for a drawing only a few subnormal steps across)
    stroke, radius = max(0.35 * unit, _TINIEST), max(0.9 * unit, _TINIEST)
    disp_w, disp_h = display_size(vw, vh)
    alphas = sorted({float(p.alpha) for _, _, p in items}) or [0.0]
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" '
        f'viewBox="{num(vx)} {num(vy)} {num(vw)} {num(vh)}" '
        f'width="{num(disp_w)}" height="{num(disp_h)}">',
        f"  <title>{escape(title)}</title>",
        "  <desc>kfeditor export: Catmull-Rom path as exact cubic Beziers, coordinates in scene "
        f"units (alpha = {', '.join(num(a) for a in alphas)}; y as in the scene, so the image is mirrored "
        "top-to-bottom compared with the editor).</desc>",
    ]
    for k, name, path in items:
        lines += _object_group(k, name, path, stroke, radius, unit)
    lines.append("</svg>")
    return "\n".join(lines) + "\n"


def _object_group(k: int, name: str, path: MotionPath, stroke: float, radius: float, unit: float) -> list[str]:
    """The lines of one object's ``<g id="obj-K">``: its path, then its markers."""
    o = f"obj-{k}"
    lines = [f'  <g id="{o}" data-name={quoteattr(name)}>',
             f'    <path id="{o}-path" d={quoteattr(path_data(path))} fill="none" stroke="#222222" '
             f'stroke-width="{num(stroke)}" stroke-linejoin="round" stroke-linecap="round"/>',
             f'    <g id="{o}-markers">']
    pts = np.asarray(path.points, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    lines.append(f'      <g id="{o}-guides" fill="none" stroke="#888888" stroke-width="{num(stroke * 0.6)}" '
                 f'stroke-dasharray="{num(2 * unit)} {num(unit)}">')
    for a, b in ((0, 1), (n - 1, n - 2)):
        lines.append(f'        <line x1="{num(pts[a, 0])}" y1="{num(pts[a, 1])}" '
                     f'x2="{num(pts[b, 0])}" y2="{num(pts[b, 1])}"/>')
    lines.append("      </g>")
    lines.append(f'      <g id="{o}-keyframes" fill="#2563eb" stroke="#ffffff" stroke-width="{num(stroke * 0.5)}">')
    for i in range(1, n - 1):
        lines.append(f'        <circle id="{o}-kf-{i}" cx="{num(pts[i, 0])}" cy="{num(pts[i, 1])}" '
                     f'r="{num(radius)}"/>')
    lines.append("      </g>")
    lines.append(f'      <g id="{o}-virtual-keyframes" fill="none" stroke="#888888" stroke-width="{num(stroke)}">')
    for i in (0, n - 1):
        lines.append(f'        <rect id="{o}-kf-{i}" x="{num(pts[i, 0] - radius)}" y="{num(pts[i, 1] - radius)}" '
                     f'width="{num(2 * radius)}" height="{num(2 * radius)}"/>')
    lines.append("      </g>")
    lines.append("    </g>")
    lines.append("  </g>")
    return lines


def max_bezier_deviation(path: MotionPath, samples_per_segment: int = 64, d: str | None = None) -> float:
    """Largest distance (scene units) between the Beziers as written in
    ``d`` (parsed back from the text; built here when not given) and
    ``MotionPath.evaluate`` at the same parameters: checks the conversion and the
    number formatting.  Parsed with numpy and compared in blocks of
    segments, so memory stays small for long paths."""
    if path.n_segments == 0:
        return 0.0
    text = path_data(path) if d is None else d
    # numpy parses the numbers itself: no Python object per number
    nums = np.fromstring(text.replace("M", " ").replace("C", " "), dtype=np.float64, sep=" ")
    start, rest = nums[:2], nums[2:].reshape(-1, 3, 2)
    ends = np.concatenate([start[None], rest[:-1, 2]])
    ctrl = np.concatenate([ends[:, None], rest], axis=1)
    u = np.linspace(0.0, 1.0, samples_per_segment)
    worst = 0.0
    block = 4096
    for lo in range(0, len(ctrl), block):
        c = ctrl[lo:lo + block]
        b = cubic_points(c, u)                                   # (B, S, 2)
        k = np.repeat(np.arange(lo, lo + len(c)), len(u))
        e = np.asarray(path.evaluate(k, np.tile(u, len(c))), dtype=np.float64).reshape(b.shape)
        worst = max(worst, float(np.max(np.hypot(b[..., 0] - e[..., 0], b[..., 1] - e[..., 1]))))
    return worst
