"""The scene's fields, each declared once.

A :class:`Field` says where a value lives in the file, its default, how a
value set through the API is checked, how it is read from a validated file
and written back, and its JSON Schema.  Loading, saving, the published
schema (``kfeditor/data/scene.schema.json`` carries each field's schema:
``tools/update_schema.py`` writes them in and a test keeps the file so), API
setters and undo snapshots all read this list, so a new setting is one entry
here (see docs/architecture.md, "Adding a field").

The curves themselves (``path.points``, ``path.alpha``, ``speed.points``)
are owned by :class:`~kfeditor.core.path.Path` and
:class:`~kfeditor.core.speed.SpeedCurve`; the fields here are the values
the :class:`~kfeditor.core.scene.Scene` holds beside them.  A field whose
validity depends on the curves (``speed.pins``) declares a ``cross_check``
run once the curves are built.
"""
from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from kfeditor.core import pins as pn
from kfeditor.core.defaults import DEFAULT_ANIMATION, LOOP_MODES
from kfeditor.core.speed_validity import invalid_segments

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene

MIN_FRAMES, MAX_FRAMES = 2, 10_000_000
MAX_FPS = 1000.0


def _num(x) -> str:
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e16 else repr(x)


@dataclass(frozen=True)
class Field:
    """One scene value.

    ``name``: the :class:`Scene` attribute; ``where``: ``(section, key)`` in
    the file; ``default``; ``check(value) -> value``: the API setter's
    validation (raises ``ValueError``), also applied to a file's value after
    the schema; ``read(JSON value)`` converts a schema-checked file value
    before ``check`` (``12.0`` frames is the integer 12); ``write(value) -> JSON value``; ``schema``: its JSON Schema;
    ``omit_default``: not written while equal to the default (so files
    without it stay readable by older readers); ``rows``: write a list one
    item per line; ``cross_check(scene, value)``: rules that need the
    curves, run by the scene's setter after ``check`` (raises
    ``ValueError``; may adjust the curves, as pins heal their distances).
    A file's cross-field rules are checked by
    :mod:`kfeditor.core.validation` with locations.
    """

    name: str
    where: tuple[str, str]
    default: Any
    check: Callable[[Any], Any]
    schema: dict
    write: Callable[[Any], Any] = lambda v: v
    read: Callable[[Any], Any] = lambda v: v
    omit_default: bool = False
    rows: bool = False
    cross_check: Callable | None = None
    doc: str = ""

    @property
    def location(self) -> str:
        return ".".join(self.where)


# -- checks ------------------------------------------------------------------------------


def check_frames(value: object) -> int:
    if isinstance(value, bool):
        raise ValueError(f"frames must be an integer, not {value!r}")
    try:
        n = operator.index(value)
    except TypeError:
        raise ValueError(f"frames must be an integer, not {value!r}") from None
    if not MIN_FRAMES <= n <= MAX_FRAMES:
        raise ValueError(f"frames must be in [{MIN_FRAMES}, {MAX_FRAMES}], not {n}")
    return int(n)


def check_fps(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"fps must be a number, not {value!r}")
    try:
        f = float(value)
    except OverflowError:
        raise ValueError(f"fps must be in (0, {_num(MAX_FPS)}], not {value!r}") from None
    if not (0.0 < f <= MAX_FPS):  # also refuses NaN
        raise ValueError(f"fps must be in (0, {_num(MAX_FPS)}], not {f!r}")
    return f


def check_loop(value: object) -> str:
    if value not in LOOP_MODES:
        raise ValueError(f"loop must be one of {', '.join(LOOP_MODES)}, not {value!r}")
    return str(value)


def check_pins(value: object) -> pn.Pins:
    """Types only (the index rules need the curves: :func:`pins_cross_check`)."""
    try:
        items = list(value)
    except TypeError:
        raise ValueError(f"pins must be a list of {{\"keyframe\": i, \"point\": j}}, not {value!r}") from None
    out = []
    for p in items:
        if isinstance(p, pn.Pin):
            out.append(p)
            continue
        if isinstance(p, dict):
            i, j = p.get("keyframe"), p.get("point")
        else:
            try:
                i, j = p
            except (TypeError, ValueError):
                raise ValueError(f"a pin is {{\"keyframe\": i, \"point\": j}}, not {p!r}") from None
        if any(isinstance(v, bool) for v in (i, j)):
            raise ValueError(f"a pin's keyframe and point are integers, not booleans: {p!r}")
        try:
            i, j = operator.index(i), operator.index(j)
        except TypeError:
            raise ValueError(f"a pin's keyframe and point are integers, not {p!r}") from None
        out.append(pn.Pin(int(i), int(j)))
    return pn.as_pins(out)


def pins_cross_check(scene: Scene, pins: pn.Pins) -> None:
    """Pins set through the API follow the file's rules: raise ``ValueError``
    unless they hold on this path and speed curve; then heal the pinned
    distances into the speed points."""
    if not pins:
        return
    probs = pn.structure_problems(pins, scene.path.n_points, scene.speed.n_points, scene.path.length,
                                  [f"pins[{k}]" for k in range(len(pins))])
    d = pn.pinned_distances(scene.path, pins) if not probs else None
    if not probs:
        probs = pn.equal_distance_problems(pins, d, [f"pins[{k}]" for k in range(len(pins))])
    if probs:
        raise ValueError(probs[0].format())
    S = pn.healed(scene.speed.points, pins, d, keep_within=pn.HEAL_TOLERANCE)
    bad = invalid_segments(S, pn.segments_of_points([p.point for p in pins], len(S)))
    if bad:
        raise ValueError(f"pins: the speed curve cannot hold them (segment from point {bad[0] + 1} "
                         f"would break monotonicity)")
    if not np.array_equal(S, scene.speed.points):
        scene.speed.assign_checked(S)


def _write_pins(pins: pn.Pins) -> list:
    return [p.to_json() for p in sorted(pins)]


FIELDS: tuple[Field, ...] = (
    Field("pins", ("speed", "pins"), (), check_pins,
          {"description": "Keyframes tied to times: the distance of speed point S[point] is always "
                          "that of path keyframe P[keyframe].",
           "type": "array",
           "items": {"type": "object",
                     "properties": {"keyframe": {"type": "integer"}, "point": {"type": "integer"}},
                     "required": ["keyframe", "point"], "additionalProperties": False}},
          write=_write_pins, read=pn.as_pins, omit_default=True, rows=True, cross_check=pins_cross_check,
          doc="pinned keyframes (kept while the path is reshaped)"),
    Field("frames", ("animation", "frames"), DEFAULT_ANIMATION["frames"], check_frames,
          {"type": "integer", "minimum": MIN_FRAMES, "maximum": MAX_FRAMES}, read=int,
          doc="frame k is at t = k / (frames - 1)"),
    Field("fps", ("animation", "fps"), float(DEFAULT_ANIMATION["fps"]), check_fps,
          {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_FPS}, write=float, read=float,
          doc="playback rate"),
    Field("loop", ("animation", "loop"), DEFAULT_ANIMATION["loop"], check_loop,
          {"enum": list(LOOP_MODES)}, doc="how playback wraps"),
)
