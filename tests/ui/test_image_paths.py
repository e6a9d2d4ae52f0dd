"""Image sprites and the editor's files (SPEC section 7): opening a scene
whose image is missing says which file, Save As into another folder
rewrites relative image paths (the scene being edited and its undo keep
theirs), the recovery file holds absolute paths, made relative again on
save.  No window needed (kfeditor.ui.sessions imports no imgui)."""
import json

from kfeditor.core.scene.look import Sprite

from .test_sessions import make


def _scene_file(folder, image):
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / "s.json"
    p.write_text(json.dumps({"format": "kfeditor-scene", "version": 2, "objects": [
        {"name": "logo", "path": {"points": [[0, 0], [10, 0], [20, 5], [30, 0]]},
         "sprite": {"kind": "image", "image": image}}]}))
    return p


def _image_in(path):
    return json.loads(path.read_text())["objects"][0]["sprite"]["image"]


def test_opening_a_scene_with_a_missing_image_says_which_file(tmp_path):
    p = _scene_file(tmp_path / "a", "art/gone.png")
    s, doc, _, _, notes = make(tmp_path)
    assert s.open_file(str(p))
    assert doc.scene.objects[0].sprite.image == "art/gone.png"      # kept as written
    assert "objects[0].sprite.image" in notes[-1] and "gone.png: no such image file" in notes[-1]
    assert "crossed box" in notes[-1]
    s.save()
    assert _image_in(p) == "art/gone.png"                            # saved as written


def test_save_as_into_another_folder_rewrites_relative_paths(tmp_path):
    p = _scene_file(tmp_path / "a", "art/logo.png")
    s, doc, chooser, _, _ = make(tmp_path)
    s.open_file(str(p))
    rev = doc.scene.objects[0].revision
    (tmp_path / "b").mkdir()
    s.save_as()
    chooser.pick(tmp_path / "b" / "copy.json")
    assert _image_in(tmp_path / "b" / "copy.json") == "../a/art/logo.png"
    assert doc.scene.objects[0].sprite.image == "art/logo.png" and doc.scene.objects[0].revision == rev
    assert not doc.dirty
    s.save()                                                          # again, to the new file
    assert _image_in(tmp_path / "b" / "copy.json") == "../a/art/logo.png"
    s.save_as()
    chooser.pick(tmp_path / "a" / "back.json")
    assert _image_in(tmp_path / "a" / "back.json") == "art/logo.png"


def test_absolute_paths_are_kept(tmp_path):
    p = _scene_file(tmp_path / "a", str(tmp_path / "art" / "logo.png"))
    s, doc, chooser, _, _ = make(tmp_path)
    s.open_file(str(p))
    (tmp_path / "b").mkdir()
    s.save_as()
    chooser.pick(tmp_path / "b" / "c.json")
    assert _image_in(tmp_path / "b" / "c.json") == str(tmp_path / "art" / "logo.png")


def test_recovery_holds_absolute_paths_made_relative_on_save(tmp_path):
    p = _scene_file(tmp_path / "a", "art/logo.png")
    s, doc, _, _, _ = make(tmp_path)
    s.open_file(str(p))
    doc.scene.objects[0].sprite = Sprite("image", size=5.0, image="art/logo.png")
    doc.commit("size")
    s.write_recovery()
    rec = json.loads(s.recovery.file.read_text())
    assert rec["scene"]["objects"][0]["sprite"]["image"] == str(tmp_path / "a" / "art" / "logo.png")
    assert doc.scene.objects[0].sprite.image == "art/logo.png"       # the document keeps its own
    s.recovery.close()                     # the first editor is gone: its recovery file is offered
    s2, doc2, _, _, _ = make(tmp_path, offer_recovery=True)
    s2.restore_recovery()
    assert doc2.scene.objects[0].sprite.image == str(tmp_path / "a" / "art" / "logo.png")
    s2.save()                                                         # to the file it came from
    assert _image_in(p) == "art/logo.png"
