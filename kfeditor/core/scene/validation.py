"""Scene validation: a decoded document to checked parts, or every problem.

Two layers, each reporting ``Problem(location, message)`` with a JSON
location such as ``speed.points[3]`` or ``speed.pins[0].keyframe``:

1. structure: the published JSON Schema (``kfeditor/data/scene.schema.json``,
   Draft 2020-12; the long point lists are checked by numpy instead of
   per item);
2. semantics the schema cannot say: the speed curve is monotonic,
   ``S[1] == (0, 0)``, ``S[m-2] == (1, 1)``, and the pins' rules
   (:mod:`kfeditor.core.timing.pins`), checked on the curve with every pinned
   distance held.

Nothing here builds a :class:`~kfeditor.core.scene.model.Scene`; it returns the
values one is built from.
"""
from __future__ import annotations

import itertools
import json
import re
from typing import Any

import numpy as np

from kfeditor import data as _data
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.curves.point_input import COORD_LIMIT
from kfeditor.core.defaults import DEFAULT_SPEED_POINTS
from kfeditor.core.errors import Problem
from kfeditor.core.jsonread import (
    MAX_DEPTH,
    MAX_REPORTED,
    _describe,
    _limit,
    _num,
    _scan_values,
    _without_refused_numbers,
    format_location,
    plain_json,
)
from kfeditor.core.scene import look
from kfeditor.core.scene.fields import TimelineFields, fields_of, name_key, name_problem, schema_slot
from kfeditor.core.scene.scene_object import SceneObject
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.speed_validity import problems as speed_problems
from kfeditor.core.timing.speed_validity import surely_valid

FORMAT = "kfeditor-scene"
VERSION = 2                         #: the version kfeditor writes
READS = (1, 2)                      #: the versions it reads
KNOWN_KEYS = ("format", "version", "animation", "objects")          #: version 2's top-level keys
V1_KEYS = ("format", "version", "path", "speed", "animation")       #: version 1's
OBJECT_KEYS = ("name", "path", "speed", "span", "visible", "locked")

_SCHEMA_FILE = "scene.schema.json"
_validators: dict = {}
_point_validator = None

def schema() -> dict:
    """The published JSON Schema (draft 2020-12) of the scene file, as a dict."""
    return json.loads(_data.read_text(_SCHEMA_FILE))   # missing: DataFileError, naming it


def generated_schema(scene_model: type = TimelineFields, object_model: type = SceneObject) -> dict:
    """The published schema with every declared field's own schema put in
    its place (:func:`~kfeditor.core.scene.fields.schema_slot`): what kfeditor
    validates with, so declaring a field is all a new key needs.  The file
    ``kfeditor/data/scene.schema.json`` is this, written by
    ``tools/update_schema.py`` (a test keeps the two equal)."""
    doc = schema()
    for owner, slot in ((scene_model, "Scene"), (object_model, "SceneObject")):
        for f in fields_of(owner):
            holder, key = schema_slot(doc, slot, f)
            holder[key] = f.schema
    return doc


def _get_validator(name: str = "v2", models: tuple[type, type] = (TimelineFields, SceneObject)):
    """The validator of one ``$defs`` entry of the generated schema (``v1``,
    ``v2``: a whole document of that version; ``point``) for the declared
    fields of ``models`` (the scene's and the object's classes)."""
    global _point_validator
    if models not in _validators:
        from jsonschema import Draft202012Validator, validators

        # Tuples are arrays too (Scene.from_dict on Python data).
        checker = Draft202012Validator.TYPE_CHECKER.redefine(
            "array", lambda _checker, x: isinstance(x, (list, tuple)))
        cls = validators.extend(Draft202012Validator, type_checker=checker)
        root = generated_schema(*models)
        _validators[models] = {key: cls({"$defs": root["$defs"], "$ref": f"#/$defs/{key}"})
                               for key in ("v1", "v2", "point", "object")}
        _point_validator = _validators[models]["point"]
    return _validators[models][name]


