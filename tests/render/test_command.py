"""`kfeditor render`: outputs, determinism, and bad input (exit 2, nothing written)."""
import json
import os

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.core.errors import UsageError
from kfeditor.render.command import MAX_SIDE, gif_delay_ms, output_kind, parse_size

from .golden_cases import SCENES


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 6
    data["animation"]["fps"] = 25
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


def run(args, capsys):
    rc = main(["render", *map(str, args)])
    return rc, capsys.readouterr().err


def listing(d):
    return sorted(os.listdir(d))


# -- bad input (no GL needed: refused before any context is made) -------------
@pytest.mark.parametrize("extra, message", [
    (["-o", "{d}/out.jpg"], "unknown output extension '.jpg'"),
    (["-o", "{d}/missing/out.png"], "does not exist"),
    (["-o", "{d}/afile/out.png"], "afile is not a directory"),
    (["-o", "{d}/out.png", "--size", "0x0"], "at least 1"),
    (["-o", "{d}/out.png", "--size", "800"], "expected WxH"),
    (["-o", "{d}/out.png", "--size=-3x5"], "expected WxH"),
    (["-o", "{d}/out.png", "--size", "9000x100"], "too large"),
    (["-o", "{d}/out.png", "--size", "5000x5000"], "too large"),
    (["-o", "{d}/out.png", "--time", "1.5"], "--time must be"),
    (["-o", "{d}/out.png", "--time", "-0.1"], "--time must be"),
    (["-o", "{d}/out.png", "--time", "nan"], "--time must be"),
    (["-o", "{d}/out.png", "--time", "inf"], "--time must be"),
    (["-o", "{d}/out.png", "--frame", "6"], "--frame must be in [0, 5]"),
    (["-o", "{d}/out.png", "--frame", "-1"], "--frame must be in [0, 5]"),
    (["-o", "{d}/out.gif", "--frame", "2"], "apply to .png output only"),
])
def test_bad_options_exit_2_and_write_nothing(tmp_path, scene_file, capsys, extra, message):
    (tmp_path / "afile").write_text("not a directory")
    before = listing(tmp_path)
    rc, err = run([scene_file] + [a.format(d=tmp_path) for a in extra], capsys)
    assert rc == 2
    assert message in err and "Traceback" not in err
    assert listing(tmp_path) == before


def test_bad_scene_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "kfeditor-scene", "version": 1, "speed": {"points": [[0, 0]]}}')
    rc, err = run([bad, "-o", tmp_path / "out.png"], capsys)
    assert rc == 2 and "bad.json" in err and "speed.points" in err
    rc, err = run([tmp_path / "nope.json", "-o", tmp_path / "out.png"], capsys)
    assert rc == 2 and "nope.json" in err
    assert listing(tmp_path) == ["bad.json"]


def test_parse_size_and_kinds(tmp_path):
    assert parse_size("800x600") == (800, 600) and parse_size(" 3X2 ") == (3, 2)
    assert parse_size(f"{MAX_SIDE}x100") == (MAX_SIDE, 100)
    with pytest.raises(UsageError):
        parse_size("8193x1")
    assert output_kind("a.PNG") == "png" and output_kind("x/y.gif") == "gif" and output_kind("m.mp4") == "mp4"
    assert output_kind("frames") == "dir" and output_kind("frames.d/") == "dir"
    assert output_kind(str(tmp_path)) == "dir"
    assert gif_delay_ms(60) == 20 and gif_delay_ms(25) == 40 and gif_delay_ms(10) == 100


# -- outputs (GL) ------------------------------------------------------------------
def test_png_default_time_and_determinism(gl, tmp_path, scene_file, capsys):
    a, b, c = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"
    assert run([scene_file, "-o", a, "--size", "160x120"], capsys)[0] == 0
    assert run([scene_file, "-o", b, "--size", "160x120", "--time", "0"], capsys)[0] == 0
    assert run([scene_file, "-o", c, "--size", "160x120", "--frame", "5"], capsys)[0] == 0
    assert a.read_bytes() == b.read_bytes()                   # default t = 0, same bytes
    assert a.read_bytes() != c.read_bytes()
    im = Image.open(a)
    assert im.size == (160, 120) and im.format == "PNG"
    assert "date" not in im.info and "Creation Time" not in im.info
    assert listing(tmp_path) == ["a.png", "b.png", "c.png", "scene.json"]   # no temp files left


