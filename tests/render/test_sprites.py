"""Sprites of the animated object (issue 22, SPEC section 7) drawn by the
production renderer: today's look kept bit for bit, sizes on screen and in
scene units, colours, image anchors, mirroring, the crossed box of a
missing image, images decoded and uploaded once per file, draws batched.
The pictures themselves are goldens (tests/render/golden_cases.py,
``sprite_*`` and ``orient_*``)."""
import math
import struct
import zlib

import numpy as np
import pytest
from PIL import Image

from kfeditor.core.scene.look import DEFAULT_COLOR, Orient, Sprite
from kfeditor.core.scene.model import load_scene
from kfeditor.core.view import Ortho2D
from kfeditor.render import headless
from kfeditor.render.sprites import ObjectLook, SpriteItem, image_box

from .golden_cases import SCENES


def _demo():
    return load_scene(str(SCENES / "demo.json"))


def _straight(direction=(1.0, 0.0)):
    """A straight path through the origin: heading ``direction`` everywhere, the object at (0, 0) at t=0.5."""
    from kfeditor.core.scene.model import Scene
    s = Scene.default()
    d = np.asarray(direction, np.float64) / np.hypot(*direction)
    s.path.set_points([(-200 * d).tolist(), (-100 * d).tolist(), (100 * d).tolist(), (200 * d).tolist()])
    return s


def _view(scale=1.0, w=400, h=300):
    return Ortho2D(w, h, center=(0.0, 0.0), scale=scale)


def _render(scene, look, t=0.5, view=None, w=400, h=300):
    return headless.render_frame(scene, w, h, time=t, object_look=look, view=view)


def _mask(img, rgb, tol=3):
    return (np.abs(img[..., :3].astype(int) - np.array(rgb)).max(axis=2) <= tol)


def _covered(img):
    """Pixels at least half covered by a magenta sprite over the paper (by the green channel)."""
    g = img[..., 1].astype(float)
    return (g < (245 + RED[1]) / 2) & (img[..., 0] > 150) & (img[..., 2] > 150)


def _extent(mask):
    ys, xs = np.nonzero(mask)
    return xs.min(), xs.max(), ys.min(), ys.max()


RED = (220, 30, 220)       # magenta: nothing else on the canvas is near it


def _red():
    return tuple(c / 255 for c in RED)


def test_default_look_is_todays_teapot(gl):
    scene = _demo()
    base = headless.render_frame(scene, 320, 240, time=0.62)
    assert np.array_equal(headless.render_frame(scene, 320, 240, time=0.62, object_look=ObjectLook()), base)
    # The teapot in today's colour and size, but written out: the general path draws the same pixels.
    same = ObjectLook(Sprite("teapot", color=DEFAULT_COLOR))
    assert np.array_equal(headless.render_frame(scene, 320, 240, time=0.62, object_look=same), base)


def test_teapot_colour_and_size_change_it(gl):
    scene = _demo()
    base = headless.render_frame(scene, 320, 240, time=0.62)
    red = headless.render_frame(scene, 320, 240, time=0.62, object_look=ObjectLook(Sprite("teapot", color=_red())))
    assert (red != base).any()
    diff = np.abs(red.astype(int) - base.astype(int)).max(axis=2) > 0
    x0, x1, y0, y1 = _extent(diff)
    assert x1 - x0 <= 56 and y1 - y0 <= 56          # only the object changed


def test_colour_is_exact_at_the_centre(gl):
    scene = _straight()
    for kind in ("circle", "square", "triangle", "arrow"):
        img = _render(scene, ObjectLook(Sprite(kind, color=_red())), view=_view())
        assert tuple(img[150, 200, :3]) == RED, kind      # the object sits on the view centre
    img = _render(scene, ObjectLook(Sprite("circle")), view=_view())
    assert tuple(img[150, 200, :3]) == tuple(round(c * 255) for c in DEFAULT_COLOR)


@pytest.mark.parametrize("scale", [0.5, 1.0, 3.0])
def test_screen_size_is_fifty_pixels_at_any_zoom(gl, scale):
    img = _render(_straight(), ObjectLook(Sprite("square", color=_red())), view=_view(scale))
    x0, x1, y0, y1 = _extent(_covered(img))
    assert x1 - x0 + 1 in (49, 50, 51) and y1 - y0 + 1 in (49, 50, 51)


@pytest.mark.parametrize("scale", [0.5, 1.0, 2.5])
def test_size_in_scene_units_scales_with_the_view(gl, scale):
    img = _render(_straight(), ObjectLook(Sprite("circle", size=80.0, color=_red())), view=_view(scale))
    x0, x1, y0, y1 = _extent(_covered(img))
    assert abs((x1 - x0 + 1) - 80 * scale) <= 1.5 and abs((y1 - y0 + 1) - 80 * scale) <= 1.5


def test_px_scale_multiplies_screen_size(gl):
    r = headless._renderer()
    r.px_scale = 2.0
    try:
        img = _render(_straight(), ObjectLook(Sprite("square", color=_red())), view=_view())
    finally:
        r.px_scale = 1.0
    x0, x1, _, _ = _extent(_covered(img))
    assert x1 - x0 + 1 in (99, 100, 101)


