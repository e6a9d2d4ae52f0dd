"""The motion trace that ``kfeditor dump`` writes (docs/trace.md), version 2:
every object's frames on the scene's one timeline.

One frame per line, written in blocks of frames so memory stays bounded for
millions of frames; :func:`trace` is the same text parsed back, so there is
one formatter.  Floats are written with ``repr`` (full precision); where a
value does not exist (an empty path's position, an infinite velocity) the
trace has ``null``.  Each frame also says how the object is drawn there:
``rotation`` (radians, in ``(-pi, pi]``) and ``mirrored``
(:func:`kfeditor.core.scene.look.orientation` of its ``angle`` and the object's
``orient``), both ``null`` where ``x`` is.
"""
from __future__ import annotations

import io
import json
from typing import Iterable, Iterator, Protocol, TextIO

from kfeditor.core.errors import UsageError
from kfeditor.core.scene.fields import check_frames
from kfeditor.core.scene.look import orientation
from kfeditor.core.scene.scene_object import SceneObject


class TracedScene(Protocol):
    """What the trace reads of a scene."""

    frames: int
    fps: float

    @property
    def objects(self) -> list[SceneObject]: ...

    def object(self, name: str) -> SceneObject: ...

TRACE_FORMAT = "kfeditor-trace"
TRACE_VERSION = 2
CHUNK = 65536
MAX_ROWS = 100_000_000      #: frames x dumped objects in one trace


def object_chunks(obj: SceneObject, frames: int | None = None, chunk: int = CHUNK) -> Iterator[tuple]:
    """One object's rows in blocks (:meth:`SceneObject.trace_chunks`)."""
    return obj.trace_chunks(frames, chunk)


def _json_float(v: float) -> str:
    return repr(v) if v == v and v not in (float("inf"), float("-inf")) else "null"


def selected(scene: TracedScene, names: Iterable[str] | None) -> list[SceneObject]:
    """The objects named in ``names`` (compared after NFC), in scene order;
    all of them for None.  An unknown name raises ``KeyError`` listing the
    known ones."""
    objs = scene.objects
    if names is None:
        return objs
    keys = set()
    for name in names:
        keys.add(scene.object(name).key)
    return [o for o in objs if o.key in keys]


def drawn(scene: TracedScene, names: Iterable[str] | None = None) -> list[SceneObject]:
    """The objects ``render`` and ``export`` draw, in drawing order: the
    visible ones, or with ``names`` the named ones (hidden ones too;
    :func:`selected`'s ``KeyError`` for an unknown name)."""
    if names is None:
        return [o for o in scene.objects if o.visible]
    return selected(scene, names)


def object_index(obj: SceneObject, position: int) -> int:
    """``obj``'s index in its scene's ``objects`` (what export ids and layer
    numbers say); ``position``, its place in the list given, for an object
    of no scene."""
    return obj.timeline.index_of(obj) if obj.member else position


def check_rows(n_frames: int, n_objects: int) -> str | None:
    """Why a trace of this size is refused, or None."""
    if n_frames * n_objects > MAX_ROWS:
        return (f"{n_frames} frames x {n_objects} objects = {n_frames * n_objects} rows is over the limit of "
                f"{MAX_ROWS}: use --frames for fewer frames or --object for fewer objects")
    return None


def _write_object(obj: SceneObject, out: TextIO, frames: int) -> None:
    times = obj.keyframe_times().tolist()
    a, b = obj.span
    out.write("    {\n"
              f'      "name": {json.dumps(obj.name, ensure_ascii=False)},\n'
              f'      "span": [{a!r}, {b!r}],\n'
              f'      "path_length": {obj.path_length!r},\n'
              f'      "keyframes": {int(obj.path.n_keyframes)},\n'
              f'      "keyframe_times": [{", ".join(repr(v) for v in times)}],\n'
              '      "frames": [\n')
    first = True
    orient = obj.orient
    for k, t, d, xy, angle, vel in object_chunks(obj, frames):
        if xy is None:
            lines = [f'        {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                     f'"x": null, "y": null, "angle": null, "velocity": null, "rotation": null, "mirrored": null}}'
                     for kk, tt, dd in zip(k.tolist(), t.tolist(), d.tolist())]
        else:
            rot, mir = orientation(angle, orient)
            lines = [f'        {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                     f'"x": {x!r}, "y": {y!r}, "angle": {an!r}, "velocity": {_json_float(v)}, '
                     f'"rotation": {r!r}, "mirrored": {"true" if m else "false"}}}'
                     for kk, tt, dd, (x, y), an, v, r, m in zip(k.tolist(), t.tolist(), d.tolist(),
                                                               xy.tolist(), angle.tolist(), vel.tolist(),
                                                               rot.tolist(), mir.tolist())]
        if not first:
            out.write(",\n")
        out.write(",\n".join(lines))
        first = False
    out.write("\n      ]\n    }")


def write_trace(scene: TracedScene, out: TextIO, frames: int | None = None,
                names: Iterable[str] | None = None) -> None:
    """Write the trace JSON (version 2) of the objects named in ``names``
    (all for None) to the text stream ``out``, one frame per line."""
    n = scene.frames if frames is None else check_frames(frames)
    objs = selected(scene, names)
    why = check_rows(n, len(objs))
    if why:
        raise ValueError(why)
    out.write("{\n"
              f'  "format": "{TRACE_FORMAT}",\n'
              f'  "version": {TRACE_VERSION},\n'
              f'  "frame_count": {n},\n'
              f'  "fps": {float(scene.fps)!r},\n')
    if not objs:
        out.write('  "objects": []\n}\n')
        return
    out.write('  "objects": [\n')
    for k, obj in enumerate(objs):
        if k:
            out.write(",\n")
        _write_object(obj, out, n)
    out.write("\n  ]\n}\n")


def trace(scene: TracedScene, frames: int | None = None, names: Iterable[str] | None = None) -> dict:
    """The trace as a dict: :func:`write_trace`'s text, parsed."""
    buf = io.StringIO()
    write_trace(scene, buf, frames, names)
    return json.loads(buf.getvalue())


def drawn_option(scene: TracedScene, names: list[str] | None, command: str) -> list[SceneObject]:
    """The objects ``render`` / ``export`` draw: the visible ones, or those
    ``--object`` names (hidden ones too); an unknown name is bad input
    (``UsageError``, exit 2) listing the known names."""
    try:
        return drawn(scene, names)
    except KeyError as exc:
        raise UsageError(f"kfeditor {command}: --object: {exc.args[0]}") from None