_TYPE_NAMES = {"number": "a number", "integer": "an integer", "object": "an object",
               "array": "an array", "string": "a string", "boolean": "a boolean", "null": "null"}

_SHAPE_HINTS = {
    (): 'an object like {"name": "ball", "path": {...}, "speed": {...}}',
    ("objects",): 'an array of objects like {"name": "ball", "path": {...}, "speed": {...}}',
    ("span",): "an array [t_in, t_out]",
    ("path",): 'an object like {"alpha": 0.0, "points": [[x, y], ...]}',
    ("speed",): 'an object like {"points": [[time, distance], ...]}',
    ("animation",): 'an object like {"frames": 120, "fps": 60, "loop": "loop"}',
}


def _range_text(sch: dict) -> str:
    lo = sch.get("minimum", sch.get("exclusiveMinimum"))
    hi = sch.get("maximum", sch.get("exclusiveMaximum"))
    left = "(" if "exclusiveMinimum" in sch else "["
    right = ")" if "exclusiveMaximum" in sch else "]"
    if lo is not None and hi is not None:
        return f"in {left}{_num(lo)}, {_num(hi)}{right}"
    if lo is not None:
        return f"{'>' if left == '(' else '>='} {_num(lo)}"
    return f"{'<' if right == ')' else '<='} {_num(hi)}"


def _schema_problem(err, prefix=()) -> Problem:
    """One jsonschema ValidationError as our Problem (plain words, our location)."""
    parts = tuple(prefix) + tuple(err.absolute_path)
    loc = format_location(parts)
    kind, inst, sch = err.validator, err.instance, err.schema
    # inside an object, the same hints as at version 1's top level
    rel = parts[2:] if len(parts) >= 2 and parts[0] == "objects" and isinstance(parts[1], int) else parts
    if kind == "type":
        want = err.validator_value
        want = [want] if isinstance(want, str) else list(want)
        want_text = " or ".join(_TYPE_NAMES.get(w, w) for w in want)
        if rel in _SHAPE_HINTS and (rel != () or parts != ()):
            want_text = _SHAPE_HINTS[rel]
        if want == ["integer"] and isinstance(inst, float):
            return Problem(loc, f"must be an integer, not {inst!r}")
        if not parts:
            return Problem(loc, f"the top level must be a JSON object (a kfeditor scene), not {_describe(inst)}")
        return Problem(loc, f"must be {want_text}, not {_describe(inst)}")
    if kind == "required":
        missing = [k for k in err.validator_value if k not in inst]
        if "format" in missing and not parts:
            return Problem(loc, f'missing "format": not a kfeditor scene file (expected "format": "{FORMAT}")')
        return Problem(loc, "missing required key " + ", ".join(json.dumps(k) for k in missing))
    if kind == "const" and parts == ("format",):
        return Problem(loc, f"must be \"{FORMAT}\", not {_describe(inst)}: not a kfeditor scene file")
    if kind == "const" and parts == ("version",):
        if isinstance(inst, (int, float)) and not isinstance(inst, bool) and inst > VERSION:
            return Problem(loc, f"this file was written by a newer kfeditor (version {_num(inst)}); "
                                f"this kfeditor reads versions {READS[0]} and {READS[1]}")
        return Problem(loc, f"unsupported version {_describe(inst)} "
                            f"(this kfeditor reads versions {READS[0]} and {READS[1]})")
    if kind == "enum":
        allowed = ", ".join(json.dumps(v) for v in err.validator_value)
        what = "loop mode" if parts[-1:] == ("loop",) else "value"
        shown = json.dumps(inst) if isinstance(inst, str) and len(inst) <= 40 else _describe(inst)
        return Problem(loc, f"unknown {what} {shown} (allowed: {allowed})")
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        what = "must be an integer" if parts == ("animation", "frames") else "must be"
        if len(rel) >= 3 and rel[-3] == "points" and isinstance(parts[-1], int):
            what = "coordinate must be"
        return Problem(loc, f"{what} {_range_text(sch)}, not {_describe(inst)}")
    if kind in ("minItems", "maxItems") and rel == ("span",):
        return Problem(loc, f"a span is [t_in, t_out] (2 numbers), not {_describe(inst)}")
    if kind == "maxItems" and parts == ("objects",):
        return Problem(loc, f"a scene holds at most {err.validator_value} objects, not {len(inst)}")
    if kind in ("minItems", "maxItems") and "prefixItems" in sch:
        return Problem(loc, f"a point must be [x, y] (2 numbers), not {_describe(inst)}")
    if kind == "minItems" and rel == ("speed", "points"):
        return Problem(loc, f"a speed curve needs at least {err.validator_value} control points "
                            f"(virtual, (0, 0), ..., (1, 1), virtual), got {len(inst)}")
    if kind == "not" and rel == ("path", "points"):
        return Problem(loc, f"a path has 0 control points (empty) or at least 3 (the first and last are "
                            f"virtual keyframes), got {len(inst)}")
    if kind == "additionalProperties":
        allowed = sorted(sch.get("properties", {}))
        extra = [k for k in inst if k not in sch.get("properties", {})]
        return Problem(loc, f"unknown key{'s' if len(extra) > 1 else ''} "
                            + ", ".join(json.dumps(k) for k in extra)
                            + f" (allowed here: {', '.join(allowed)}; keep other data in a top-level key)")
    msg = err.message if len(err.message) <= 200 else err.message[:197] + "..."
    return Problem(loc, msg)


