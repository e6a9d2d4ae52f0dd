"""The scene model: a path, a speed curve, the pins and the animation settings.

:class:`Scene` holds the curves (:class:`~kfeditor.core.path.Path`,
:class:`~kfeditor.core.speed.SpeedCurve`) and the values declared in
:mod:`kfeditor.core.fields` (``pins``, ``frames``, ``fps``, ``loop``), each an
attribute that validates what it is given.  Reading a file is
:mod:`kfeditor.core.jsonread`, checking it :mod:`kfeditor.core.validation`,
the file text :mod:`kfeditor.core.scene_json`, the motion trace
:mod:`kfeditor.core.trace`; edits that hold the pins are
:mod:`kfeditor.core.timed_edits`.  The file format: docs/scene-format.md.
"""
from __future__ import annotations

import copy as _copy
import os
from dataclasses import dataclass
from typing import Any, Iterator, TextIO

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core import timing
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.errors import Problem, SceneError
from kfeditor.core.fields import FIELDS, MAX_FPS, MAX_FRAMES, MIN_FRAMES, check_frames
from kfeditor.core.jsonread import (  # noqa: F401  (re-exported: the file limits)
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_REPORTED,
    _describe,
    display_name,
    parse_json_bytes,
    read_json_document,
)
from kfeditor.core.output import open_output
from kfeditor.core.path import Path
from kfeditor.core.speed import SpeedCurve
from kfeditor.core.validation import (  # noqa: F401  (re-exported)
    COORD_LIMIT,
    FORMAT,
    KNOWN_KEYS,
    VERSION,
    schema,
    validate_document,
)

__all__ = ["Scene", "SceneState", "load_scene", "MIN_FRAMES", "MAX_FRAMES", "MAX_FPS"]

TIME_TOLERANCE = 1e-9               #: times this far outside [0, 1] are clipped, further is an error


@dataclass(frozen=True)
class SceneState:
    """An immutable snapshot of everything the user can edit (undo, recovery):
    the curves' points and every declared field's value."""

    path_points: np.ndarray
    alpha: float
    speed_points: np.ndarray
    values: tuple


def _is_time_scalar(x) -> bool:
    return (isinstance(x, (int, float, np.integer, np.floating))
            and not isinstance(x, (bool, np.bool_)))


_NUMBER_TYPES = frozenset([int, float] + [np.dtype(c).type for c in "bhilqpBHILQPefdg"])


def _first_non_time(times):
    """The first value found in ``times`` (a scalar, nested lists/tuples, or
    an array) that is not a number -- a boolean, a string, None, a complex,
    any other object -- as ``(True, value)``, or ``(False, None)`` when all
    are numbers.  Numeric numpy arrays are accepted without looking at
    their items; a list of plain numbers costs one ``set(map(type, ...))``."""
    if isinstance(times, np.ndarray):
        if times.dtype.kind in "iuf":
            return False, None
        if times.dtype.kind != "O":
            return (True, times.reshape(-1)[0].item()) if times.size else (False, None)
        times = times.reshape(-1).tolist()
    elif not isinstance(times, (list, tuple)):
        return (False, None) if _is_time_scalar(times) else (True, times)
    stack = [times]
    while stack:
        seq = stack.pop()
        if set(map(type, seq)) <= _NUMBER_TYPES:
            continue
        for x in seq:
            if isinstance(x, (list, tuple)):
                stack.append(x)
            elif isinstance(x, np.ndarray):
                if x.dtype.kind not in "iuf":
                    stack.append(x.reshape(-1).tolist() if x.dtype.kind == "O" else x.reshape(-1)[:1].tolist())
            elif not _is_time_scalar(x):
                return True, x
    return False, None


def _field_property(f):
    def get(self):
        return self._values[f.name]

    def set(self, value):
        value = f.check(value)
        if f.cross_check is not None:
            f.cross_check(self, value)
        if self._values.get(f.name, _UNSET) != value:
            self._values[f.name] = value
            self._own_revision += 1

    return property(get, set, doc=f.doc)


_UNSET = object()


