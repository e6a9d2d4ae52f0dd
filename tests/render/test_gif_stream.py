"""GIF frames are streamed (issue 7 item 8): the bytes are what Pillow's
``save_all`` writes for the same frames, and peak memory does not grow with
the number of frames.  No GL needed: the writer gets synthetic frames."""
from __future__ import annotations

import io
import os
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from kfeditor.render.writers import _gif_frames, gif_delay_ms, write_gif

ROOT = Path(__file__).resolve().parents[2]


def synthetic(n, w=97, h=61, repeat_every=4):
    """A moving blue block over a gradient; every ``repeat_every``-th frame
    repeats the one before (a pause in the speed curve)."""
    base = np.zeros((h, w, 4), np.uint8)
    base[..., :3] = (240, 240, 235)
    base[..., 3] = 255
    base[5:h - 5, 3:w - 3, 0] = np.linspace(0, 255, w - 6).astype(np.uint8)[None, :]
    prev = base
    for k in range(n):
        if k and k % repeat_every == repeat_every - 1:
            img = prev
        else:
            img = base.copy()
            x = (k * 7) % (w - 12)
            img[20:32, x:x + 12, :3] = (30, 80, 200)
            img[k % h, :, 1] = 200
        prev = img
        yield img


def _no_timing(fn, *a, **kw):
    return fn(*a, **kw)


def pillow_reference(frames, fps):
    """What the writer did before streaming: every frame kept, then one
    ``save_all``."""
    images = [f.copy() for f in _gif_frames(frames, _no_timing)]
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:],
                   duration=gif_delay_ms(fps), loop=0, optimize=False)
    return buf.getvalue()


@pytest.mark.parametrize("n, size", [(2, (97, 61)), (3, (8, 8)), (17, (97, 61)), (41, (160, 120))])
def test_streamed_gif_has_pillows_bytes(tmp_path, n, size):
    out = tmp_path / "a.gif"
    write_gif(types.SimpleNamespace(fps=25.0), str(out), synthetic(n, *size), _no_timing)
    assert out.read_bytes() == pillow_reference(synthetic(n, *size), 25.0)
    im = Image.open(out)
    assert im.n_frames == n and im.info["duration"] == 40        # repeated frames are kept
    assert os.listdir(tmp_path) == ["a.gif"]


MEASURE = textwrap.dedent("""
    import resource, sys, types
    sys.path.insert(0, sys.argv[3])
    from tests.render.test_gif_stream import synthetic, _no_timing
    from kfeditor.render.writers import write_gif
    n = int(sys.argv[1])
    write_gif(types.SimpleNamespace(fps=25.0), sys.argv[2], synthetic(n, 160, 120, 50), _no_timing)
    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss is in KiB on Linux")
def test_gif_memory_does_not_grow_with_frames(tmp_path):
    """Peak RSS at 1,000 and 5,000 frames of 160x120 (19 KB a frame as
    palette indices, so keeping frames would add ~75 MB): the growth must
    stay within 1 KB a frame."""
    peaks = {}
    for n in (1000, 5000):
        r = subprocess.run([sys.executable, "-c", MEASURE, str(n), str(tmp_path / f"{n}.gif"), str(ROOT)],
                           capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        peaks[n] = int(r.stdout.split()[-1]) * 1024
        assert Image.open(tmp_path / f"{n}.gif").n_frames == n
    per_frame = (peaks[5000] - peaks[1000]) / 4000
    assert per_frame <= 1024, f"{per_frame:.0f} bytes per frame"