def _plain_number(x) -> bool:
    return type(x) is float or (type(x) is int and -1e300 < x < 1e300)


def _plain_point(p) -> bool:
    return type(p) in (list, tuple) and len(p) == 2 and _plain_number(p[0]) and _plain_number(p[1])


def _all_plain_points(value) -> bool:
    """Whether every item is a plain point (:func:`_plain_point`), decided in
    a few passes at C speed (10M points: no Python call per point)."""
    if not set(map(type, value)) <= {list, tuple} or not set(map(len, value)) <= {2}:
        return False
    types = set(map(type, itertools.chain.from_iterable(value)))
    if not types <= {int, float}:
        return False
    # (a float beyond 1e300 is plain too: the slow check tells the two apart)
    return int not in types or (-1e300 < min(itertools.chain.from_iterable(value))
                                and max(itertools.chain.from_iterable(value)) < 1e300)


def _split_points(value):
    """Check a point list without jsonschema's per-item cost (a 100k-point
    path would take seconds).  Returns ``(arr, index, bad)``: the plain
    ``[x, y]`` number pairs as ``(k, 2)`` float64 with their indices, and the
    indices of the other items, which the point schema then explains."""
    bad = [] if _all_plain_points(value) else [i for i, p in enumerate(value) if not _plain_point(p)]
    if not bad:
        index = np.arange(len(value))
        # every item is [x, y] of numbers: fromiter, without np.array's
        # shape discovery per item (10M points: 0.3 s, not 2.5 s)
        arr = np.fromiter(itertools.chain.from_iterable(value), dtype=np.float64,
                          count=2 * len(value)).reshape(-1, 2)
    else:
        bad_set = set(bad)
        index = np.array([i for i in range(len(value)) if i not in bad_set], dtype=np.intp)
        arr = np.array([value[i] for i in index], dtype=np.float64).reshape(-1, 2)
    return arr, index, bad


def _range_problems(arr, index, prefix, problems):
    if not arr.size or (arr.min() >= -COORD_LIMIT and arr.max() <= COORD_LIMIT):
        return                                  # (NaN and inf fall through to the search below)
    bad = np.argwhere(np.abs(arr) > COORD_LIMIT)
    for r, j in bad[: MAX_REPORTED + 1]:
        i = index[r]
        problems.append(Problem(f"{prefix}[{i}][{j}]",
                                f"coordinate must be in [{_num(-COORD_LIMIT)}, {_num(COORD_LIMIT)}], "
                                f"not {float(arr[r, j])!r}"))


