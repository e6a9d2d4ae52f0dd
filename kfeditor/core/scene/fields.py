"""The scene's fields, each declared once.

A :class:`Field` says where a value lives in the file, its default, how a
value set through the API is checked, how it is read from a validated file
and written back, and its JSON Schema.  Loading, saving, the published
schema (``kfeditor/data/scene.schema.json`` carries each field's schema:
``tools/update_schema.py`` writes them in and a test keeps the file so), API
setters and undo snapshots all read this list, so a new setting is one entry
here (see docs/architecture.md, "Adding a field").

The curves themselves (``path.points``, ``path.alpha``, ``speed.points``)
are owned by :class:`~kfeditor.core.curves.path.MotionPath` and
:class:`~kfeditor.core.timing.speed.SpeedCurve`; the fields here are the values
the :class:`~kfeditor.core.scene.model.Scene` holds beside them.  A field whose
validity depends on the curves (``speed.pins``) declares a ``cross_check``
run once the curves are built.
"""
from __future__ import annotations

import json
import operator
import unicodedata
from typing import Any, Callable, Generic, TypeVar, overload

import numpy as np

from kfeditor.core.defaults import DEFAULT_ANIMATION, LOOP_MODES
from kfeditor.core.jsonread import _describe
from kfeditor.core.scene import look
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.speed_validity import invalid_segments

T = TypeVar("T")

MIN_FRAMES, MAX_FRAMES = 2, 10_000_000
MAX_FPS = 1000.0


def _same(v: Any) -> Any:
    return v


def _num(x) -> str:
    x = float(x)
    return str(int(x)) if x.is_integer() and abs(x) < 1e16 else repr(x)


class Field(Generic[T]):
    """One declared value of a model class, a typed descriptor.

    Declared in the class body (``frames: Field[int] = Field(...)`` or just
    ``frames = Field(...)``, the type following ``check``'s return type), so
    ``scene.frames`` is an ``int`` to a type checker and every assignment
    goes through ``check``.  :func:`fields_of` gathers a class's fields in
    declaration order; loading, saving, validation, the published schema,
    undo snapshots and the editor's generic field widget all read them.

    ``where``: the key path inside the model's own JSON object (``("animation",
    "frames")`` for the scene, ``("span",)`` for an object); ``default``;
    ``check(value) -> value``: the setter's validation (raises
    ``ValueError``), also applied to a file's value after the schema;
    ``read(JSON value)`` converts a schema-checked file value before
    ``check`` (``12.0`` frames is the integer 12); ``write(value) -> JSON
    value``; ``schema``: its JSON Schema; ``omit_default``: not written while
    equal to the default; ``rows``: a list written one item per line;
    ``cross_check(owner, value)``: rules that need the curves, run by the
    setter after ``check`` (raises ``ValueError``; may adjust the curves, as
    pins heal their distances).  For the editor: ``label``, ``widget``
    (``"int"``, ``"float"``, ``"choice"``, ``"bool"``, ``"span"``), ``step``
    and ``tooltip``.  ``example`` and ``bad``: a valid non-default file value
    and one the field refuses, which the field tests run over every
    declared field (tests/core/test_fields.py).

    The owner keeps values in ``self._values`` and counts changes in
    ``self._own_revision``.
    """

    def __init__(self, where: tuple[str, ...], default: T, check: Callable[[Any], T], schema: dict, *,
                 write: Callable[[Any], Any] = _same, read: Callable[[Any], Any] = _same,
                 omit_default: bool = False, rows: bool = False, cross_check: Callable | None = None,
                 doc: str = "", label: str = "", widget: str = "", step: float | None = None,
                 tooltip: str = "", choices: tuple = (), example: Any = None, bad: Any = None):
        self.name = ""
        self.where = tuple(where)
        self.default = default
        self.check = check
        self.schema = schema
        self.write = write
        self.read = read
        self.omit_default = omit_default
        self.rows = rows
        self.cross_check = cross_check
        self.doc = doc
        self.__doc__ = doc
        self.label = label
        self.widget = widget
        self.step = step
        self.tooltip = tooltip
        self.choices = tuple(choices)
        self.example = example          # a valid file value other than the default (for the tests)
        self.bad = bad                  # a file value the field refuses (for the tests)

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name
        _FIELDS.clear()                 # a field declared (or added) anew: gather again

    @overload
    def __get__(self, obj: None, owner: type | None = None) -> "Field[T]": ...
    @overload
    def __get__(self, obj: object, owner: type | None = None) -> T: ...

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        return obj._values[self.name]

    def __set__(self, obj: Any, value: T) -> None:
        value = self.check(value)
        if self.cross_check is not None:
            self.cross_check(obj, value)
        if obj._values.get(self.name, _UNSET) != value:
            obj._values[self.name] = value
            obj._own_revision += 1

    @property
    def location(self) -> str:
        return ".".join(self.where)

    def __repr__(self) -> str:
        return f"Field({self.name!r}, where={self.location!r})"


