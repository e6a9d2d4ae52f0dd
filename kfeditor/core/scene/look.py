"""How an object looks (docs/looks.md): its sprite and its orientation.

``Sprite`` (``kind``, ``size``, ``color``, ``image``, ``anchor``) and
``Orient`` (``along_path``, ``upright``, ``offset``) are frozen values; the
defaults (:data:`DEFAULT_SPRITE`, :data:`DEFAULT_ORIENT`) are the original
look: the blue teapot, 50 logical px on screen, turning along the path,
mirrored instead of upside down.  This module holds their file rules
(:func:`sprite_problems`, :func:`orient_problems`, each problem located
like ``objects[2].sprite.color``), their JSON form (``*_from_json``,
``*_to_json``: ``None`` at the default, so the key is left out), the drawn
rotation and mirroring (:func:`orientation`), and the one check of an
image file before anything decodes it (:func:`image_header`: kind and size
from the header, standard library only).  No GL, no Pillow.
"""
from __future__ import annotations

import json
import math
import os
import struct
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from kfeditor.core.errors import Problem
from kfeditor.core.jsonread import _describe

KINDS = ("teapot", "circle", "square", "triangle", "arrow", "image")
SHAPE_KINDS = ("circle", "square", "triangle", "arrow")
SPRITE_KEYS = ("kind", "size", "color", "image", "anchor")
ORIENT_KEYS = ("along_path", "upright", "offset")
MAX_SIZE = 1e6                      # scene units, the larger side of the bounding box
MAX_OFFSET_DEG = 1e6                # |offset| (degrees): any turn, but a sane number
DEFAULT_COLOR = (0.16, 0.42, 0.92)  # today's blue, exactly as the renderer draws it
DEFAULT_ANCHOR = (0.5, 0.5)
SCREEN_SIZE_PX = 50.0               # size absent: logical px on screen (times the content scale)
MIRROR_TIE = 1e-9                   # cos(angle) below -MIRROR_TIE: heading left, mirrored

MAX_IMAGE_SIDE = 4096               # px per side
MAX_IMAGE_BYTES = 64 * 1024 * 1024  # 64 MiB
IMAGE_KINDS = ("png", "jpeg")


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def parse_color(text: str) -> tuple[float, float, float]:
    """``"#rrggbb"`` (either case) -> ``(r, g, b)`` floats in ``[0, 1]``
    (each ``int / 255``); ``ValueError`` for anything else."""
    if not (isinstance(text, str) and len(text) == 7 and text[0] == "#"
            and all(c in "0123456789abcdefABCDEF" for c in text[1:])):
        raise ValueError(f'a colour is written "#rrggbb" (six hex digits), not {_describe(text)}')
    return tuple(int(text[i:i + 2], 16) / 255.0 for i in (1, 3, 5))


def format_color(rgb: tuple[float, float, float]) -> str:
    """``(r, g, b)`` in ``[0, 1]`` -> ``"#rrggbb"`` (lower case, each channel rounded to 1/255)."""
    return "#" + "".join(f"{min(max(int(round(float(c) * 255.0)), 0), 255):02x}" for c in rgb)


@dataclass(frozen=True)
class Sprite:
    """What an object is drawn as.

    ``kind``: one of :data:`KINDS`.  ``size``: the larger side of the
    sprite's bounding box in scene units (``0 < size <= 1e6``; scales with
    the view), or ``None`` for the fixed on-screen size
    (:data:`SCREEN_SIZE_PX` logical px times the content scale).
    ``color``: ``(r, g, b)`` in ``[0, 1]``, or ``None`` for today's blue
    (:data:`DEFAULT_COLOR`); images ignore it.  ``image``: the file as
    written in the scene (relative to the scene's folder, or absolute),
    only for ``kind == "image"``, which needs it.  ``anchor``: the point of
    the image drawn at the object's position, ``(ax, ay)`` in ``[0, 1]``
    from its left and top (shapes are anchored at their centre).
    Constructing a sprite that breaks a rule raises ``ValueError``."""

    kind: str = "teapot"
    size: float | None = None
    color: tuple[float, float, float] | None = None
    image: str | None = None
    anchor: tuple[float, float] = DEFAULT_ANCHOR

    def __post_init__(self) -> None:
        if self.color is not None:
            object.__setattr__(self, "color", tuple(float(c) for c in self.color))
        object.__setattr__(self, "anchor", tuple(float(a) for a in self.anchor))
        if self.size is not None and _is_number(self.size):
            object.__setattr__(self, "size", float(self.size))
        problems = _sprite_value_problems(self, "sprite")
        if problems:
            raise ValueError("; ".join(p.format() for p in problems))

    @property
    def rgb(self) -> tuple[float, float, float]:
        """The colour drawn (the default blue when ``color`` is None)."""
        return DEFAULT_COLOR if self.color is None else self.color


