"""Frame rates at the edges of float64 (issue 7, item 7): fps = 1e-310 made
the GIF writer raise OverflowError (100 / fps is inf), and fps = 1e-7 made
ffmpeg fail ("cannot write: Broken pipe") because -r became 0."""
import json
import os

import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.core.errors import UsageError
from kfeditor.render.command import MIN_MP4_FPS, check_fps, gif_delay_ms

from .golden_cases import SCENES


def _scene(tmp_path, fps, name="slow.json"):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 3
    data["animation"]["fps"] = fps
    f = tmp_path / name
    f.write_text(json.dumps(data))
    return f


@pytest.mark.parametrize("fps", [1e-7, 1e-310, 5e-324, 100 / 65535 * 0.999])
def test_gif_delay_is_capped_for_any_positive_fps(fps):
    assert gif_delay_ms(fps) == 655350                 # the longest delay a GIF stores


def test_gif_delay_unchanged_for_ordinary_rates():
    # the old formula, for the rates where it worked
    for fps in (1000, 60, 57, 50, 40.1, 25, 24, 1, 0.01, 0.0016):
        assert gif_delay_ms(fps) == min(max(2, int(round(100.0 / fps))), 65535) * 10


def test_check_fps():
    check_fps("mp4", MIN_MP4_FPS, "a.json")
    check_fps("mp4", 60.0, "a.json")
    for kind in ("gif", "png", "dir"):
        check_fps(kind, 1e-310, "a.json")
    with pytest.raises(UsageError, match=r"^a\.json: animation\.fps: 1e-07 is too slow to encode as MP4"):
        check_fps("mp4", 1e-7, "a.json")


@pytest.mark.parametrize("fps", [1e-7, 1e-310])
def test_mp4_too_slow_is_refused_before_rendering(tmp_path, capsys, fps):
    scene = _scene(tmp_path, fps)
    out = tmp_path / "a.mp4"
    assert main(["render", str(scene), "-o", str(out), "--size", "64x48"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{scene}: animation.fps: {fps!r} is too slow to encode as MP4")
    assert "ffmpeg" not in err and "Broken pipe" not in err and len(err.splitlines()) == 1
    assert sorted(os.listdir(tmp_path)) == ["slow.json"]


def test_gif_of_a_subnormal_fps_is_written_with_the_longest_delay(gl, tmp_path, capsys):
    scene = _scene(tmp_path, 1e-310)
    out = tmp_path / "a.gif"
    assert main(["render", str(scene), "-o", str(out), "--size", "64x48", "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "plays at 0.00153 fps instead of the scene's 1e-310" in err
    im = Image.open(out)
    assert im.n_frames == 3 and im.info["duration"] == 655350


def test_slow_mp4_at_the_limit_is_written(gl, tmp_path, capsys):
    import imageio_ffmpeg
    scene = _scene(tmp_path, 1e-4)
    out = tmp_path / "a.mp4"
    assert main(["render", str(scene), "-o", str(out), "--size", "64x48", "--quiet"]) == 0
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    assert sum(1 for _ in reader) == 3