_UNSET = object()


_FIELDS: dict[type, tuple[Field, ...]] = {}


def fields_of(cls: type) -> tuple[Field, ...]:
    """Every :class:`Field` declared on ``cls`` (and its bases), in
    declaration order, bases first.  Remembered per class (fields are
    declared in class bodies; loading a scene asks several times an object)."""
    hit = _FIELDS.get(cls)
    if hit is not None:
        return hit
    seen: dict[str, Field] = {}
    for klass in reversed(cls.__mro__):
        for name, value in vars(klass).items():
            if isinstance(value, Field):
                seen[name] = value
    out = tuple(seen.values())
    _FIELDS[cls] = out
    return out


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


def pins_cross_check(scene: Any, pins: pn.Pins) -> None:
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


# -- object fields (version 2: docs/scene-format.md, "Objects") --------------------------

MAX_NAME_LENGTH = 64
#: Unicode White_Space (a name may not start or end with one)
WHITE_SPACE = frozenset("\t\n\v\f\r \x85\xa0\u1680\u2000\u2001\u2002\u2003\u2004\u2005\u2006"
                        "\u2007\u2008\u2009\u200a\u2028\u2029\u202f\u205f\u3000")


def name_problem(value: object) -> str | None:
    """Why ``value`` cannot be an object's name, or None (docs/scene-format.md)."""
    if not isinstance(value, str):
        return f"a name must be a string, not {value!r}"
    n = len(value)
    if not 1 <= n <= MAX_NAME_LENGTH:
        return f"a name has 1 to {MAX_NAME_LENGTH} characters, not {n}"
    # printable ASCII holds no Cc, Cf or Cs character: only the ends to look at
    for k, ch in enumerate(() if value.isascii() and value.isprintable() else value):
        cat = unicodedata.category(ch)
        if cat in ("Cc", "Cf"):
            return f"a name may not hold control or format characters (U+{ord(ch):04X} at {k})"
        if cat == "Cs":
            return f"a name may not hold a lone surrogate (U+{ord(ch):04X} at {k})"
    if value[0] in WHITE_SPACE or value[-1] in WHITE_SPACE:
        return "a name may not start or end with white space"
    return None


def name_key(name: str) -> str:
    """The key names are compared by (unique after NFC normalization)."""
    return unicodedata.normalize("NFC", name)


def check_name(value: object) -> str:
    why = name_problem(value)
    if why:
        raise ValueError(why)
    return str(value)


class Span(tuple):
    """An object's ``(t_in, t_out)``: a tuple of two floats that also
    compares equal to a list of the same numbers (as the file writes it)."""

    __slots__ = ()

    def __new__(cls, t_in: float, t_out: float) -> "Span":
        return super().__new__(cls, (float(t_in), float(t_out)))

    @property
    def t_in(self) -> float:
        return self[0]

    @property
    def t_out(self) -> float:
        return self[1]

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (list, tuple)):
            return tuple(self) == tuple(other)
        return NotImplemented

    def __ne__(self, other: object) -> bool:
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    __hash__ = tuple.__hash__

    def __repr__(self) -> str:
        return f"({self[0]!r}, {self[1]!r})"


def _json_text(value: object) -> str:
    try:
        return json.dumps(list(value) if isinstance(value, tuple) else value)   # type: ignore[arg-type]
    except (TypeError, ValueError):
        return repr(value)