def _sort_key(problem: Problem):
    loc = problem.location
    if not loc:
        return (-1, "", ())
    head = re.match(r"[A-Za-z_][A-Za-z0-9_-]*", loc)
    order = V1_KEYS + ("objects",)
    rank = order.index(head.group()) if head and head.group() in order else len(order)
    nums = tuple(int(n) for n in re.findall(r"\[(\d+)\]", loc))
    return (rank, nums[:1] if loc.startswith("objects[") else (), re.sub(r"\[\d+\]", "[]", loc), nums)


_SECTION = re.compile(r"(objects\[\d+\]\.)?([A-Za-z_][A-Za-z0-9_-]*)?")


def _section(problem: Problem) -> str:
    """The part of the document a problem breaks: ``speed``, ``animation``,
    ``objects[2].speed``, ``objects[2].`` (the object itself), ``objects``."""
    loc = problem.location
    m = _SECTION.match(loc)
    obj, key = m.group(1), m.group(2)
    if obj:
        return obj + (key or "")
    if key == "objects" and loc[len("objects"):len("objects") + 1] == "[":
        return loc.split("]", 1)[0] + "]."
    return key or ""


def _held_pins(S: np.ndarray, path_parts, pins_raw, problems: list[Problem], pre: str = ""):
    """Check the pins against the path and heal the pinned distances.
    Returns (speed points to check, the built path, the pins sorted)."""
    path = MotionPath(path_parts[0], alpha=path_parts[1])
    pins = tuple(pn.Pin(int(p["keyframe"]), int(p["point"])) for p in pins_raw)
    names = [f"{pre}speed.pins[{k}]" for k in range(len(pins))]
    probs = pn.structure_problems(pins, path.n_points, len(S), path.length, names)
    if not probs:
        d = pn.pinned_distances(path, pins)
        probs = pn.equal_distance_problems(pins, d, names)
        if not probs:
            S = pn.healed(S, pins, d, keep_within=pn.HEAL_TOLERANCE)
    problems.extend(probs)
    return S, path, pn.as_pins(pins)


def _speed_problem(p: Problem, pins, pins_raw, pre: str = "") -> Problem:
    """A speed-curve problem, naming the pin whose held distance shapes
    the failing segment (``speed.points[k]`` names its first point)."""
    loc = p.location
    m = re.fullmatch(r"\[(\d+)\]", loc)
    if m and pins:
        k = int(m.group(1)) - 1                   # the segment S[k+1] -> S[k+2]
        for n, raw in enumerate(pins_raw):
            j = int(raw["point"])
            if k <= j <= k + 3:
                return Problem(f"{pre}speed.pins[{n}]", f"with keyframe {int(raw['keyframe'])}'s distance held at "
                                                        f"point {j}, {p.message}")
    sep = "" if (not loc or loc.startswith("[")) else "."
    return Problem(f"{pre}speed.points{sep}{loc}", p.message)


def _fast_points(holder: dict, where: tuple, problems: list[Problem], point_errors: list, fast: dict) -> dict:
    """Check the point lists of ``holder``'s ``path`` and ``speed`` with numpy
    (jsonschema's per-item cost would take seconds for 100k points) and
    return a shallow copy of ``holder`` with short stand-ins of the same
    count for the schema.  ``where``: ``holder``'s location parts."""
    out = dict(holder)
    loc = format_location(where)
    pre = loc + "." if loc else ""
    for section in ("path", "speed"):
        sec = holder.get(section)
        if isinstance(sec, dict) and isinstance(sec.get("points"), (list, tuple)):
            pts = sec["points"]
            arr, index, bad = _split_points(pts)
            _range_problems(arr, index, f"{pre}{section}.points", problems)
            for i in bad[: MAX_REPORTED + 1]:
                point_errors.extend((where + (section, "points", i), err)
                                    for err in itertools.islice(_point_validator.iter_errors(pts[i]), 4))
            if not bad:
                fast[(where, section)] = arr
            out[section] = dict(sec, points=[[0, 0]] * min(len(pts), 4))
    return out