def test_shapes_point_along_the_heading(gl):
    """The triangle's and the arrow's tip is where the object heads: the
    pixels furthest ahead are a point on the axis, those furthest behind a
    wide edge (the triangle's base, the arrow's tail)."""
    for deg in (30.0, 150.0, -100.0):
        d = np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])
        for kind in ("triangle", "arrow"):
            for orient in (Orient(), Orient(upright=False)):
                img = _render(_straight(d), ObjectLook(Sprite(kind, color=_red()), orient), view=_view())
                ys, xs = np.nonzero(_covered(img))
                along = (xs - 200) * d[0] + (150 - ys) * d[1]        # image rows run down
                perp = -(xs - 200) * d[1] + (150 - ys) * d[0]
                front = perp[along > along.max() - 3]
                back = perp[along < along.min() + 3]
                assert np.ptp(front) < 5 and np.ptp(back) > 9, (kind, deg, orient)
                assert abs(along.max() + along.min()) < 3                # centred on its box


def _asym_png(path):
    """32 x 16: the left half red, the right half blue; the top row green."""
    a = np.zeros((16, 32, 4), np.uint8)
    a[..., 3] = 255
    a[:, :16, 0] = 255
    a[:, 16:, 2] = 255
    a[:2, :, :3] = (0, 255, 0)
    Image.fromarray(a, "RGBA").save(path)


def _pure(img):
    """Pixels of the test image: one channel high, the other two low."""
    c = img[..., :3].astype(int)
    hi, lo = c.max(axis=2), np.sort(c, axis=2)[..., 1]
    return (hi > 180) & (lo < 90)


def test_image_anchor_puts_that_point_on_the_object(gl, tmp_path):
    _asym_png(tmp_path / "a.png")
    scene = _straight((1.0, 0.0))
    # anchor (0, 0): the image's top-left corner at the object, the image to its lower right
    img = _render(scene, ObjectLook(Sprite("image", size=64.0, image="a.png", anchor=(0.0, 0.0)),
                                    base_dir=str(tmp_path)), view=_view())
    opaque = _pure(img)
    x0, x1, y0, y1 = _extent(opaque)
    assert abs(x0 - 200) <= 1 and abs(y0 - 150) <= 1 and abs(x1 - 263) <= 1 and abs(y1 - 181) <= 1
    assert img[165, 210, 0] > 200 and img[165, 250, 2] > 200          # red left, blue right
    # anchor (1, 1): the bottom-right corner at the object
    img = _render(scene, ObjectLook(Sprite("image", size=64.0, image="a.png", anchor=(1.0, 1.0)),
                                    base_dir=str(tmp_path)), view=_view())
    opaque = _pure(img)
    x0, x1, y0, y1 = _extent(opaque)
    assert abs(x1 - 199) <= 1 and abs(y1 - 149) <= 1 and abs(x0 - 136) <= 1 and abs(y0 - 118) <= 1


def test_image_heading_left_is_mirrored_unless_not_upright(gl, tmp_path):
    _asym_png(tmp_path / "a.png")
    scene = _straight((-1.0, 0.0))            # heading left
    look = ObjectLook(Sprite("image", size=64.0, image="a.png"), base_dir=str(tmp_path))
    img = _render(scene, look, view=_view())
    # mirrored, upright: forward (+x, the blue half) points left, the green top stays up
    assert img[150, 185, 2] > 200 and img[150, 215, 0] > 200
    assert img[135, 200, 1] > 200
    flipped = _render(scene, ObjectLook(look.sprite, Orient(upright=False), look.base_dir), view=_view())
    # turned by pi: blue half left as well, but the green top row now at the bottom
    assert flipped[150, 185, 2] > 200 and flipped[165, 200, 1] > 200 and flipped[135, 200, 1] < 100


def test_fixed_orientation_ignores_the_heading(gl):
    fixed = ObjectLook(Sprite("arrow", color=_red()), Orient(along_path=False))
    a = _render(_straight((1.0, 1.0)), fixed, view=_view())
    b = _render(_straight((-1.0, 0.3)), fixed, view=_view())
    assert np.array_equal(_mask(a, RED, 0), _mask(b, RED, 0))
    ys, xs = np.nonzero(_mask(a, RED, 40))
    assert xs.max() - 200 > 20 and 200 - xs.min() > 20 and ys.max() - ys.min() < 35   # lies along +x


def _bomb(path):
    ihdr = struct.pack(">IIBBBBB", 50_000, 50_000, 8, 6, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr
                     + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr)))


