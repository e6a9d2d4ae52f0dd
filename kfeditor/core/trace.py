"""The motion trace that ``kfeditor dump`` writes (docs/trace.md).

One frame per line, written in blocks of frames so memory stays bounded for
millions of frames; :func:`trace` is the same text parsed back, so there is
one formatter.  Floats are written with ``repr`` (full precision); where a
value does not exist (an empty path's position, an infinite velocity) the
trace has ``null``.
"""
from __future__ import annotations

import io
import json
from typing import TYPE_CHECKING, Iterator, TextIO

import numpy as np

from kfeditor.core import timing
from kfeditor.core.fields import check_frames

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene

TRACE_FORMAT = "kfeditor-trace"
TRACE_VERSION = 1
CHUNK = 65536


def chunks(scene: "Scene", frames: int | None = None, chunk: int = CHUNK) -> Iterator[tuple]:
    """Yield ``(k, t, d, xy, angle, velocity)`` arrays for consecutive blocks
    of frames (``xy`` / ``angle`` / ``velocity`` are None for an empty path).
    Playback order keeps the speed curve's segment cursor warm."""
    n = scene.frames if frames is None else check_frames(frames)
    path, speed = scene.path, scene.speed
    empty = path.n_points == 0
    length = scene.path_length
    for start in range(0, n, chunk):
        k = np.arange(start, min(start + chunk, n))
        t = k.astype(np.float64) / (n - 1)
        d, seg, u = speed.distance_and_locate(t)      # one solve for distance and velocity
        if not np.isfinite(d).all():
            raise RuntimeError("non-finite distance evaluated")
        if empty:
            xy = angle = vel = None
        else:
            xy = path.position_at_distance(d)
            angle = path.angle_at_distance(d)
            if not (np.isfinite(xy).all() and np.isfinite(angle).all()):
                raise RuntimeError("non-finite position or angle evaluated")
            vel = timing.velocity(length, speed, t, n, scene.fps, located=(seg, u))
        yield k, t, d, xy, angle, vel


def _json_float(v: float) -> str:
    return repr(v) if v == v and v not in (float("inf"), float("-inf")) else "null"


def write_trace(scene: "Scene", out: TextIO, frames: int | None = None) -> None:
    """Write the trace JSON to the text stream ``out``, one frame per line."""
    times = scene.keyframe_times().tolist()
    out.write("{\n"
              f'  "format": "{TRACE_FORMAT}",\n'
              f'  "version": {TRACE_VERSION},\n'
              f'  "path_length": {scene.path_length!r},\n'
              f'  "keyframes": {int(scene.path.n_keyframes)},\n'
              f'  "keyframe_times": [{", ".join(repr(v) for v in times)}],\n'
              '  "frames": [\n')
    first = True
    for k, t, d, xy, angle, vel in scene.trace_chunks(frames):
        if xy is None:
            lines = [f'    {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                     f'"x": null, "y": null, "angle": null, "velocity": null}}'
                     for kk, tt, dd in zip(k.tolist(), t.tolist(), d.tolist())]
        else:
            lines = [f'    {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                     f'"x": {x!r}, "y": {y!r}, "angle": {a!r}, "velocity": {_json_float(v)}}}'
                     for kk, tt, dd, (x, y), a, v in zip(k.tolist(), t.tolist(), d.tolist(),
                                                        xy.tolist(), angle.tolist(), vel.tolist())]
        if not first:
            out.write(",\n")
        out.write(",\n".join(lines))
        first = False
    out.write("\n  ]\n}\n")


def trace(scene: "Scene", frames: int | None = None) -> dict:
    """The trace as a dict: :func:`write_trace`'s text, parsed."""
    buf = io.StringIO()
    write_trace(scene, buf, frames)
    return json.loads(buf.getvalue())
