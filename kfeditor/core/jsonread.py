"""A strict JSON reader for scene files: one job, bytes to a decoded document.

What a file may be (all checked before or while reading it):

* at most :data:`MAX_FILE_BYTES` (64 MiB); larger files are refused from
  ``os.stat`` before a byte is read;
* UTF-8 text (a BOM is tolerated) holding one JSON document;
* numbers are finite: the ``NaN`` / ``Infinity`` literals Python's json would
  accept, and literals that overflow a float (``1e999``), are kept as
  stand-ins (``_Refused``) so the validator can name their location;
* no object repeats a key; nesting is at most :data:`MAX_DEPTH` levels.

Also here: JSON locations (``speed.points[3]``) and the short value
descriptions every message uses.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import re
import stat
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from kfeditor.core.errors import Problem, SceneError

MAX_FILE_BYTES = 64 * 1024 * 1024   #: scene files larger than this are refused before reading
MAX_DEPTH = 64                      #: deepest nesting of arrays/objects accepted anywhere in a file
MAX_REPORTED = 50                   #: at most this many problems are listed (then "... and more")
_MAX_INT_CHARS = 300                #: longer integer literals are refused (beyond any float)

# ---------------------------------------------------------------------------
# locations and small helpers

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")


def format_location(parts: Sequence[str | int]) -> str:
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
        text = _int_text(value) if isinstance(value, int) else repr(value)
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


def _int_text(v: int) -> str:
    """``str(v)``, also for an integer past Python's 4300-digit ``str`` limit
    (written as that many 9s: only its length is ever shown)."""
    try:
        return str(int(v))
    except ValueError:
        return "9" * (int(abs(v).bit_length() * math.log10(2)) + 1)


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


def read_json_document(filename: str | bytes | os.PathLike) -> tuple[Any, bool]:
    """Read ``filename`` as a scene JSON document (not yet validated).

    Raises :class:`SceneError` naming the file for: a missing, unreadable or
    non-regular file (directories are refused; FIFOs and devices are read up
    to the size limit), a file over :data:`MAX_FILE_BYTES`, an empty file,
    binary data or non-UTF-8 text, invalid JSON (with line and column),
    nesting too deep to parse.  Refused number literals and duplicate keys are
    reported with their JSON location.  Returns ``(document, clean)``;
    ``clean`` is True when the document holds only plain JSON values.
    """
    shown = display_name(filename)

    def fail(message):
        raise SceneError([Problem("", message)], source=shown)

    if hasattr(filename, "read") and not isinstance(filename, (str, bytes, os.PathLike)):
        return _read_stream(filename, shown, fail)
    try:
        src = os.fspath(filename)
    except TypeError:
        fail(f"not a file name or a stream: {_describe(filename)}")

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
            # A regular file is read at its size (plus one byte, to notice
            # growth past the limit), not into a 64 MiB buffer; a FIFO or
            # device up to the limit.
            want = min(st.st_size + 1, MAX_FILE_BYTES + 1) if stat.S_ISREG(st.st_mode) else MAX_FILE_BYTES + 1
            raw = f.read(want)
            if len(raw) == want and want <= MAX_FILE_BYTES:
                raw += f.read(MAX_FILE_BYTES + 1 - want)
    except PermissionError:
        fail("cannot read: permission denied")
    except OSError as exc:
        fail(f"cannot read: {exc.strerror or exc}")
    if len(raw) > MAX_FILE_BYTES:
        fail(f"more than {MAX_FILE_BYTES} bytes; scene files are limited to {_size_text()}")
    held = [raw]
    del raw                      # the parse frees the bytes once decoded (peak: the text and the document)
    return _parse_held(held, shown)


def _read_stream(stream, shown: str, fail) -> tuple[Any, bool]:
    """A scene document from an open stream (text or binary), read to its
    end up to the size limit."""
    try:
        data = stream.read(MAX_FILE_BYTES + 1)
    except (OSError, ValueError) as exc:   # closed, not readable
        fail(f"cannot read: {getattr(exc, 'strerror', None) or exc}")
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogatepass")
    if not isinstance(data, (bytes, bytearray)):
        fail(f"cannot read: the stream gave {_describe(data)}, not text or bytes")
    if len(data) > MAX_FILE_BYTES:
        fail(f"more than {MAX_FILE_BYTES} bytes; scene files are limited to {_size_text()}")
    held = [bytes(data)]
    del data
    return _parse_held(held, shown)


def display_name(filename: str | bytes | os.PathLike) -> str:
    """``filename`` (str, bytes or path-like) as text for messages: bytes that
    are not UTF-8 (``$'\\xff.json'``) appear as ``\\xff`` escapes, so the
    message can be printed on any terminal or log and still names the file.
    A stream is named by its ``name`` (``<stream>`` without one), anything
    else by its type (``<int>``)."""
    if not isinstance(filename, (str, bytes, os.PathLike)):
        name = getattr(filename, "name", None) if hasattr(filename, "read") else None
        if isinstance(name, (str, bytes)):
            return display_name(name)
        return "<stream>" if hasattr(filename, "read") else f"<{type(filename).__name__}>"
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


def parse_json_bytes(raw: bytes, source: str | None = None) -> tuple[Any, bool]:
    """Decode and parse scene bytes; see :func:`read_json_document`."""
    return _parse_held([raw], source)


def _parse_held(held: list, source: str | None) -> tuple[Any, bool]:
    """:func:`parse_json_bytes` of ``held[0]``, which it takes out of the
    list: when that was the last reference, the bytes are freed as soon as
    they are decoded."""
    raw = held.pop()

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

    # (checked on the bytes, which are then let go: C-speed passes)
    plain_digits = _DIGIT_RUN not in raw.translate(_DIGITS)
    colons = raw.count(b":")
    del raw
    fast = _parse_fast(text, colons) if plain_digits else None
    if fast is not None:
        return fast, True
    return _parse_strict(text, fail)


def _parse_fast(text: str, colons: int) -> Any | None:
    """The document of an ordinary file at plain ``json.loads`` cost, or
    None when the file needs the strict parse: it fails to parse, holds a
    digit run longer than any accepted number, a non-finite number or a
    repeated key.  A repeated key is noticed by counting: every ``:``
    outside a string separates one key from its value, so a file without
    repeats has as many of them as its objects have keys (the colons inside
    strings are only counted when the totals differ)."""
    try:
        doc = json.loads(text)
    except (ValueError, RecursionError):
        return None
    ok, keys = plain_json(doc)
    if not ok:
        return None
    if colons != keys and _STRINGS.sub("", text).count(":") != keys:
        return None
    return doc


def _parse_strict(text: str, fail) -> tuple[Any, bool]:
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
        if len(s) > _MAX_INT_CHARS:  # beyond any float; also avoids Python's int-digits limit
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


_DIGITS = bytes.maketrans(b"0123456789", b"0" * 10)
_DIGIT_RUN = b"0" * (_MAX_INT_CHARS + 1)
_STRINGS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_SCALARS = frozenset((int, str, bool, type(None)))
_PLAIN = _SCALARS | {float, dict, list, tuple}
_MAX_INT = 10 ** _MAX_INT_CHARS        # the file's rule (at most 300 characters) for Python ints
_MIN_INT = -(10 ** (_MAX_INT_CHARS - 1))


def _int_ok(v: int) -> bool:
    return _MIN_INT < v < _MAX_INT


def plain_json(value: Any, max_depth: int = MAX_DEPTH, python: bool = False) -> tuple[bool, int]:
    """``(ok, keys)``: ``ok`` when ``value`` holds only what a scene file may
    hold -- dicts, lists (and tuples), strings, booleans, None, finite
    floats, integers (``python``: within the file's 300 characters too, and
    only string keys) -- nested at most ``max_depth`` levels (so a circular
    structure is not ok either); ``keys`` is the
    number of keys of all its objects.  Exact types only: a subclass, or
    anything else, is not ok (the caller then scans it with locations,
    :func:`_scan_values`).  Level by level, each a few passes at C speed:
    no location, tuple or stack entry per element, nothing copied but the
    containers of the next level."""
    keys = 0
    lists: list = []
    dicts: list = []
    t = type(value)
    if t is dict:
        dicts.append(value)
    elif t is list or t is tuple:
        lists.append(value)
    elif t not in _PLAIN:
        return False, 0
    elif t is float:
        return math.isfinite(value), 0
    elif t is int:
        return (not python or _int_ok(value)), 0
    else:
        return True, 0
    depth = 0
    while lists or dicts:
        if depth >= max_depth:
            return False, keys
        depth += 1
        lists = list(filter(None, lists))      # empty containers need nothing more
        dicts = list(filter(None, dicts))
        keys += sum(map(len, dicts))
        if python and dicts and set(map(type, itertools.chain.from_iterable(dicts))) - {str}:
            return False, keys
        # A large container is looked at alone (its types decide which
        # passes it needs); the small ones of a level together.
        groups = [([c], []) for c in _sized(lists, _ALONE.__lt__)]
        groups += [([], [c]) for c in _sized(dicts, _ALONE.__lt__)]
        groups.append((list(_sized(lists, _ALONE.__ge__)), list(_sized(dicts, _ALONE.__ge__))))
        lists, dicts = [], []
        for group in groups:
            ok = _plain_level(*group, python, lists, dicts)
            if not ok:
                return False, keys
    return True, keys


_ALONE = 256


def _sized(containers: list, keep) -> Iterator:
    return itertools.compress(containers, map(keep, map(len, containers)))


def _plain_level(lists: list, dicts: list, python: bool, next_lists: list, next_dicts: list) -> bool:
    """Check the items of ``lists`` and the values of ``dicts`` (one level of
    :func:`plain_json`) and append their containers to the next level's."""
    def items():
        return itertools.chain(itertools.chain.from_iterable(lists),
                               itertools.chain.from_iterable(map(dict.values, dicts)))

    types = set(map(type, items()))
    if not types <= _PLAIN:
        return False
    if float in types:
        finite = items() if types <= {int, float} else (x for x in items() if type(x) is float)
        try:
            if not all(map(math.isfinite, finite)):
                return False
        except OverflowError:          # a Python int beyond a float
            return False
    if python and int in types and not all(_int_ok(x) for x in items() if type(x) is int):
        return False
    if list in types or tuple in types:
        if types <= {list, tuple}:
            next_lists.extend(items())
        else:
            next_lists.extend(x for x in items() if type(x) is list or type(x) is tuple)
    if dict in types:
        next_dicts.extend(items() if types == {dict} else (x for x in items() if type(x) is dict))
    return True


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
        elif isinstance(v, int) and not isinstance(v, bool) and not _int_ok(v):
            problems.append(Problem(format_location(loc),
                                    f"an integer of {len(_int_text(v))} characters is too large"))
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


