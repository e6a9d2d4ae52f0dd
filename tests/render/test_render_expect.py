"""`render --expect GOLDEN [--tolerance N] [--diff DIFF]` (issue 19): exit 0
when every pixel is within N, 3 when one is not or the sizes or frame counts
differ (the output still written, the message saying where and by how
much, the diff marking exactly the differing pixels), 2 for bad input."""
import json
import os

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.render.compare import MARK, compare_frames, diff_image, frame_name, golden_frames

from .golden_cases import SCENES


def run(args, capsys):
    rc = main(["render", *map(str, args)])
    return rc, capsys.readouterr().err


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 5
    data["animation"]["fps"] = 25
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


SMALL = ["--size", "160x120"]


def marks(diff_png):
    img = np.asarray(Image.open(diff_png).convert("RGB")).astype(int)
    return (img == MARK).all(axis=2)


# -- the comparison (no GL) ---------------------------------------------------------
def test_compare_frames_says_where_and_by_how_much():
    a = np.full((20, 30, 4), 100, np.uint8)
    assert compare_frames(a, a.copy()) is None
    b = a.copy()
    b[5:8, 10:14, 1] = 107          # 12 pixels, by 7
    b[6, 12, 3] = 90                # the largest: alpha, by 10
    d = compare_frames(a, b, 0)
    assert (d.count, d.worst, d.box, d.at) == (12, 10, (10, 5, 13, 7), (12, 6))
    assert d.rendered == (100, 100, 100, 100) and d.expected == (100, 107, 100, 90)
    assert "12 pixels differ (of 600) by up to 10 (tolerance 0), in x 10..13, y 5..7" in d.describe()
    assert compare_frames(a, b, 10) is None
    assert compare_frames(a, b, 7).count == 1
    s = compare_frames(a, np.zeros((20, 31, 4), np.uint8))
    assert s.size_differs and s.describe() == "size differs: rendered 30x20, golden 31x20"


def test_diff_image_marks_exactly_the_pixels_beyond_the_tolerance():
    rng = np.random.default_rng(3)
    a = rng.integers(0, 256, (40, 50, 4), dtype=np.uint8)
    b = a.astype(int)
    b[rng.random((40, 50)) < 0.1, rng.integers(0, 4)] += 9
    b = np.clip(b, 0, 255).astype(np.uint8)
    for tol in (0, 4, 8, 9):
        img = diff_image(a, b, tol)
        expected = np.abs(a.astype(int) - b).max(axis=2) > tol
        assert np.array_equal((img == MARK).all(axis=2), expected)
        grey = ~expected
        assert (img[grey][:, 0] == img[grey][:, 1]).all() and (img[grey][:, 0] >= 191).all()


def test_frame_names_match_the_png_sequence_writer():
    assert frame_name(3, 120) == "frame_00003.png"
    assert frame_name(7, 123457) == "frame_000007.png"


def test_golden_frames_refuses_two_files_for_one_frame(tmp_path):
    (tmp_path / "frame_00001.png").write_bytes(b"")
    (tmp_path / "frame_1.png").write_bytes(b"")
    (tmp_path / "notes.txt").write_text("kept")
    with pytest.raises(ValueError, match="are both frame 1"):
        golden_frames(str(tmp_path))


# -- one frame -----------------------------------------------------------------------
def test_a_render_matches_its_own_output(gl, scene_file, tmp_path, capsys):
    golden = tmp_path / "golden.png"
    assert run([scene_file, "-o", golden, *SMALL, "--time", "0.3"], capsys)[0] == 0
    rc, err = run([scene_file, "-o", tmp_path / "b.png", *SMALL, "--time", "0.3", "--expect", golden,
                   "--diff", tmp_path / "d.png"], capsys)
    assert (rc, err) == (0, "")
    assert not (tmp_path / "d.png").exists()          # nothing to show
    # an RGB golden (the render's own output has no alpha) compares as opaque
    assert Image.open(golden).mode == "RGB"