@dataclass(frozen=True)
class Orient:
    """How a sprite turns: along the path (``along_path``), kept upright by
    mirroring instead of going upside down (``upright``), turned further by
    ``offset`` degrees (counter-clockwise, y up).  See :func:`orientation`."""

    along_path: bool = True
    upright: bool = True
    offset: float = 0.0

    def __post_init__(self) -> None:
        if _is_number(self.offset):
            object.__setattr__(self, "offset", float(self.offset))
        problems = orient_problems(self.to_raw(), "orient")
        if problems:
            raise ValueError("; ".join(p.format() for p in problems))

    def to_raw(self) -> dict:
        return {"along_path": self.along_path, "upright": self.upright, "offset": self.offset}


# -- file rules ----------------------------------------------------------------

def _sprite_value_problems(s: Sprite, loc: str) -> list[Problem]:
    raw: dict[str, Any] = {"kind": s.kind}
    if s.size is not None:
        raw["size"] = s.size
    if s.image is not None:
        raw["image"] = s.image
    if s.kind == "image" or s.anchor != DEFAULT_ANCHOR:
        raw["anchor"] = list(s.anchor)
    out = sprite_problems(raw, loc)
    if s.color is not None:
        c = s.color
        if len(c) != 3 or not all(_is_number(v) and 0.0 <= float(v) <= 1.0 for v in c):
            out.append(Problem(f"{loc}.color", f"must be three numbers in [0, 1], not {c!r}"))
    return out


def sprite_problems(value: object, loc: str) -> list[Problem]:
    """Every rule of docs/looks.md that the JSON value of a ``sprite`` key
    breaks, each located under ``loc`` (``objects[2].sprite`` ->
    ``objects[2].sprite.color``); ``[]`` when it is valid.  Reads no file
    (the image's header is :func:`image_header`'s job)."""
    if not isinstance(value, dict):
        return [Problem(loc, 'must be an object like {"kind": "circle", "size": 20, "color": "#e03030"}, '
                             f"not {_describe(value)}")]
    out: list[Problem] = []
    for key in value:
        if key not in SPRITE_KEYS:
            out.append(Problem(loc, f"unknown key {json.dumps(key)} (allowed here: {', '.join(sorted(SPRITE_KEYS))})"))
    kind = value.get("kind", "teapot")
    if kind not in KINDS:
        out.append(Problem(f"{loc}.kind", f"must be one of {', '.join(KINDS)}, not {_describe(kind)}"))
        kind = None
    if "size" in value:
        s = value["size"]
        if not _is_number(s) or not math.isfinite(float(s)):
            out.append(Problem(f"{loc}.size", f"must be a number (scene units), not {_describe(s)}"))
        elif not 0.0 < float(s) <= MAX_SIZE:
            out.append(Problem(f"{loc}.size", f"must be in (0, 1e6] scene units, not {_describe(s)}"))
    if "color" in value:
        try:
            parse_color(value["color"])
        except ValueError as exc:
            out.append(Problem(f"{loc}.color", str(exc)))
    if kind == "image":
        if "image" not in value:
            out.append(Problem(f"{loc}.image", 'a sprite of kind "image" needs an image file (PNG or JPEG)'))
    elif kind is not None:
        for key in ("image", "anchor"):
            if key in value:
                out.append(Problem(f"{loc}.{key}", f'applies only to a sprite of kind "image", not {kind!r}'))
    if "image" in value:
        im = value["image"]
        if not isinstance(im, str) or not im:
            out.append(Problem(f"{loc}.image", f"must be a file name (a non-empty string), not {_describe(im)}"))
        elif "\x00" in im:
            out.append(Problem(f"{loc}.image", "a file name cannot hold a NUL character"))
    if "anchor" in value:
        a = value["anchor"]
        if not (isinstance(a, (list, tuple)) and len(a) == 2):
            out.append(Problem(f"{loc}.anchor", f"must be [ax, ay] (two numbers in [0, 1]), not {_describe(a)}"))
        else:
            for j, v in enumerate(a):
                if not _is_number(v) or not 0.0 <= float(v) <= 1.0:
                    out.append(Problem(f"{loc}.anchor[{j}]", f"must be a number in [0, 1], not {_describe(v)}"))
    return out