def _curve_parts(holder: dict, where: tuple, broken: set, fast: dict, problems: list[Problem],
                 speed_ok: bool = False) -> dict | None:
    """The semantic checks of one object's curves (or a version 1 file's):
    speed validity, the fixed points, the pins.  Returns the object's parts
    (``path``, ``speed``, ``pins``, maybe ``path_object``), or None when its
    structure was already found broken.  ``speed_ok``: its speed points (no
    pins) were already found valid (:func:`_valid_speeds`)."""
    loc = format_location(where)
    pre = loc + "." if loc else ""
    parts: dict = {"prefix": pre}
    if pre + "path" not in broken:
        sec = holder.get("path", {})
        pts = fast.get((where, "path"))
        if pts is None:
            pts = np.asarray(sec.get("points", []), dtype=np.float64).reshape(-1, 2)
        parts["path"] = (pts, float(sec.get("alpha", 0.0)))
    if pre + "speed" not in broken:
        sec = holder.get("speed", {})
        pts = fast.get((where, "speed"))
        if pts is None:
            pts = np.asarray(sec.get("points", DEFAULT_SPEED_POINTS), dtype=np.float64).reshape(-1, 2)
        pins_raw = sec.get("pins", [])
        if pins_raw and "path" in parts:
            pts, path, pins = _held_pins(pts, parts["path"], pins_raw, problems, pre)
            parts["path_object"] = path
            parts["pins"] = pins
        elif pins_raw:
            parts["pins"] = ()            # the path's own problems are reported instead
        for p in () if speed_ok and not pins_raw else speed_problems(pts):
            problems.append(_speed_problem(p, parts.get("pins", ()), pins_raw, pre))
        parts["speed"] = pts
    return parts


def _valid_speeds(objects: list, fast: dict) -> set[int]:
    """Indices of the objects whose speed points (numpy-read, no pins) are
    certainly valid, found for all objects in one vectorized pass
    (:func:`~kfeditor.core.timing.speed_validity.surely_valid`); the others are
    checked one by one, with their messages."""
    idx, curves = [], []
    for i, o in enumerate(objects):
        arr = fast.get((("objects", i), "speed"))
        sec = o.get("speed") if isinstance(o, dict) else None
        if arr is not None and isinstance(sec, dict) and not sec.get("pins"):
            idx.append(i)
            curves.append(arr)
    return {i for i, ok in zip(idx, surely_valid(curves)) if ok} if curves else set()


def _field_values(fields, holder: dict, pre: str, broken: set, parts: dict) -> list[Problem]:
    """Each declared field's value from a schema-checked ``holder`` (its
    default when absent), into ``parts``; returns the problems of values a
    field's own check refuses, each at its location."""
    found = []
    for f in fields:
        if f.name in parts:
            continue
        *outer, key = f.where
        sec = holder
        for k in outer:
            sec = sec.get(k, {}) if isinstance(sec, dict) else {}
        section = pre + (f.where[0] if len(f.where) > 1 else "")
        if len(f.where) > 1 and section in broken:
            continue
        if isinstance(sec, dict) and key in sec:
            try:
                parts[f.name] = f.check(f.read(sec[key]))
            except (ValueError, TypeError) as exc:
                found.append(Problem(pre + f.location, _plain(str(exc))))
        else:
            parts[f.name] = f.default
    return found


_OBJECT = re.compile(r"objects\[(\d+)\]")