def test_a_changed_golden_exits_3_with_the_diff(gl, scene_file, tmp_path, capsys):
    golden, out, diff = tmp_path / "golden.png", tmp_path / "out.png", tmp_path / "diff.png"
    assert run([scene_file, "-o", golden, *SMALL], capsys)[0] == 0
    img = np.asarray(Image.open(golden)).copy()
    img[30:34, 40:45] = (255 - img[30:34, 40:45].astype(int)) // 2 + 1     # 20 pixels, each clearly other
    Image.fromarray(img).save(golden)
    rc, err = run([scene_file, "-o", out, *SMALL, "--expect", golden, "--diff", diff], capsys)
    assert rc == 3
    assert out.exists() and np.asarray(Image.open(out)).shape == (120, 160, 3)   # still written
    m = marks(diff)
    want = np.zeros((120, 160), bool)
    want[30:34, 40:45] = True
    assert np.array_equal(m, want)
    line = err.strip()
    assert line.count("\n") == 0
    assert f"{out} differs from {golden}: 20 pixels differ (of 19200)" in line
    assert "in x 40..44, y 30..33" in line and f"diff image {diff}" in line


def test_tolerance(gl, scene_file, tmp_path, capsys):
    golden = tmp_path / "golden.png"
    assert run([scene_file, "-o", golden, *SMALL], capsys)[0] == 0
    img = np.asarray(Image.open(golden)).astype(int)
    img[10:20, 10:20, 2] = np.where(img[10:20, 10:20, 2] > 128, img[10:20, 10:20, 2] - 5,
                                    img[10:20, 10:20, 2] + 5)
    Image.fromarray(img.astype(np.uint8)).save(golden)
    base = [scene_file, "-o", tmp_path / "o.png", *SMALL, "--expect", golden]
    assert run([*base, "--tolerance", "5"], capsys)[0] == 0
    rc, err = run([*base, "--tolerance", "4"], capsys)
    assert rc == 3 and "100 pixels differ (of 19200) by up to 5 (tolerance 4)" in err


def test_a_size_mismatch_exits_3(gl, scene_file, tmp_path, capsys):
    golden = tmp_path / "golden.png"
    assert run([scene_file, "-o", golden, *SMALL], capsys)[0] == 0
    rc, err = run([scene_file, "-o", tmp_path / "o.png", "--size", "160x121", "--expect", golden,
                   "--diff", tmp_path / "d.png"], capsys)
    assert rc == 3 and "size differs: rendered 160x121, golden 160x120" in err
    assert (tmp_path / "o.png").exists() and not (tmp_path / "d.png").exists()


def test_alpha_counts_against_a_transparent_golden(gl, scene_file, tmp_path, capsys):
    golden = tmp_path / "golden.png"
    args = [*SMALL, "--show", "objects", "--background", "transparent"]
    assert run([scene_file, "-o", golden, *args], capsys)[0] == 0
    assert run([scene_file, "-o", tmp_path / "o.png", *args, "--expect", golden], capsys)[0] == 0
    # the same picture on an opaque background differs (every pixel's alpha)
    rc, err = run([scene_file, "-o", tmp_path / "o.png", *SMALL, "--show", "objects", "--background", "#000000",
                   "--expect", golden], capsys)
    assert rc == 3 and "by up to 255" in err


# -- several frames -------------------------------------------------------------------
def test_folder_golden_for_gif_mp4_and_folder(gl, scene_file, tmp_path, capsys):
    golden = tmp_path / "golden"
    assert run([scene_file, "-o", f"{golden}/", *SMALL, "--quiet"], capsys)[0] == 0
    for out in ("a.gif", "b/", "c.mp4"):
        rc, err = run([scene_file, "-o", tmp_path / out, *SMALL, "--quiet", "--expect", golden], capsys)
        assert rc == 0, err
        assert os.path.exists(tmp_path / out.rstrip("/"))