def orient_problems(value: object, loc: str) -> list[Problem]:
    """Every rule the JSON value of an ``orient`` key breaks, located under
    ``loc`` (``objects[0].orient`` -> ``objects[0].orient.offset``)."""
    if not isinstance(value, dict):
        return [Problem(loc, 'must be an object like {"along_path": true, "upright": true, "offset": 0}, '
                             f"not {_describe(value)}")]
    out: list[Problem] = []
    for key in value:
        if key not in ORIENT_KEYS:
            out.append(Problem(loc, f"unknown key {json.dumps(key)} (allowed here: {', '.join(sorted(ORIENT_KEYS))})"))
    for key in ("along_path", "upright"):
        if key in value and not isinstance(value[key], (bool, np.bool_)):
            out.append(Problem(f"{loc}.{key}", f"must be true or false, not {_describe(value[key])}"))
    if "offset" in value:
        o = value["offset"]
        if not _is_number(o) or not math.isfinite(float(o)):
            out.append(Problem(f"{loc}.offset", f"must be a number of degrees, not {_describe(o)}"))
        elif abs(float(o)) > MAX_OFFSET_DEG:
            out.append(Problem(f"{loc}.offset", f"must be within [-1e6, 1e6] degrees, not {_describe(o)}"))
    return out


DEFAULT_SPRITE = Sprite()
DEFAULT_ORIENT = Orient()


# -- JSON form -----------------------------------------------------------------

def sprite_from_json(value: object, loc: str = "sprite") -> Sprite:
    """The :class:`Sprite` of a JSON ``sprite`` value (``None``: the
    default); ``ValueError`` listing :func:`sprite_problems` otherwise."""
    if value is None:
        return DEFAULT_SPRITE
    problems = sprite_problems(value, loc)
    if problems or not isinstance(value, dict):
        raise ValueError("\n".join(p.format() for p in problems))
    color = parse_color(value["color"]) if "color" in value else None
    size = float(value["size"]) if "size" in value else None
    anchor = tuple(float(a) for a in value.get("anchor", DEFAULT_ANCHOR))
    return Sprite(value.get("kind", "teapot"), size, color, value.get("image"), anchor)


def sprite_to_json(sprite: Sprite) -> dict | None:
    """The JSON value of ``sprite``: ``None`` at the default (leave the key
    out); else ``kind``, then ``size`` and ``color`` when set, then for an
    image ``image`` and ``anchor``."""
    if sprite == DEFAULT_SPRITE:
        return None
    out: dict[str, Any] = {"kind": sprite.kind}
    if sprite.size is not None:
        out["size"] = sprite.size
    if sprite.color is not None:
        out["color"] = format_color(sprite.color)
    if sprite.kind == "image":
        out["image"] = sprite.image
        out["anchor"] = list(sprite.anchor)
    return out


def orient_from_json(value: object, loc: str = "orient") -> Orient:
    """The :class:`Orient` of a JSON ``orient`` value (``None``: the default)."""
    if value is None:
        return DEFAULT_ORIENT
    problems = orient_problems(value, loc)
    if problems or not isinstance(value, dict):
        raise ValueError("\n".join(p.format() for p in problems))
    return Orient(bool(value.get("along_path", True)), bool(value.get("upright", True)),
                  float(value.get("offset", 0.0)))


