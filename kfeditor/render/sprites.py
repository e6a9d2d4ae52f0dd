"""The animated object's sprite (docs/looks.md) on GL: circles, squares,
triangles, arrows, images, and the crossed box of a missing image, as
instanced quads of one program (a signed distance per kind, antialiased
in the fragment shader at one sample per pixel; images are textures with
mipmaps, edges antialiased the same way).  Teapots stay the shaded mesh
of :class:`~kfeditor.render.markers.MarkerPainter` (the default look, bit
for bit, when size and colour are the defaults).

A sprite's local frame: +x forward (the heading when turned along the
path), y up, the larger side of its bounding box 1 unit; it is drawn with
``matrix @ local * size_px`` pixels from its position, ``matrix`` the
orientation (:func:`kfeditor.core.scene.look.orientation_matrix`) and
``size_px`` the sprite's size in scene units times the view's scale, or
:data:`~kfeditor.core.scene.look.SCREEN_SIZE_PX` times the content scale.

Consecutive items that share a texture (none for shapes) are one
instanced draw call; images are decoded (Pillow, only after
:func:`~kfeditor.core.scene.look.image_header` accepted the file) and uploaded
once per file (:class:`ImageCache`, ``uploads`` / ``decodes`` counters),
whatever the number of objects showing them.
"""
from __future__ import annotations

import ctypes
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from OpenGL import GL

from kfeditor.core.scene.look import (  # noqa: F401 (ObjectLook, DEFAULT_OBJECT_LOOK: re-exported for the renderer's callers)
    DEFAULT_OBJECT_LOOK,
    SCREEN_SIZE_PX,
    ImageError,
    ObjectLook,
    Sprite,
    image_header,
)
from kfeditor.core.view import Ortho2D
from kfeditor.render.geometry import Rect
from kfeditor.render.gl import Buffer, Program, blend_premultiplied, blend_straight

KIND_CODES = {"circle": 0, "square": 1, "triangle": 2, "arrow": 3, "image": 4, "missing": 5}
_TRI_X = math.sqrt(3.0) / 4.0           # the equilateral triangle: 1 unit tall, sqrt(3)/2 long
LOCAL_BOXES = {
    "circle": (-0.5, -0.5, 0.5, 0.5),
    "square": (-0.5, -0.5, 0.5, 0.5),
    "triangle": (-_TRI_X, -0.5, _TRI_X, 0.5),
    "arrow": (-0.5, -0.3, 0.5, 0.3),
    "missing": (-0.5, -0.5, 0.5, 0.5),
}
MISSING_COLOR = (0.78, 0.16, 0.16, 1.0)     # the crossed box of an image that cannot be shown
AA_PAD_PX = 1.5                             # the quads reach this far past the shape (its edge ramp)
FLOATS = 16                                 # per instance: centre 2, matrix 4, box 4, colour 4, kind, px

SPRITE_VS = """
#version 330 core
layout(location = 0) in vec2 a_center;     // world, relative to the geometry origin
layout(location = 1) in vec4 a_m;          // local -> pixel map, columns (m00, m10), (m01, m11)
layout(location = 2) in vec4 a_box;        // the local bounding box x0, y0, x1, y1
layout(location = 3) in vec4 a_color;      // straight alpha
layout(location = 4) in vec2 a_kind_px;    // kind code, pixels per local unit
uniform mat4 u_proj;
uniform vec2 u_viewport;
out vec2 v_local;
flat out vec4 v_box;
flat out vec4 v_color;
flat out int v_kind;
flat out float v_px;
void main() {
    vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    float pad = 1.5 / max(a_kind_px.y, 1e-6);
    vec2 local = mix(a_box.xy - pad, a_box.zw + pad, c);
    vec2 off = mat2(a_m.xy, a_m.zw) * local;
    vec4 p = u_proj * vec4(a_center, 0.0, 1.0);
    p.xy += off * 2.0 / u_viewport;
    gl_Position = p;
    v_local = local;
    v_box = a_box;
    v_color = a_color;
    v_kind = int(a_kind_px.x + 0.5);
    v_px = a_kind_px.y;
}
"""