def test_differing_frames_get_one_diff_image_each(gl, scene_file, tmp_path, capsys):
    golden, diff = tmp_path / "golden", tmp_path / "diff"
    assert run([scene_file, "-o", f"{golden}/", *SMALL, "--quiet"], capsys)[0] == 0
    for k in (1, 3):
        p = golden / frame_name(k, 5)
        img = np.asarray(Image.open(p)).copy()
        img[0:3, 0:2] = (0, 255, 0)
        Image.fromarray(img).save(p)
    (golden / "README").write_text("other files are ignored")
    rc, err = run([scene_file, "-o", tmp_path / "out.gif", *SMALL, "--quiet", "--expect", golden,
                   "--diff", diff], capsys)
    assert rc == 3
    assert sorted(os.listdir(diff)) == ["frame_00001.png", "frame_00003.png"]
    want = np.zeros((120, 160), bool)
    want[0:3, 0:2] = True
    assert np.array_equal(marks(diff / "frame_00001.png"), want)
    lines = err.strip().splitlines()
    assert f"out.gif differs from {golden}: 2 of 5 frames differ (tolerance 0)" in lines[0]
    assert f"diff images in {diff}" in lines[0]
    assert lines[1].endswith("") and "frame 1: 6 pixels differ (of 19200)" in lines[1]
    assert "frame 3: 6 pixels differ" in lines[2] and len(lines) == 3
    assert (tmp_path / "out.gif").exists()


@pytest.mark.parametrize("remove, extra, message", [
    ([4], [], "the render has 5 frames, the golden 4 (none for frame 4)"),
    ([], ["frame_00005.png"], "the render has 5 frames, the golden 6"),
])
def test_a_frame_count_mismatch_exits_3(gl, scene_file, tmp_path, capsys, remove, extra, message):
    golden = tmp_path / "golden"
    assert run([scene_file, "-o", f"{golden}/", *SMALL, "--quiet"], capsys)[0] == 0
    for k in remove:
        (golden / frame_name(k, 5)).unlink()
    for name in extra:
        (golden / name).write_bytes((golden / "frame_00000.png").read_bytes())
    rc, err = run([scene_file, "-o", tmp_path / "o/", *SMALL, "--quiet", "--expect", golden], capsys)
    assert rc == 3 and message in err
    assert len(os.listdir(tmp_path / "o")) == 5


