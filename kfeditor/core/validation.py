"""Scene validation: a decoded document to checked parts, or every problem.

Two layers, each reporting ``Problem(location, message)`` with a JSON
location such as ``speed.points[3]`` or ``speed.pins[0].keyframe``:

1. structure: the published JSON Schema (``kfeditor/data/scene.schema.json``,
   Draft 2020-12; the long point lists are checked by numpy instead of
   per item);
2. semantics the schema cannot say: the speed curve is monotonic,
   ``S[1] == (0, 0)``, ``S[m-2] == (1, 1)``, and the pins' rules
   (:mod:`kfeditor.core.pins`), checked on the curve with every pinned
   distance held.

Nothing here builds a :class:`~kfeditor.core.scene.Scene`; it returns the
values one is built from.
"""
from __future__ import annotations

import itertools
import json
import re
from typing import Any

import numpy as np

from kfeditor import data as _data
from kfeditor.core import pins as pn
from kfeditor.core.defaults import DEFAULT_SPEED_POINTS
from kfeditor.core.errors import Problem
from kfeditor.core.fields import FIELDS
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
from kfeditor.core.path import Path
from kfeditor.core.point_input import COORD_LIMIT
from kfeditor.core.speed_validity import problems as speed_problems

FORMAT = "kfeditor-scene"
VERSION = 1
KNOWN_KEYS = ("format", "version", "path", "speed", "animation")

_SCHEMA_FILE = "scene.schema.json"
_validator = None
_point_validator = None

def schema() -> dict:
    """The published JSON Schema (draft 2020-12) of the scene file, as a dict."""
    return json.loads(_data.read_text(_SCHEMA_FILE))   # missing: DataFileError, naming it


def _get_validator():
    global _validator
    if _validator is None:
        from jsonschema import Draft202012Validator, validators

        # Tuples are arrays too (Scene.from_dict on Python data).
        checker = Draft202012Validator.TYPE_CHECKER.redefine(
            "array", lambda _checker, x: isinstance(x, (list, tuple)))
        cls = validators.extend(Draft202012Validator, type_checker=checker)
        root = schema()
        _validator = cls(root)
        global _point_validator
        _point_validator = cls({"$defs": root["$defs"], "$ref": "#/$defs/point"})
    return _validator


_TYPE_NAMES = {"number": "a number", "integer": "an integer", "object": "an object",
               "array": "an array", "string": "a string", "boolean": "a boolean", "null": "null"}

_SHAPE_HINTS = {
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
    if kind == "type":
        want = err.validator_value
        want = [want] if isinstance(want, str) else list(want)
        want_text = " or ".join(_TYPE_NAMES.get(w, w) for w in want)
        if parts in _SHAPE_HINTS:
            want_text = _SHAPE_HINTS[parts]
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
                                f"this kfeditor reads version {VERSION}")
        return Problem(loc, f"unsupported version {_describe(inst)} (this kfeditor reads version {VERSION})")
    if kind == "enum":
        allowed = ", ".join(json.dumps(v) for v in err.validator_value)
        what = "loop mode" if parts[-1:] == ("loop",) else "value"
        shown = json.dumps(inst) if isinstance(inst, str) and len(inst) <= 40 else _describe(inst)
        return Problem(loc, f"unknown {what} {shown} (allowed: {allowed})")
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        what = "must be an integer" if parts == ("animation", "frames") else "must be"
        if len(parts) >= 2 and isinstance(parts[-1], int):
            what = "coordinate must be"
        return Problem(loc, f"{what} {_range_text(sch)}, not {_describe(inst)}")
    if kind in ("minItems", "maxItems") and "prefixItems" in sch:
        return Problem(loc, f"a point must be [x, y] (2 numbers), not {_describe(inst)}")
    if kind == "minItems" and parts == ("speed", "points"):
        return Problem(loc, f"a speed curve needs at least {err.validator_value} control points "
                            f"(virtual, (0, 0), ..., (1, 1), virtual), got {len(inst)}")
    if kind == "not" and parts == ("path", "points"):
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
    rank = KNOWN_KEYS.index(head.group()) if head and head.group() in KNOWN_KEYS else len(KNOWN_KEYS)
    nums = tuple(int(n) for n in re.findall(r"\[(\d+)\]", loc))
    return (rank, loc.split("[")[0], nums)


def _section(problem: Problem) -> str:
    return re.split(r"[.\[]", problem.location, maxsplit=1)[0]


def _held_pins(S: np.ndarray, path_parts, pins_raw, problems: list[Problem]):
    """Check the pins against the path and heal the pinned distances.
    Returns (speed points to check, the built path, the pins sorted)."""
    path = Path(path_parts[0], alpha=path_parts[1])
    pins = tuple(pn.Pin(int(p["keyframe"]), int(p["point"])) for p in pins_raw)
    probs = pn.structure_problems(pins, path.n_points, len(S), path.length)
    if not probs:
        d = pn.pinned_distances(path, pins)
        probs = pn.equal_distance_problems(pins, d)
        if not probs:
            S = pn.healed(S, pins, d, keep_within=pn.HEAL_TOLERANCE)
    problems.extend(probs)
    return S, path, pn.as_pins(pins)


