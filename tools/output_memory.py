"""Peak memory of ``kfeditor render`` to GIF and MP4 at two frame counts.

    .venv/bin/python tools/output_memory.py [--frames 1000 10000] [--size 320x240] [--kinds gif mp4]

Each render runs as its own process (``python -m kfeditor render``, the
demo scene with ``animation.frames`` set); its peak resident size comes from
``os.wait4`` (ru_maxrss of that process alone; ffmpeg, a separate process,
is measured the same way through its own rusage only when it is the child,
so it is not counted here).  The bound: beyond a fixed base,
peak memory grows by at most 1 KB per frame, so the growth between the two
counts divided by the difference in frames must stay under 1024 bytes.
Exits 1 when a kind exceeds it.  Needs an OpenGL context (a display, Xvfb
or EGL), like ``kfeditor render``.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BOUND_PER_FRAME = 1024


def peak_rss(frames: int, kind: str, size: str, workdir: Path) -> tuple[int, float]:
    """(peak RSS in bytes, seconds) of one render of ``frames`` frames."""
    doc = json.loads((ROOT / "assets" / "scenes" / "demo.json").read_text())
    doc.setdefault("animation", {})["frames"] = frames
    scene = workdir / f"scene_{frames}.json"
    scene.write_text(json.dumps(doc))
    out = workdir / f"out_{frames}.{kind}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    t0 = time.perf_counter()
    p = subprocess.Popen([sys.executable, "-m", "kfeditor", "render", str(scene), "-o", str(out),
                          "--size", size, "--quiet"], env=env)
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise SystemExit(f"render of {frames} frames to {kind} failed (exit {p.returncode})")
    out.unlink()
    return usage.ru_maxrss * 1024, time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, nargs=2, default=[1000, 10000])
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--kinds", nargs="+", default=["gif", "mp4"], choices=["gif", "mp4"])
    args = ap.parse_args(argv)
    lo, hi = sorted(args.frames)
    ok = True
    with tempfile.TemporaryDirectory() as d:
        for kind in args.kinds:
            (a, ta), (b, tb) = (peak_rss(n, kind, args.size, Path(d)) for n in (lo, hi))
            per = (b - a) / (hi - lo)
            ok &= per <= BOUND_PER_FRAME
            print(f"{kind} {args.size}: {lo} frames {a / 2**20:.1f} MiB ({ta:.0f} s), "
                  f"{hi} frames {b / 2**20:.1f} MiB ({tb:.0f} s): {per:+.0f} B/frame "
                  f"({'within' if per <= BOUND_PER_FRAME else 'OVER'} the {BOUND_PER_FRAME} B/frame bound)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