# -- bad input: exit 2, one line, nothing written ---------------------------------------
@pytest.mark.parametrize("out, extra, message", [
    ("a.png", ["--expect", "{d}/missing.png"], "--expect {d}/missing.png: no such golden image"),
    ("a/", ["--expect", "{d}/missing"], "--expect {d}/missing: no such golden folder"),
    ("a.png", ["--expect", "{d}/text.png"], "--expect {d}/text.png: not a readable PNG"),
    ("a.png", ["--expect", "{d}/pic.jpg"], "--expect {d}/pic.jpg: is a JPEG image, not a PNG"),
    ("a.gif", ["--expect", "{d}/good.png"], "--expect {d}/good.png: is a file, but this render draws 5 frames"),
    ("a/", ["--expect", "{d}/frames"], "--expect {d}/frames/frame_00000.png: not a readable PNG"),
    ("a.png", ["--expect", "{d}/goldens"], "--expect {d}/goldens: is a folder, but this render draws one frame"),
    ("a.png", ["--expect", "{d}/good.png", "--tolerance", "256"], "--tolerance 256: must be an integer from 0 to 255"),
    ("a.png", ["--expect", "{d}/good.png", "--tolerance", "-1"], "--tolerance -1: must be an integer from 0 to 255"),
    ("a.png", ["--expect", "{d}/good.png", "--tolerance", "2.5"], "--tolerance 2.5: must be an integer"),
    ("a.png", ["--diff", "{d}/d.png"], "--diff {d}/d.png: needs --expect GOLDEN"),
    ("a.png", ["--tolerance", "3"], "--tolerance 3: needs --expect GOLDEN"),
    ("a.png", ["--expect", "{d}/good.png", "--diff", "{d}/good.png"], "--diff {d}/good.png: is the golden"),
    ("a.png", ["--expect", "{d}/good.png", "--diff", "{d}/goldens"], "--diff {d}/goldens: is a directory"),
    ("a/", ["--expect", "{d}/goldens", "--diff", "{d}/good.png"], "--diff {d}/good.png: exists and is not a "
                                                                   "directory (a render of several frames"),
])
def test_bad_expect_input_exits_2(tmp_path, scene_file, capsys, out, extra, message):
    (tmp_path / "text.png").write_text("not a png")
    Image.new("RGB", (4, 4)).save(tmp_path / "good.png")
    Image.new("RGB", (4, 4)).save(tmp_path / "pic.jpg")
    (tmp_path / "goldens").mkdir()
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "frame_00000.png").write_text("not a png")
    before = sorted(os.listdir(tmp_path))
    rc, err = run([scene_file, "-o", tmp_path / out, *[a.format(d=tmp_path) for a in extra]], capsys)
    assert rc == 2, err
    assert len(err.strip().splitlines()) == 1 and err.startswith(message.format(d=tmp_path))
    assert sorted(os.listdir(tmp_path)) == before


def test_an_interrupted_render_writes_neither_output_nor_diff(gl, scene_file, tmp_path, capsys, monkeypatch):
    from kfeditor.render import compare
    golden = tmp_path / "golden"
    assert run([scene_file, "-o", f"{golden}/", *SMALL, "--quiet"], capsys)[0] == 0
    for k in range(5):
        p = golden / frame_name(k, 5)
        img = np.asarray(Image.open(p)).copy()
        img[0, 0] = (1, 2, 3)
        Image.fromarray(img).save(p)
    check = compare.Expectation.check

    def interrupted(self, k, img, encoded=None):
        check(self, k, img, encoded)          # frames 0.. differ: diff images are on their way
        if k == 3:
            raise KeyboardInterrupt

    monkeypatch.setattr(compare.Expectation, "check", interrupted)
    before = sorted(os.listdir(tmp_path))
    for out, diff in (("o/", "d"), ("o.gif", "d")):
        rc, _ = run([scene_file, "-o", tmp_path / out, *SMALL, "--quiet", "--expect", golden, "--diff",
                     tmp_path / diff], capsys)
        assert rc == 130
        assert sorted(os.listdir(tmp_path)) == before


def test_a_report_lists_ten_frames_and_counts_the_rest(tmp_path):
    from kfeditor.render.compare import Expectation
    golden = tmp_path / "golden"
    golden.mkdir()
    frames = [np.full((6, 8, 4), k, np.uint8) for k in range(15)]
    for k, f in enumerate(frames):
        Image.fromarray(f[..., :3]).save(golden / frame_name(k, 15))     # RGB: compares as opaque
    with Expectation(str(golden), 15, tolerance=1) as ex:
        for k, f in enumerate(frames):
            g = f.copy()
            g[..., 3] = 255
            if k % 5 != 0:
                g[2, 3, 0] += 2 + k                                      # 12 frames differ, by 3 .. 16
            ex.check(k, g)
    assert not ex.ok and ex.diff_count == 12
    lines = ex.report("out")
    assert lines[0] == (f"out differs from {golden}: 12 of 15 frames differ (tolerance 1), "
                        "by up to 16 at frame 14 pixel (3, 2)")
    assert len(lines) == 12 and lines[-1] == "  ... and 2 more frames"
    assert lines[1].startswith("  frame 1: 1 pixel differs (of 48) by up to 3 (tolerance 1), in x 3..3, y 2..2")