def check_span(value: object) -> Span:
    try:
        a, b = value  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ValueError(f"a span must be [t_in, t_out] (2 numbers), not {_json_text(value)}") from None
    for v in (a, b):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ValueError(f"a span must be [t_in, t_out] (2 numbers), not {_json_text(value)}")
    try:
        a, b = float(a), float(b)
    except OverflowError:
        raise ValueError(f"a span needs 0 <= t_in < t_out <= 1, not {_json_text(value)}") from None
    if not (0.0 <= a < b <= 1.0):      # also refuses NaN
        raise ValueError(f"a span needs 0 <= t_in < t_out <= 1, not [{_num(a)}, {_num(b)}]")
    return Span(a, b)


def _check_bool(what: str) -> Callable[[Any], bool]:
    def check(value: object) -> bool:
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"{what} must be a boolean (true or false), not {_json_text(value)}")
        return bool(value)
    check.__name__ = f"check_{what}"
    return check


check_visible = _check_bool("visible")
check_locked = _check_bool("locked")


def _write_span(span: tuple[float, float]) -> list:
    return [float(span[0]), float(span[1])]


def _write_pins(pins: pn.Pins) -> list:
    return [p.to_json() for p in sorted(pins)]


_PINS_SCHEMA = {
    "description": "Keyframes tied to times: the distance of speed point S[point] is always "
                   "that of path keyframe P[keyframe].",
    "type": "array",
    "items": {"type": "object",
              "properties": {"keyframe": {"type": "integer"}, "point": {"type": "integer"}},
              "required": ["keyframe", "point"], "additionalProperties": False}}


def pins_field() -> Field[pn.Pins]:
    """An object's ``speed.pins``."""
    return Field(("speed", "pins"), (), check_pins, _PINS_SCHEMA,
                 write=_write_pins, read=pn.as_pins, omit_default=True, rows=True, cross_check=pins_cross_check,
                 doc="pinned keyframes (kept while the path is reshaped)",
                 example=[{"keyframe": 2, "point": 2}], bad=[{"keyframe": 1, "point": 2}])


def name_unique(owner: Any, name: str) -> None:
    """An object's name is unique in its scene (``owner.timeline``) after NFC."""
    timeline = getattr(owner, "timeline", None)
    if timeline is None:
        return
    key = name_key(name)
    for k, other in enumerate(timeline.objects):
        if other is not owner and name_key(other.name) == key:
            raise ValueError(f"{json.dumps(name, ensure_ascii=False)} is already the name of objects[{k}]")


def name_field() -> Field[str]:
    return Field(("name",), "object", check_name,
                 {"type": "string", "minLength": 1, "maxLength": MAX_NAME_LENGTH},
                 cross_check=name_unique,
                 doc="the object's name: unique in its scene (after NFC normalization)",
                 label="Name", widget="text", example="ball", bad=" ball")


def span_field() -> Field[Span]:
    return Field(("span",), Span(0.0, 1.0), check_span,
                 {"description": "[t_in, t_out] in normalized global time, 0 <= t_in < t_out <= 1",
                  "type": "array", "prefixItems": [{"type": "number", "minimum": 0, "maximum": 1},
                                                   {"type": "number", "minimum": 0, "maximum": 1}],
                  "minItems": 2, "maxItems": 2},
                 write=_write_span, omit_default=True,
                 doc="when the object moves (global time)", label="Span", widget="span", step=0.01,
                 tooltip="the object moves from t_in to t_out and waits at its path's ends outside",
                 example=[0.25, 0.75], bad=[0.75, 0.25])


def visible_field() -> Field[bool]:
    return Field(("visible",), True, check_visible, {"type": "boolean"}, omit_default=True,
                 doc="drawn by render and export", label="Visible", widget="bool", example=False, bad=0)


def locked_field() -> Field[bool]:
    return Field(("locked",), False, check_locked, {"type": "boolean"}, omit_default=True,
                 doc="the editor refuses every change", label="Locked", widget="bool", example=True, bad="yes")


def check_sprite(value: object) -> "look.Sprite":
    """A :class:`~kfeditor.core.scene.look.Sprite`, or its JSON form (a dict), as a Sprite."""
    if isinstance(value, look.Sprite):
        return value
    if isinstance(value, dict):
        return look.sprite_from_json(value)
    raise ValueError(f"a sprite is a kfeditor.core.scene.look.Sprite or its JSON object, not {_describe(value)}")