def _limit_each_object(problems: list[Problem]) -> list[Problem]:
    """At most ``MAX_REPORTED`` lines for the file's top level and as many
    for each object (``check`` reports the problems of every object), each
    group's rest summed up in one line."""
    groups: dict[int, list[Problem]] = {}
    for p in dict.fromkeys(problems):
        m = _OBJECT.match(p.location)
        groups.setdefault(int(m.group(1)) if m else -1, []).append(p)
    out = []
    for k, ps in groups.items():
        if len(ps) > MAX_REPORTED:
            where = f" in objects[{k}]" if k >= 0 else ""
            ps = ps[:MAX_REPORTED] + [Problem(f"objects[{k}]" if k >= 0 else "",
                                              f"... and {len(ps) - MAX_REPORTED} more problem(s){where} not shown")]
        out.extend(ps)
    return out


def _within(loc: str, outer: str) -> bool:
    """``loc`` is ``outer`` or inside it (``objects[0].span[1]`` in ``objects[0].span``)."""
    return loc == outer or loc.startswith(outer + "[") or loc.startswith(outer + ".")


def _one_line_each(scanned: list[Problem], schema_probs: list[Problem], rules: list[Problem]) -> list[Problem]:
    """One line per problem: a refused number (``scanned``) stands alone
    where it is (no rule then judges its stand-in 0); the plain rules of a
    field (a name's, a span's) replace the schema's words at and below
    their location; the rest of the schema's problems stay."""
    rules = [r for r in rules if not any(_within(s.location, r.location) for s in scanned)]
    seen: set[str] = set()
    kept_rules = []
    for r in rules:
        if r.location not in seen:
            seen.add(r.location)
            kept_rules.append(r)
    stronger = scanned + kept_rules
    schema_probs = [p for p in schema_probs if not any(_within(p.location, x.location) for x in stronger)]
    return scanned + schema_probs + kept_rules


def _plain(message: str) -> str:
    """A field check's message without its own leading "<name> " ("frames
    must be ..." at ``animation.frames`` reads "must be ...")."""
    return re.sub(r"^(a span|a name|frames|fps|loop|visible|locked) (must|needs|has|is|may)", r"\2", message)


_OBJECT_KEYS = frozenset(("name", "path", "speed", "span", "visible", "locked"))
_MAX_OBJECTS = 1000             # the schema's objects.maxItems


def _unit_number(x) -> bool:
    return (type(x) is float or type(x) is int) and 0 <= x <= 1


def _plain_object(o) -> bool:
    """Whether the schema's ``object`` accepts ``o`` (an object whose point
    lists ``_fast_points`` already replaced), decided in a few dict looks;
    False only means "ask jsonschema" (which then explains any problem).
    jsonschema costs milliseconds an object, most of a 50-object load."""
    if type(o) is not dict or not o.keys() <= _OBJECT_KEYS:
        return False
    name = o.get("name")
    if type(name) is not str or not 1 <= len(name) <= 64:
        return False
    path = o.get("path", {})
    if type(path) is not dict or not path.keys() <= {"alpha", "points"}:
        return False
    if ("alpha" in path and not _unit_number(path["alpha"])) or\
            ("points" in path and not (type(path["points"]) is list and len(path["points"]) not in (1, 2))):
        return False
    speed = o.get("speed", {})
    if type(speed) is not dict or not speed.keys() <= {"points", "pins"}:
        return False
    if "points" in speed and not (type(speed["points"]) is list and len(speed["points"]) >= 4):
        return False
    pins = speed.get("pins", [])
    if type(pins) is not list or not all(type(p) is dict and p.keys() == {"keyframe", "point"}
                                         and type(p["keyframe"]) is int and type(p["point"]) is int for p in pins):
        return False
    span = o.get("span", [0, 1])
    if type(span) is not list or len(span) != 2 or not (_unit_number(span[0]) and _unit_number(span[1])):
        return False
    return all(type(o.get(k, True)) is bool for k in ("visible", "locked"))