def orient_to_json(orient: Orient) -> dict | None:
    """The JSON value of ``orient``: ``None`` at the default, else all three keys."""
    if orient == DEFAULT_ORIENT:
        return None
    return {"along_path": orient.along_path, "upright": orient.upright, "offset": float(orient.offset)}


SPRITE_SCHEMA = {
    "type": "object",
    "properties": {
        "kind": {"enum": list(KINDS)},
        "size": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_SIZE},
        "color": {"type": "string", "pattern": "^#[0-9a-fA-F]{6}$"},
        "image": {"type": "string", "minLength": 1},
        "anchor": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
                   "minItems": 2, "maxItems": 2},
    },
    "additionalProperties": False,
}
"""The JSON Schema of a ``sprite`` value (the kind-dependent rules, such as
``image`` only for images, are :func:`sprite_problems`')."""

ORIENT_SCHEMA = {
    "type": "object",
    "properties": {
        "along_path": {"type": "boolean"},
        "upright": {"type": "boolean"},
        "offset": {"type": "number", "minimum": -MAX_OFFSET_DEG, "maximum": MAX_OFFSET_DEG},
    },
    "additionalProperties": False,
}


# -- orientation -----------------------------------------------------------------

def wrap_angle(a: ArrayLike) -> np.ndarray:
    """Radians wrapped into ``(-pi, pi]`` (NaN stays NaN)."""
    a = np.asarray(a, dtype=np.float64)
    w = a - 2.0 * np.pi * np.ceil((a - np.pi) / (2.0 * np.pi))
    # rounding of the product can land a hair outside: fold those back in
    w = np.where(w > np.pi, w - 2.0 * np.pi, w)
    return np.where(w <= -np.pi, w + 2.0 * np.pi, w)


def mirrored_at(angle: ArrayLike, orient: Orient = DEFAULT_ORIENT) -> np.ndarray:
    """Whether the sprite is mirrored left-right at each heading ``angle``
    (radians): along the path and upright, and the heading points left
    (``cos(angle) < -MIRROR_TIE``).  NaN: not mirrored."""
    a = np.asarray(angle, dtype=np.float64)
    if not (orient.along_path and orient.upright):
        return np.zeros(a.shape, dtype=bool)
    with np.errstate(invalid="ignore"):
        return np.cos(a) < -MIRROR_TIE


def unwrapped_rotation(angle: ArrayLike, orient: Orient = DEFAULT_ORIENT) -> tuple[np.ndarray, np.ndarray]:
    """``(rotation, mirrored)`` before wrapping: ``angle`` (or ``angle - pi``
    where mirrored) plus the offset, or the offset alone when not along the
    path.  Continuous where ``angle`` is; what a renderer turns by (its
    cosine at the default orientation is the cosine of today's teapot,
    bit for bit) and what Lottie's keys unwrap from."""
    a = np.asarray(angle, dtype=np.float64)
    off = math.radians(orient.offset)
    m = mirrored_at(a, orient)
    if orient.along_path:
        r = np.where(m, a - np.pi, a)
        if off != 0.0:
            r = r + off
    else:
        r = np.where(np.isnan(a), np.nan, off)
    return r, m


def orientation(angle: ArrayLike, orient: Orient = DEFAULT_ORIENT) -> tuple[np.ndarray, np.ndarray]:
    """The drawn ``(rotation, mirrored)`` at headings ``angle`` (radians,
    any shape; docs/looks.md).

    ``rotation`` (radians, in ``(-pi, pi]``): with ``orient.along_path``,
    ``angle`` plus the offset, or where mirrored ``angle - pi`` plus the
    offset; without it the offset alone.  ``mirrored`` (bool): along the
    path, upright, and the heading points left (``cos(angle) < -1e-9``, so
    a path running straight up or down is never mirrored by an ulp of
    rounding).  The sprite is drawn as ``R(rotation) @ diag(-1 if mirrored
    else 1, 1)`` applied to its local shape (+x forward, y up).  A NaN
    angle (no position) gives a NaN rotation, not mirrored."""
    r, m = unwrapped_rotation(angle, orient)
    return wrap_angle(r), m