def _speed_problem(p: Problem, pins, pins_raw) -> Problem:
    """A speed-curve problem, naming the pin whose held distance shapes
    the failing segment (``speed.points[k]`` names its first point)."""
    loc = p.location
    m = re.fullmatch(r"\[(\d+)\]", loc)
    if m and pins:
        k = int(m.group(1)) - 1                   # the segment S[k+1] -> S[k+2]
        for n, raw in enumerate(pins_raw):
            j = int(raw["point"])
            if k <= j <= k + 3:
                return Problem(f"speed.pins[{n}]", f"with keyframe {int(raw['keyframe'])}'s distance held at point "
                                                  f"{j}, {p.message}")
    sep = "" if (not loc or loc.startswith("[")) else "."
    return Problem(f"speed.points{sep}{loc}", p.message)


def _one_line_per_refused_value(problems: list[Problem], refused_at: set[str]) -> list[Problem]:
    """Drop what the later checks said about a refused number's stand-in
    (``animation.frames: 1e400`` is read as 0 so the rest is checked, and
    ``must be ... not 0.0`` would be a second, invented line for it)."""
    if not refused_at:
        return problems
    first = {}
    for i, p in enumerate(problems):
        first.setdefault(p.location, i)
    return [p for i, p in enumerate(problems) if p.location not in refused_at or first[p.location] == i]


def validate_document(data: Any, *, clean: bool | None = None) -> tuple[list[Problem], dict | None]:
    """Check a decoded scene document completely.

    Returns ``(problems, parts)``; when ``problems`` is empty, ``parts`` holds
    the validated values ready to build a scene (numpy points, python scalars).
    ``clean``: True when ``data`` came from :func:`parse_json_bytes` with
    nothing flagged (no whole-document scan needed), False when it flagged
    something (scan it), None for Python data of unknown origin (a fast
    :func:`~kfeditor.core.jsonread.plain_json` check decides whether to
    scan).
    """
    problems: list[Problem] = []
    if not isinstance(data, dict):
        return [Problem("", f"the top level must be a JSON object (a kfeditor scene), not {_describe(data)}")], None

    # 1. values that cannot be JSON at all (NaN, repeated keys, Python objects)
    refused_at: set[str] = set()      # locations of values refused here: no second line for them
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
            refused_at = {p.location for p in problems}
    # nesting: only the kept extra keys can hold arbitrary structure (the
    # schema fixes everything else and stops at the first wrong level)
    refused = len(problems)
    for key, value in data.items():
        if (key not in KNOWN_KEYS and isinstance(value, (dict, list, tuple))
                and not plain_json(value, MAX_DEPTH - 1)[0]):
            _scan_values(value, problems, (key,), MAX_DEPTH - 1)
    if len(problems) > refused:
        return _limit(problems), None

    # 2. structure: the schema, with the (usually long) point lists checked
    #    by numpy and replaced by short stand-ins of the same count.
    validator = _get_validator()
    doc = dict(data)
    fast = {}
    point_errors = []
    for section in ("path", "speed"):
        sec = doc.get(section)
        if isinstance(sec, dict) and isinstance(sec.get("points"), (list, tuple)):
            pts = sec["points"]
            arr, index, bad = _split_points(pts)
            _range_problems(arr, index, f"{section}.points", problems)
            for i in bad[: MAX_REPORTED + 1]:
                point_errors.extend(((section, "points", i), err)
                                    for err in itertools.islice(_point_validator.iter_errors(pts[i]), 4))
            if not bad:
                fast[section] = arr
            doc[section] = dict(sec, points=[[0, 0]] * min(len(pts), 4))
    errors = point_errors + [((), e) for e in itertools.islice(validator.iter_errors(doc), MAX_REPORTED + 1)]
    # a value of the wrong type gets one line, not one per rule it then fails
    mistyped = {pre + tuple(e.absolute_path) for pre, e in errors if e.validator == "type"}
    for pre, err in errors:
        if err.validator == "type" or pre + tuple(err.absolute_path) not in mistyped:
            problems.append(_schema_problem(err, pre))

    # 3. semantics, for every section whose structure is right
    broken = {_section(p) for p in problems}
    parts = {}
    if "path" not in broken:
        sec = data.get("path", {})
        pts = fast.get("path")
        if pts is None:
            pts = np.asarray(sec.get("points", []), dtype=np.float64).reshape(-1, 2)
        parts["path"] = (pts, float(sec.get("alpha", 0.0)))
    if "speed" not in broken:
        sec = data.get("speed", {})
        pts = fast.get("speed")
        if pts is None:
            pts = np.asarray(sec.get("points", DEFAULT_SPEED_POINTS), dtype=np.float64).reshape(-1, 2)
        pins_raw = sec.get("pins", [])
        if pins_raw and "path" in parts:
            pts, path, pins = _held_pins(pts, parts["path"], pins_raw, problems)
            parts["path_object"] = path
            parts["pins"] = pins
        elif pins_raw:
            parts["pins"] = ()            # the path's own problems are reported instead
        for p in speed_problems(pts):
            problems.append(_speed_problem(p, parts.get("pins", ()), pins_raw))
        parts["speed"] = pts
    for f in FIELDS:
        section, key = f.where
        if section not in broken and f.name not in parts:
            sec = data.get(section, {})
            parts[f.name] = f.check(f.read(sec[key])) if key in sec else f.default
    parts["extra"] = {k: v for k, v in data.items() if k not in KNOWN_KEYS}
    problems = _one_line_per_refused_value(problems, refused_at)
    problems.sort(key=_sort_key)
    return _limit(problems), (None if problems else parts)


