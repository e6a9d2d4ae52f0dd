"""The many-object editor's model, without a window (issue 21): the active
object across list edits and undo, object fragments on the clipboard,
pasted names, the 1000-object limit, Reset's saved objects."""
import json

import numpy as np

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import MAX_OBJECTS, Scene, SceneObject
from kfeditor.ui.document import Document
from kfeditor.ui.object_list import add_operation, objects_text, parse_objects, paste_operation
from tests.ui.objects_scene import three_objects


def names(scene):
    return [o.name for o in scene.objects]


def test_the_active_object_is_kept_by_instance_across_reorder_delete_and_undo():
    doc = Document(three_objects())
    assert doc.active.name == "ball" and doc.active_index == 0
    doc.set_active(2)
    bird = doc.active
    assert doc.scene.set_locked(2, False).ok
    doc.commit("unlock")
    assert doc.scene.move_object(2, 0).ok
    doc.commit("move")
    assert doc.active is bird and doc.active_index == 0
    doc.set_active(1)                                   # ball, now at 1
    doc.remember_active()
    assert doc.scene.delete_object(1).ok
    doc.commit("delete")
    assert doc.active.name == "shadow" and doc.active_index == 1     # the one that came to its place
    assert doc.undo()
    assert names(doc.scene) == ["bird", "ball", "shadow"]
    assert doc.active.name == "shadow"
    doc.cycle_active(1)
    assert doc.active.name == "bird"
    doc.cycle_active(-1)
    assert doc.active.name == "shadow"


def test_an_empty_scene_has_a_placeholder_until_the_first_edit():
    doc = Document(Scene(objects=[]))
    ph = doc.active
    assert doc.active_index is None and not doc.scene.objects and ph.timeline is doc.scene
    assert ph.path.insert_end((1.0, 2.0)).ok
    doc.adopt(ph)
    assert doc.scene.objects == [ph] and doc.active_index == 0


def test_object_fragments_round_trip_and_only_tagged_text_adds_objects():
    scene = three_objects()
    text = objects_text([scene.object("shadow")], scene)
    doc = json.loads(text)
    assert doc["format"] == "kfeditor-scene" and doc["version"] == 2 and doc["fragment"] == "objects"
    objs, why = parse_objects(text)
    assert why == "" and [o.name for o in objs] == ["shadow"] and objs[0].span == (0.25, 0.75)
    assert parse_objects(scene.to_json()) == (None, "")                     # a scene: not objects
    assert parse_objects("hello") == (None, "")
    bad = json.loads(text)
    bad["objects"][0]["span"] = [0.8, 0.2]
    objs, why = parse_objects(json.dumps(bad))
    assert objs is None and "objects[0].span" in why


def test_pasted_names_get_numbers_and_stay_within_64_code_points():
    scene = three_objects()
    objs, _ = parse_objects(objects_text([scene.object("shadow"), scene.object("ball")], scene))
    r = paste_operation(objs, 1)(scene)
    assert r.ok and names(scene) == ["ball", "shadow", "shadow 2", "ball 2", "bird"] and r.index == 3
    r = paste_operation(objs)(scene)
    assert r.ok and names(scene)[-2:] == ["shadow 3", "ball 3"]
    long = "x" * 64
    scene2 = Scene(objects=[SceneObject(long)])
    objs, _ = parse_objects(objects_text(scene2.objects, scene2))
    assert paste_operation(objs)(scene2).ok
    assert names(scene2)[1] == "x" * 62 + " 2" and len(names(scene2)[1]) == 64


def test_a_paste_beyond_1000_objects_is_refused_and_changes_nothing():
    scene = Scene(objects=[SceneObject(f"o{k}") for k in range(MAX_OBJECTS - 1)])
    objs = [SceneObject("a"), SceneObject("b")]
    r = paste_operation(objs)(scene)
    assert not r.ok and "1000" in r.reason and len(scene.objects) == MAX_OBJECTS - 1
    assert paste_operation(objs[:1])(scene).ok and len(scene.objects) == MAX_OBJECTS


def test_add_with_a_short_path_goes_above_the_active_one():
    scene = three_objects()
    r = add_operation(True, 0)(scene)
    assert r.ok and r.index == 1 and names(scene)[1] == "object"
    assert scene.objects[1].path.n_keyframes == 3
    r = add_operation(False, None)(scene)
    assert r.ok and names(scene)[-1] == "object 2" and scene.objects[-1].path.n_keyframes == 0


def test_saved_objects_follow_the_last_save(tmp_path):
    f = tmp_path / "s.json"
    doc = Document(three_objects(), str(f))
    assert set(doc.saved_objects) == {"ball", "shadow", "bird"}
    doc.scene.object("ball").path = MotionPath(np.array([[0, 0], [1, 1], [2, 0], [3, 1.0]]))
    doc.save()
    assert np.array_equal(doc.saved_objects["ball"].path_points, doc.scene.object("ball").path.points)


def test_copied_objects_name_their_images_absolutely_and_paste_relative_to_the_scene(tmp_path):
    """SPEC section 7: the clipboard holds absolute image paths, made relative
    again where the objects land (or on save, for a scene of no folder)."""
    from kfeditor.core.scene.look import Sprite
    from kfeditor.ui.object_list import _images_for
    src = tmp_path / "a" / "b"
    obj = SceneObject("logo", MotionPath([[0, 0], [0, 0], [10, 0], [10, 0]]),
                      sprite=Sprite("image", image="img/logo.png"))
    scene = Scene(objects=[obj])
    text = objects_text(scene.objects, scene, str(src))
    assert json.loads(text)["objects"][0]["sprite"]["image"] == str(src / "img" / "logo.png")
    assert obj.sprite.image == "img/logo.png"                      # the copied scene keeps its own value
    objs, why = parse_objects(text)
    assert why == "" and objs[0].sprite.image == str(src / "img" / "logo.png")
    assert _images_for(objs, str(tmp_path / "a")) is False
    assert objs[0].sprite.image == "b/img/logo.png"                # relative to where it is pasted
    again, _ = parse_objects(text)
    assert _images_for(again, None) is True and again[0].sprite.image == str(src / "img" / "logo.png")