def test_gif_has_every_frame(gl, tmp_path, scene_file, capsys):
    out = tmp_path / "anim.gif"
    assert run([scene_file, "-o", out, "--size", "120x90", "--quiet"], capsys)[0] == 0
    im = Image.open(out)
    assert im.size == (120, 90) and im.n_frames == 6 and im.info["duration"] == 40
    first = np.asarray(im.convert("RGB")).copy()
    im.seek(5)
    assert not np.array_equal(first, np.asarray(im.convert("RGB")))   # the teapot moved
    out2 = tmp_path / "anim2.gif"
    run([scene_file, "-o", out2, "--size", "120x90"], capsys)
    assert out.read_bytes() == out2.read_bytes()


def test_mp4_smoke_odd_size_is_made_even(gl, tmp_path, scene_file, capsys):
    import imageio_ffmpeg
    out = tmp_path / "anim.mp4"
    assert run([scene_file, "-o", out, "--size", "121x91"], capsys)[0] == 0
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    n = sum(1 for _ in reader)
    assert tuple(meta["size"]) == (122, 92) and n == 6 and abs(meta["fps"] - 25) < 1e-6
    assert listing(tmp_path) == ["anim.mp4", "scene.json"]


def test_png_directory_new_and_existing(gl, tmp_path, scene_file, capsys):
    d = tmp_path / "frames"
    assert run([scene_file, "-o", f"{d}/", "--size", "64x48"], capsys)[0] == 0
    assert listing(d) == [f"frame_{k:05d}.png" for k in range(6)]
    first = (d / "frame_00000.png").read_bytes()
    (d / "keep.txt").write_text("user file")
    assert run([scene_file, "-o", d, "--size", "64x48"], capsys)[0] == 0    # existing dir, no slash
    assert listing(d) == sorted([f"frame_{k:05d}.png" for k in range(6)] + ["keep.txt"])
    assert (d / "frame_00000.png").read_bytes() == first
    assert Image.open(d / "frame_00003.png").size == (64, 48)
    e = tmp_path / "noext"
    assert run([scene_file, "-o", e, "--size", "64x48"], capsys)[0] == 0
    assert len(listing(e)) == 6
    assert not [n for n in listing(tmp_path) if n.startswith(".")]


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_directory(tmp_path, scene_file, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        rc, err = run([scene_file, "-o", ro / "out.png"], capsys)
        assert rc == 2 and "not writable" in err
    finally:
        ro.chmod(0o700)


@pytest.mark.parametrize("name", ["out.png", "out.gif", "out.mp4", "frames/"])
def test_failure_mid_render_leaves_nothing(gl, tmp_path, scene_file, monkeypatch, name):
    from kfeditor.core.scene.model import load_scene
    from kfeditor.render import command, headless

    real = headless.render_frames

    def broken(*a, **kw):
        for k, img in enumerate(real(*a, **kw)):
            if k == 3 or name == "out.png":
                raise RuntimeError("boom")
            yield img

    monkeypatch.setattr(headless, "render_frames", broken)
    out = str(tmp_path / name)
    with pytest.raises(RuntimeError, match="boom"):
        command.render_to(load_scene(str(scene_file)), out.rstrip("/"), command.output_kind(out), (64, 48))
    assert listing(tmp_path) == ["scene.json"]


def test_progress_only_when_enabled(capsys):
    from kfeditor.render.command import _Progress
    p = _Progress(4, False)
    for k in range(1, 5):
        p.update(k)
    assert capsys.readouterr().err == ""
    p = _Progress(4, True)
    for k in range(1, 5):
        p.update(k)
    err = capsys.readouterr().err
    assert "4/4" in err and err.endswith("\n")


def test_quiet_non_tty_run_prints_nothing(gl, tmp_path, scene_file, capsys):
    rc, err = run([scene_file, "-o", tmp_path / "f/", "--size", "32x24"], capsys)
    assert rc == 0 and err == ""
