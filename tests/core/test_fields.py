"""Every declared field, end to end (docs/architecture.md, "Adding a
field"): its default, left out of the file at its default where it says
so, a file round trip, undo and redo, a refusal located at its key, its
place in the generated schema; and a field declared in a test (a
throwaway) gets all of that with nothing else written for it."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path as FsPath

import pytest

from kfeditor.core.editing.history import History
from kfeditor.core.errors import SceneError
from kfeditor.core.scene import fields, validation
from kfeditor.core.scene.fields import Field, fields_of, schema_slot
from kfeditor.core.scene.model import Scene, SceneObject, load_scene
from kfeditor.core.scene.playback import Timeline

ROOT = FsPath(__file__).resolve().parents[2]
SCENE_FIELDS = [("Scene", f) for f in fields_of(Scene)]
OBJECT_FIELDS = [("SceneObject", f) for f in fields_of(SceneObject)]
ALL = SCENE_FIELDS + OBJECT_FIELDS
IDS = [f"{o}.{f.name}" for o, f in ALL]
PATH = [[0, 0], [0, 0], [100, 0], [200, 50], [300, 0], [300, 0]]
SPEED = [[-0.25, -0.25], [0, 0], [0.5, 0.5], [1, 1], [1.25, 1.25]]


def base() -> dict:
    return {"format": "kfeditor-scene", "version": 2, "animation": {},
            "objects": [{"name": "object", "path": {"points": PATH}, "speed": {"points": SPEED}}]}


def put(d: dict, where: tuple, value) -> None:
    for k in where[:-1]:
        d = d.setdefault(k, {})
    d[where[-1]] = value


def get(d: dict, where: tuple):
    for k in where:
        d = d[k]
    return d


def holder(doc: dict, owner: str) -> dict:
    return doc if owner == "Scene" else doc["objects"][0]


def model(scene: Scene, owner: str):
    return scene if owner == "Scene" else scene.objects[0]


def location(owner: str, f: Field) -> str:
    return f.location if owner == "Scene" else "objects[0]." + f.location


@pytest.mark.parametrize("owner, f", ALL, ids=IDS)
def test_default_and_left_out_at_its_default(owner, f):
    s = Scene.from_dict(base())
    assert getattr(model(s, owner), f.name) == f.default
    saved = holder(s.to_dict(), owner)
    try:
        get(saved, f.where)
        present = True
    except KeyError:
        present = False
    assert present == (not f.omit_default or f.name == "name")


@pytest.mark.parametrize("owner, f", ALL, ids=IDS)
def test_round_trip_through_a_file(owner, f, tmp_path):
    doc = base()
    put(holder(doc, owner), f.where, f.example)
    p = tmp_path / "s.json"
    p.write_text(json.dumps(doc))
    s = load_scene(p)
    value = getattr(model(s, owner), f.name)
    assert value != f.default
    assert f.write(value) == f.example
    s.save(p)
    assert get(holder(json.loads(p.read_text()), owner), f.where) == f.example


@pytest.mark.parametrize("owner, f", ALL, ids=IDS)
def test_undo_and_redo(owner, f):
    s = Scene.from_dict(base())
    h = History(s.snapshot())
    target = model(s, owner)
    setattr(target, f.name, f.read(f.example))
    h.commit(s.snapshot(), f.name)
    changed = getattr(target, f.name)
    s.restore(h.undo())
    assert getattr(model(s, owner), f.name) == f.default
    s.restore(h.redo())
    assert getattr(model(s, owner), f.name) == changed


@pytest.mark.parametrize("owner, f", ALL, ids=IDS)
def test_a_bad_value_is_refused_at_its_location(owner, f):
    doc = base()
    put(holder(doc, owner), f.where, f.bad)
    with pytest.raises(SceneError) as err:
        Scene.from_dict(doc)
    locs = [p.location for p in err.value.problems]
    want = location(owner, f)
    assert any(loc == want or loc.startswith(want + "[") for loc in locs), (want, locs)
    s = Scene.from_dict(base())
    with pytest.raises(ValueError):
        setattr(model(s, owner), f.name, f.bad)       # the API refuses it too


@pytest.mark.parametrize("owner, f", ALL, ids=IDS)
def test_the_published_schema_holds_its_schema(owner, f):
    holder_, key = schema_slot(validation.schema(), owner, f)
    assert holder_[key] == f.schema


def test_the_playback_timeline_checks_as_the_scene_does():
    for f in fields_of(Timeline):
        with pytest.raises(ValueError):
            Timeline(**{f.name: f.bad})
    assert [f.name for f in fields_of(Timeline)] == [f.name for f in fields_of(Scene)]
    with pytest.raises(ValueError):
        Timeline(frames=10**9)
    with pytest.raises(ValueError):
        Timeline(fps=1e6)


def check_note(value: object) -> str:
    if not isinstance(value, str) or len(value) > 20:
        raise ValueError(f"a note is a string of at most 20 characters, not {value!r}")
    return value


@pytest.fixture
def throwaway(monkeypatch):
    """A field declared on the object class for this test only."""
    f = Field(("note",), "", check_note, {"type": "string", "maxLength": 20}, omit_default=True,
              doc="a note", example="hello", bad="x" * 30)
    monkeypatch.setattr(SceneObject, "note", f, raising=False)
    f.__set_name__(SceneObject, "note")
    monkeypatch.setattr(validation, "_validators", {})
    yield f
    monkeypatch.undo()
    fields._FIELDS.clear()
    validation._validators.clear()


def test_a_declared_field_needs_nothing_else(throwaway, tmp_path):
    f = throwaway
    assert f in fields_of(SceneObject)
    doc = base()
    doc["objects"][0]["note"] = "hello"
    p = tmp_path / "s.json"
    p.write_text(json.dumps(doc))
    s = load_scene(p)                                        # loads
    assert s.objects[0].note == "hello"
    s.save(p)                                                # saves
    assert json.loads(p.read_text())["objects"][0]["note"] == "hello"
    doc["objects"][0]["note"] = "x" * 30                     # validates (schema and check), located
    with pytest.raises(SceneError, match=r"objects\[0\]\.note"):
        Scene.from_dict(doc)
    h = History(s.snapshot())                                # undoes
    s.objects[0].note = "changed"
    h.commit(s.snapshot(), "note")
    s.restore(h.undo())
    assert s.objects[0].note == "hello"
    gen = validation.generated_schema(Scene, SceneObject)    # appears in the generated schema
    assert gen["$defs"]["object"]["properties"]["note"] == f.schema
    assert "note" not in validation.schema()["$defs"]["object"]["properties"]   # (the file knows nothing of it)


def test_the_schema_file_is_the_generated_one():
    here = json.loads((ROOT / "kfeditor" / "data" / "scene.schema.json").read_text())
    assert here == validation.generated_schema(Scene, SceneObject), "run tools/update_schema.py"


def test_mypy_sees_every_field_of_the_core():
    """mypy finds no missing attribute in kfeditor/core (fields are typed
    descriptors in the class bodies); its other findings are not gated."""
    pytest.importorskip("mypy")
    r = subprocess.run([sys.executable, "-m", "mypy", "kfeditor/core", "--ignore-missing-imports",
                        "--no-error-summary", "--no-incremental", "--cache-dir", "/dev/null"],
                       cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode in (0, 1), r.stderr
    missing = [ln for ln in r.stdout.splitlines() if "[attr-defined]" in ln]
    assert missing == [], "\n".join(missing)