def test_missing_and_refused_images_draw_a_crossed_box(gl, tmp_path):
    _bomb(tmp_path / "bomb.png")
    painter = headless._renderer().sprite_painter()
    decodes = painter.images.decodes
    for name in ("missing.png", "bomb.png"):
        img = _render(_straight(), ObjectLook(Sprite("image", image=name), base_dir=str(tmp_path)), view=_view())
        box = np.abs(img[..., :3].astype(int) - np.array([199, 41, 41])).max(axis=2) < 40
        x0, x1, y0, y1 = _extent(box)
        assert 48 <= x1 - x0 <= 53 and 48 <= y1 - y0 <= 53          # a 50 px box (today's screen size)
        assert box[150, 200] and box[150 - 20, 200 - 20]            # the crossing and a diagonal
    errors = painter.images.errors
    assert "no such image file" in errors[str(tmp_path / "missing.png")]
    assert "more than 4096 px per side" in errors[str(tmp_path / "bomb.png")]
    assert painter.images.decodes == decodes                        # nothing was decoded


def test_an_image_is_decoded_and_uploaded_once(gl, tmp_path):
    _asym_png(tmp_path / "once.png")
    painter = headless._renderer().sprite_painter()
    d0, u0 = painter.images.decodes, painter.images.uploads
    look = ObjectLook(Sprite("image", image="once.png"), base_dir=str(tmp_path))
    other = ObjectLook(Sprite("image", image=str(tmp_path / "once.png"), size=40.0))       # the same file, absolute
    for t in np.linspace(0.1, 0.9, 9):
        _render(_straight(), look, t=float(t), view=_view())
        _render(_straight(), other, t=float(t), view=_view())
    assert painter.images.decodes - d0 == 1 and painter.images.uploads - u0 == 1


def test_draws_are_batched(gl, tmp_path):
    """Consecutive sprites sharing a texture are one instanced draw."""
    _asym_png(tmp_path / "b.png")
    from OpenGL import GL

    from kfeditor.render.gl import SavedState, TextureTarget
    headless._renderer()
    painter = headless._renderer().sprite_painter()
    view = _view()
    items = [SpriteItem(np.array([x, 0.0]), np.eye(2), 20.0, Sprite(k, color=_red()))
             for x, k in zip(range(-150, 150, 25), ["circle", "square", "triangle", "arrow"] * 3)]
    im = Sprite("image", image=str(tmp_path / "b.png"))
    images = [SpriteItem(np.array([x, 60.0]), np.eye(2), 20.0, im, im.image) for x in range(-150, 150, 30)]
    with SavedState():
        target = TextureTarget(400, 300)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, target.fbo)
        GL.glViewport(0, 0, 400, 300)
        GL.glClearColor(1, 1, 1, 1)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        n0 = painter.draw_calls
        painter.draw(items, np.zeros(2), view.projection_matrix(), 400, 300)
        assert painter.draw_calls - n0 == 1
        painter.draw(items + images, np.zeros(2), view.projection_matrix(), 400, 300)
        assert painter.draw_calls - n0 == 3
        pix = target.read()
        target.delete()
    # every one of the 12 shapes and 10 images was drawn
    assert _mask(pix, RED, 40).sum() > 12 * 100
    blue = (pix[..., 2] > 200) & (pix[..., 0] < 60)
    assert blue.sum() > 10 * 40


def test_image_box():
    assert image_box(200, 100, (0.5, 0.5)) == (-0.5, -0.25, 0.5, 0.25)
    assert image_box(100, 200, (0.0, 0.0)) == (0.0, -1.0, 0.5, 0.0)
    assert image_box(64, 64, (1.0, 1.0)) == (-1.0, 0.0, 0.0, 1.0)


def test_look_changes_redraw_and_idle_frames_do_not(gl):
    scene = _demo()
    r = headless._renderer()
    a = headless.render_frame(scene, 320, 240, time=0.3, object_look=ObjectLook(Sprite("circle")))
    n = r.frame_count
    b = headless.render_frame(scene, 320, 240, time=0.3, object_look=ObjectLook(Sprite("circle")))
    assert r.frame_count == n and np.array_equal(a, b)
    c = headless.render_frame(scene, 320, 240, time=0.3, object_look=ObjectLook(Sprite("square")))
    assert r.frame_count == n + 1 and (c != a).any()


def test_sprites_at_a_content_scale_of_two(gl):
    """A HiDPI editor (content scale 2): today's teapot and a sprite without
    a size are twice as large, a sprite with a size in scene units is not."""
    scene = _demo()
    r = headless._renderer()

    def extent(look, px):
        r.px_scale = px
        try:
            img = headless.render_frame(scene, 320, 240, time=0.62, object_look=look)
            empty = headless.render_frame(scene, 320, 240, time=None)      # no object at all
        finally:
            r.px_scale = 1.0
        x0, x1, y0, y1 = _extent(np.abs(img.astype(int) - empty.astype(int)).max(axis=2) > 24)
        return max(x1 - x0, y1 - y0) + 1
    for look, ratio in ((ObjectLook(), 2.0), (ObjectLook(Sprite("square", color=_red())), 2.0),
                        (ObjectLook(Sprite("square", size=120.0, color=_red())), 1.0)):
        small, large = extent(look, 1.0), extent(look, 2.0)
        assert abs(large / small - ratio) < 0.1, (look, small, large)
