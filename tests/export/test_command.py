"""`kfeditor export` end to end: formats, reports, bad input, atomic output,
and the exported Lottie played by rlottie against `kfeditor dump`."""
import json
import os
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from kfeditor.cli import main
from kfeditor.core.scene.model import Scene
from tests.tolerances import BEZIER_MOTION_PX, COORD_ROUND_OFF, EXPORT_FRAMES_DEG, EXPORT_FRAMES_PX, POSITION_TIGHT

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture()
def scene_file(tmp_path):
    f = tmp_path / "walk.json"
    sc = Scene.default()
    sc.frames = 40
    sc.fps = 20.0
    sc.save(str(f))
    return f


def run(*argv):
    return main([str(a) for a in argv])


def test_svg_by_extension(scene_file, tmp_path, capsys):
    out = tmp_path / "walk.svg"
    assert run("export", scene_file, "-o", out) == 0
    root = ET.fromstring(out.read_text())
    assert root.find(".//{http://www.w3.org/2000/svg}path").get("d").startswith("M -300.0 -150.0 C ")
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("ext", (".json", ".JSON"))
def test_lottie_by_extension_with_summary(scene_file, tmp_path, capsys, ext):
    out = tmp_path / f"anim{ext}"
    assert run("export", scene_file, "-o", out) == 0
    doc = json.loads(out.read_text())
    assert doc["op"] == 40 and doc["fr"] == 20.0 and doc["nm"] == "walk"
    err = capsys.readouterr().err
    assert err.startswith("lottie: 40 frames at 20 fps, max deviation from the trace ")
    assert "px" in err and err.count("\n") == 1


def test_format_option_overrides_extension(scene_file, tmp_path):
    out = tmp_path / "walk.out"
    assert run("export", scene_file, "-o", out, "--format", "svg") == 0
    assert out.read_text().startswith("<?xml")
    assert run("export", scene_file, "-o", out, "--format", "lottie") == 0
    assert json.loads(out.read_text())["layers"]


def test_report_file(scene_file, tmp_path, capsys):
    out, rep = tmp_path / "walk.lottie.json", tmp_path / "report.json"
    assert run("export", scene_file, "-o", out, "--orient", "--report", rep, "--size", "640x360") == 0
    r = json.loads(rep.read_text())
    assert r["format"] == "kfeditor-lottie-report" and r["frames"] == 40
    assert r["fit"]["width"] == 640 and r["fit"]["height"] == 360
    assert r["max_deviation"] < POSITION_TIGHT * r["path_length"] and r["max_deviation_px"] < EXPORT_FRAMES_PX
    assert r["max_angle_deviation_deg"] < EXPORT_FRAMES_DEG
    assert r["keyframes"] == 80 and r["bytes"] == out.stat().st_size
    out2, rep2 = tmp_path / "walk.svg", tmp_path / "svg-report.json"
    assert run("export", scene_file, "-o", out2, "--report", rep2) == 0
    r2 = json.loads(rep2.read_text())
    assert r2["format"] == "kfeditor-svg-report" and r2["max_bezier_deviation"] < COORD_ROUND_OFF


def test_bezier_motion_option(scene_file, tmp_path, capsys):
    out, rep = tmp_path / "anim.json", tmp_path / "r.json"
    assert run("export", scene_file, "-o", out, "--motion", "bezier", "--orient", "--report", rep) == 0
    doc = json.loads(out.read_text())
    assert doc["layers"][0]["ao"] == 0 and doc["layers"][0]["ks"]["r"]["a"] == 1   # keyed, not auto-orient
    r = json.loads(rep.read_text())
    assert r["encoding"].startswith("spatial Bezier") and r["max_deviation_px"] < BEZIER_MOTION_PX
    assert "lottie: 40 frames" in capsys.readouterr().err


def test_too_many_frames_for_frame_keys(tmp_path, capsys):
    sc = Scene.default()
    sc.frames = 2_000_000
    f = tmp_path / "long.json"
    sc.save(str(f))
    assert run("export", f, "-o", tmp_path / "out.json") == 2
    assert "use --motion bezier" in capsys.readouterr().err
    _no_leftovers(tmp_path, ["long.json"])


def _no_leftovers(directory, allowed):
    assert sorted(p.name for p in directory.iterdir()) == sorted(allowed)


