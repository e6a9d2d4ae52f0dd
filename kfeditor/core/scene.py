"""Scene: a path, a speed curve and the animation settings (SPEC section 2).

Loading validates everything before building anything: a load either yields a
whole valid :class:`Scene` or raises one :class:`SceneError` listing every
problem found, each as ``FILE: LOCATION: message`` where LOCATION is a JSON
path such as ``speed.points[3]`` or ``path.points[2][0]``.

What a file may be (all checked before or while reading it):

* at most :data:`MAX_FILE_BYTES` (64 MiB); larger files are refused from
  ``os.stat`` before a byte is read;
* UTF-8 text (a BOM is tolerated) holding one JSON object;
* numbers are finite: the ``NaN`` / ``Infinity`` literals Python's json would
  accept, and literals that overflow a float (``1e999``), are refused;
* no object repeats a key; nesting is at most :data:`MAX_DEPTH` levels;
* the structure follows ``kfeditor/data/scene.schema.json`` (JSON Schema
  draft 2020-12); then the semantic rules the schema cannot say (the speed
  curve is monotonic, ``S[1] == (0, 0)``, ``S[m-2] == (1, 1)``).

Decisions the SPEC leaves open:

* ``animation.frames`` must be integral: ``12.5`` is refused, ``12.0`` is
  accepted as ``12`` (JSON has one number type; JSON Schema calls 12.0 an
  integer).  Booleans are never numbers.
* Unknown keys *inside* ``path``, ``speed`` and ``animation`` are refused (a
  typo such as ``"frame"`` would otherwise be silently ignored); tools that
  need their own data put it in a top-level key, which is kept in
  ``scene.extra`` and written back on save.
* Missing sections take the SPEC defaults; missing ``format`` or ``version``
  is refused (a file without them is not a scene).

Saving is atomic (temporary file in the same directory, flush, fsync,
``os.replace``), pretty-printed with two-space indentation, keys in a stable
order (format, version, path, speed, animation, then the extra keys sorted),
each point ``[x, y]`` on one line, floats written with ``repr`` precision.

The schema is checked with ``jsonschema`` (imported lazily: it is only needed
when a scene is loaded, and it costs a noticeable fraction of start-up time).
"""
from __future__ import annotations

import contextlib
import errno
import copy as _copy
import itertools
import json
import math
import operator
import os
import re
import stat

import numpy as np

from kfeditor import data as _data
from kfeditor.core.defaults import (
    DEFAULT_ANIMATION,
    DEFAULT_PATH_POINTS,
    DEFAULT_SPEED_POINTS,
    DEMO_SPEED_POINTS,
    LOOP_MODES,
)
from kfeditor.core.errors import Problem, SceneError
from kfeditor.core.path import Path
from kfeditor.core.speed import SpeedCurve
from kfeditor.core.speed import problems as speed_problems

FORMAT = "kfeditor-scene"
VERSION = 1
TRACE_FORMAT = "kfeditor-trace"
MAX_FILE_BYTES = 64 * 1024 * 1024   #: scene files larger than this are refused before reading
MAX_DEPTH = 64                      #: deepest nesting of arrays/objects accepted anywhere in a file
COORD_LIMIT = 1e7                   #: every coordinate lies in [-COORD_LIMIT, COORD_LIMIT]
MIN_FRAMES, MAX_FRAMES = 2, 10_000_000
MAX_FPS = 1000.0
MAX_REPORTED = 50                   #: at most this many problems are listed (then "... and more")
TIME_TOLERANCE = 1e-9               #: times this far outside [0, 1] are clipped, further is an error
KNOWN_KEYS = ("format", "version", "path", "speed", "animation")

_SCHEMA_FILE = "scene.schema.json"
_validator = None
_point_validator = None


# ---------------------------------------------------------------------------
# locations and small helpers

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")


def format_location(parts) -> str:
    """``("speed", "points", 3)`` -> ``"speed.points[3]"``."""
    out = []
    for p in parts:
        if isinstance(p, int):
            out.append(f"[{p}]")
        elif _IDENT.match(p):
            out.append(("." if out else "") + p)
        else:
            out.append(f"[{json.dumps(p)}]")
    return "".join(out)