def _structure(doc: dict, version: int, problems: list[Problem], fast: dict,
               models: tuple[type, type] = (TimelineFields, SceneObject)) -> None:
    """Layer 1 for a whole document of ``version``: the published schema,
    point lists checked by numpy; the objects that :func:`_plain_object`
    cannot pass alone are checked by the schema's ``object``, located."""
    validator = _get_validator(f"v{version}", models)    # (also makes the point validator _fast_points uses)
    point_errors: list = []
    stand_in = _fast_points(doc, (), problems, point_errors, fast) if version == 1 else dict(doc)
    if version == 2 and isinstance(doc.get("objects"), (list, tuple)):
        objs = [_fast_points(o, ("objects", i), problems, point_errors, fast)
                if isinstance(o, dict) else o for i, o in enumerate(doc["objects"])]
        stand_in["objects"] = objs
        if len(objs) <= _MAX_OBJECTS:
            stand_in["objects"] = []            # the top level alone, then each object that needs it
            object_validator = _get_validator("object", models)
            for i, o in enumerate(objs):
                if not _plain_object(o):
                    point_errors.extend((("objects", i), e)
                                        for e in itertools.islice(object_validator.iter_errors(o), MAX_REPORTED + 1))
    n_objects = len(doc["objects"]) if version == 2 and isinstance(doc.get("objects"), (list, tuple)) else 0
    cap = (MAX_REPORTED + 1) * (1 + n_objects)        # every object's problems are reported
    errors = point_errors + [((), e) for e in itertools.islice(validator.iter_errors(stand_in), cap)]
    # a value of the wrong type gets one line, not one per rule it then fails
    mistyped = {pre + tuple(e.absolute_path) for pre, e in errors if e.validator == "type"}
    for pre, err in errors:
        if err.validator == "type" or pre + tuple(err.absolute_path) not in mistyped:
            problems.append(_schema_problem(err, pre))


def _v2_rules(doc: dict, problems: list[Problem]) -> None:
    """Version 2's rules beyond the schema: no top-level curves, unique names."""
    for key, where in (("path", "path"), ("speed", "speed")):
        if key in doc:
            problems.append(Problem(key, f"in version 2 a {key} belongs to an object: objects[i].{where}"))
    seen: dict[str, int] = {}
    objs = doc.get("objects")
    if isinstance(objs, (list, tuple)):
        _look_rules(objs, problems)
        for i, o in enumerate(objs):
            name = o.get("name") if isinstance(o, dict) else None
            if isinstance(name, str):
                why = name_problem(name)
                if why:
                    problems.append(Problem(f"objects[{i}].name", _plain(why)))
                    continue
                key = name_key(name)
                if key in seen:
                    problems.append(Problem(f"objects[{i}].name", f"{json.dumps(name, ensure_ascii=False)} is "
                                                                  f"already the name of objects[{seen[key]}]"))
                else:
                    seen[key] = i


def _look_rules(objs, problems: list[Problem]) -> None:
    """docs/looks.md's rules of each object's ``sprite`` and ``orient``
    (:mod:`kfeditor.core.scene.look`), located at their keys.  They cover every
    rule of the keys' schema too, in plainer words, so the schema's
    problems under those keys give way to them."""
    for i, o in enumerate(objs):
        if not isinstance(o, dict):
            continue
        for key, rules in (("sprite", look.sprite_problems), ("orient", look.orient_problems)):
            if key not in o:
                continue
            loc = f"objects[{i}].{key}"
            mine = rules(o[key], loc)
            if mine:
                problems[:] = [p for p in problems if not (p.location == loc or p.location.startswith(loc + ".")
                                                           or p.location.startswith(loc + "["))]
                problems.extend(mine)


