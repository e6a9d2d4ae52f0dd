"""kfeditor.core.scene.look: sprites and orientation (SPEC section 7): the key
rules with their locations, the JSON form, the drawn rotation and
mirroring, and the image header check (standard library, before decoding)."""
import math
import struct
import zlib

import numpy as np
import pytest

from kfeditor.core.scene import look
from kfeditor.core.scene.look import (
    DEFAULT_ORIENT,
    DEFAULT_SPRITE,
    ImageError,
    Orient,
    Sprite,
    image_header,
    image_problem,
    orient_from_json,
    orient_problems,
    orient_to_json,
    orientation,
    orientation_matrix,
    sprite_from_json,
    sprite_problems,
    sprite_to_json,
)
from tests.tolerances import ROUND_OFF, ULPS

LOC = "objects[2].sprite"


def _locs(problems):
    return [p.location for p in problems]


# -- defaults and JSON ----------------------------------------------------------

def test_defaults_are_todays_look():
    assert DEFAULT_SPRITE == Sprite("teapot", None, None, None, (0.5, 0.5))
    assert DEFAULT_SPRITE.rgb == (0.16, 0.42, 0.92)
    assert DEFAULT_ORIENT == Orient(True, True, 0.0)
    assert sprite_to_json(DEFAULT_SPRITE) is None and orient_to_json(DEFAULT_ORIENT) is None
    assert sprite_from_json(None) == DEFAULT_SPRITE and orient_from_json(None) == DEFAULT_ORIENT
    assert sprite_from_json({}) == DEFAULT_SPRITE and orient_from_json({}) == DEFAULT_ORIENT
    assert sprite_to_json(sprite_from_json({"kind": "teapot"})) is None


@pytest.mark.parametrize("value", [
    {"kind": "circle"},
    {"kind": "arrow", "size": 12.5, "color": "#e03030"},
    {"kind": "square", "size": 1e6},
    {"kind": "triangle", "color": "#00ff7f"},
    {"kind": "teapot", "size": 40},
    {"kind": "image", "image": "logo.png", "anchor": [0.0, 1.0]},
    {"kind": "image", "size": 3, "image": "/abs/photo.jpg", "anchor": [0.25, 0.75]},
])
def test_sprite_json_round_trip(value):
    s = sprite_from_json(value, LOC)
    out = sprite_to_json(s)
    assert sprite_from_json(out) == s
    assert list(out) == [k for k in look.SPRITE_KEYS if k in out]      # stable key order
    assert out["kind"] == value["kind"]


def test_sprite_values():
    s = sprite_from_json({"kind": "arrow", "size": 20, "color": "#FF8000"})
    assert s.size == 20.0 and isinstance(s.size, float)
    assert s.color == (1.0, 128 / 255, 0.0)
    assert sprite_to_json(s)["color"] == "#ff8000"
    im = sprite_from_json({"kind": "image", "image": "a.png"})
    assert im.anchor == (0.5, 0.5)
    assert sprite_to_json(im) == {"kind": "image", "image": "a.png", "anchor": [0.5, 0.5]}


def test_orient_json_round_trip():
    for v in ({"along_path": False}, {"upright": False}, {"offset": 90}, {"offset": -12.5, "upright": False}):
        o = orient_from_json(v)
        assert orient_from_json(orient_to_json(o)) == o
        assert list(orient_to_json(o)) == list(look.ORIENT_KEYS)
    off = orient_to_json(Orient(offset=90))["offset"]
    assert off == 90.0 and isinstance(off, float)


# -- rules and locations -----------------------------------------------------------

