"""One animated object of a scene: its path, speed curve and pins, and when
it moves on the scene's shared timeline (docs/scene-format.md, "Objects").

:class:`SceneObject` is the model of version 1's whole scene (path, speed
curve, pins) plus the object's declared fields ``name``, ``span``,
``visible`` and ``locked``.  The speed curve, pins, keyframe times and
velocity live in the object's *local* time ``tau``; the evaluation methods
here take *global* times ``t`` (the scene's timeline) and map them through
the span::

    tau = clamp((t - t_in) / (t_out - t_in), 0, 1)      t = (1 - tau) * t_in + tau * t_out

With the default span ``[0, 1]`` both maps are the identity bit for bit, so
a version 1 scene moves exactly as it did.

An object belongs to at most one :class:`~kfeditor.core.scene.model.Scene`, its
``timeline``: ``frames``, ``fps`` and ``loop`` are read from (and set on)
it, and a name must be unique in it.  A detached object (no timeline) uses
the default animation settings.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Iterator, Protocol

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_ANIMATION, DEFAULT_SPEED_POINTS
from kfeditor.core.jsonread import _describe
from kfeditor.core.scene import fields as fl
from kfeditor.core.scene.fields import Field, check_frames, fields_of, name_key
from kfeditor.core.timing import arrivals as timing
from kfeditor.core.timing.speed import SpeedCurve


class Timeline(Protocol):
    """What an object reads of the scene it belongs to."""

    frames: int
    fps: float
    loop: str
    _own_revision: int

    @property
    def objects(self) -> list: ...


__all__ = ["SceneObject", "ObjectState", "TIME_TOLERANCE", "as_times"]

TIME_TOLERANCE = 1e-9               #: times this far outside [0, 1] are clipped, further is an error
_uids = itertools.count(1)


@dataclass(frozen=True)
class ObjectState:
    """An immutable snapshot of one object (undo, recovery): its curves'
    points and every declared field's value; ``uid`` names the object
    instance it was taken from, so a restore can reuse it."""

    uid: int
    path_points: np.ndarray
    alpha: float
    speed_points: np.ndarray
    values: tuple


# -- times ------------------------------------------------------------------------------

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


def as_times(times: ArrayLike) -> np.ndarray:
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


def local_times(t: np.ndarray, span: tuple[float, float]) -> np.ndarray:
    """Global times ``t`` (in [0, 1]) to local times of an object moving
    during ``span``; the identity (the same array) for ``[0, 1]``."""
    a, b = span
    if a == 0.0 and b == 1.0:
        return t
    with np.errstate(over="ignore"):           # a span narrower than ~1e-300: the step is infinite
        return np.clip((t - a) / (b - a), 0.0, 1.0)


def global_times(tau: np.ndarray, span: tuple[float, float]) -> np.ndarray:
    """Local times ``tau`` to global times: ``(1 - tau) * t_in + tau * t_out``
    (exact at both ends); the identity for ``[0, 1]``."""
    a, b = span
    if a == 0.0 and b == 1.0:
        return tau
    return (1.0 - tau) * a + tau * b


class SceneObject:
    """An animated object: ``path`` (:class:`MotionPath`), ``speed``
    (:class:`SpeedCurve`), ``pins`` (tuple of :class:`~kfeditor.core.timing.pins.Pin`
    sorted by keyframe), and the declared fields ``name`` (str), ``span``
    (``(t_in, t_out)`` floats), ``visible`` and ``locked`` (bool).  Setting
    any attribute validates it (``ValueError``).

    ``revision`` changes whenever anything of the object changes, and when
    its timeline's animation settings change (frame dots depend on them).
    """

    name: Field[str] = fl.name_field()
    pins = fl.pins_field()
    span: Field[fl.Span] = fl.span_field()
    visible: Field[bool] = fl.visible_field()
    locked: Field[bool] = fl.locked_field()
    sprite = fl.sprite_field()
    orient = fl.orient_field()

    def __init__(self, name: str = "object", path: MotionPath | None = None, speed: SpeedCurve | None = None, *,
                 timeline: Timeline | None = None, **values: Any):
        self.uid = next(_uids)
        self._own_revision = 0
        self._revision = 0
        self._revision_key: tuple | None = None
        self._values: dict = {}
        self.timeline = timeline
        self.path = path if path is not None else MotionPath()
        self.speed = speed if speed is not None else SpeedCurve(DEFAULT_SPEED_POINTS)
        declared = {f.name for f in fields_of(SceneObject)}
        unknown = set(values) - declared
        if unknown:
            raise TypeError(f"SceneObject() got unknown settings: {', '.join(sorted(unknown))}")
        values["name"] = name
        for f in fields_of(SceneObject):
            setattr(self, f.name, values.get(f.name, f.default))

    # -- the shared timeline ---------------------------------------------------------------
    @property
    def frames(self) -> int:
        return self.timeline.frames if self.timeline is not None else int(DEFAULT_ANIMATION["frames"])

    @frames.setter
    def frames(self, value: int) -> None:
        if self.timeline is None:
            raise ValueError("a detached object has no timeline: set frames on its scene")
        self.timeline.frames = value

    @property
    def fps(self) -> float:
        return self.timeline.fps if self.timeline is not None else float(DEFAULT_ANIMATION["fps"])

    @fps.setter
    def fps(self, value: float) -> None:
        if self.timeline is None:
            raise ValueError("a detached object has no timeline: set fps on its scene")
        self.timeline.fps = value

    @property
    def loop(self) -> str:
        return self.timeline.loop if self.timeline is not None else str(DEFAULT_ANIMATION["loop"])

    @loop.setter
    def loop(self, value: str) -> None:
        if self.timeline is None:
            raise ValueError("a detached object has no timeline: set loop on its scene")
        self.timeline.loop = value

    # -- the curves ------------------------------------------------------------------------
    @property
    def path(self) -> MotionPath:
        return self._path

    @path.setter
    def path(self, value: MotionPath) -> None:
        if not isinstance(value, MotionPath):
            raise TypeError(f"path must be a Path, not {type(value).__name__}")
        self._path = value
        self._own_revision += 1

    @property
    def speed(self) -> SpeedCurve:
        return self._speed

    @speed.setter
    def speed(self, value: SpeedCurve) -> None:
        if not isinstance(value, SpeedCurve):
            raise TypeError(f"speed must be a SpeedCurve, not {type(value).__name__}")
        self._speed = value
        self._own_revision += 1

    @property
    def revision(self) -> int:
        """Monotonic counter; differs from every earlier value after any
        change of the object (or of its timeline's settings)."""
        tl = self.timeline._own_revision if self.timeline is not None else 0
        key = (self._path.revision, self._speed.revision, self._own_revision, tl)
        if key != self._revision_key:
            self._revision_key = key
            self._revision += 1
        return self._revision

    @property
    def key(self) -> str:
        """The name as compared for uniqueness (NFC)."""
        return name_key(self.name)

    # -- snapshots ---------------------------------------------------------------------------
    def snapshot(self) -> ObjectState:
        pp = np.array(self.path.points, dtype=np.float64)
        sp = np.array(self.speed.points, dtype=np.float64)
        pp.flags.writeable = False
        sp.flags.writeable = False
        return ObjectState(self.uid, pp, float(self.path.alpha), sp,
                           tuple((f.name, getattr(self, f.name)) for f in fields_of(SceneObject)))

    def restore(self, state: ObjectState) -> None:
        """Put ``state`` back in place (this object and its revision counters
        live on, so caches keyed on them stay right).  Names are not checked
        against the timeline here: the scene restores all its objects at once."""
        r = self.path.set_points(state.path_points, alpha=state.alpha)
        if not r.ok:
            raise RuntimeError(f"could not restore the path: {r.reason}")
        self._values["pins"] = ()          # the old pins may not fit the restored curves
        r = self.speed.set_points(state.speed_points)
        if not r.ok:
            raise RuntimeError(f"could not restore the speed curve: {r.reason}")
        timeline, self.timeline = self.timeline, None      # names are restored together
        try:
            for name, value in state.values:
                setattr(self, name, value)
        finally:
            self.timeline = timeline
        self._own_revision += 1

    def copy(self, name: str | None = None) -> "SceneObject":
        """An independent deep copy that reads the same timeline's settings
        but is not one of its objects (a trial edit's copy; adding it to a
        scene makes it that scene's)."""
        values = {f.name: getattr(self, f.name) for f in fields_of(SceneObject)}
        if name is not None:
            values["name"] = name
        copy = SceneObject(path=self.path.copy(), speed=self.speed.copy(), **values)
        copy.timeline = self.timeline
        return copy

    @property
    def member(self) -> bool:
        """Whether this object is one of its timeline's objects."""
        return self.timeline is not None and any(o is self for o in self.timeline.objects)

    def frame_times(self, frames: int | None = None) -> np.ndarray:
        """``(N,)`` global times of the timeline's frames (``t = k / (N - 1)``)."""
        n = self.frames if frames is None else check_frames(frames)
        return np.arange(n, dtype=np.float64) / (n - 1)

    # -- evaluation (global time) --------------------------------------------------------------
    @property
    def path_length(self) -> float:
        """Exact arc length of the path in scene units (0 for empty / one keyframe)."""
        return float(self._path.length)

    def local_time(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` local times of global ``times`` (clamped to the span)."""
        return local_times(as_times(times), self.span)

    def global_time(self, local: ArrayLike) -> np.ndarray:
        """``(N,)`` global times of local times ``local`` in [0, 1]."""
        return global_times(as_times(local), self.span)

    def distance_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` normalized distance in [0, 1] at global ``times``: 0
        before the span, 1 after it."""
        return self._speed.distance_at(self.local_time(times))

    def sample(self, times: ArrayLike) -> np.ndarray:
        """``(N, 2)`` positions at global ``times``: the point at arc length
        ``distance_at(t) * path_length``.  NaN rows for an empty path; the
        keyframe itself for a one-keyframe path."""
        return self._path.position_at_distance(self.distance_at(times))

    def angle_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` heading in radians at global ``times`` (docs/mathematics.md,
        "Headings"); 0 for a one-keyframe path, NaN for an empty one."""
        return self._path.angle_at_distance(self.distance_at(times))

    def keyframe_local_times(self) -> np.ndarray:
        """``(K,)`` arrival time of every interpolated keyframe in local time
        (docs/mathematics.md, "Keyframe times"): the first at 0, the last at
        1, a pinned one at its pin's time exactly; empty for an empty path."""
        return timing.keyframe_times(self._path, self._speed, self.pins)

    def keyframe_times(self) -> np.ndarray:
        """``(K,)`` global arrival time of every interpolated keyframe: the
        first at ``t_in``, the last at ``t_out``; empty for an empty path."""
        return global_times(self.keyframe_local_times(), self.span)

    def keyframe_distances(self) -> np.ndarray:
        """``(K,)`` normalized arc length of every interpolated keyframe."""
        return timing.keyframe_distances(self._path)

    def velocity_at(self, times: ArrayLike, frames: int | None = None, fps: float | None = None) -> np.ndarray:
        """``(N,)`` speed in scene units per second at global ``times``
        (``inf`` where the speed curve is vertical): inside the span the
        local velocity divided by the span's width, 0 outside it, the limit
        from inside at its ends.  ``frames`` and ``fps`` default to the
        timeline's."""
        n = self.frames if frames is None else check_frames(frames)
        f = self.fps if fps is None else fl.check_fps(fps)
        t = as_times(times)
        a, b = self.span
        tau = local_times(t, self.span)
        v = timing.velocity(self.path_length, self._speed, tau, n, f)
        if a == 0.0 and b == 1.0:
            return v
        with np.errstate(over="ignore"):       # too narrow a span: the speed is no float (inf, null in a trace)
            v = v / (b - a)
        v[(t < a) | (t > b)] = 0.0
        return v

    def trace_chunks(self, frames: int | None = None, chunk: int = 65536) -> Iterator[tuple]:
        """Yield ``(k, t, d, xy, angle, velocity)`` arrays for consecutive
        blocks of frames (``t`` global time; ``xy`` / ``angle`` / ``velocity``
        are None for an empty path): what the trace writes.  Outside its span
        the object waits at its path's ends with velocity 0.  Playback order
        keeps the speed curve's segment cursor warm."""
        n = self.frames if frames is None else check_frames(frames)
        path, speed = self._path, self._speed
        empty = path.n_points == 0
        length = self.path_length
        a, b = self.span
        whole = a == 0.0 and b == 1.0
        for start in range(0, n, chunk):
            k = np.arange(start, min(start + chunk, n))
            t = k.astype(np.float64) / (n - 1)
            tau = local_times(t, self.span)
            d, seg, u = speed.distance_and_locate(tau)      # one solve for distance and velocity
            if not np.isfinite(d).all():
                raise RuntimeError("non-finite distance evaluated")
            if empty:
                xy = angle = vel = None
            else:
                xy = path.position_at_distance(d)
                angle = path.angle_at_distance(d)
                if not (np.isfinite(xy).all() and np.isfinite(angle).all()):
                    raise RuntimeError("non-finite position or angle evaluated")
                vel = timing.velocity(length, speed, tau, n, self.fps, located=(seg, u))
                if not whole:
                    with np.errstate(over="ignore"):
                        vel = vel / (b - a)
                    vel[(t < a) | (t > b)] = 0.0
            yield k, t, d, xy, angle, vel

    def __repr__(self) -> str:
        a, b = self.span
        return (f"SceneObject({self.name!r}, {self._path.n_keyframes} keyframes, "
                f"{self._speed.points.shape[0]} speed points, {len(self.pins)} pins, "
                f"span=[{a!r}, {b!r}]{'' if self.visible else ', hidden'}{', locked' if self.locked else ''})")


def unique_name(wanted: str, taken: set[str]) -> str:
    """``wanted``, or ``"wanted 2"``, ``"wanted 3"``, ... (shortened to stay
    within the name limit) -- the first whose NFC key is not in ``taken``."""
    if name_key(wanted) not in taken:
        return wanted
    for n in itertools.count(2):
        tail = f" {n}"
        head = wanted[: fl.MAX_NAME_LENGTH - len(tail)].rstrip("".join(fl.WHITE_SPACE)) or "object"
        cand = head + tail
        if name_key(cand) not in taken:
            return cand
    raise AssertionError("unreachable")