SPRITE_FS = """
#version 330 core
uniform sampler2D u_tex;                   // premultiplied, for kind 4
in vec2 v_local;
flat in vec4 v_box;
flat in vec4 v_color;
flat in int v_kind;
flat in float v_px;
out vec4 frag;
float edge(vec2 p, vec2 a, vec2 b) {       // > 0 right of a -> b (outside a counter-clockwise polygon)
    vec2 e = b - a;
    return (e.y * (p.x - a.x) - e.x * (p.y - a.y)) / length(e);
}
float box(vec2 p, vec2 lo, vec2 hi) {
    vec2 q = abs(p - (lo + hi) * 0.5) - (hi - lo) * 0.5;
    return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
}
void main() {
    vec2 p = v_local;
    float d;
    vec4 col = vec4(v_color.rgb * v_color.a, v_color.a);
    if (v_kind == 0) {
        d = length(p) - 0.5;
    } else if (v_kind == 1) {
        d = box(p, vec2(-0.5), vec2(0.5));
    } else if (v_kind == 2) {
        const float X = 0.4330127018922193;
        vec2 a = vec2(X, 0.0), b = vec2(-X, 0.5), c = vec2(-X, -0.5);
        d = max(max(edge(p, a, b), edge(p, b, c)), edge(p, c, a));
    } else if (v_kind == 3) {
        vec2 t = vec2(0.5, 0.0), u = vec2(0.0, 0.3), w = vec2(0.0, -0.3);
        float head = max(max(edge(p, t, u), edge(p, u, w)), edge(p, w, t));
        d = min(head, box(p, vec2(-0.5, -0.12), vec2(0.02, 0.12)));
    } else if (v_kind == 4) {
        d = box(p, v_box.xy, v_box.zw);
        vec2 uv = vec2((p.x - v_box.x) / (v_box.z - v_box.x), (v_box.w - p.y) / (v_box.w - v_box.y));
        col = texture(u_tex, clamp(uv, 0.0, 1.0));
    } else {                                // the crossed box: its outline and both diagonals
        float hw = 1.0 / v_px;              // lines 2 px wide
        float b = box(p, vec2(-0.5), vec2(0.5));
        float outline = abs(b + hw) - hw;
        float diag = max(min(abs(p.x - p.y), abs(p.x + p.y)) * 0.7071067811865476 - hw, b);
        d = min(outline, diag);
    }
    float a = clamp(0.5 - d * v_px, 0.0, 1.0);
    if (a <= 0.0) discard;
    frag = col * a;
}
"""




def size_px(sprite: Sprite, view: Ortho2D, content_scale: float = 1.0) -> float:
    """The sprite's size (the larger side of its box) in framebuffer pixels."""
    if sprite.size is None:
        return SCREEN_SIZE_PX * float(content_scale)
    return float(sprite.size) * view.px_per_unit


@dataclass
class _Image:
    texture: int
    width: int
    height: int


@dataclass
class ImageCache:
    """Image textures by file: each file's header checked, then decoded with
    Pillow and uploaded once (premultiplied RGBA8 with mipmaps); a file that
    cannot be shown is remembered too, with its message (``errors``), and
    drawn as the crossed box.  Counters: ``uploads``, ``decodes``."""

    images: dict[str, _Image | None] = field(default_factory=dict)
    errors: dict[str, str] = field(default_factory=dict)
    uploads: int = 0
    decodes: int = 0

    def get(self, path: str) -> _Image | None:
        key = os.path.abspath(path)
        if key not in self.images:
            self.images[key] = self._load(path, key)
        return self.images[key]

    def _load(self, path: str, key: str) -> _Image | None:
        try:
            image_header(path)
            rgba = decode_image(path)
        except ImageError as exc:
            self.errors[key] = str(exc)
            return None
        self.decodes += 1
        h, w = rgba.shape[:2]
        tex = upload_texture(rgba)
        self.uploads += 1
        return _Image(tex, w, h)

    def forget(self, path: str | None = None) -> None:
        """Drop one file (or all): the next use reads it again (a file that changed on disk)."""
        keys = list(self.images) if path is None else [os.path.abspath(path)]
        for k in keys:
            im = self.images.pop(k, None)
            self.errors.pop(k, None)
            if im is not None:
                GL.glDeleteTextures(1, [im.texture])

    def release(self) -> None:
        self.forget()