def orientation_matrix(angle: float, orient: Orient = DEFAULT_ORIENT) -> np.ndarray:
    """The 2x2 linear map a sprite is drawn with at heading ``angle``:
    ``R(rotation) @ diag(-1 if mirrored else 1, 1)``, from the unwrapped
    rotation (:func:`unwrapped_rotation`).  A non-finite angle: the identity."""
    if not math.isfinite(float(angle)):
        return np.eye(2)
    r, m = unwrapped_rotation(float(angle), orient)
    a = float(r)
    c, s = math.cos(a), math.sin(a)
    rot = np.array([[c, -s], [s, c]])
    return rot @ np.diag([-1.0, 1.0]) if bool(m) else rot


@dataclass(frozen=True)
class ObjectLook:
    """How one object is drawn: its sprite, its orientation, and the folder
    its relative image file is found in (the scene file's; None: the
    working directory)."""

    sprite: Sprite = DEFAULT_SPRITE
    orient: Orient = DEFAULT_ORIENT
    base_dir: str | None = None

    @property
    def is_default(self) -> bool:
        """Today's look: the blue teapot at screen size, turning along the path."""
        return self.sprite == DEFAULT_SPRITE and self.orient == DEFAULT_ORIENT

    def image_file(self) -> str | None:
        """The image file the sprite shows (resolved against ``base_dir``), or None."""
        s = self.sprite
        return resolve_image(s.image, self.base_dir) if s.kind == "image" and s.image else None


DEFAULT_OBJECT_LOOK = ObjectLook()


# -- image files ---------------------------------------------------------------

class ImageError(ValueError):
    """An image file that cannot be used: missing, unreadable, not a PNG or
    JPEG, corrupt, or over the limits.  ``str(err)`` names the file."""


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# JPEG start-of-frame markers (baseline, progressive, lossless, arithmetic...): they carry the size
_SOF = {0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF}
_JPEG_SCAN_LIMIT = 1 << 20      # bytes of markers read looking for the frame header


def _check_side(path: str, kind: str, w: int, h: int) -> tuple[str, int, int]:
    if w < 1 or h < 1:
        raise ImageError(f"{path}: a corrupt {kind.upper()} header (size {w} x {h})")
    if w > MAX_IMAGE_SIDE or h > MAX_IMAGE_SIDE:
        raise ImageError(f"{path}: the image is {w} x {h} px, more than {MAX_IMAGE_SIDE} px per side")
    return kind, w, h


def _png_header(path: str, f) -> tuple[str, int, int]:
    f.seek(0)
    head = f.read(8 + 8 + 13 + 4)
    if len(head) < 33 or head[12:16] != b"IHDR":
        raise ImageError(f"{path}: a corrupt PNG file (no image header)")
    length, = struct.unpack(">I", head[8:12])
    if length != 13 or struct.unpack(">I", head[29:33])[0] != zlib.crc32(head[12:29]):
        raise ImageError(f"{path}: a corrupt PNG file (bad image header)")
    w, h = struct.unpack(">II", head[16:24])
    return _check_side(path, "png", w, h)


def _jpeg_header(path: str, f) -> tuple[str, int, int]:
    f.read(2)
    read = 2
    while read < _JPEG_SCAN_LIMIT:
        b = f.read(1)
        read += 1
        if not b:
            break
        if b != b"\xff":
            raise ImageError(f"{path}: a corrupt JPEG file (no marker where one belongs)")
        marker = 0xFF
        while marker == 0xFF:           # fill bytes
            b = f.read(1)
            read += 1
            if not b:
                raise ImageError(f"{path}: a corrupt JPEG file (it ends before its frame header)")
            marker = b[0]
        if marker in (0x01, *range(0xD0, 0xD8)):     # markers without a length
            continue
        if marker in (0xD8, 0xD9, 0xDA):             # another start, the end, or the scan: no frame header
            break
        seg = f.read(2)
        read += 2
        if len(seg) < 2:
            break
        length, = struct.unpack(">H", seg)
        if length < 2:
            raise ImageError(f"{path}: a corrupt JPEG file (bad segment length)")
        if marker in _SOF:
            body = f.read(5)
            if len(body) < 5:
                break
            h, w = struct.unpack(">HH", body[1:5])
            return _check_side(path, "jpeg", w, h)
        f.seek(length - 2, os.SEEK_CUR)
        read += length - 2
    raise ImageError(f"{path}: a corrupt JPEG file (no frame header giving its size)")