def _describe(value) -> str:
    """A short description of a JSON value for messages (never a huge repr)."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return f"{'true' if value else 'false'} (a boolean)"
    if isinstance(value, (int, float)):
        text = repr(value)
        return text if len(text) <= 30 else f"an integer of {len(text)} digits"
    if isinstance(value, str):
        text = value if len(value) <= 40 else value[:37] + "..."
        return f"the string {json.dumps(text)}"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, (list, tuple)):
        return f"an array of {len(value)}"
    if isinstance(value, _Refused):
        return f"the number {value.text} (numbers must be finite)"
    return f"a Python {type(value).__name__}"


def _num(x) -> str:
    """A number for a message: integral values without ".0" (10000000, 0)."""
    x = float(x)
    if x.is_integer() and abs(x) < 1e16:
        return str(int(x))
    return repr(x)


def _limit(problems: list[Problem]) -> list[Problem]:
    # One line per distinct problem (jsonschema can report one cause twice).
    problems = list(dict.fromkeys(problems))
    if len(problems) <= MAX_REPORTED:
        return problems
    rest = len(problems) - MAX_REPORTED
    return problems[:MAX_REPORTED] + [Problem("", f"... and {rest} more problem(s) not shown")]


# ---------------------------------------------------------------------------
# reading a file


class _Refused:
    """Stands in for a JSON number literal we refuse (NaN, Infinity, 1e999, a
    300-digit integer) so that the scan can report its location."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text

    def message(self) -> str:
        if self.text in ("NaN", "Infinity", "-Infinity"):
            return f"{self.text} is not allowed: numbers must be finite"
        if re.fullmatch(r"-?\d+", self.text):
            return f"an integer of {len(self.text)} characters is too large"
        short = self.text if len(self.text) <= 30 else self.text[:27] + "..."
        return f"{short} is out of the range of a 64-bit float (numbers must be finite)"


class _DuplicateKeys(dict):
    """A JSON object that repeated a key (its last value wins, as in json)."""

    duplicates: list[str] = []