def decode_image(path: str) -> np.ndarray:
    """The image at ``path`` as ``(H, W, 4)`` uint8 straight RGBA, top row
    first, decoded with Pillow (call only after
    :func:`~kfeditor.core.scene.look.image_header` accepted the file).
    :class:`~kfeditor.core.scene.look.ImageError` when Pillow cannot decode it."""
    from PIL import Image, ImageOps
    try:
        with Image.open(path) as im:
            im = ImageOps.exif_transpose(im) if im.format == "JPEG" else im
            return np.asarray(im.convert("RGBA"), dtype=np.uint8).copy()
    except (OSError, ValueError, SyntaxError, Image.DecompressionBombError) as exc:
        raise ImageError(f"{path}: cannot decode the image ({exc})") from None


def upload_texture(rgba: np.ndarray) -> int:
    """A mipmapped texture of straight ``rgba`` (``(H, W, 4)`` uint8, top
    row first at ``t = 0``), stored premultiplied (so filtering never
    bleeds the colour of transparent texels)."""
    a = rgba[..., 3:4].astype(np.uint16)
    pm = rgba.copy()
    pm[..., :3] = ((rgba[..., :3].astype(np.uint16) * a + 127) // 255).astype(np.uint8)
    h, w = pm.shape[:2]
    bound = int(GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D))
    align = int(GL.glGetIntegerv(GL.GL_UNPACK_ALIGNMENT))
    tex = int(GL.glGenTextures(1))
    GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
    GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 4)
    GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA8, w, h, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE,
                    np.ascontiguousarray(pm))
    GL.glGenerateMipmap(GL.GL_TEXTURE_2D)
    for p, v in ((GL.GL_TEXTURE_MIN_FILTER, GL.GL_LINEAR_MIPMAP_LINEAR), (GL.GL_TEXTURE_MAG_FILTER, GL.GL_LINEAR),
                 (GL.GL_TEXTURE_WRAP_S, GL.GL_CLAMP_TO_EDGE), (GL.GL_TEXTURE_WRAP_T, GL.GL_CLAMP_TO_EDGE)):
        GL.glTexParameteri(GL.GL_TEXTURE_2D, p, v)
    GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, align)
    GL.glBindTexture(GL.GL_TEXTURE_2D, bound)
    return tex


@dataclass(frozen=True)
class SpriteItem:
    """One sprite to draw: at ``world`` (scene units), turned by the 2x2
    ``matrix`` (orientation and mirroring), ``size_px`` pixels for the larger
    side of its box, showing ``sprite`` (an image from ``image_file``)."""

    world: np.ndarray
    matrix: np.ndarray
    size_px: float
    sprite: Sprite
    image_file: str | None = None


def image_box(width: int, height: int, anchor: Sequence[float]) -> tuple[float, float, float, float]:
    """The local box of a ``width x height`` image anchored at ``anchor``
    (0..1 from its left and top): the larger side 1 unit, the anchor at 0."""
    m = float(max(width, height))
    wn, hn = width / m, height / m
    ax, ay = float(anchor[0]), float(anchor[1])
    return (-ax * wn, -(1.0 - ay) * hn, (1.0 - ax) * wn, ay * hn)


