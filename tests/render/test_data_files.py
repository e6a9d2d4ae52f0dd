"""Data files come from the package (kfeditor/data), and a missing one is an
internal error that names it (exit 1), never blamed on the output file."""
import json

import pytest

import kfeditor.data
from kfeditor.cli import main
from kfeditor.core.scene import validation
from kfeditor.render import headless, teapot

from .golden_cases import SCENES


def lose_data_file(name, tmp_path, monkeypatch):
    """kfeditor/data as an install that lost the file ``name``: a copy of
    the folder without it."""
    copy = tmp_path / "data-copy"
    copy.mkdir()
    for f in kfeditor.data._root().iterdir():
        if f.is_file() and f.name != name:
            (copy / f.name).write_bytes(f.read_bytes())
    monkeypatch.setattr(kfeditor.data, "_root", lambda: copy)


@pytest.fixture
def fresh_teapot():
    teapot.marker_mesh.cache_clear()
    yield
    teapot.marker_mesh.cache_clear()


def test_teapot_is_read_from_the_package():
    text = kfeditor.data.read_text(teapot.DATA_FILE)
    assert text.startswith("# Utah teapot")
    assert teapot.load_teapot()[0].shape == (306, 3)


def test_missing_teapot_file_is_an_internal_error(gl, fresh_teapot, tmp_path, monkeypatch, capsys):
    lose_data_file(teapot.DATA_FILE, tmp_path, monkeypatch)
    # A fresh renderer in the shared context, so the teapot mesh is loaded again.
    monkeypatch.setattr(headless, "_state", {"ctx": headless._state["ctx"], "renderer": None})
    out = tmp_path / "x.png"
    rc = main(["render", str(SCENES / "demo.json"), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 1, err
    assert "kfeditor/data/teapot.txt" in err and "internal error" in err
    assert "cannot write" not in err and "Traceback" not in err
    assert not out.exists()


def test_missing_schema_file_is_an_internal_error(tmp_path, monkeypatch, capsys):
    lose_data_file("scene.schema.json", tmp_path, monkeypatch)
    monkeypatch.setattr(validation, "_validators", {})
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"format": "kfeditor-scene", "version": 1}))
    rc = main(["check", str(f)])
    err = capsys.readouterr().err
    assert rc == 1, err
    assert "kfeditor/data/scene.schema.json" in err and "Traceback" not in err