@pytest.mark.parametrize("argv_tail, needle", [
    (["-o", "{d}/walk.png"], "cannot tell the export format from extension '.png'"),
    (["-o", "{d}/walk"], "cannot tell the export format from no extension"),
    (["-o", "{d}/missing/walk.svg"], "does not exist"),
    (["-o", "{d}"], "is a directory"),
    (["-o", "{d}/walk.svg", "--orient"], "--orient applies to Lottie export only"),
    (["-o", "{d}/walk.svg", "--motion", "bezier"], "--motion applies to Lottie export only"),
    (["-o", "{d}/out.json", "--size", "0x0"], "--size 0x0"),
    (["-o", "{d}/out.json", "--size", "wide"], "expected WxH"),
    (["-o", "{d}/out.json", "--report", "{d}/out.json"], "same file as the output"),
    (["-o", "{d}/out.json", "--report", "{d}/walk.json"], "same file as the output or the scene"),
    (["-o", "{d}/walk.json"], "is the input scene"),
    (["-o", "{d}/out.json", "--format", "png"], "invalid choice"),
])
def test_bad_options_exit_2(scene_file, tmp_path, capsys, argv_tail, needle):
    d = tmp_path
    argv = ["export", scene_file] + [a.format(d=d) for a in argv_tail]
    assert run(*argv) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err
    _no_leftovers(tmp_path, ["walk.json"])


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root ignores permissions")
def test_read_only_directory(scene_file, tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert run("export", scene_file, "-o", ro / "walk.svg") == 2
        assert "not writable" in capsys.readouterr().err
    finally:
        ro.chmod(0o755)


def test_parent_is_a_file(scene_file, tmp_path, capsys):
    assert run("export", scene_file, "-o", scene_file / "out.svg") == 2
    assert "is not a directory" in capsys.readouterr().err
    _no_leftovers(tmp_path, ["walk.json"])


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux /proc")
def test_unwritable_filesystem(scene_file, capsys):
    # /proc refuses new files even for root: the temporary file cannot be created.
    assert run("export", scene_file, "-o", "/proc/kfeditor-export-test.svg") == 2
    err = capsys.readouterr().err
    assert "cannot write" in err and "Traceback" not in err


@pytest.mark.parametrize("content, needle", [
    ("{not json", "bad.json"),
    ('{"format": "kfeditor-scene", "version": 1, "speed": {"points": [[0, 0], [1, 1]]}}', "speed.points"),
    ('{"format": "kfeditor-scene", "version": 1, "animation": {"frames": 1}}', "animation.frames"),
])
def test_bad_scene_exit_2_and_no_output(tmp_path, capsys, content, needle):
    bad = tmp_path / "bad.json"
    bad.write_text(content)
    for out in ("out.svg", "out.json"):
        assert run("export", bad, "-o", tmp_path / out) == 2
        err = capsys.readouterr().err
        assert needle in err and "Traceback" not in err
    _no_leftovers(tmp_path, ["bad.json"])


def test_missing_scene(tmp_path, capsys):
    assert run("export", tmp_path / "nope.json", "-o", tmp_path / "out.svg") == 2
    assert "nope.json" in capsys.readouterr().err
    _no_leftovers(tmp_path, [])


@pytest.mark.parametrize("out_name", ("walk.svg", "anim.json"))
def test_failed_write_leaves_old_file_and_no_temp(scene_file, tmp_path, monkeypatch, capsys, out_name):
    out = tmp_path / out_name
    out.write_text("previous content")
    import kfeditor.core.output.files as files

    def broken_fsync(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, "fsync", broken_fsync)
    assert run("export", scene_file, "-o", out) == 2
    assert "No space left on device" in capsys.readouterr().err
    assert out.read_text() == "previous content"
    _no_leftovers(tmp_path, ["walk.json", out_name])


def test_overwrite_keeps_permissions(scene_file, tmp_path):
    out = tmp_path / "walk.svg"
    out.write_text("x")
    out.chmod(0o640)
    assert run("export", scene_file, "-o", out) == 0
    assert (out.stat().st_mode & 0o777) == 0o640 and out.read_text().startswith("<?xml")


def test_rlottie_plays_export_where_dump_says(scene_file, tmp_path):
    rlottie = pytest.importorskip("rlottie_python")
    from kfeditor.export.lottie import Fit
    out, rep, trace = tmp_path / "walk.lottie.json", tmp_path / "r.json", tmp_path / "trace.json"
    assert run("export", scene_file, "-o", out, "--report", rep, "--orient") == 0
    assert run("dump", scene_file, "-o", trace) == 0
    r = json.loads(rep.read_text())
    fit = Fit(r["fit"]["width"], r["fit"]["height"], r["fit"]["scale"], *r["fit"]["center"])
    frames = json.loads(trace.read_text())["objects"][0]["frames"]
    anim = rlottie.LottieAnimation.from_file(str(out))
    for f in (0, 7, 13, 20, 26, 33, 39):
        img = np.asarray(anim.render_pillow_frame(frame_num=f), dtype=np.float64)
        w = img[..., 3] / 255.0
        ys, xs = np.mgrid[0:img.shape[0], 0:img.shape[1]]
        got = np.array([(w * (xs + 0.5)).sum(), (w * (ys + 0.5)).sum()]) / w.sum()
        want = fit.to_px(np.array([frames[f]["x"], frames[f]["y"]]))
        assert np.linalg.norm(got - want) < 1.0


def test_dotlottie_extension_is_refused_with_a_reason(tmp_path):
    from kfeditor.cli import main
    out = tmp_path / "walk.lottie"
    scene = tmp_path / "s.json"
    from kfeditor.core.scene.model import Scene
    Scene.default().save(scene)
    assert main(["export", str(scene), "-o", str(out)]) == 2
    assert not out.exists()