class SpritePainter:
    """The GL objects for sprites: one program, one instance buffer, the
    image textures (:attr:`images`).  Use with a GL 3.3 core context current
    (the caller saves state)."""

    def __init__(self) -> None:
        self._prog = Program(SPRITE_VS, SPRITE_FS)
        self._vbo = Buffer()
        self._vbo.upload(np.zeros((1, FLOATS), np.float32))
        self._vao = GL.glGenVertexArrays(1)
        GL.glBindVertexArray(self._vao)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._vbo.id)
        for loc, (n, off) in enumerate(((2, 0), (4, 2), (4, 6), (4, 10), (2, 14))):
            GL.glEnableVertexAttribArray(loc)
            GL.glVertexAttribPointer(loc, n, GL.GL_FLOAT, GL.GL_FALSE, FLOATS * 4, ctypes.c_void_p(off * 4))
            GL.glVertexAttribDivisor(loc, 1)
        GL.glBindVertexArray(0)
        self.images = ImageCache()
        self.draw_calls = 0          # instanced draws so far (tests: one per run, not one per sprite)

    def release(self) -> None:
        self.images.release()
        self._prog.delete()
        self._vbo.delete()
        GL.glDeleteVertexArrays(1, [self._vao])

    # -- what an item covers -------------------------------------------------------
    def local_box(self, item: SpriteItem) -> tuple[tuple[float, float, float, float], str, int]:
        """``(local box, kind drawn, texture or 0)``: an image that cannot be
        shown is the crossed box (``"missing"``)."""
        kind = item.sprite.kind
        if kind == "image":
            im = self.images.get(item.image_file) if item.image_file else None
            if im is None:
                return LOCAL_BOXES["missing"], "missing", 0
            return image_box(im.width, im.height, item.sprite.anchor), "image", im.texture
        return LOCAL_BOXES[kind], kind, 0

    def pixel_rect(self, item: SpriteItem, view: Ortho2D) -> Rect | None:
        """The framebuffer rectangle ``(x0, y0, x1, y1)`` (origin bottom-left)
        the item can touch, or None when it is not finite or far off screen."""
        box, _, _ = self.local_box(item)
        return sprite_rect(item, box, view)

    # -- drawing ---------------------------------------------------------------------
    def draw(self, items: Sequence[SpriteItem], origin: np.ndarray, proj: np.ndarray, w: int, h: int) -> None:
        """Draw ``items`` (bottom first) into the bound framebuffer, blended
        premultiplied; consecutive items sharing a texture are one draw."""
        if not items:
            return
        rows = np.zeros((len(items), FLOATS), np.float64)
        textures = []
        for i, it in enumerate(items):
            box, kind, tex = self.local_box(it)
            m = np.asarray(it.matrix, np.float64) * float(it.size_px)
            color = MISSING_COLOR if kind == "missing" else (*it.sprite.rgb, 1.0)
            rows[i] = (*(np.asarray(it.world, np.float64) - origin), m[0, 0], m[1, 0], m[0, 1], m[1, 1],
                       *box, *color, KIND_CODES[kind], float(it.size_px))
            textures.append(tex)
        self._vbo.upload(rows.astype(np.float32))
        p = self._prog
        p.use_on_canvas(proj, w, h)
        p.set_i("u_tex", 0)
        GL.glEnable(GL.GL_BLEND)
        blend_premultiplied()
        GL.glBindVertexArray(self._vao)
        GL.glActiveTexture(GL.GL_TEXTURE0)
        start = 0
        for i in range(1, len(items) + 1):
            if i == len(items) or textures[i] != textures[start]:
                GL.glBindTexture(GL.GL_TEXTURE_2D, textures[start])
                for loc, off in enumerate((0, 2, 6, 10, 14)):
                    n = 2 if loc in (0, 4) else 4
                    GL.glVertexAttribPointer(loc, n, GL.GL_FLOAT, GL.GL_FALSE, FLOATS * 4,
                                             ctypes.c_void_p((start * FLOATS + off) * 4))
                GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, i - start)
                self.draw_calls += 1
                start = i
        GL.glBindTexture(GL.GL_TEXTURE_2D, 0)
        GL.glBindVertexArray(0)
        blend_straight()


def sprite_rect(item: SpriteItem, box: Sequence[float], view: Ortho2D) -> Rect | None:
    """The framebuffer pixels a sprite with local ``box`` covers (its edge ramp included)."""
    sx, sy = view.world_to_screen(np.asarray(item.world, np.float64))
    p = np.array([sx, view.height - sy], np.float64)
    corners = np.array([[box[0], box[1]], [box[2], box[1]], [box[0], box[3]], [box[2], box[3]]], np.float64)
    off = corners @ (np.asarray(item.matrix, np.float64) * float(item.size_px)).T
    pad = AA_PAD_PX + 1.5
    lo, hi = p + off.min(axis=0) - pad, p + off.max(axis=0) + pad
    if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        return None
    lo = np.maximum(lo, -1.0)
    hi = np.minimum(hi, [view.width + 1.0, view.height + 1.0])
    if (hi <= lo).any():
        return None
    return (int(math.floor(lo[0])), int(math.floor(lo[1])), int(math.ceil(hi[0])), int(math.ceil(hi[1])))
