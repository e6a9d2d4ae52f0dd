"""The scene as JSON data and as file text (docs/scene-format.md, "Saving").

:func:`scene_dict` is the one place that lays a scene out as the file's
structure, from the curves and the declared fields; :func:`scene_text`
formats that dict: two-space indentation, keys in file order (format,
version, path, speed, animation, then the extra keys sorted), each point or
pin on one line, floats with ``repr`` precision, so a scene diffs well.
"""
from __future__ import annotations

import copy as _copy
import json
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.fields import FIELDS
from kfeditor.core.validation import FORMAT, KNOWN_KEYS, VERSION

if TYPE_CHECKING:
    from kfeditor.core.scene import Scene

#: lists written one item per line: the point lists and every ``rows`` field
_ROWS = {("path", "points"), ("speed", "points")} | {f.where for f in FIELDS if f.rows}


def scene_dict(scene: "Scene") -> dict:
    """The scene as plain JSON data, keys in file order."""
    d = {
        "format": FORMAT,
        "version": VERSION,
        "path": {"alpha": float(scene.path.alpha), "points": np.asarray(scene.path.points).tolist()},
        "speed": {"points": np.asarray(scene.speed.points).tolist()},
        "animation": {},
    }
    for f in FIELDS:
        value = getattr(scene, f.name)
        if f.omit_default and value == f.default:
            continue
        d[f.where[0]][f.where[1]] = f.write(value)
    for key in sorted(scene.extra, key=str):
        if key not in KNOWN_KEYS:
            d[key] = _copy.deepcopy(scene.extra[key])
    return d


def _value(v, indent: int, ensure_ascii: bool) -> str:
    return json.dumps(v, indent=2, ensure_ascii=ensure_ascii, allow_nan=False).replace("\n", "\n" + " " * indent)


def _rows(items: list, indent: int, ensure_ascii: bool) -> str:
    if not items:
        return "[]"
    pad = " " * (indent + 2)
    body = ",\n".join(pad + json.dumps(item, ensure_ascii=ensure_ascii, allow_nan=False) for item in items)
    return "[\n" + body + "\n" + " " * indent + "]"


def format_scene(d: dict, ensure_ascii: bool = False) -> str:
    """The file text of scene data laid out by :func:`scene_dict`."""
    lines = []
    for key, value in d.items():
        if not isinstance(key, str):
            raise ValueError(f"extra key {key!r} is not a string")
        name = json.dumps(key, ensure_ascii=ensure_ascii)
        if key in KNOWN_KEYS and isinstance(value, dict):
            inner = []
            for k, v in value.items():
                text = _rows(v, 4, ensure_ascii) if (key, k) in _ROWS else _value(v, 4, ensure_ascii)
                inner.append(f"    {json.dumps(k)}: {text}")
            lines.append(f"  {name}: {{\n" + ",\n".join(inner) + "\n  }")
        else:
            lines.append(f"  {name}: {_value(value, 2, ensure_ascii)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def scene_text(scene: "Scene", ensure_ascii: bool = False) -> str:
    """The file text of ``scene``; refuses (``ValueError``) non-finite points."""
    for name, pts in (("path", scene.path.points), ("speed", scene.speed.points)):
        if not np.isfinite(np.asarray(pts)).all():
            raise ValueError(f"{name} has non-finite points; refusing to save")
    return format_scene(scene_dict(scene), ensure_ascii)
