"""Looks in scene files (SPEC section 7, v2.1): ``sprite`` and ``orient``
as optional keys of an object, left out at their defaults, refused with
their locations; the trace's ``rotation`` and ``mirrored``; ``check``
reading image headers (``dump`` never reads images); undo snapshots."""
import json
import math
import struct
import zlib

import numpy as np
import pytest

from kfeditor.cli import main
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.look import DEFAULT_ORIENT, DEFAULT_SPRITE, Orient, Sprite, orientation
from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.core.scene.validation import schema
from tests.tolerances import ROUND_OFF

PATH = {"points": [[0, 0], [100, 0], [200, 100], [100, 200], [0, 100], [-100, 100]]}


def _doc(**obj):
    return {"format": "kfeditor-scene", "version": 2,
            "objects": [{"name": "ball", "path": PATH, **obj}]}


def _write(tmp_path, doc, name="s.json"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def _png(path, w=8, h=8):
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr
                     + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr)))
    return path


def test_defaults_are_left_out_and_v2_0_files_unchanged(tmp_path):
    p = _write(tmp_path, _doc())
    s = load_scene(p)
    assert s.objects[0].sprite == DEFAULT_SPRITE and s.objects[0].orient == DEFAULT_ORIENT
    s.save(tmp_path / "out.json")
    obj = json.loads((tmp_path / "out.json").read_text())["objects"][0]
    assert "sprite" not in obj and "orient" not in obj
    s.objects[0].sprite = Sprite("teapot")            # the default, written out by the API: still left out
    s.save(tmp_path / "out2.json")
    assert (tmp_path / "out2.json").read_text() == (tmp_path / "out.json").read_text()


def test_looks_save_and_load(tmp_path):
    doc = _doc(sprite={"kind": "image", "image": "art/logo.png", "anchor": [0, 1], "size": 12.5},
               orient={"along_path": True, "upright": False, "offset": -30})
    s = load_scene(_write(tmp_path, doc))
    o = s.objects[0]
    assert o.sprite == Sprite("image", 12.5, None, "art/logo.png", (0.0, 1.0))
    assert o.orient == Orient(True, False, -30.0)
    s.save(tmp_path / "out.json")
    text = (tmp_path / "out.json").read_text()
    obj = json.loads(text)["objects"][0]
    assert list(obj)[-2:] == ["sprite", "orient"]                 # after span, visible, locked
    assert obj["sprite"] == {"kind": "image", "size": 12.5, "image": "art/logo.png", "anchor": [0.0, 1.0]}
    assert obj["orient"] == {"along_path": True, "upright": False, "offset": -30.0}
    again = load_scene(tmp_path / "out.json")
    assert again.objects[0].sprite == o.sprite and again.objects[0].orient == o.orient
    again.save(tmp_path / "out2.json")
    assert (tmp_path / "out2.json").read_text() == text             # stable


def test_key_order_after_the_other_object_fields(tmp_path):
    doc = _doc(span=[0.1, 0.9], visible=False, locked=True, sprite={"kind": "circle"}, orient={"offset": 5})
    s = load_scene(_write(tmp_path, doc))
    s.save(tmp_path / "o.json")
    assert list(json.loads((tmp_path / "o.json").read_text())["objects"][0]) == [
        "name", "path", "speed", "span", "visible", "locked", "sprite", "orient"]


@pytest.mark.parametrize("obj, where", [
    ({"sprite": {"kind": "hexagon"}}, "objects[0].sprite.kind"),
    ({"sprite": {"kind": "circle", "size": -2}}, "objects[0].sprite.size"),
    ({"sprite": {"kind": "circle", "size": 2e6}}, "objects[0].sprite.size"),
    ({"sprite": {"color": "#ggg000"}}, "objects[0].sprite.color"),
    ({"sprite": {"kind": "image"}}, "objects[0].sprite.image"),
    ({"sprite": {"kind": "arrow", "anchor": [0, 0]}}, "objects[0].sprite.anchor"),
    ({"sprite": {"kind": "image", "image": "a.png", "anchor": [0, 2]}}, "objects[0].sprite.anchor[1]"),
    ({"sprite": {"kind": "circle", "extra": 1}}, "objects[0].sprite"),
    ({"sprite": "circle"}, "objects[0].sprite"),
    ({"orient": {"upright": "no"}}, "objects[0].orient.upright"),
    ({"orient": {"offset": True}}, "objects[0].orient.offset"),
    ({"orient": {"turn": 1}}, "objects[0].orient"),
])
def test_bad_keys_are_refused_with_their_location(tmp_path, capsys, obj, where):
    p = _write(tmp_path, _doc(**obj))
    with pytest.raises(SceneError) as e:
        load_scene(p)
    assert where in [q.location for q in e.value.problems], e.value.problems
    assert main(["check", str(p)]) == 2
    out = capsys.readouterr()
    assert f"s.json: {where}: " in out.out and "Traceback" not in out.err