def validate_document(data: Any, *, clean: bool | None = None, scene_model: type = TimelineFields,
                      object_model: type = SceneObject) -> tuple[list[Problem], dict | None]:
    """Check a decoded scene document (version 1 or 2) completely.

    Returns ``(problems, parts)``; when ``problems`` is empty, ``parts`` holds
    the validated values ready to build a scene: ``version``, the scene's
    fields, ``extra`` (unknown top-level keys) and ``objects``, a list of
    dicts with each object's ``prefix`` (its location, ``"objects[2]."``;
    ``""`` for version 1's one object), ``path``, ``speed``, ``pins`` (maybe
    ``path_object``) and its declared fields.  A version 1 file's object is
    named ``"object"``.
    ``clean``: True when ``data`` came from :func:`parse_json_bytes` with
    nothing flagged (no whole-document scan needed), False when it flagged
    something (scan it), None for Python data of unknown origin (a fast
    :func:`~kfeditor.core.jsonread.plain_json` check decides whether to
    scan).  ``scene_model`` and ``object_model``: the classes whose
    declared fields are read.
    """
    problems: list[Problem] = []
    if not isinstance(data, dict):
        return [Problem("", f"the top level must be a JSON object (a kfeditor scene), not {_describe(data)}")], None

    # 1. values that cannot be JSON at all (NaN, repeated keys, Python objects)
    scan = clean is False
    if clean is None:    # Python data: the file's rules, unknown keys included
        scan = not plain_json(data, python=True)[0]
    if scan:
        _scan_values(data, problems)
        if problems:
            # Refused numbers (NaN, Infinity, 1e999) alone do not stop the
            # check: the rest of the file is checked with them read as 0, so
            # one NaN does not hide every other problem.  (The sections
            # holding them are then "broken" and skip the semantic checks.)
            clean_copy = _without_refused_numbers(data)
            rest: list[Problem] = []
            if clean_copy is not None:
                _scan_values(clean_copy, rest)
            if clean_copy is None or rest:
                return _limit(problems), None
            data = clean_copy
    v = data.get("version")
    version = 2 if (type(v) in (int, float) and v == 2) else 1
    known = KNOWN_KEYS if version == 2 else V1_KEYS
    # nesting: only the kept extra keys can hold arbitrary structure (the
    # schema fixes everything else and stops at the first wrong level)
    refused = len(problems)
    for key, value in data.items():
        if (key not in known and key not in ("path", "speed") and isinstance(value, (dict, list, tuple))
                and not plain_json(value, MAX_DEPTH - 1)[0]):
            _scan_values(value, problems, (key,), MAX_DEPTH - 1)
    if len(problems) > refused:
        return _limit(problems), None
    scanned = problems
    rules: list[Problem] = []
    if type(v) in (int, float) and v == 1 and "objects" in data:
        rules.append(Problem("objects", "objects is a version 2 key (this file says \"version\": 1)"))

    # 2. structure: the schema, with the (usually long) point lists checked
    #    by numpy and replaced by short stand-ins of the same count.
    fast: dict = {}
    schema_probs: list[Problem] = []
    _structure(data, version, schema_probs, fast, (scene_model, object_model))
    if version == 2:
        _v2_rules(data, rules)

    # 3. semantics, for every section whose structure is right
    broken = {_section(p) for p in scanned + schema_probs + rules}
    semantic: list[Problem] = []
    parts: dict = {"version": version, "objects": []}
    rules += _field_values(fields_of(scene_model), data, "", broken, parts)
    if version == 1:
        obj = _curve_parts(data, (), broken, fast, semantic)
        obj.update(name="object", span=(0.0, 1.0), visible=True, locked=False,
                   sprite=look.DEFAULT_SPRITE, orient=look.DEFAULT_ORIENT)
        rules += _field_values(fields_of(object_model), data, "", broken, obj)
        parts["objects"].append(obj)
    elif isinstance(data.get("objects"), (list, tuple)):
        speed_ok = _valid_speeds(data["objects"], fast)
        for i, o in enumerate(data["objects"]):
            if not isinstance(o, dict):
                continue
            obj = _curve_parts(o, ("objects", i), broken, fast, semantic, i in speed_ok)
            rules += _field_values(fields_of(object_model), o, obj["prefix"], broken, obj)
            parts["objects"].append(obj)
    problems = _one_line_each(scanned, schema_probs, rules) + semantic
    parts["extra"] = {k: v for k, v in data.items() if k not in known}
    problems.sort(key=_sort_key)
    return _limit_each_object(problems), (None if problems else parts)
