"""The scene model: a path, a speed curve, the pins and the animation settings.

:class:`Scene` holds the curves (:class:`~kfeditor.core.curves.path.MotionPath`,
:class:`~kfeditor.core.timing.speed.SpeedCurve`) and the values declared in
:mod:`kfeditor.core.scene.fields` (``pins``, ``frames``, ``fps``, ``loop``), each an
attribute that validates what it is given.  Reading a file is
:mod:`kfeditor.core.jsonread`, checking it :mod:`kfeditor.core.scene.validation`,
the file text :mod:`kfeditor.core.scene.scene_json`, the motion trace
:mod:`kfeditor.core.scene.trace`; edits that hold the pins are
:mod:`kfeditor.core.editing.timed_edits`.  The file format: docs/scene-format.md.
"""
from __future__ import annotations

import copy as _copy
import json
import os
import weakref
from dataclasses import dataclass
from typing import IO, Any, Iterable, Iterator, TextIO

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.edits import EditResult
from kfeditor.core.errors import Problem, SceneError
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
from kfeditor.core.scene import fields as fl
from kfeditor.core.scene import scene_json, trace
from kfeditor.core.scene.fields import (
    MAX_FPS,
    MAX_FRAMES,
    MIN_FRAMES,
    TimelineFields,
    check_frames,
    fields_of,
    name_key,
)
from kfeditor.core.scene.scene_object import ObjectState, SceneObject, as_times, unique_name
from kfeditor.core.scene.validation import (  # noqa: F401  (re-exported)
    COORD_LIMIT,
    FORMAT,
    KNOWN_KEYS,
    VERSION,
    schema,
    validate_document,
)
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.speed import SpeedCurve

__all__ = ["Scene", "SceneState", "SceneObject", "load_scene", "MIN_FRAMES", "MAX_FRAMES", "MAX_FPS",
           "MAX_OBJECTS"]

MAX_OBJECTS = 1000                  #: objects in one scene


@dataclass(frozen=True)
class SceneState:
    """An immutable snapshot of everything the user can edit (undo, recovery):
    every object's state, in drawing order, and the scene's declared fields."""

    objects: tuple[ObjectState, ...]
    values: tuple


def _locked(obj: SceneObject) -> EditResult:
    return EditResult.refused(f"{json.dumps(obj.name, ensure_ascii=False)} is locked: unlock it to change it")


