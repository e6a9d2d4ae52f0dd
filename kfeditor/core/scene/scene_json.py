"""The scene as JSON data and as file text (docs/scene-format.md, "Saving").

:func:`scene_dict` is the one place that lays a scene out as the file's
structure (always version 2), from the objects' curves and the declared
fields; :func:`format_scene` formats that dict: two-space indentation, keys
in file order (format, version, animation, objects, then the extra keys
sorted; in an object name, path, speed, then its other fields), each point
or pin on one line, floats with ``repr`` precision, so a scene diffs well.
"""
from __future__ import annotations

import copy as _copy
import json
from typing import Any

import numpy as np

from kfeditor.core.scene.fields import fields_of
from kfeditor.core.scene.scene_object import SceneObject
from kfeditor.core.scene.validation import FORMAT, KNOWN_KEYS, VERSION

#: lists written one item per line, by their key path inside an object
_ROWS = {("path", "points"), ("speed", "points")} | {f.where for f in fields_of(SceneObject) if f.rows}


def _put(d: dict, where: tuple, value: Any) -> None:
    for k in where[:-1]:
        d = d.setdefault(k, {})
    d[where[-1]] = value


def object_dict(obj: SceneObject) -> dict:
    """One object as plain JSON data, keys in file order; every field left
    out at its default (except the curves, always written)."""
    d: dict = {"name": obj.name,
               "path": {"alpha": float(obj.path.alpha), "points": np.asarray(obj.path.points).tolist()},
               "speed": {"points": np.asarray(obj.speed.points).tolist()}}
    for f in fields_of(SceneObject):
        if f.name == "name":
            continue
        value = getattr(obj, f.name)
        if f.omit_default and value == f.default:
            continue
        _put(d, f.where, f.write(value))
    return d


def scene_dict(scene: Any) -> dict:
    """The scene (a :class:`~kfeditor.core.scene.model.Scene`) as plain JSON data
    (version 2), keys in file order."""
    d: dict = {"format": FORMAT, "version": VERSION, "animation": {}}
    for f in fields_of(type(scene)):
        _put(d, f.where, f.write(getattr(scene, f.name)))      # the animation, always in full
    d["objects"] = [object_dict(o) for o in scene.objects]
    for key in sorted(scene.extra, key=str):
        if key in ("path", "speed"):
            raise ValueError(f"extra key {key!r}: in version 2 a {key} belongs to an object (objects[i].{key}); "
                             f"refusing to save")
        if key not in KNOWN_KEYS:
            d[key] = _copy.deepcopy(scene.extra[key])
    return d


def _dumps(v: Any, ensure_ascii: bool) -> str:
    return json.dumps(v, ensure_ascii=ensure_ascii, allow_nan=False)


def _value(v: Any, indent: int, ensure_ascii: bool) -> str:
    return json.dumps(v, indent=2, ensure_ascii=ensure_ascii, allow_nan=False).replace("\n", "\n" + " " * indent)


def _rows(items: list, indent: int, ensure_ascii: bool) -> str:
    if not items:
        return "[]"
    pad = " " * (indent + 2)
    body = ",\n".join(pad + _dumps(item, ensure_ascii) for item in items)
    return "[\n" + body + "\n" + " " * indent + "]"


def _block(d: dict, indent: int, where: tuple, ensure_ascii: bool) -> str:
    """A dict of an object (or one of its sections), one key per line."""
    pad = " " * (indent + 2)
    inner = []
    for k, v in d.items():
        key = _dumps(k, ensure_ascii)
        if where + (k,) in _ROWS and isinstance(v, list):
            text = _rows(v, indent + 2, ensure_ascii)
        elif isinstance(v, dict):
            text = _block(v, indent + 2, where + (k,), ensure_ascii)
        elif isinstance(v, list) and all(not isinstance(x, (list, dict)) for x in v):
            text = _dumps(v, ensure_ascii)          # a span: one line
        else:
            text = _value(v, indent + 2, ensure_ascii)
        inner.append(f"{pad}{key}: {text}")
    if not inner:
        return "{}"
    return "{\n" + ",\n".join(inner) + "\n" + " " * indent + "}"


def format_scene(d: dict, ensure_ascii: bool = False) -> str:
    """The file text of scene data laid out by :func:`scene_dict`."""
    lines = []
    for key, value in d.items():
        if not isinstance(key, str):
            raise ValueError(f"extra key {key!r} is not a string")
        name = json.dumps(key, ensure_ascii=ensure_ascii)
        if key == "animation" and isinstance(value, dict):
            lines.append(f"  {name}: {_block(value, 2, (), ensure_ascii)}")
        elif key == "objects" and isinstance(value, list):
            if not value:
                lines.append(f"  {name}: []")
            else:
                body = ",\n".join("    " + _block(o, 4, (), ensure_ascii) for o in value)
                lines.append(f"  {name}: [\n{body}\n  ]")
        else:
            lines.append(f"  {name}: {_value(value, 2, ensure_ascii)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def scene_text(scene: Any, ensure_ascii: bool = False) -> str:
    """The file text of ``scene``; refuses (``ValueError``) non-finite points."""
    for k, obj in enumerate(scene.objects):
        for name, pts in (("path", obj.path.points), ("speed", obj.speed.points)):
            if not np.isfinite(np.asarray(pts)).all():
                raise ValueError(f"objects[{k}].{name} has non-finite points; refusing to save")
    return format_scene(scene_dict(scene), ensure_ascii)
