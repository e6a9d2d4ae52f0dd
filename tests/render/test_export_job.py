"""ExportJob, the editor's Export animation: the command line's checks,
frames and writers, stepped a few frames at a time (no GUI needed)."""
import json
import os

import pytest

from kfeditor.cli import main
from kfeditor.core.errors import UsageError
from kfeditor.core.scene.model import load_scene
from kfeditor.render.export_job import ExportJob
from kfeditor.render.look import Look

from .golden_cases import SCENES


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 7
    data["animation"]["fps"] = 25
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


def finish(job, max_steps=10_000):
    import time
    for _ in range(max_steps):
        job.step(0.01)
        if job.all_drawn or job.done:
            break
        time.sleep(0.001)            # the encoder's turn, as between two GUI frames
    assert job.wait(30.0), "the export did not finish"
    return job


@pytest.mark.parametrize("name, extra, look", [
    ("a.gif", ["--show", "objects", "--background", "transparent"],
     Look(frozenset({"objects"}), (0.0, 0.0, 0.0, 0.0))),
    ("frames/", ["--show", "grid,path,objects", "--background", "#336699"],
     Look(frozenset({"grid", "path", "objects"}), (0x33 / 255, 0x66 / 255, 0x99 / 255, 1.0))),
    ("one.png", [], Look()),
])
def test_the_same_bytes_as_the_command_line(gl, scene_file, tmp_path, name, extra, look):
    cli_out, job_out = tmp_path / "cli" / name, tmp_path / "job" / name
    cli_out.parent.mkdir()
    job_out.parent.mkdir()
    t = ["--time", "0.25"] if name.endswith(".png") else []
    assert main(["render", str(scene_file), "-o", str(cli_out), "--size", "120x90", "--quiet", *t, *extra]) == 0
    job = finish(ExportJob(load_scene(str(scene_file)), str(job_out), (120, 90), look, time=0.25,
                           scene_file=str(scene_file)))
    assert job.error is None and not job.cancelled and job.progress == 1.0
    if name.endswith("/"):
        files = sorted(os.listdir(cli_out))
        assert files == sorted(os.listdir(job_out)) and len(files) == 7
        for f in files:
            assert (cli_out / f).read_bytes() == (job_out / f).read_bytes()
    else:
        assert cli_out.read_bytes() == job_out.read_bytes()


def test_the_job_renders_the_scene_as_it_was(gl, scene_file, tmp_path):
    scene = load_scene(str(scene_file))
    job = ExportJob(scene, str(tmp_path / "a.gif"), (80, 60))
    job.step(0.0)
    scene.frames = 3                              # an edit meanwhile does not reach the file
    finish(job)
    assert job.total == 7 and job.drawn == 7


def test_cancel_leaves_nothing(gl, scene_file, tmp_path):
    out = tmp_path / "out"
    job = ExportJob(load_scene(str(scene_file)), f"{out}/", (80, 60))
    job.step(0.0)
    assert 0 < job.drawn < job.total
    job.cancel()
    assert job.wait(10.0) and job.cancelled and job.error is None
    assert not out.exists() and sorted(os.listdir(tmp_path)) == ["scene.json"]


@pytest.mark.parametrize("name, look, size, message", [
    ("a.mp4", Look(background=(0.0, 0.0, 0.0, 0.0)), (80, 60), "--background transparent: MP4"),
    ("a.txt", Look(), (80, 60), "unknown output extension '.txt'"),
    ("missing/a.gif", Look(), (80, 60), "does not exist"),
    ("a.gif", Look(), (9000, 60), "too large"),
    ("", Look(), (80, 60), "give an output file name"),
])
def test_bad_choices_are_refused_before_drawing(scene_file, tmp_path, name, look, size, message):
    with pytest.raises(UsageError, match=message.replace("(", r"\(").replace(".", r"\.")):
        ExportJob(load_scene(str(scene_file)), str(tmp_path / name) if name else "", size, look)
    assert sorted(os.listdir(tmp_path)) == ["scene.json"]
