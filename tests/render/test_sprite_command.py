"""``kfeditor render`` and ``kfeditor export`` with an object's look
(SPEC section 7): the sprite drawn, image files read relative to the
scene, a bad image refused (exit 2, naming it) before anything is written."""
import json

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from tests.tolerances import EXPORT_FRAMES_DEG, ROUND_OFF

PATH = {"points": [[0, 0], [100, 0], [200, 100], [300, 0], [400, 0]]}


def _scene(tmp_path, name="s.json", **obj):
    p = tmp_path / name
    p.write_text(json.dumps({"format": "kfeditor-scene", "version": 2,
                             "objects": [{"name": "ball", "path": PATH, **obj}]}))
    return p


def test_render_draws_the_objects_sprite(gl, tmp_path):
    p = _scene(tmp_path, sprite={"kind": "square", "size": 40, "color": "#dc1ed2"})
    out = tmp_path / "a.png"
    assert main(["render", str(p), "-o", str(out), "--time", "0.5", "--size", "400x300"]) == 0
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    magenta = (np.abs(img - [0xDC, 0x1E, 0xD2]).max(axis=2) <= 2)
    assert magenta.sum() > 200                      # a 40-unit square, a few hundred pixels here


def test_render_finds_images_next_to_the_scene(gl, tmp_path, monkeypatch):
    (tmp_path / "art").mkdir()
    a = np.zeros((20, 20, 4), np.uint8)
    a[..., 1] = 255
    a[..., 3] = 255
    Image.fromarray(a, "RGBA").save(tmp_path / "art" / "g.png")
    p = _scene(tmp_path, sprite={"kind": "image", "image": "art/g.png", "size": 60})
    monkeypatch.chdir("/")                          # relative to the scene file, not the working folder
    out = tmp_path / "g.png"
    assert main(["render", str(p), "-o", str(out), "--time", "0.3", "--size", "400x300"]) == 0
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert ((img[..., 1] > 240) & (img[..., 0] < 30) & (img[..., 2] < 30)).sum() > 300


@pytest.mark.parametrize("command", [["render", "-o", "{d}/x.png"], ["render", "-o", "{d}/x.gif"],
                                     ["export", "-o", "{d}/x.json"], ["export", "-o", "{d}/x.svg"],
                                     ["check"]])
def test_a_missing_image_exits_2_naming_it_and_writes_nothing(gl, tmp_path, capsys, command):
    p = _scene(tmp_path, sprite={"kind": "image", "image": "missing.png"})
    argv = [command[0], str(p)] + [a.format(d=tmp_path) for a in command[1:]]
    assert main(argv) == 2
    cap = capsys.readouterr()
    text = cap.out + cap.err
    assert "s.json: objects[0].sprite.image: " in text and "missing.png: no such image file" in text
    assert "Traceback" not in text
    assert not list(tmp_path.glob("x.*"))


def test_an_oversized_image_is_refused_from_its_header(gl, tmp_path, capsys):
    import struct
    import zlib
    ihdr = struct.pack(">IIBBBBB", 100_000, 100_000, 8, 6, 0, 0, 0)
    (tmp_path / "bomb.png").write_bytes(b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr
                                        + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr)))
    p = _scene(tmp_path, sprite={"kind": "image", "image": "bomb.png"})
    assert main(["render", str(p), "-o", str(tmp_path / "x.png")]) == 2
    assert "100000 x 100000 px, more than 4096 px per side" in capsys.readouterr().err


def test_export_embeds_the_image_and_turns_as_the_trace(tmp_path, capsys):
    Image.new("RGB", (16, 8), (255, 0, 0)).save(tmp_path / "logo.jpg")
    p = _scene(tmp_path, sprite={"kind": "image", "image": "logo.jpg"}, orient={"upright": False})
    out, rep = tmp_path / "a.json", tmp_path / "r.json"
    assert main(["export", str(p), "-o", str(out), "--report", str(rep)]) == 0
    doc = json.loads(out.read_text())
    assert doc["assets"][0]["p"].startswith("data:image/jpeg;base64,")
    assert doc["layers"][0]["ty"] == 0
    r = json.loads(rep.read_text())
    assert r["max_angle_deviation_deg"] < EXPORT_FRAMES_DEG and r["mirror_mismatches"] == 0


def test_export_orient_forces_along_path(tmp_path, capsys):
    p = _scene(tmp_path, sprite={"kind": "arrow"}, orient={"along_path": False, "offset": 30})
    still, turning = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["export", str(p), "-o", str(still)]) == 0
    assert main(["export", str(p), "-o", str(turning), "--orient"]) == 0
    r = json.loads(still.read_text())["layers"][0]["ks"]["r"]
    assert r["a"] == 0 and r["k"] == pytest.approx(-30.0, abs=ROUND_OFF)
    assert json.loads(turning.read_text())["layers"][0]["ks"]["r"]["a"] == 1


def test_every_object_in_its_own_look(gl, tmp_path, capsys):
    p = tmp_path / "two.json"
    p.write_text(json.dumps({"format": "kfeditor-scene", "version": 2, "objects": [
        {"name": "a", "path": PATH, "sprite": {"kind": "circle", "size": 40, "color": "#dc1ed2"}},
        {"name": "b", "path": {"points": [[0, 150], [100, 150], [200, 250], [300, 150], [400, 150]]},
         "sprite": {"kind": "square", "size": 40, "color": "#1edc28"}, "orient": {"along_path": False}}]}))
    out = tmp_path / "two.png"
    assert main(["render", str(p), "-o", str(out), "--time", "0.5", "--size", "400x300"]) == 0
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert (np.abs(img - [0xDC, 0x1E, 0xD2]).max(axis=2) <= 2).sum() > 200
    assert (np.abs(img - [0x1E, 0xDC, 0x28]).max(axis=2) <= 2).sum() > 200
    lottie = tmp_path / "two.json.lottie.json"
    assert main(["export", str(p), "-o", str(lottie), "--format", "lottie"]) == 0
    layers = {lay["nm"]: lay for lay in json.loads(lottie.read_text())["layers"]}
    assert layers["a"]["shapes"][0]["nm"] == "circle" and layers["b"]["shapes"][0]["nm"] == "square"
    assert layers["b"]["ks"]["r"] == {"a": 0, "k": 0.0} and layers["a"]["ks"]["r"]["a"] == 1