class Scene(TimelineFields):
    """Animated objects on one shared timeline.

    ``objects`` (list of :class:`SceneObject`, drawing order: the first is
    drawn first), the declared timeline fields ``frames`` (int in [2,
    10_000_000]), ``fps`` (float in (0, 1000]) and ``loop`` (one of
    ``LOOP_MODES``), and ``extra`` (dict of unknown top-level keys, written
    back on save).  Setting a field validates it (``ValueError``).

    ``Scene(path, speed, pins=...)`` makes a scene of one object named
    ``"object"`` (version 1's model); ``Scene(objects=[...])`` one of those
    objects (each detached object is attached; names must be unique).  For a
    scene of exactly one object the version 1 names (``path``, ``speed``,
    ``pins``, ``path_length``, ``distance_at``, ``sample``, ``angle_at``,
    ``keyframe_times``, ``keyframe_distances``, ``velocity_at``) pass through
    to it, span applied; otherwise they raise ``ValueError`` naming
    :meth:`object`.

    ``revision`` changes whenever an object, the list of objects or a field
    changes, so caches can compare it.
    """

    def __init__(self, path: MotionPath | None = None, speed: SpeedCurve | None = None, *,
                 objects: Iterable[SceneObject] | None = None, extra: dict | None = None, **values: Any):
        self._own_revision = 0
        self._revision = 0
        self._revision_key: tuple | None = None
        self._values: dict = {}
        self._objects: list[SceneObject] = []
        # objects deleted from this scene, while something still holds them:
        # an undo brings the same instance back (caches keyed on it stay right)
        self._retired: weakref.WeakValueDictionary[int, SceneObject] = weakref.WeakValueDictionary()
        scene_names = {f.name for f in fields_of(Scene)}
        object_names = {f.name for f in fields_of(SceneObject)}
        unknown = set(values) - scene_names - object_names
        if unknown:
            raise TypeError(f"Scene() got unknown settings: {', '.join(sorted(unknown))}")
        for f in fields_of(Scene):
            setattr(self, f.name, values.get(f.name, f.default))
        if objects is not None:
            if path is not None or speed is not None or set(values) & object_names:
                raise TypeError("Scene(objects=...) takes no path, speed or object settings")
            taken: set[str] = set()
            for obj in objects:
                self._attach(obj, len(self._objects), taken)
        else:
            obj = SceneObject(path=path, speed=speed, **{k: v for k, v in values.items() if k in object_names})
            self._attach(obj, 0)
        self.extra = dict(extra) if extra else {}

    def _attach(self, obj: SceneObject, index: int, taken: set[str] | None = None) -> None:
        """Put a detached object into the list at ``index`` (its name checked;
        against ``taken``, the keys of the names so far, when given: a scene
        of many objects is then built in linear time)."""
        if not isinstance(obj, SceneObject):
            raise TypeError(f"objects are SceneObject, not {type(obj).__name__}")
        if obj.member:
            raise ValueError(f"object {obj.name!r} already belongs to a scene (add a copy)")
        if len(self._objects) >= MAX_OBJECTS:
            raise ValueError(f"a scene holds at most {MAX_OBJECTS} objects")
        if taken is None or obj.key in taken:
            fl.name_unique(_Probe(self), obj.name)       # (raises, saying where the name is taken)
        if taken is not None:
            taken.add(obj.key)
        obj.timeline = self
        self._objects.insert(index, obj)
        self._own_revision += 1

    # -- construction ------------------------------------------------------
    @classmethod
    def default(cls) -> "Scene":
        """The built-in demo scene (the editor's start-up scene)."""
        return cls(MotionPath(DEFAULT_PATH_POINTS), SpeedCurve(DEMO_SPEED_POINTS))

    @classmethod
    def from_dict(cls, data: Any, source: str | None = None, *, _clean: bool | None = None) -> "Scene":
        """Build a scene from decoded JSON data (version 1 or 2), validating
        everything first.

        Raises :class:`SceneError` (a ``ValueError``) listing every problem,
        each with its JSON location; ``source`` (a file name) prefixes every
        line.  Tuples are accepted where arrays belong.
        """
        problems, parts = validate_document(data, clean=_clean, scene_model=cls)
        if problems:
            raise SceneError(problems, source=source)
        built: list[Problem] = []
        objects = []
        for op in parts["objects"]:
            pre = op["prefix"]
            path = op.get("path_object")
            try:
                if path is None:
                    path = MotionPath(op["path"][0], alpha=op["path"][1])
            except ValueError as exc:
                built.append(Problem(pre + "path", str(exc)))
            try:
                speed = SpeedCurve.checked(op["speed"])      # validate_document checked it
            except ValueError as exc:
                built.append(Problem(pre + "speed.points", str(exc)))
            if not built:
                objects.append(SceneObject(path=path, speed=speed,
                                           **{f.name: op[f.name] for f in fields_of(SceneObject)}))
        if built:
            raise SceneError(built, source=source)
        # A document read from a file is ours: its unknown keys are kept as
        # they are (a copy of 25M values would double the memory).
        extra = parts["extra"] if _clean is not None else _copy.deepcopy(parts["extra"])
        scene = cls(objects=objects, extra=extra, **{f.name: parts[f.name] for f in fields_of(Scene)})
        scene.read_version = parts["version"]
        return scene

    #: the file version a scene was read from (2 for one made in memory)
    read_version: int = VERSION

    def to_dict(self) -> dict:
        """The scene as plain JSON data (version 2), keys in file order."""
        return scene_json.scene_dict(self)

    def to_json(self, ensure_ascii: bool = False) -> str:
        """The file text: indent 2, stable key order, one point (or pin) per line."""
        return scene_json.scene_text(self, ensure_ascii=ensure_ascii)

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
        scene = Scene(objects=[o.copy() for o in self._objects], extra=_copy.deepcopy(self.extra),
                      **{f.name: getattr(self, f.name) for f in fields_of(Scene)})
        scene.read_version = self.read_version
        return scene

    def snapshot(self) -> SceneState:
        """Everything editable, immutable (undo steps, recovery)."""
        return SceneState(tuple(o.snapshot() for o in self._objects),
                          tuple((f.name, getattr(self, f.name)) for f in fields_of(Scene)))

    def restore(self, state: SceneState) -> None:
        """Put ``state`` back in place.  The scene object lives on, and so does
        every object instance the state was taken from that is still here
        (matched by ``uid``), so caches keyed on them stay right."""
        by_uid = {o.uid: o for o in self._objects}
        for uid, gone in list(self._retired.items()):
            by_uid.setdefault(uid, gone)
        new = []
        for st in state.objects:
            obj = by_uid.pop(st.uid, None)
            if obj is None:
                obj = SceneObject()
                obj.uid = st.uid
            obj.timeline = None
            obj.restore(st)
            new.append(obj)
        for gone in by_uid.values():
            if gone.timeline is self:
                gone.timeline = None
                self._retired[gone.uid] = gone
        for obj in new:
            self._retired.pop(obj.uid, None)
            obj.timeline = self
        self._objects = new
        for name, value in state.values:
            setattr(self, name, value)
        self._own_revision += 1

    # -- the objects ---------------------------------------------------------------
    @property
    def objects(self) -> list[SceneObject]:
        """The objects in drawing order (a new list: change the scene through
        its methods)."""
        return list(self._objects)

    def object(self, name: str) -> SceneObject:
        """The object named ``name`` (compared after NFC normalization);
        ``KeyError`` listing the known names."""
        key = name_key(name) if isinstance(name, str) else None
        for obj in self._objects:
            if obj.key == key:
                return obj
        known = ", ".join(json.dumps(o.name, ensure_ascii=False) for o in self._objects) or "none"
        raise KeyError(f"no object named {json.dumps(name, ensure_ascii=False) if key else repr(name)} "
                       f"(objects: {known})")

    def index_of(self, obj: SceneObject) -> int:
        for k, o in enumerate(self._objects):
            if o is obj:
                return k
        raise ValueError(f"{obj!r} is not an object of this scene")

    def _only(self, what: str) -> SceneObject:
        if len(self._objects) == 1:
            return self._objects[0]
        names = ", ".join(json.dumps(o.name, ensure_ascii=False) for o in self._objects[:10])
        more = ", ..." if len(self._objects) > 10 else ""
        raise ValueError(f"scene.{what} needs a scene of exactly one object, and this one has "
                         f"{len(self._objects)}: use scene.object(name).{what}"
                         + (f" (objects: {names}{more})" if names else ""))

    def taken_names(self) -> set[str]:
        return {o.key for o in self._objects}

    def _index(self, index: int) -> int | EditResult:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            return EditResult.refused(f"an object index is an integer, not {index!r}")
        if not 0 <= index < len(self._objects):
            return EditResult.refused(f"no object {index} (the scene has {len(self._objects)})")
        return int(index)

    # -- edits of the object list (each one undo step in the editor) -------------------
    def add_object(self, obj: SceneObject | None = None, *, name: str | None = None,
                   index: int | None = None) -> EditResult:
        """Add ``obj`` (a detached object; default: an empty one) at ``index``
        (default: on top).  ``name`` (default: the object's own, or "object")
        is made unique ("NAME 2", ...) only when none was asked for; a taken
        or invalid asked-for name is refused.  ``result.index`` is where it went."""
        if len(self._objects) >= MAX_OBJECTS:
            return EditResult.refused(f"add refused: a scene holds at most {MAX_OBJECTS} objects")
        if obj is None:
            obj = SceneObject()
        elif obj.member:
            return EditResult.refused("add refused: the object belongs to a scene (add a copy)")
        if name is not None:
            why = fl.name_problem(name)
            if why:
                return EditResult.refused(f"add refused: {why}")
            if name_key(name) in self.taken_names():
                return EditResult.refused(f"add refused: {json.dumps(name, ensure_ascii=False)} is already "
                                          f"the name of objects[{self.index_of(self.object(name))}]")
        else:
            name = unique_name(obj.name, self.taken_names())
        at = len(self._objects) if index is None else max(0, min(int(index), len(self._objects)))
        obj.timeline = None                  # (a copy reading this timeline) the name is checked on attach
        obj.name = name
        self._attach(obj, at)
        return EditResult(True, f"added {json.dumps(name, ensure_ascii=False)}", at)

    def duplicate_object(self, index: int) -> EditResult:
        """A copy of object ``index`` just above it, named "NAME 2" (or the
        next free number).  Allowed on a locked object (the copy is locked too)."""
        i = self._index(index)
        if isinstance(i, EditResult):
            return i
        if len(self._objects) >= MAX_OBJECTS:
            return EditResult.refused(f"duplicate refused: a scene holds at most {MAX_OBJECTS} objects")
        src = self._objects[i]
        copy = src.copy(name=unique_name(src.name, self.taken_names()))
        self._attach(copy, i + 1)
        return EditResult(True, f"duplicated {json.dumps(src.name, ensure_ascii=False)} as "
                                f"{json.dumps(copy.name, ensure_ascii=False)}", i + 1)

    def _editable(self, index: int, locked_blocks: bool = True) -> tuple[int, SceneObject] | EditResult:
        """``(i, object)`` for an edit of object ``index``, or the refusal of
        a bad index (and, with ``locked_blocks``, of a locked object)."""
        i = self._index(index)
        if isinstance(i, EditResult):
            return i
        obj = self._objects[i]
        if locked_blocks and obj.locked:
            return _locked(obj)
        return i, obj

    def delete_object(self, index: int) -> EditResult:
        found = self._editable(index)
        if isinstance(found, EditResult):
            return found
        i, obj = found
        del self._objects[i]
        obj.timeline = None
        self._retired[obj.uid] = obj
        self._own_revision += 1
        return EditResult(True, f"deleted {json.dumps(obj.name, ensure_ascii=False)}", i)

    def rename_object(self, index: int, name: str) -> EditResult:
        found = self._editable(index)
        if isinstance(found, EditResult):
            return found
        i, obj = found
        if name == obj.name:
            return EditResult(True, "", i)
        try:
            obj.name = name
        except ValueError as exc:
            return EditResult.refused(f"rename refused: {exc}")
        self._own_revision += 1
        return EditResult(True, f"renamed to {json.dumps(name, ensure_ascii=False)}", i)

    def move_object(self, index: int, to: int) -> EditResult:
        """Move object ``index`` to position ``to`` in the drawing order."""
        i = self._index(index)
        if isinstance(i, EditResult):
            return i
        j = self._index(to)
        if isinstance(j, EditResult):
            return j
        obj = self._objects[i]
        if obj.locked:
            return _locked(obj)
        if i != j:
            self._objects.insert(j, self._objects.pop(i))
            self._own_revision += 1
        return EditResult(True, f"moved {json.dumps(obj.name, ensure_ascii=False)} to {j}", j)

    def _set_field(self, index: int, name: str, value: Any, what: str, locked_blocks: bool) -> EditResult:
        """Set one declared field of object ``index``: refused (nothing
        changed) for a bad index, a value the field refuses, or, when
        ``locked_blocks``, a locked object."""
        found = self._editable(index, locked_blocks)
        if isinstance(found, EditResult):
            return found
        i, obj = found
        try:
            setattr(obj, name, value)
        except ValueError as exc:
            return EditResult.refused(f"{what} refused: {exc}")
        return EditResult(True, "", i)

    def set_span(self, index: int, span: Any) -> EditResult:
        return self._set_field(index, "span", span, "span", locked_blocks=True)

    def set_visible(self, index: int, visible: bool) -> EditResult:
        """Hide or show an object (allowed while it is locked)."""
        return self._set_field(index, "visible", visible, "visibility", locked_blocks=False)

    def set_locked(self, index: int, locked: bool) -> EditResult:
        return self._set_field(index, "locked", locked, "lock", locked_blocks=False)

    # -- version 1's names, for a scene of one object ------------------------------
    @property
    def path(self) -> MotionPath:
        return self._only("path").path

    @path.setter
    def path(self, value: MotionPath) -> None:
        self._only("path").path = value

    @property
    def speed(self) -> SpeedCurve:
        return self._only("speed").speed

    @speed.setter
    def speed(self, value: SpeedCurve) -> None:
        self._only("speed").speed = value

    @property
    def pins(self) -> pn.Pins:
        return self._only("pins").pins

    @pins.setter
    def pins(self, value: Any) -> None:
        self._only("pins").pins = value

    @property
    def revision(self) -> int:
        """Monotonic counter; differs from every earlier value after any change
        of an object, the list of objects or a field."""
        key = (self._own_revision, tuple(o.revision for o in self._objects))
        if key != self._revision_key:
            self._revision_key = key
            self._revision += 1
        return self._revision

    # -- evaluation ----------------------------------------------------------
    @property
    def path_length(self) -> float:
        """The one object's exact arc length in scene units."""
        return self._only("path_length").path_length

    @staticmethod
    def _times(times) -> np.ndarray:
        return as_times(times)

    def distance_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` the one object's normalized distance at global ``times``."""
        return self._only("distance_at").distance_at(times)

    def sample(self, times: ArrayLike) -> np.ndarray:
        """``(N, 2)`` the one object's positions at global ``times``."""
        return self._only("sample").sample(times)

    def angle_at(self, times: ArrayLike) -> np.ndarray:
        """``(N,)`` the one object's heading in radians at global ``times``."""
        return self._only("angle_at").angle_at(times)

    def keyframe_times(self) -> np.ndarray:
        """``(K,)`` the one object's global keyframe arrival times."""
        return self._only("keyframe_times").keyframe_times()

    def keyframe_distances(self) -> np.ndarray:
        """``(K,)`` the one object's keyframe distances."""
        return self._only("keyframe_distances").keyframe_distances()

    def velocity_at(self, times: ArrayLike, frames: int | None = None, fps: float | None = None) -> np.ndarray:
        """``(N,)`` the one object's speed in scene units per second."""
        return self._only("velocity_at").velocity_at(times, frames, fps)

    def frame_times(self, frames: int | None = None) -> np.ndarray:
        """``(N,)`` times of the frames: ``t = k / (N - 1)``, ``N = frames``
        or ``scene.frames``; the last is exactly 1."""
        n = self.frames if frames is None else check_frames(frames)
        return np.arange(n, dtype=np.float64) / (n - 1)

    # -- the trace (kfeditor.core.scene.trace) ------------------------------------------
    def trace(self, frames: int | None = None, names: Iterable[str] | None = None) -> dict:
        """The motion trace (docs/trace.md) as a dict; for millions of frames use
        :meth:`write_trace`."""
        return trace.trace(self, frames, names)

    def trace_chunks(self, frames: int | None = None, chunk: int = 65536) -> Iterator[tuple]:
        """The one object's blocks of ``(k, t, d, xy, angle, velocity)`` arrays."""
        return self._only("trace_chunks").trace_chunks(frames, chunk)

    def write_trace(self, out: TextIO, frames: int | None = None, names: Iterable[str] | None = None) -> None:
        """Write the trace JSON to the text stream ``out`` in blocks."""
        trace.write_trace(self, out, frames, names)

    def __repr__(self) -> str:
        return (f"Scene({len(self._objects)} objects, frames={self.frames}, fps={self.fps!r}, "
                f"loop={self.loop!r})")


class _Probe:
    """Stands for a new object while its name is checked against a scene."""

    def __init__(self, scene: Scene):
        self.timeline = scene


def load_scene(filename: str | bytes | os.PathLike | IO) -> Scene:
    """Load and validate a scene file; raises :class:`SceneError` (a
    ``ValueError``) naming the file and the JSON location of every problem.
    ``filename`` is a file name (str, bytes, path-like) or an open stream
    (anything with ``read``, text or binary), which is read to its end
    (at most :data:`MAX_FILE_BYTES`); anything else is a SceneError too."""
    doc, clean = read_json_document(filename)
    return Scene.from_dict(doc, source=display_name(filename), _clean=clean)