@pytest.mark.parametrize("value, where, words", [
    ([1, 2], LOC, "must be an object"),
    ({"kind": "star"}, f"{LOC}.kind", "must be one of"),
    ({"kind": 3}, f"{LOC}.kind", "must be one of"),
    ({"size": 0}, f"{LOC}.size", "(0, 1e6]"),
    ({"size": -1}, f"{LOC}.size", "(0, 1e6]"),
    ({"size": 1e6 + 1}, f"{LOC}.size", "(0, 1e6]"),
    ({"size": True}, f"{LOC}.size", "a boolean"),
    ({"size": "10"}, f"{LOC}.size", "must be a number"),
    ({"color": "red"}, f"{LOC}.color", "#rrggbb"),
    ({"color": "#12345"}, f"{LOC}.color", "#rrggbb"),
    ({"color": "#12345g"}, f"{LOC}.color", "#rrggbb"),
    ({"color": [1, 0, 0]}, f"{LOC}.color", "#rrggbb"),
    ({"kind": "image"}, f"{LOC}.image", "needs an image file"),
    ({"kind": "circle", "image": "a.png"}, f"{LOC}.image", 'only to a sprite of kind "image"'),
    ({"image": "a.png"}, f"{LOC}.image", 'only to a sprite of kind "image"'),
    ({"kind": "square", "anchor": [0.5, 0.5]}, f"{LOC}.anchor", 'only to a sprite of kind "image"'),
    ({"kind": "image", "image": ""}, f"{LOC}.image", "non-empty string"),
    ({"kind": "image", "image": 7}, f"{LOC}.image", "non-empty string"),
    ({"kind": "image", "image": "a.png", "anchor": [0.5]}, f"{LOC}.anchor", "two numbers"),
    ({"kind": "image", "image": "a.png", "anchor": [0.5, 1.5]}, f"{LOC}.anchor[1]", "in [0, 1]"),
    ({"kind": "image", "image": "a.png", "anchor": [-0.1, 0]}, f"{LOC}.anchor[0]", "in [0, 1]"),
    ({"kind": "image", "image": "a.png", "anchor": [False, 0]}, f"{LOC}.anchor[0]", "boolean"),
    ({"kind": "circle", "shape": 1}, LOC, 'unknown key "shape"'),
])
def test_sprite_rules(value, where, words):
    problems = sprite_problems(value, LOC)
    assert where in _locs(problems), problems
    assert any(words in p.message for p in problems if p.location == where), problems
    with pytest.raises(ValueError):
        sprite_from_json(value, LOC)


def test_sprite_reports_every_problem():
    problems = sprite_problems({"kind": "circle", "size": 0, "color": "blue", "x": 1}, LOC)
    assert sorted(_locs(problems)) == sorted([LOC, f"{LOC}.size", f"{LOC}.color"])


@pytest.mark.parametrize("value, where", [
    ("yes", "objects[0].orient"),
    ({"along_path": 1}, "objects[0].orient.along_path"),
    ({"upright": "true"}, "objects[0].orient.upright"),
    ({"offset": True}, "objects[0].orient.offset"),
    ({"offset": "90"}, "objects[0].orient.offset"),
    ({"offset": 2e6}, "objects[0].orient.offset"),
    ({"spin": 1}, "objects[0].orient"),
])
def test_orient_rules(value, where):
    assert where in _locs(orient_problems(value, "objects[0].orient"))
    with pytest.raises(ValueError):
        orient_from_json(value)


def test_constructors_check():
    with pytest.raises(ValueError):
        Sprite("hexagon")
    with pytest.raises(ValueError):
        Sprite("circle", size=0.0)
    with pytest.raises(ValueError):
        Sprite("circle", color=(1.0, 2.0, 0.0))
    with pytest.raises(ValueError):
        Sprite("image")
    with pytest.raises(ValueError):
        Orient(offset=float("nan"))
    assert Sprite("circle", size=3).size == 3.0