def test_problems_in_the_second_object(tmp_path):
    doc = _doc()
    doc["objects"].append({"name": "b", "path": PATH, "sprite": {"kind": "circle", "color": "blue"}})
    with pytest.raises(SceneError) as e:
        load_scene(_write(tmp_path, doc))
    assert [q.location for q in e.value.problems] == ["objects[1].sprite.color"]


def test_schema_describes_the_keys():
    obj = schema()["$defs"]["object"]["properties"]
    assert obj["sprite"]["properties"]["kind"]["enum"] == ["teapot", "circle", "square", "triangle", "arrow",
                                                           "image"]
    assert obj["orient"]["properties"]["upright"] == {"type": "boolean"}
    assert schema()["$id"] == "urn:kfeditor:scene:2.1"


def test_api_setters_check_and_undo_snapshots():
    s = Scene.default()
    o = s.objects[0]
    before = s.snapshot() if hasattr(s, "snapshot") else None
    with pytest.raises(ValueError):
        o.sprite = {"kind": "circle", "size": 0}
    with pytest.raises(ValueError):
        o.sprite = "circle"
    with pytest.raises(ValueError):
        o.orient = {"offset": float("nan")}
    r0 = o.revision
    o.sprite = {"kind": "square", "color": "#102030"}
    o.orient = Orient(upright=False)
    assert o.revision != r0 and o.sprite.kind == "square"
    if before is not None:
        s.restore(before)
        assert s.objects[0].sprite == DEFAULT_SPRITE and s.objects[0].orient == DEFAULT_ORIENT


# -- the trace --------------------------------------------------------------------

def test_trace_has_rotation_and_mirrored(tmp_path):
    for orient in (Orient(), Orient(upright=False), Orient(offset=40.0), Orient(along_path=False, offset=-90.0)):
        s = load_scene(_write(tmp_path, _doc()))
        s.objects[0].orient = orient
        tr = s.trace(frames=50)
        frames = tr["objects"][0]["frames"]
        angle = np.array([f["angle"] for f in frames])
        rot, mir = orientation(angle, orient)
        assert [f["rotation"] for f in frames] == rot.tolist()
        assert [f["mirrored"] for f in frames] == mir.tolist()
        assert all(-math.pi < f["rotation"] <= math.pi for f in frames)
        if orient == Orient():
            assert any(mir) and not all(mir)      # the path heads left for a while
            for f in frames:                       # rotation = angle, or angle - pi mirrored (wrapped)
                want = f["angle"] - (math.pi if f["mirrored"] else 0.0)
                assert abs(math.remainder(f["rotation"] - want, 2 * math.pi)) < ROUND_OFF


def test_trace_nulls_without_a_position(tmp_path):
    doc = {"format": "kfeditor-scene", "version": 2, "objects": [{"name": "e", "path": {"points": []}}]}
    frames = load_scene(_write(tmp_path, doc)).trace(frames=3)["objects"][0]["frames"]
    assert all(f["rotation"] is None and f["mirrored"] is None and f["x"] is None for f in frames)


# -- image files ---------------------------------------------------------------------

def test_check_reads_image_headers_relative_to_the_scene(tmp_path, capsys):
    (tmp_path / "art").mkdir()
    _png(tmp_path / "art" / "logo.png")
    p = _write(tmp_path, _doc(sprite={"kind": "image", "image": "art/logo.png"}))
    assert main(["check", str(p)]) == 0 and capsys.readouterr().out == "ok\n"
    p = _write(tmp_path, _doc(sprite={"kind": "image", "image": "art/gone.png"}), "gone.json")
    assert main(["check", str(p)]) == 2
    out = capsys.readouterr().out
    assert "gone.json: objects[0].sprite.image: " in out and "art/gone.png: no such image file" in out
    _png(tmp_path / "big.png", 5000, 10)
    p = _write(tmp_path, _doc(sprite={"kind": "image", "image": str(tmp_path / "big.png")}), "big.json")
    assert main(["check", str(p)]) == 2
    assert "5000 x 10 px, more than 4096 px per side" in capsys.readouterr().out


def test_loading_and_dump_never_read_images(tmp_path, capsys, monkeypatch):
    from kfeditor.core.scene import look
    p = _write(tmp_path, _doc(sprite={"kind": "image", "image": "nowhere.png"}))
    calls = []
    monkeypatch.setattr(look, "image_header", lambda *a: calls.append(a))
    s = load_scene(p)
    assert s.objects[0].sprite.image == "nowhere.png"
    assert main(["dump", str(p), "--frames", "3"]) == 0
    assert json.loads(capsys.readouterr().out)["objects"][0]["frames"][0]["rotation"] is not None
    assert calls == []
