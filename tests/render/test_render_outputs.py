"""render outputs: unwritable places exit 2 even for
root, GIFs keep one frame per scene frame, a PNG directory holds exactly
the new sequence, very low fps does not overflow the GIF delay."""
import os

import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.core.scene.model import Scene
from kfeditor.render.command import gif_delay_ms


@pytest.fixture
def still_scene(tmp_path):
    # One keyframe: every frame is the same picture.
    f = tmp_path / "still.json"
    Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": [[0, 0]] * 3},
                     "animation": {"frames": 7, "fps": 10}}).save(f)
    return f


def test_unwritable_places_exit_2(still_scene, tmp_path, capsys):
    assert main(["render", str(still_scene), "-o", "/proc/kfeditor-test.png"]) == 2
    plain = tmp_path / "plainfile"
    plain.write_text("x")
    assert main(["render", str(still_scene), "-o", str(plain)]) == 2
    err = capsys.readouterr().err
    assert "/proc/kfeditor-test.png" in err and "plainfile" in err and "Traceback" not in err
    assert plain.read_text() == "x"


def test_gif_keeps_identical_frames(still_scene, tmp_path):
    out = tmp_path / "still.gif"
    assert main(["render", str(still_scene), "-o", str(out), "--size", "64x48", "--quiet"]) == 0
    import numpy as np
    with Image.open(out) as im:
        assert im.n_frames == 7
        frames = []
        for k in range(7):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB"), dtype=int))
    for f in frames[1:]:   # the same picture every frame
        assert np.array_equal(f, frames[0])


def test_directory_holds_exactly_the_new_sequence(still_scene, tmp_path):
    d = tmp_path / "seq"
    d.mkdir()
    (d / "frame_00009.png").write_bytes(b"old")
    (d / "notes.txt").write_text("mine")
    assert main(["render", str(still_scene), "-o", str(d), "--size", "32x24", "--quiet"]) == 0
    names = sorted(os.listdir(d))
    assert names == [f"frame_{k:05d}.png" for k in range(7)] + ["notes.txt"]


def test_gif_delay_is_capped():
    assert gif_delay_ms(0.001) == 655350
    assert gif_delay_ms(60) == 20


def test_small_paths_are_zoomed_to_fit():
    from kfeditor.render.headless import fit_view
    tiny = Scene.from_dict({"format": "kfeditor-scene", "version": 1,
                            "path": {"points": [[0, 0], [0.001, 0], [0.002, 0.001], [0.003, 0], [0.004, 0]]}})
    view = fit_view(tiny, 400, 300)
    assert view.px_per_unit > 50_000          # 0.004 units across most of 400 px
    one = Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": [[5, 5]] * 3}})
    assert fit_view(one, 400, 300).px_per_unit < 10   # a single point: the 100-unit box


def test_standard_output_gets_one_png(still_scene, capfdbinary):
    # '-' and /dev/stdout are streams, never a folder named '-'
    assert main(["render", str(still_scene), "-o", "-", "--size", "32x24", "--quiet"]) == 0
    out = capfdbinary.readouterr().out
    assert out.startswith(b"\x89PNG\r\n\x1a\n")
    assert not os.path.exists("-")