def test_schema_agrees_with_rules():
    jsonschema = pytest.importorskip("jsonschema")
    good = [{"kind": "circle", "size": 2, "color": "#aabbcc"},
            {"kind": "image", "image": "x.png", "anchor": [0, 1]}]
    for v in good:
        jsonschema.validate(v, look.SPRITE_SCHEMA)
    for v in ({"kind": "star"}, {"size": 0}, {"color": "red"}, {"anchor": [2, 0]}, {"zz": 1}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(v, look.SPRITE_SCHEMA)
        assert sprite_problems(v, "s")
    jsonschema.validate({"along_path": False, "upright": True, "offset": -30}, look.ORIENT_SCHEMA)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"along_path": 1}, look.ORIENT_SCHEMA)


# -- orientation -----------------------------------------------------------------

def _deg(x):
    return np.radians(np.asarray(x, dtype=np.float64))


def test_orientation_default_right_and_left():
    a = _deg([0, 30, 89, -60, 135, -135, 180, -179])
    rot, mir = orientation(a)
    assert mir.tolist() == [False, False, False, False, True, True, True, True]
    np.testing.assert_allclose(rot[:4], a[:4], atol=ULPS)
    np.testing.assert_allclose(rot[4:], _deg([-45, 45, 0, 1]), atol=ROUND_OFF)


def test_orientation_vertical_is_never_mirrored():
    # cos(pi/2) is about 6e-17, cos(-pi/2) too: within the tie
    rot, mir = orientation(np.array([math.pi / 2, -math.pi / 2, math.pi / 2 + 2e-9]))
    assert mir.tolist() == [False, False, True]
    assert rot[0] == math.pi / 2 and rot[1] == -math.pi / 2


def test_orientation_not_upright_and_not_along_path():
    a = _deg([170, -100, 10])
    rot, mir = orientation(a, Orient(upright=False))
    assert not mir.any()
    np.testing.assert_allclose(rot, a)
    rot, mir = orientation(a, Orient(along_path=False, offset=30))
    assert not mir.any()
    np.testing.assert_allclose(rot, _deg([30, 30, 30]))
    rot, mir = orientation(a, Orient(along_path=False, offset=-270))
    np.testing.assert_allclose(rot, _deg([90, 90, 90]))


def test_orientation_offset_added_after_mirroring():
    rot, mir = orientation(_deg([170.0, 10.0]), Orient(offset=45))
    assert mir.tolist() == [True, False]
    np.testing.assert_allclose(rot, _deg([170 - 180 + 45, 55]))
    rot, _ = orientation(_deg([170.0]), Orient(offset=200))      # -10 + 200 = 190 -> -170
    np.testing.assert_allclose(rot, _deg([-170]), atol=ROUND_OFF)


def test_rotation_range_is_half_open():
    rng = np.random.default_rng(3)
    a = rng.uniform(-math.pi, math.pi, 20000)
    for o in (Orient(), Orient(offset=179.9), Orient(offset=-720), Orient(upright=False, offset=180),
              Orient(along_path=False, offset=540)):
        rot, _ = orientation(a, o)
        assert ((rot > -math.pi) & (rot <= math.pi)).all()
    assert orientation(np.array([0.0]), Orient(offset=180))[0][0] == math.pi
    assert orientation(np.array([0.0]), Orient(offset=-180))[0][0] == math.pi


def test_orientation_nan_and_shapes():
    rot, mir = orientation(np.array([np.nan, 0.0]))
    assert np.isnan(rot[0]) and not mir[0] and rot[1] == 0.0
    rot, mir = orientation(np.array([np.nan]), Orient(along_path=False, offset=10))
    assert np.isnan(rot[0])
    rot, mir = orientation(0.5)
    assert rot.shape == () and mir.shape == ()