def check_orient(value: object) -> "look.Orient":
    """An :class:`~kfeditor.core.scene.look.Orient`, or its JSON form (a dict), as an Orient."""
    if isinstance(value, look.Orient):
        return value
    if isinstance(value, dict):
        return look.orient_from_json(value)
    raise ValueError(f"an orient is a kfeditor.core.scene.look.Orient or its JSON object, not {_describe(value)}")


def _read_look(parse: Callable, problems: Callable, default: Any) -> Callable[[Any], Any]:
    """A file value to a Sprite / Orient.  A value breaking a rule reads as
    the default: validation reports its problems, each at its own key
    (``objects[2].sprite.color``), with the object's other rules."""
    def read(value: Any) -> Any:
        return default if problems(value, "") else parse(value)
    return read


def sprite_field() -> Field["look.Sprite"]:
    return Field(("sprite",), look.DEFAULT_SPRITE, check_sprite, look.SPRITE_SCHEMA,
                 write=look.sprite_to_json, read=_read_look(look.sprite_from_json, look.sprite_problems,
                                                            look.DEFAULT_SPRITE),
                 omit_default=True, doc="what the object is drawn as (kfeditor.core.scene.look.Sprite)",
                 label="Sprite", widget="sprite",
                 example={"kind": "circle", "size": 20.0, "color": "#e03030"}, bad="circle")


def orient_field() -> Field["look.Orient"]:
    return Field(("orient",), look.DEFAULT_ORIENT, check_orient, look.ORIENT_SCHEMA,
                 write=look.orient_to_json, read=_read_look(look.orient_from_json, look.orient_problems,
                                                            look.DEFAULT_ORIENT),
                 omit_default=True, doc="how the sprite turns along the path (kfeditor.core.scene.look.Orient)",
                 label="Orientation", widget="orient",
                 example={"along_path": True, "upright": False, "offset": 30.0}, bad="upright")


# -- scene fields (the shared timeline) ---------------------------------------------------

def frames_field() -> Field[int]:
    return Field(("animation", "frames"), DEFAULT_ANIMATION["frames"], check_frames,
                 {"type": "integer", "minimum": MIN_FRAMES, "maximum": MAX_FRAMES}, read=int,
                 doc="frame k is at t = k / (frames - 1)", label="Frames", widget="int", step=1,
                 tooltip="frames per timeline, frame k at t = k / (frames - 1) (applied on Enter): "
                         "fewer frames, faster motion",
                 example=48, bad=1)


def fps_field() -> Field[float]:
    return Field(("animation", "fps"), float(DEFAULT_ANIMATION["fps"]), check_fps,
                 {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_FPS}, write=float, read=float,
                 doc="playback rate", label="fps", widget="float", step=1.0,
                 tooltip="frames per second (applied on Enter); pins keep their share of the timeline",
                 example=24.0, bad=0)


def loop_field() -> Field[str]:
    return Field(("animation", "loop"), DEFAULT_ANIMATION["loop"], check_loop,
                 {"enum": list(LOOP_MODES)}, doc="how playback wraps", label="Loop", widget="choice",
                 choices=tuple(LOOP_MODES), example="pingpong", bad="bounce")


class TimelineFields:
    """The shared timeline's declared fields (``frames``, ``fps``,
    ``loop``), a base of :class:`~kfeditor.core.scene.model.Scene` and of the
    playback clock's stand-alone :class:`~kfeditor.core.scene.playback.Timeline`,
    so both check them alike.  Keeps values in ``_values``."""

    frames: Field[int] = frames_field()
    fps: Field[float] = fps_field()
    loop: Field[str] = loop_field()

    _values: dict
    _own_revision: int


def schema_slot(schema: dict, owner: str, field: Field) -> tuple[dict, str]:
    """Where ``field`` of the model class named ``owner`` (``"Scene"`` or
    ``"SceneObject"``; another model's fields sit like an object's) lives in
    the published schema: ``(properties dict, key)``.  A field in a section
    (``("animation", "frames")``, ``("speed", "pins")``) goes into that
    section's shared definition; an object's own key into ``$defs.object``."""
    defs = schema["$defs"]
    if len(field.where) > 1:
        return defs[field.where[0]]["properties"], field.where[-1]
    if owner == "Scene":
        return defs["v2"]["properties"], field.where[0]
    return defs["object"]["properties"], field.where[0]