def read_json_document(filename):
    """Read ``filename`` as a scene JSON document (not yet validated).

    Raises :class:`SceneError` naming the file for: a missing, unreadable or
    non-regular file (directories are refused; FIFOs and devices are read up
    to the size limit), a file over :data:`MAX_FILE_BYTES`, an empty file,
    binary data or non-UTF-8 text, invalid JSON (with line and column),
    nesting too deep to parse.  Refused number literals and duplicate keys are
    reported with their JSON location.  Returns ``(document, clean)``;
    ``clean`` is True when the document holds only plain JSON values.
    """
    src = os.fspath(filename)
    shown = display_name(filename)

    def fail(message):
        raise SceneError([Problem("", message)], source=shown)

    try:
        st = os.stat(src)
    except FileNotFoundError:
        fail("no such file")
    except PermissionError:
        fail("cannot read: permission denied")
    except (OSError, ValueError) as exc:
        fail(f"cannot read: {getattr(exc, 'strerror', None) or exc}")
    if stat.S_ISDIR(st.st_mode):
        fail("is a directory, not a scene file")
    if st.st_size > MAX_FILE_BYTES:
        fail(f"file is {st.st_size} bytes; scene files are limited to {_size_text()}")
    try:
        with open(src, "rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except PermissionError:
        fail("cannot read: permission denied")
    except OSError as exc:
        fail(f"cannot read: {exc.strerror or exc}")
    if len(raw) > MAX_FILE_BYTES:
        fail(f"more than {MAX_FILE_BYTES} bytes; scene files are limited to {_size_text()}")
    return parse_json_bytes(raw, shown)


def display_name(filename) -> str:
    """``filename`` (str, bytes or path-like) as text for messages: bytes that
    are not UTF-8 (``$'\\xff.json'``) appear as ``\\xff`` escapes, so the
    message can be printed on any terminal or log and still names the file."""
    name = os.fsdecode(os.fspath(filename))
    try:
        raw = name.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:           # lone surrogates that no file name decodes to
        return name.encode("utf-8", "backslashreplace").decode("utf-8")
    return raw.decode("utf-8", "backslashreplace")


def _size_text() -> str:
    mib = MAX_FILE_BYTES / 2**20
    return f"{MAX_FILE_BYTES} bytes ({mib:g} MiB)"


def _line_col(raw: bytes, offset: int) -> tuple[int, int]:
    line = raw.count(b"\n", 0, offset) + 1
    col = offset - (raw.rfind(b"\n", 0, offset) + 1) + 1
    return line, col


def parse_json_bytes(raw: bytes, source: str | None = None):
    """Decode and parse scene bytes; see :func:`read_json_document`."""

    def fail(message):
        raise SceneError([Problem("", message)], source=source)

    if not raw.strip():
        fail("empty file" if not raw else "empty file (only whitespace)")
    nul = raw.find(b"\0")
    if nul >= 0:
        line, col = _line_col(raw, nul)
        fail(f"binary data, not a JSON text file (NUL byte at line {line}, column {col})")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line, col = _line_col(raw, exc.start)
        fail(f"not UTF-8 text (invalid byte 0x{raw[exc.start]:02x} at line {line}, column {col}); "
             "a scene file is UTF-8 JSON")

    flagged = [False]

    def parse_constant(name):
        flagged[0] = True
        return _Refused(name)

    def parse_float(s):
        v = float(s)
        if math.isfinite(v):
            return v
        flagged[0] = True
        return _Refused(s)

    def parse_int(s):
        if len(s) > 300:  # beyond any float; also avoids Python's int-digits limit
            flagged[0] = True
            return _Refused(s)
        return int(s)

    def object_pairs(pairs):
        d = dict(pairs)
        if len(d) != len(pairs):
            flagged[0] = True
            seen, dups = set(), []
            for k, _ in pairs:
                if k in seen and k not in dups:
                    dups.append(k)
                seen.add(k)
            d = _DuplicateKeys(d)
            d.duplicates = dups
        return d

    try:
        doc = json.loads(text, parse_constant=parse_constant, parse_float=parse_float,
                         parse_int=parse_int, object_pairs_hook=object_pairs)
    except json.JSONDecodeError as exc:
        fail(f"not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})")
    except RecursionError:
        fail(f"nested too deeply (arrays/objects are limited to {MAX_DEPTH} levels)")
    except ValueError as exc:  # defensive: json raises only JSONDecodeError for syntax
        fail(f"not valid JSON: {exc}")
    return doc, not flagged[0]


def _without_refused_numbers(value):
    """A copy of a decoded document with refused number literals and
    non-finite floats replaced by 0.0 (iterative; containers are copied).
    None when the document nests deeper than ``MAX_DEPTH`` (or is circular):
    such a document is refused for that alone."""
    root = [value]
    stack = [(root, 0, 0)]
    while stack:
        holder, key, depth = stack.pop()
        v = holder[key]
        if isinstance(v, (dict, list, tuple)):
            if depth > MAX_DEPTH:
                return None
            if isinstance(v, dict):
                new = type(v)(v)
                if hasattr(v, "duplicates"):
                    new.duplicates = v.duplicates
                keys = list(new)
            else:
                new = list(v)
                keys = range(len(new))
            holder[key] = new
            stack.extend((new, k, depth + 1) for k in keys)
        elif isinstance(v, _Refused) or (isinstance(v, float) and not math.isfinite(v)):
            holder[key] = 0.0
    return root[0]


def _scan_values(value, problems: list[Problem], parts=(), max_depth=MAX_DEPTH):
    """Report every value that cannot be part of a scene file: refused number
    literals, non-finite floats, repeated keys, non-JSON Python types, non-string
    keys, nesting deeper than ``max_depth``.  Iterative (no recursion)."""
    stack = [(value, tuple(parts), 0)]
    while stack:
        v, loc, depth = stack.pop()
        if isinstance(v, _Refused):
            problems.append(Problem(format_location(loc), v.message()))
        elif v is None or isinstance(v, (bool, int, str)):
            continue
        elif isinstance(v, float):
            if not math.isfinite(v):
                problems.append(Problem(format_location(loc), f"{v!r} is not allowed: numbers must be finite"))
        elif isinstance(v, (dict, list, tuple)):
            if depth >= max_depth:  # reported at the top-level key: the full location is unreadable
                problems.append(Problem(format_location(loc[:1]),
                                        f"nested too deeply (arrays/objects are limited to {MAX_DEPTH} levels)"))
                continue
            if isinstance(v, dict):
                for k in getattr(v, "duplicates", ()):
                    problems.append(Problem(format_location(loc),
                                            f"key {json.dumps(k)} appears more than once"))
                items = []
                for k, item in v.items():
                    if not isinstance(k, str):
                        problems.append(Problem(format_location(loc), f"key {k!r} is not a string"))
                        continue
                    items.append((item, loc + (k,), depth + 1))
            else:
                items = [(item, loc + (i,), depth + 1) for i, item in enumerate(v)]
            stack.extend(reversed(items))
        else:
            problems.append(Problem(format_location(loc),
                                    f"{_describe(v)} cannot be stored in a scene file (not a JSON value)"))
        if len(problems) > MAX_REPORTED:
            break


# ---------------------------------------------------------------------------
# schema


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


def _split_points(value):
    """Check a point list without jsonschema's per-item cost (a 100k-point
    path would take seconds).  Returns ``(arr, index, bad)``: the plain
    ``[x, y]`` number pairs as ``(k, 2)`` float64 with their indices, and the
    indices of the other items, which the point schema then explains."""
    bad = [i for i, p in enumerate(value) if not _plain_point(p)]
    if not bad:
        index = np.arange(len(value))
        arr = np.array(value, dtype=np.float64).reshape(-1, 2)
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


def validate_document(data, *, clean: bool | None = None):
    """Check a decoded scene document completely.

    Returns ``(problems, parts)``; when ``problems`` is empty, ``parts`` holds
    the validated values ready to build a scene (numpy points, python scalars).
    ``clean``: True when ``data`` came from :func:`parse_json_bytes` with
    nothing flagged (no whole-document scan needed), False when it flagged
    something (scan it), None for Python data of unknown origin (a fast
    ``json.dumps`` probe decides whether to scan).
    """
    problems: list[Problem] = []
    if not isinstance(data, dict):
        return [Problem("", f"the top level must be a JSON object (a kfeditor scene), not {_describe(data)}")], None

    # 1. values that cannot be JSON at all (NaN, repeated keys, Python objects)
    scan = clean is False
    if clean is None:
        try:
            json.dumps(data, allow_nan=False)
        except (ValueError, TypeError, RecursionError):
            scan = True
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
    # nesting: only the kept extra keys can hold arbitrary structure (the
    # schema fixes everything else and stops at the first wrong level)
    refused = len(problems)
    for key, value in data.items():
        if key not in KNOWN_KEYS and isinstance(value, (dict, list, tuple)):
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
        for p in speed_problems(pts):
            loc = p.location
            sep = "" if (not loc or loc.startswith("[")) else "."
            problems.append(Problem(f"speed.points{sep}{loc}", p.message))
        parts["speed"] = pts
    if "animation" not in broken:
        sec = data.get("animation", {})
        parts["frames"] = int(sec.get("frames", DEFAULT_ANIMATION["frames"]))
        parts["fps"] = float(sec.get("fps", DEFAULT_ANIMATION["fps"]))
        parts["loop"] = str(sec.get("loop", DEFAULT_ANIMATION["loop"]))
    parts["extra"] = {k: v for k, v in data.items() if k not in KNOWN_KEYS}
    problems.sort(key=_sort_key)
    return _limit(problems), (None if problems else parts)


# ---------------------------------------------------------------------------
# checks for values set through the API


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


def _check_frames(value) -> int:
    if isinstance(value, bool):
        raise ValueError(f"frames must be an integer, not {value!r}")
    try:
        n = operator.index(value)
    except TypeError:
        raise ValueError(f"frames must be an integer, not {value!r}") from None
    if not MIN_FRAMES <= n <= MAX_FRAMES:
        raise ValueError(f"frames must be in [{MIN_FRAMES}, {MAX_FRAMES}], not {n}")
    return int(n)


def _check_fps(value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"fps must be a number, not {value!r}")
    f = float(value)
    if not (0.0 < f <= MAX_FPS):  # also refuses NaN
        raise ValueError(f"fps must be in (0, {_num(MAX_FPS)}], not {f!r}")
    return f


def _check_loop(value) -> str:
    if value not in LOOP_MODES:
        raise ValueError(f"loop must be one of {', '.join(LOOP_MODES)}, not {value!r}")
    return str(value)


# ---------------------------------------------------------------------------
# atomic writes

def atomic_write(filename, encoding: str = "utf-8"):
    """Open a text file that replaces ``filename`` only when the ``with`` block
    succeeds (``kfeditor.core.output.open_output``: a short temporary name in
    the same folder, flushed, fsynced and renamed; the old file is untouched
    on any error).  An existing file keeps its permission bits; symlinks are
    written through; devices and FIFOs are written in place; a name ending
    in ``/`` or naming a folder is ``IsADirectoryError``."""
    from kfeditor.core.output import open_output
    return open_output(filename, "w", encoding=encoding)


# ---------------------------------------------------------------------------
# the scene


class Scene:
    """A path, a speed curve and the animation settings.

    ``path`` (:class:`Path`), ``speed`` (:class:`SpeedCurve`), ``frames``
    (int in [2, 10_000_000]), ``fps`` (float in (0, 1000]), ``loop`` (one of
    ``LOOP_MODES``) and ``extra`` (dict of unknown top-level keys, written back
    on save).  Setting any attribute validates it (``ValueError``).

    ``revision`` changes whenever the path, the speed curve or an animation
    setting changes (edits of the curves included), so caches can compare it.
    """

    def __init__(self, path: Path | None = None, speed: SpeedCurve | None = None, *,
                 frames: int = DEFAULT_ANIMATION["frames"], fps: float = DEFAULT_ANIMATION["fps"],
                 loop: str = DEFAULT_ANIMATION["loop"], extra: dict | None = None):
        self._own_revision = 0
        self._revision = 0
        self._revision_key = None
        self.path = path if path is not None else Path()
        self.speed = speed if speed is not None else SpeedCurve(DEFAULT_SPEED_POINTS)
        self.frames = frames
        self.fps = fps
        self.loop = loop
        self.extra = dict(extra) if extra else {}

    # -- construction ------------------------------------------------------
    @classmethod
    def default(cls) -> "Scene":
        """The built-in demo scene (the editor's start-up scene)."""
        return cls(Path(DEFAULT_PATH_POINTS), SpeedCurve(DEMO_SPEED_POINTS))

    @classmethod
    def from_dict(cls, data, source: str | None = None, *, _clean: bool | None = None) -> "Scene":
        """Build a scene from decoded JSON data, validating everything first.

        Raises :class:`SceneError` (a ``ValueError``) listing every problem,
        each with its JSON location; ``source`` (a file name) prefixes every
        line.  Tuples are accepted where arrays belong.
        """
        problems, parts = validate_document(data, clean=_clean)
        if problems:
            raise SceneError(problems, source=source)
        built: list[Problem] = []
        try:
            path = Path(parts["path"][0], alpha=parts["path"][1])
        except ValueError as exc:
            built.append(Problem("path", str(exc)))
        try:
            speed = SpeedCurve(parts["speed"])
        except ValueError as exc:
            built.append(Problem("speed.points", str(exc)))
        if built:
            raise SceneError(built, source=source)
        return cls(path, speed, frames=parts["frames"], fps=parts["fps"], loop=parts["loop"],
                   extra=_copy.deepcopy(parts["extra"]))

    def to_dict(self) -> dict:
        """The scene as plain JSON data, keys in file order."""
        d = {
            "format": FORMAT,
            "version": VERSION,
            "path": {"alpha": float(self.path.alpha), "points": np.asarray(self.path.points).tolist()},
            "speed": {"points": np.asarray(self.speed.points).tolist()},
            "animation": {"frames": self.frames, "fps": self.fps, "loop": self.loop},
        }
        for key in sorted(self.extra):
            if key not in KNOWN_KEYS:
                d[key] = _copy.deepcopy(self.extra[key])
        return d

    def to_json(self, ensure_ascii: bool = False) -> str:
        """The file text: indent 2, stable key order, one ``[x, y]`` per line."""
        for name, pts in (("path", self.path.points), ("speed", self.speed.points)):
            if not np.isfinite(np.asarray(pts)).all():
                raise ValueError(f"{name} has non-finite points; refusing to save")

        def points(pts, indent):
            rows = np.asarray(pts, dtype=np.float64).reshape(-1, 2).tolist()
            if not rows:
                return "[]"
            pad = " " * (indent + 2)
            body = ",\n".join(f"{pad}[{x!r}, {y!r}]" for x, y in rows)
            return "[\n" + body + "\n" + " " * indent + "]"

        def value(v):
            return json.dumps(v, indent=2, ensure_ascii=ensure_ascii, allow_nan=False).replace("\n", "\n  ")

        lines = [
            "{",
            f'  "format": {json.dumps(FORMAT)},',
            f'  "version": {VERSION},',
            '  "path": {',
            f'    "alpha": {float(self.path.alpha)!r},',
            f'    "points": {points(self.path.points, 4)}',
            "  },",
            '  "speed": {',
            f'    "points": {points(self.speed.points, 4)}',
            "  },",
            '  "animation": {',
            f'    "frames": {int(self.frames)},',
            f'    "fps": {float(self.fps)!r},',
            f'    "loop": {json.dumps(self.loop)}',
            "  }",
        ]
        for key in sorted(k for k in self.extra if k not in KNOWN_KEYS):
            if not isinstance(key, str):
                raise ValueError(f"extra key {key!r} is not a string")
            lines[-1] += ","
            lines.append(f"  {json.dumps(key, ensure_ascii=ensure_ascii)}: {value(self.extra[key])}")
        lines.append("}")
        return "\n".join(lines) + "\n"

    def save(self, filename) -> None:
        """Write the scene to ``filename`` atomically: the complete file or
        nothing (a previous file stays intact on any failure)."""
        text = self.to_json()
        try:
            text.encode("utf-8")
        except UnicodeEncodeError:  # lone surrogates in extra strings: escape them
            text = self.to_json(ensure_ascii=True)
        with atomic_write(filename) as f:
            f.write(text)

    def copy(self) -> "Scene":
        """An independent deep copy."""
        return Scene(self.path.copy(), self.speed.copy(), frames=self.frames, fps=self.fps,
                     loop=self.loop, extra=_copy.deepcopy(self.extra))

    # -- validated attributes ------------------------------------------------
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
    def frames(self) -> int:
        return self._frames

    @frames.setter
    def frames(self, value):
        value = _check_frames(value)
        if getattr(self, "_frames", None) != value:
            self._frames = value
            self._own_revision += 1

    @property
    def fps(self) -> float:
        return self._fps

    @fps.setter
    def fps(self, value):
        value = _check_fps(value)
        if getattr(self, "_fps", None) != value:
            self._fps = value
            self._own_revision += 1

    @property
    def loop(self) -> str:
        return self._loop

    @loop.setter
    def loop(self, value):
        value = _check_loop(value)
        if getattr(self, "_loop", None) != value:
            self._loop = value
            self._own_revision += 1

    @property
    def revision(self) -> int:
        """Monotonic counter; differs from every earlier value after any change
        of path, speed curve or animation settings."""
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

    def distance_at(self, times) -> np.ndarray:
        """``(N,)`` normalized distance ``d`` in [0, 1] at normalized times
        ``times`` (any array-like in [0, 1], flattened)."""
        return self._speed.distance_at(self._times(times))

    def sample(self, times) -> np.ndarray:
        """``(N, 2)`` positions at ``times``: the point at arc length
        ``distance_at(t) * path_length``.  NaN rows for an empty path; the
        keyframe itself for a one-keyframe path."""
        return self._path.position_at_distance(self.distance_at(times))

    def angle_at(self, times) -> np.ndarray:
        """``(N,)`` heading in radians (``atan2`` of the tangent) at ``times``;
        0 for a one-keyframe path, NaN for an empty one."""
        return self._path.angle_at_distance(self.distance_at(times))

    def frame_times(self, frames: int | None = None) -> np.ndarray:
        """``(N,)`` times of the frames: ``t = k / (N - 1)``, ``N = frames``
        or ``scene.frames``; the last is exactly 1."""
        n = self._frames if frames is None else _check_frames(frames)
        return np.arange(n, dtype=np.float64) / (n - 1)

    def trace_chunks(self, frames: int | None = None, chunk: int = 65536):
        """Yield ``(k, t, d, xy, angle)`` arrays for consecutive blocks of
        frames (``xy`` / ``angle`` are None for an empty path).  Memory stays
        bounded for millions of frames; playback order keeps the speed curve's
        segment cursor warm."""
        n = self._frames if frames is None else _check_frames(frames)
        empty = self._path.n_points == 0
        for start in range(0, n, chunk):
            k = np.arange(start, min(start + chunk, n))
            t = k.astype(np.float64) / (n - 1)
            d = self._speed.distance_at(t)
            if empty:
                xy = angle = None
            else:
                xy = self._path.position_at_distance(d)
                angle = self._path.angle_at_distance(d)
                if not (np.isfinite(xy).all() and np.isfinite(angle).all()):
                    raise RuntimeError("non-finite position or angle evaluated")
            if not np.isfinite(d).all():
                raise RuntimeError("non-finite distance evaluated")
            yield k, t, d, xy, angle

    def _trace_header(self) -> dict:
        return {"format": TRACE_FORMAT, "version": 1, "path_length": self.path_length,
                "keyframes": int(self._path.n_keyframes)}

    def trace(self, frames: int | None = None) -> dict:
        """The motion trace of SPEC section 3 as a dict (``frames`` overrides
        ``scene.frames``).  For millions of frames use :meth:`write_trace`."""
        out = self._trace_header()
        rows = []
        for k, t, d, xy, angle in self.trace_chunks(frames):
            if xy is None:
                rows.extend({"frame": kk, "time": tt, "distance": dd, "x": None, "y": None, "angle": None}
                            for kk, tt, dd in zip(k.tolist(), t.tolist(), d.tolist()))
            else:
                rows.extend({"frame": kk, "time": tt, "distance": dd, "x": x, "y": y, "angle": a}
                            for kk, tt, dd, (x, y), a in zip(k.tolist(), t.tolist(), d.tolist(),
                                                            xy.tolist(), angle.tolist()))
        out["frames"] = rows
        return out

    def write_trace(self, out, frames: int | None = None) -> None:
        """Write the trace JSON to the text stream ``out``, one frame per line,
        in blocks (about a second per million frames).  ``json.loads`` of the
        text equals :meth:`trace`."""
        h = self._trace_header()
        out.write("{\n"
                  f'  "format": "{h["format"]}",\n'
                  f'  "version": {h["version"]},\n'
                  f'  "path_length": {h["path_length"]!r},\n'
                  f'  "keyframes": {h["keyframes"]},\n'
                  '  "frames": [\n')
        first = True
        for k, t, d, xy, angle in self.trace_chunks(frames):
            if xy is None:
                lines = [f'    {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                         f'"x": null, "y": null, "angle": null}}'
                         for kk, tt, dd in zip(k.tolist(), t.tolist(), d.tolist())]
            else:
                lines = [f'    {{"frame": {kk}, "time": {tt!r}, "distance": {dd!r}, '
                         f'"x": {x!r}, "y": {y!r}, "angle": {a!r}}}'
                         for kk, tt, dd, (x, y), a in zip(k.tolist(), t.tolist(), d.tolist(),
                                                         xy.tolist(), angle.tolist())]
            if not first:
                out.write(",\n")
            out.write(",\n".join(lines))
            first = False
        out.write("\n  ]\n}\n")

    def __repr__(self) -> str:
        return (f"Scene({self._path.n_keyframes} keyframes, {self._speed.points.shape[0]} speed points, "
                f"frames={self._frames}, fps={self._fps!r}, loop={self._loop!r})")


def load_scene(filename) -> Scene:
    """Load and validate a scene file; raises :class:`SceneError` (a
    ``ValueError``) naming the file and the JSON location of every problem."""
    doc, clean = read_json_document(filename)
    return Scene.from_dict(doc, source=display_name(filename), _clean=clean)