def test_matrix_matches_rotation_and_todays_teapot():
    from kfeditor.render.canvas_kinds import object_rotation
    for deg in np.linspace(-180, 180, 73) + 0.3:
        a = math.radians(deg)
        m = orientation_matrix(a)
        assert np.array_equal(m, object_rotation(a))           # today's teapot, bit for bit
        rot, mir = orientation(np.array([a]), Orient(offset=20))
        want = np.array([[math.cos(rot[0]), -math.sin(rot[0])], [math.sin(rot[0]), math.cos(rot[0])]])
        if mir[0]:
            want = want @ np.diag([-1.0, 1.0])
        np.testing.assert_allclose(orientation_matrix(a, Orient(offset=20)), want, atol=ROUND_OFF)
    assert np.array_equal(orientation_matrix(float("nan")), np.eye(2))


# -- image headers -----------------------------------------------------------------

def _png_bytes(w, h, crc_ok=True):
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    crc = zlib.crc32(b"IHDR" + ihdr) ^ (0 if crc_ok else 1)
    return (b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr + struct.pack(">I", crc)
            + struct.pack(">I", 0) + b"IEND" + struct.pack(">I", zlib.crc32(b"IEND")))


def _jpeg_bytes(w, h, app=True, sof=0xC0):
    out = b"\xff\xd8"
    if app:
        out += b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\x00" + b"\x01\x01\x00\x00\x01\x00\x01\x00\x00"
    out += b"\xff\xff" + bytes([0xFF, sof]) + struct.pack(">HBHHB", 11, 8, h, w, 1) + b"\x01\x11\x00"
    return out + b"\xff\xd9"


def test_real_images_from_pillow(tmp_path):
    Image = pytest.importorskip("PIL.Image")
    Image.new("RGBA", (37, 21), (255, 0, 0, 128)).save(tmp_path / "a.png")
    Image.new("RGB", (640, 480), (0, 90, 200)).save(tmp_path / "b.jpg", quality=80)
    Image.new("RGB", (33, 17)).save(tmp_path / "c.jpg", progressive=True)
    assert image_header(tmp_path / "a.png") == ("png", 37, 21)
    assert image_header(tmp_path / "b.jpg") == ("jpeg", 640, 480)
    assert image_header(str(tmp_path / "c.jpg")) == ("jpeg", 33, 17)


def test_header_limits_before_decoding(tmp_path):
    # A 100-byte file claiming 100000 x 100000 px (a decompression bomb): refused from its header.
    (tmp_path / "bomb.png").write_bytes(_png_bytes(100_000, 100_000))
    with pytest.raises(ImageError, match="100000 x 100000 px, more than 4096"):
        image_header(tmp_path / "bomb.png")
    (tmp_path / "wide.jpg").write_bytes(_jpeg_bytes(4097, 10, sof=0xC2))
    with pytest.raises(ImageError, match="4097 x 10 px"):
        image_header(tmp_path / "wide.jpg")
    (tmp_path / "edge.png").write_bytes(_png_bytes(4096, 4096))
    assert image_header(tmp_path / "edge.png") == ("png", 4096, 4096)
    assert image_header_with_fill(tmp_path) == ("jpeg", 12, 34)


def image_header_with_fill(tmp_path):
    p = tmp_path / "fill.jpg"
    p.write_bytes(_jpeg_bytes(12, 34, app=False))
    return image_header(p)


def test_header_file_size_limit(tmp_path):
    big = tmp_path / "big.png"
    with open(big, "wb") as f:
        f.write(_png_bytes(10, 10))
        f.truncate(look.MAX_IMAGE_BYTES + 1)          # sparse: no 64 MiB written
    with pytest.raises(ImageError, match="more than 64 MiB"):
        image_header(big)


@pytest.mark.parametrize("data, words", [
    (b"", "not a PNG or JPEG"),
    (b"GIF89a\x01\x00\x01\x00", "not a PNG or JPEG"),
    (b"\x89PNG\r\n\x1a\n", "corrupt PNG"),
    (None, "corrupt PNG"),                  # bad CRC
    (b"\xff\xd8\xff\xe0\x00", "corrupt JPEG"),
    (b"\xff\xd8\xff\xda\x00\x02", "corrupt JPEG"),
    (b"\xff\xd8\xff\xe0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00\x00\x00", "corrupt JPEG"),
    ("zero", "corrupt PNG header (size 0 x 5)"),
])
def test_header_refuses_corrupt_files(tmp_path, data, words):
    if data is None:
        data = _png_bytes(10, 10, crc_ok=False)
    elif data == "zero":
        data = _png_bytes(0, 5)
    p = tmp_path / "x.img"
    p.write_bytes(data)
    with pytest.raises(ImageError, match="x.img: ") as e:
        image_header(p)
    assert words in str(e.value)