def image_header(path: str | os.PathLike) -> tuple[str, int, int]:
    """``(kind, width, height)`` of a PNG or JPEG file (``kind`` ``"png"``
    or ``"jpeg"``), read from its header with the standard library only,
    before anything decodes it (so a small file claiming a huge image, a
    decompression bomb, is refused here).  Raises :class:`ImageError`
    naming the file for a missing or unreadable file, a file over
    :data:`MAX_IMAGE_BYTES`, one that is neither PNG nor JPEG, a corrupt
    header, or an image over :data:`MAX_IMAGE_SIDE` px per side."""
    p = os.fspath(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise ImageError(f"{p}: no such image file") from None
    except OSError as exc:
        raise ImageError(f"{p}: cannot read the image ({exc.strerror or exc})") from None
    if not os.path.isfile(p):
        raise ImageError(f"{p}: not a file")
    if st.st_size > MAX_IMAGE_BYTES:
        raise ImageError(f"{p}: the file is {st.st_size / 2**20:.1f} MiB, more than 64 MiB")
    try:
        with open(p, "rb") as f:
            sig = f.read(8)
            if sig == _PNG_SIGNATURE:
                return _png_header(p, f)
            if sig[:3] == b"\xff\xd8\xff":
                f.seek(0)
                return _jpeg_header(p, f)
    except OSError as exc:
        raise ImageError(f"{p}: cannot read the image ({exc.strerror or exc})") from None
    raise ImageError(f"{p}: not a PNG or JPEG file")


def resolve_image(image: str, base_dir: str | os.PathLike | None) -> str:
    """The file an ``image`` value names: itself when absolute (or when
    ``base_dir`` is None), else joined to ``base_dir`` (the scene file's folder)."""
    if os.path.isabs(image) or base_dir is None:
        return image
    return os.path.join(os.fspath(base_dir), image)


def image_problem(sprite: Sprite, base_dir: str | os.PathLike | None, loc: str) -> Problem | None:
    """The problem of an image sprite's file (``loc``: ``objects[i].sprite``,
    the problem is located at ``loc.image`` and names the file), or None
    (also for a sprite that is no image)."""
    if sprite.kind != "image" or sprite.image is None:
        return None
    try:
        image_header(resolve_image(sprite.image, base_dir))
    except ImageError as exc:
        return Problem(f"{loc}.image", str(exc))
    return None


def rebase_image(image: str, old_dir: str | os.PathLike | None, new_dir: str | os.PathLike | None) -> str:
    """An ``image`` value written relative to ``old_dir`` (the folder of
    the file it was read from) rewritten to name the same file relative
    to ``new_dir`` (Save As into another folder).  Absolute values are
    kept; so is a relative value when either folder is unknown, or when no
    relative path joins them (another drive)."""
    if os.path.isabs(image) or old_dir is None or new_dir is None:
        return image
    target = os.path.normpath(os.path.join(os.path.abspath(os.fspath(old_dir)), image))
    try:
        rel = os.path.relpath(target, os.path.abspath(os.fspath(new_dir)))
    except ValueError:
        return target
    return rel.replace(os.sep, "/") if os.sep != "/" else rel


def absolute_image(image: str, base_dir: str | os.PathLike | None) -> str:
    """An ``image`` value as an absolute path (what the recovery file and
    the clipboard hold, so they stay right wherever they are pasted or
    restored); unchanged when ``base_dir`` is unknown."""
    if os.path.isabs(image) or base_dir is None:
        return image
    return os.path.normpath(os.path.join(os.path.abspath(os.fspath(base_dir)), image))


def relative_image(image: str, base_dir: str | os.PathLike | None) -> str:
    """An absolute ``image`` value made relative to ``base_dir`` (the folder
    a scene is saved in) when that is possible; anything else unchanged."""
    if not os.path.isabs(image) or base_dir is None:
        return image
    try:
        rel = os.path.relpath(image, os.path.abspath(os.fspath(base_dir)))
    except ValueError:
        return image
    return rel.replace(os.sep, "/") if os.sep != "/" else rel


def with_image(sprite: Sprite, image: str) -> Sprite:
    """``sprite`` showing ``image`` instead (itself when it is no image sprite)."""
    if sprite.kind != "image":
        return sprite
    return Sprite(sprite.kind, sprite.size, sprite.color, image, sprite.anchor)


def scene_folder(scene_file: str | os.PathLike | None) -> str | None:
    """The folder relative image paths of a scene file are found in (None
    for a scene with no file, or read from standard input)."""
    if scene_file is None or os.fspath(scene_file) in ("-", "/dev/stdin"):
        return None
    return os.path.dirname(os.fspath(scene_file)) or "."


def object_look(obj: Any, scene_file: str | os.PathLike | None = None) -> ObjectLook:
    """The :class:`ObjectLook` of a scene object (anything with ``sprite`` and
    ``orient``), its images found next to ``scene_file``."""
    return ObjectLook(obj.sprite, obj.orient, scene_folder(scene_file))


def image_problems(scene: Any, scene_file: str | os.PathLike | None) -> list[Problem]:
    """Every object's image file problem (``objects[i].sprite.image``, naming
    the file): what ``check``, ``render`` and ``export`` refuse after a
    scene loaded.  Reads each image's header only, never decodes it."""
    base = scene_folder(scene_file)
    out = []
    for i, obj in enumerate(scene.objects):
        p = image_problem(obj.sprite, base, f"objects[{i}].sprite")
        if p is not None:
            out.append(p)
    return out


def check_images(scene: Any, scene_file: str | os.PathLike | None) -> None:
    """Raise :class:`~kfeditor.core.errors.SceneError` (exit 2) listing
    :func:`image_problems`, each prefixed with the scene file's name."""
    problems = image_problems(scene, scene_file)
    if problems:
        from kfeditor.core.errors import SceneError
        from kfeditor.core.jsonread import display_name
        raise SceneError(problems, source=None if scene_file is None else display_name(scene_file))


def map_images(scene: Any, fn: Any) -> Any:
    """``scene`` with every image sprite's ``image`` value replaced by
    ``fn(value)``: the scene itself when nothing changes, else a copy (so
    the scene being edited, and its undo history, keep their values)."""
    changes = [(i, fn(o.sprite.image)) for i, o in enumerate(scene.objects)
               if o.sprite.kind == "image" and o.sprite.image]
    changes = [(i, v) for i, v in changes if v != scene.objects[i].sprite.image]
    if not changes:
        return scene
    out = scene.copy()
    for i, v in changes:
        obj = out.objects[i]
        obj.sprite = with_image(obj.sprite, v)
    return out


def images_for_save(scene: Any, image_base: str | None, target_file: str | os.PathLike,
                    relative_absolutes: bool = False) -> Any:
    """The scene to write to ``target_file``: relative image values (relative
    to ``image_base``, the folder the scene was read from) rebased onto the
    target's folder (Save As into another folder); absolute values kept as
    written, or, with ``relative_absolutes`` (a scene restored from the
    recovery file, whose paths were made absolute), made relative again."""
    target_dir = os.path.dirname(os.path.abspath(os.fspath(target_file)))

    def fn(image: str) -> str:
        if os.path.isabs(image):
            return relative_image(image, target_dir) if relative_absolutes else image
        return rebase_image(image, image_base, target_dir)
    return map_images(scene, fn)


def images_absolute(scene: Any, image_base: str | None) -> Any:
    """The scene with every relative image value made absolute against
    ``image_base`` (for the recovery file and the clipboard)."""
    return map_images(scene, lambda image: absolute_image(image, image_base))


def look_of_scene(scene: Any, scene_file: str | os.PathLike | None = None) -> ObjectLook:
    """The look ``render`` and ``export`` draw a scene's object with: the one
    object's own (:func:`object_look`), today's for a scene of none or of
    several (whose drawing of every object, each in its look, goes through
    :func:`object_look` per object)."""
    objs = scene.objects
    return object_look(objs[0], scene_file) if len(objs) == 1 else DEFAULT_OBJECT_LOOK