class Scene:
    """A path, a speed curve and the declared fields.

    ``path`` (:class:`Path`), ``speed`` (:class:`SpeedCurve`), ``pins``
    (tuple of :class:`~kfeditor.core.pins.Pin`, sorted by keyframe),
    ``frames`` (int in [2, 10_000_000]), ``fps`` (float in (0, 1000]),
    ``loop`` (one of ``LOOP_MODES``) and ``extra`` (dict of unknown top-level
    keys, written back on save).  Setting any attribute validates it
    (``ValueError``); pins are checked against the curves and their
    distances healed into the speed points.

    ``revision`` changes whenever the path, the speed curve or a field
    changes (edits of the curves included), so caches can compare it.
    """

    def __init__(self, path: Path | None = None, speed: SpeedCurve | None = None, *,
                 extra: dict | None = None, **values: Any):
        self._own_revision = 0
        self._revision = 0
        self._revision_key = None
        self._values: dict = {}
        self.path = path if path is not None else Path()
        self.speed = speed if speed is not None else SpeedCurve(DEFAULT_SPEED_POINTS)
        unknown = set(values) - {f.name for f in FIELDS}
        if unknown:
            raise TypeError(f"Scene() got unknown settings: {', '.join(sorted(unknown))}")
        for f in FIELDS:
            setattr(self, f.name, values.get(f.name, f.default))
        self.extra = dict(extra) if extra else {}

    # -- construction ------------------------------------------------------
    @classmethod
    def default(cls) -> "Scene":
        """The built-in demo scene (the editor's start-up scene)."""
        return cls(Path(DEFAULT_PATH_POINTS), SpeedCurve(DEMO_SPEED_POINTS))

    @classmethod
    def from_dict(cls, data: Any, source: str | None = None, *, _clean: bool | None = None) -> "Scene":
        """Build a scene from decoded JSON data, validating everything first.

        Raises :class:`SceneError` (a ``ValueError``) listing every problem,
        each with its JSON location; ``source`` (a file name) prefixes every
        line.  Tuples are accepted where arrays belong.
        """
        problems, parts = validate_document(data, clean=_clean)
        if problems:
            raise SceneError(problems, source=source)
        built: list[Problem] = []
        path = parts.get("path_object")
        try:
            if path is None:
                path = Path(parts["path"][0], alpha=parts["path"][1])
        except ValueError as exc:
            built.append(Problem("path", str(exc)))
        try:
            speed = SpeedCurve(parts["speed"])
        except ValueError as exc:
            built.append(Problem("speed.points", str(exc)))
        if built:
            raise SceneError(built, source=source)
        return cls(path, speed, extra=_copy.deepcopy(parts["extra"]), **{f.name: parts[f.name] for f in FIELDS})

    def to_dict(self) -> dict:
        """The scene as plain JSON data, keys in file order."""
        from kfeditor.core.scene_json import scene_dict
        return scene_dict(self)

    def to_json(self, ensure_ascii: bool = False) -> str:
        """The file text: indent 2, stable key order, one point (or pin) per line."""
        from kfeditor.core.scene_json import scene_text
        return scene_text(self, ensure_ascii=ensure_ascii)

    def save(self, filename: str | bytes | os.PathLike) -> None:
        """Write the scene to ``filename`` atomically: the complete file or
        nothing (a previous file stays intact on any failure)."""
        text = self.to_json()
        try:
            text.encode("utf-8")
        except UnicodeEncodeError:  # lone surrogates in extra strings: escape them
            text = self.to_json(ensure_ascii=True)
        with open_output(filename, "w", encoding="utf-8") as f:
            f.write(text)

    def copy(self) -> "Scene":
        """An independent deep copy."""
        return Scene(self.path.copy(), self.speed.copy(), extra=_copy.deepcopy(self.extra),
                     **{f.name: getattr(self, f.name) for f in FIELDS})

    def snapshot(self) -> SceneState:
        """Everything editable, immutable (undo steps, recovery)."""
        pp = np.array(self.path.points, dtype=np.float64)
        sp = np.array(self.speed.points, dtype=np.float64)
        pp.flags.writeable = False
        sp.flags.writeable = False
        return SceneState(pp, float(self.path.alpha), sp, tuple((f.name, getattr(self, f.name)) for f in FIELDS))

    def restore(self, state: SceneState) -> None:
        """Put ``state`` back in place (the scene object and its revision
        counters live on, so caches keyed on them stay right)."""
        r = self.path.set_points(state.path_points, alpha=state.alpha)
        if not r.ok:
            raise RuntimeError(f"could not restore the path: {r.reason}")
        self._values["pins"] = ()          # the old pins may not fit the restored curves
        r = self.speed.set_points(state.speed_points)
        if not r.ok:
            raise RuntimeError(f"could not restore the speed curve: {r.reason}")
        for name, value in state.values:
            setattr(self, name, value)
        self._own_revision += 1

    # -- the curves ------------------------------------------------------------
    @property
    def path(self) -> Path:
        return self._path

    @path.setter
    def path(self, value: Path):
        if not isinstance(value, Path):
            raise TypeError(f"scene.path must be a Path, not {type(value).__name__}")
        self._path = value
        self._own_revision += 1

    @property
    def speed(self) -> SpeedCurve:
        return self._speed

    @speed.setter
    def speed(self, value: SpeedCurve):
        if not isinstance(value, SpeedCurve):
            raise TypeError(f"scene.speed must be a SpeedCurve, not {type(value).__name__}")
        self._speed = value
        self._own_revision += 1

    @property
    def revision(self) -> int:
        """Monotonic counter; differs from every earlier value after any change
        of path, speed curve or a field."""
        key = (self._path.revision, self._speed.revision, self._own_revision)
        if key != self._revision_key:
            self._revision_key = key
            self._revision += 1
        return self._revision

    # -- evaluation ----------------------------------------------------------
    @property
    def path_length(self) -> float:
        """Exact arc length of the path in scene units (0 for empty / one keyframe)."""
        return float(self._path.length)

    @staticmethod
    def _times(times) -> np.ndarray:
        """``times`` as a flat float64 array in [0, 1]; values within
        ``TIME_TOLERANCE`` outside are clipped, others raise ``ValueError``.
        Only numbers are times: booleans, strings, ``None`` and other objects
        raise ``ValueError`` (as in scene files), and so does an integer too
        large for a float (``10**400``; not an ``OverflowError``)."""
        found, bad = _first_non_time(times)
        if found:
            raise ValueError(f"times must be numbers in [0, 1], not {_describe(bad)}")
        try:
            t = np.asarray(times, dtype=np.float64).reshape(-1)
        except OverflowError:
            raise ValueError("times must be in [0, 1], not an integer too large for a float") from None
        except (TypeError, ValueError):
            raise ValueError(f"times must be numbers in [0, 1], not {_describe(times)}") from None
        if t.size:
            lo, hi = t.min(), t.max()  # NaN propagates and fails the test below
            if not (lo >= -TIME_TOLERANCE and hi <= 1.0 + TIME_TOLERANCE):
                bad = t[~((t >= -TIME_TOLERANCE) & (t <= 1.0 + TIME_TOLERANCE))][0]
                raise ValueError(f"times must be finite and in [0, 1], got {float(bad)!r}")
            if lo < 0.0 or hi > 1.0:
                t = np.clip(t, 0.0, 1.0)
        return t

    def distance_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` normalized distance ``d`` in [0, 1] at normalized times
        ``times`` (any array-like in [0, 1], flattened)."""
        return self._speed.distance_at(self._times(times))

    def sample(self, times: ArrayLike) -> np.ndarray:
        """``(N, 2)`` positions at ``times``: the point at arc length
        ``distance_at(t) * path_length``.  NaN rows for an empty path; the
        keyframe itself for a one-keyframe path."""
        return self._path.position_at_distance(self.distance_at(times))

    def angle_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` heading in radians (``atan2`` of the tangent) at ``times``;
        0 for a one-keyframe path, NaN for an empty one."""
        return self._path.angle_at_distance(self.distance_at(times))

    def keyframe_times(self) -> np.ndarray:
        """``(K,)`` arrival time of every interpolated keyframe (docs/mathematics.md,
        "Keyframe times"): the first at 0, the last at 1, a pinned one at its
        pin's time exactly; empty for an empty path."""
        return timing.keyframe_times(self._path, self._speed, self.pins)

    def keyframe_distances(self) -> np.ndarray:
        """``(K,)`` normalized arc length of every interpolated keyframe."""
        return timing.keyframe_distances(self._path)

    def velocity_at(self, times: ArrayLike, frames: int | None = None, fps: float | None = None) -> np.ndarray:
        """``(N,)`` speed of the object in scene units per second at ``times``
        (``inf`` where the speed curve is vertical); ``frames`` and ``fps``
        default to the scene's."""
        n = self.frames if frames is None else check_frames(frames)
        return timing.velocity(self.path_length, self._speed, self._times(times), n,
                               self.fps if fps is None else float(fps))

    def frame_times(self, frames: int | None = None) -> np.ndarray:
        """``(N,)`` times of the frames: ``t = k / (N - 1)``, ``N = frames``
        or ``scene.frames``; the last is exactly 1."""
        n = self.frames if frames is None else check_frames(frames)
        return np.arange(n, dtype=np.float64) / (n - 1)

    # -- the trace (kfeditor.core.trace) ------------------------------------------
    def trace(self, frames: int | None = None) -> dict:
        """The motion trace (docs/trace.md) as a dict; for millions of frames use
        :meth:`write_trace`."""
        from kfeditor.core import trace
        return trace.trace(self, frames)

    def trace_chunks(self, frames: int | None = None, chunk: int = 65536) -> Iterator[tuple]:
        """Blocks of ``(k, t, d, xy, angle, velocity)`` arrays (:func:`kfeditor.core.trace.chunks`)."""
        from kfeditor.core import trace
        return trace.chunks(self, frames, chunk)

    def write_trace(self, out: TextIO, frames: int | None = None) -> None:
        """Write the trace JSON to the text stream ``out`` in blocks."""
        from kfeditor.core import trace
        trace.write_trace(self, out, frames)

    def __repr__(self) -> str:
        return (f"Scene({self._path.n_keyframes} keyframes, {self._speed.points.shape[0]} speed points, "
                f"{len(self.pins)} pins, frames={self.frames}, fps={self.fps!r}, loop={self.loop!r})")


for _f in FIELDS:
    setattr(Scene, _f.name, _field_property(_f))


def load_scene(filename: str | bytes | os.PathLike) -> Scene:
    """Load and validate a scene file; raises :class:`SceneError` (a
    ``ValueError``) naming the file and the JSON location of every problem."""
    doc, clean = read_json_document(filename)
    return Scene.from_dict(doc, source=display_name(filename), _clean=clean)