def test_missing_and_unreadable(tmp_path):
    with pytest.raises(ImageError, match="no such image file"):
        image_header(tmp_path / "nope.png")
    with pytest.raises(ImageError, match="not a file"):
        image_header(tmp_path)


def test_image_problem_resolves_relative_paths(tmp_path):
    (tmp_path / "art").mkdir()
    (tmp_path / "art" / "logo.png").write_bytes(_png_bytes(8, 8))
    ok = Sprite("image", image="art/logo.png")
    assert image_problem(ok, tmp_path, LOC) is None
    assert image_problem(Sprite("image", image=str(tmp_path / "art" / "logo.png")), "/elsewhere", LOC) is None
    p = image_problem(Sprite("image", image="art/missing.png"), tmp_path, LOC)
    assert p.location == f"{LOC}.image" and "missing.png" in p.message and "no such image file" in p.message
    assert image_problem(Sprite("circle"), tmp_path, LOC) is None


def test_image_paths_follow_save_as(tmp_path):
    from kfeditor.core.scene.look import absolute_image, rebase_image, relative_image, with_image
    old, new = tmp_path / "a" / "scenes", tmp_path / "b"
    assert rebase_image("logo.png", old, new) == "../a/scenes/logo.png"
    assert rebase_image("../art/logo.png", old, tmp_path / "a") == "art/logo.png"
    assert rebase_image("logo.png", old, old) == "logo.png"
    assert rebase_image("/abs/logo.png", old, new) == "/abs/logo.png"        # absolute: as written
    assert rebase_image("logo.png", None, new) == "logo.png"
    a = absolute_image("art/logo.png", old)
    assert a == str(old / "art" / "logo.png") and absolute_image(a, new) == a
    assert relative_image(a, old) == "art/logo.png" and relative_image(a, new) == "../a/scenes/art/logo.png"
    assert relative_image("art/logo.png", new) == "art/logo.png"
    s = Sprite("image", image="x.png", anchor=(0.0, 1.0), size=3.0)
    assert with_image(s, "y.png") == Sprite("image", 3.0, None, "y.png", (0.0, 1.0))
    assert with_image(Sprite("circle"), "y.png") == Sprite("circle")


def test_save_as_and_recovery_rewrite_copies(tmp_path):
    from kfeditor.core.scene.look import images_absolute, images_for_save
    from kfeditor.core.scene.model import Scene
    s = Scene.default()
    s.objects[0].sprite = Sprite("image", image="art/logo.png")
    rev = s.objects[0].revision
    old = tmp_path / "a"
    same = images_for_save(s, str(old), old / "x.json")
    assert same is s                                                # same folder: nothing to rewrite
    moved = images_for_save(s, str(old), tmp_path / "b" / "x.json")
    assert moved is not s and moved.objects[0].sprite.image == "../a/art/logo.png"
    assert s.objects[0].sprite.image == "art/logo.png" and s.objects[0].revision == rev   # untouched
    absolute = images_absolute(s, str(old))
    assert absolute.objects[0].sprite.image == str(old / "art" / "logo.png")
    back = images_for_save(absolute, None, tmp_path / "c" / "y.json", relative_absolutes=True)
    assert back.objects[0].sprite.image == "../a/art/logo.png"
    kept = images_for_save(absolute, None, tmp_path / "c" / "y.json")
    assert kept is absolute                                         # an absolute path as written stays
