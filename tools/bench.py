#!/usr/bin/env python3
"""kfeditor benchmarks: medians and ratios measured in one run.

    .venv/bin/python tools/bench.py            # core + render + ui where available
    .venv/bin/python tools/bench.py core       # one section: core|timing|pins|objects|memory|reader|render|ui

Times are medians of repeated runs; every speed target is a ratio to a
baseline measured in the same run (machines here are noisy), so the table
says "x baseline" as well as milliseconds.  No timed unit tests exist: this
script is how the targets in the issues are checked.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kfeditor.core.curves import catmull_rom as cr  # noqa: E402
from kfeditor.core.curves.path import MotionPath as KPath  # noqa: E402
from kfeditor.core.defaults import DEMO_SPEED_POINTS  # noqa: E402
from kfeditor.core.timing.speed import SpeedCurve  # noqa: E402


def median_time(fn, repeat=7, warmup=1):
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def walk(n, seed=1, turn=0.35):
    """A hand-drawn-like path: a random walk with smooth turns, steps of 10-40 units."""
    rng = np.random.default_rng(seed)
    ang = np.cumsum(rng.normal(0, turn, n))
    step = rng.uniform(10, 40, n)
    return np.cumsum(np.stack([np.cos(ang) * step, np.sin(ang) * step], 1), 0)


class Table:
    def __init__(self, title):
        self.title = title
        self.rows = []

    def add(self, what, ms, ratio="", target="", ok=None):
        self.rows.append((what, ms, ratio, target, "" if ok is None else ("ok" if ok else "MISSED")))

    def print(self):
        print(f"\n## {self.title}\n")
        print(f"| {'measurement':<62} | {'median':>12} | {'ratio':>10} | {'target':<14} | {'':<6} |")
        print(f"|{'-' * 64}|{'-' * 14}|{'-' * 12}|{'-' * 16}|{'-' * 8}|")
        for what, ms, ratio, target, ok in self.rows:
            print(f"| {what:<62} | {ms:>12} | {ratio:>10} | {target:<14} | {ok:<6} |")


def fmt_ms(sec):
    return f"{sec * 1e3:.3f} ms" if sec >= 1e-4 else f"{sec * 1e6:.2f} us"


# -- reference for accuracy ----------------------------------------------------------

_GX, _GW = np.polynomial.legendre.leggauss(20)
_GX = (_GX + 1) / 2
_GW = _GW / 2


def _ref_arc(c, u0, u1, pieces=64):
    e = np.linspace(u0, u1, pieces + 1)
    h = np.diff(e)
    u = e[:-1, None] + h[:, None] * _GX
    d = cr.derivative(c, u.ravel())
    sp = np.hypot(d[:, 0], d[:, 1]).reshape(u.shape)
    return float((sp @ _GW * h).sum())


def reference_positions(P, s_queries):
    """High-precision positions at arc lengths: composite 20-point
    Gauss-Legendre (64 pieces per segment, converged to ~1e-15 for smooth
    segments) and 60 bisection steps, independent of kfeditor's tables."""
    C = cr.segment_coefficients(P, 0.0)
    lengths = np.array([_ref_arc(C[k], 0, 1) for k in range(len(C))])
    cum = np.concatenate([[0], np.cumsum(lengths)])
    out = []
    for s in s_queries:
        k = int(np.clip(np.searchsorted(cum, s, "right") - 1, 0, len(C) - 1))
        target = s - cum[k]
        lo, hi = 0.0, 1.0
        for _ in range(55):
            mid = (lo + hi) / 2
            if _ref_arc(C[k], 0, mid, 16) < target:
                lo = mid
            else:
                hi = mid
        out.append(cr.evaluate(C[k], np.array([(lo + hi) / 2]))[0])
    return np.array(out), float(cum[-1])


# -- sections ----------------------------------------------------------------------------


def bench_core(quick=False):
    tab = Table("core")
    N = 1_000_000
    rng = np.random.default_rng(0)
    a, b, c = rng.random(N), rng.random(N), rng.random(N)
    base = median_time(lambda: a * b + c, repeat=15)
    tab.add("baseline: numpy a*b+c, 1,000,000 float64", fmt_ms(base), "1.0x")

    P = walk(1002)
    path = KPath(P)
    speed = SpeedCurve(DEMO_SPEED_POINTS)
    _ = path.length
    times = rng.random(N)
    times_sorted = np.linspace(0, 1, N)

    def sample(t):
        return path.position_at_distance(speed.distance_at(t))

    t_sample = median_time(lambda: sample(times))
    tab.add("scene.sample 1M random times, 1,000-keyframe path", fmt_ms(t_sample),
            f"{t_sample / base:.1f}x", "<= 75x (aim 25x)", t_sample / base <= 75)
    t_sample_s = median_time(lambda: sample(times_sorted))
    tab.add("scene.sample 1M increasing times (playback order)", fmt_ms(t_sample_s),
            f"{t_sample_s / base:.1f}x", "<= 75x (aim 25x)", t_sample_s / base <= 75)
    t_dist = median_time(lambda: speed.distance_at(times))
    tab.add("scene.distance_at 1M random times (demo speed curve)", fmt_ms(t_dist),
            f"{t_dist / base:.1f}x", "<= 70x", t_dist / base <= 70)
    tab.add("  per position", f"{t_sample / N * 1e9:.1f} ns", "", "~100 ns")

    # Scalar cursor: playback-style increasing queries.
    ts = np.linspace(0, 1, 20001)
    t_scalar = median_time(lambda: [speed.distance(x) for x in ts], repeat=3) / len(ts)
    tab.add("speed.distance scalar with cursor, increasing t (per call)", fmt_ms(t_scalar))

    # Incremental edit on a 10,000-keyframe path.
    big = KPath(walk(10_002, seed=2))
    t_full = median_time(lambda: KPath(big.points.copy()).length, repeat=5)
    tab.add("full rebuild from scratch, 10,000 keyframes", fmt_ms(t_full), f"{t_full / base:.1f}x",
            "<= 35x", t_full / base <= 35)
    _ = big.length
    moves = []
    for i in range(25):
        k = 1000 + 300 * i
        xy = big.points[k] + [3.0, -2.0]
        t0 = time.perf_counter()
        big.move(k, xy)
        _ = big.position_at_distance(np.array([0.5]))
        moves.append(time.perf_counter() - t0)
    t_move = float(np.median(moves))
    tab.add("move 1 keyframe of 10,000 + next query up to date", fmt_ms(t_move), f"{t_move / base:.2f}x",
            "<= 1.5x", t_move / base <= 1.5)
    curvy = KPath(walk(10_002, seed=3, turn=0.8))
    t_curvy = median_time(lambda: KPath(curvy.points.copy()).length, repeat=3)
    tab.add("  full rebuild, 10,000 keyframes, very curvy walk (turn 0.8 rad)", fmt_ms(t_curvy))

    # Accuracy and the peer (splines package).
    n_small = 22 if not quick else 12
    Ps = walk(n_small, seed=5)
    ps = KPath(Ps)
    nq = 200 if not quick else 50
    sq = np.sort(rng.uniform(0, ps.length, nq))
    ref, Lref = reference_positions(Ps, sq)
    ours = ps.position_at_arclength(sq)
    err_ours = float(np.linalg.norm(ours - ref, axis=1).max() / Lref)
    t_ours_q = median_time(lambda: ps.position_at_arclength(sq)) / nq
    tab.add(f"kfeditor max position error / path length ({n_small - 2} keyframes)", f"{err_ours:.2e}", "",
            "<= 1e-6 (aim 1e-9)", err_ours <= 1e-6)
    tab.add("kfeditor time per query (200 queries, small batch)", fmt_ms(t_ours_q))
    try:
        import splines

        def peer():
            curve = splines.CatmullRom(Ps[1:-1], alpha=0,
                                       endconditions=[list((Ps[2] - Ps[0]) / 2), list((Ps[-1] - Ps[-3]) / 2)])
            return splines.UnitSpeedAdapter(curve)
        t0 = time.perf_counter()
        adapter = peer()
        t_peer_build = time.perf_counter() - t0
        t0 = time.perf_counter()
        theirs = np.array([adapter.evaluate(float(x)) for x in sq])
        t_peer_q = (time.perf_counter() - t0) / nq
        err_peer = float(np.linalg.norm(theirs - ref, axis=1).max() / Lref)
        tab.add("splines.UnitSpeedAdapter(CatmullRom) max error / length", f"{err_peer:.2e}")
        tab.add("splines time per query", fmt_ms(t_peer_q), f"{t_peer_q / t_ours_q:.0f}x ours")
        tab.add("splines build (segment lengths)", fmt_ms(t_peer_build))
    except ImportError as exc:
        tab.add(f"splines peer skipped ({exc})", "-")
    tab.print()
    return tab


def bench_timing(quick=False):
    """Issue 9: keyframe arrival times on a 10,000-keyframe path, per
    keyframe against the per-element time of numpy a*b+c (1M elements)."""
    from kfeditor.core.defaults import DEFAULT_SPEED_POINTS
    from kfeditor.core.timing.arrivals import keyframe_times
    tab = Table("keyframe times")
    N = 1_000_000
    rng = np.random.default_rng(0)
    a, b, c = rng.random(N), rng.random(N), rng.random(N)
    base = median_time(lambda: a * b + c, repeat=15) / N
    tab.add("baseline: numpy a*b+c per element (1M float64)", f"{base * 1e9:.2f} ns", "1.0x")
    path = KPath(walk(10_002, seed=2))
    _ = path.length        # the arc table is the scene's cached data, built once
    K = path.n_keyframes
    for name, pts in (("demo", DEMO_SPEED_POINTS), ("ease", ((-0.2, 1), (0, 0), (1, 1), (1.2, 0))),
                      ("default", DEFAULT_SPEED_POINTS)):
        speed = SpeedCurve(pts)
        per = median_time(lambda speed=speed: keyframe_times(path, speed), repeat=7 if quick else 31) / K
        tab.add(f"keyframe_times() per keyframe, 10,000 keyframes, {name} curve", f"{per * 1e9:.1f} ns",
                f"{per / base:.1f}x", "<= 70x", per / base <= 70)
    tab.print()
    return tab


def bench_pins(quick=False):
    """Issue 9: dragging a keyframe of a 10,000-keyframe path with 100 pins
    against the same drag without pins, free and held at a pin's limit."""
    from kfeditor.core.editing import timed_edits as te
    from kfeditor.core.scene.model import Scene
    tab = Table("pinned drags")
    n_key = 10_000

    def make(pins: int) -> Scene:
        P = np.column_stack([np.arange(n_key + 2) * 10.0, np.zeros(n_key + 2)])
        P[:, 1] = 40.0 * np.sin(np.arange(n_key + 2) * 0.01)
        keys = np.linspace(200, n_key - 200, pins).astype(int) if pins else np.zeros(0, int)
        t = (keys - 1) / (n_key - 1)
        S = np.vstack([[-0.01, -0.01], [0, 0], np.column_stack([t, t]), [1, 1], [1.01, 1.01]])
        sc = Scene(KPath(P), SpeedCurve(S))
        for j, i in enumerate(keys):
            r = te.pin(sc, int(i), j + 2)
            assert r.ok, r.reason
        _ = sc.path.length
        return sc

    def drag_frames(sc: Scene, i: int, offsets, limit: bool) -> float:
        times = []
        start = np.array(sc.path.points[i])
        for off in offsets:
            t0 = time.perf_counter()
            te.drag_keyframe(sc, i, start + off, precision=1.0)
            _ = sc.sample(np.array([0.5]))          # the frame's next query, up to date
            times.append(time.perf_counter() - t0)
        return float(np.median(times))

    steps = 15 if quick else 40
    free = [np.array([2.0 * k, 3.0 * np.sin(k)]) for k in range(1, steps + 1)]
    base_sc = make(0)
    pinned = make(100)
    i = 5050                                         # between two pins
    t_plain = drag_frames(base_sc, i, free, False)
    t_pins = drag_frames(pinned, i, free, False)
    tab.add("drag frame, 10,000 keyframes, no pins", fmt_ms(t_plain), "1.0x")
    tab.add("drag frame, same path with 100 pins", fmt_ms(t_pins), f"{t_pins / t_plain:.2f}x", "<= 3x",
            t_pins / t_plain <= 3)
    # Held at a pin's limit: drag the keyframe just before a pin far past it,
    # the mouse moving on by a few pixels each frame.
    q = pinned.pins[50].keyframe
    far = [np.array([20_000.0 + 3.0 * k, 0.0]) for k in range(steps)]
    t_limit = drag_frames(pinned, q - 1, far, True)
    r = te.drag_keyframe(pinned, q - 1, np.array(pinned.path.points[q - 1]) + [30_000.0, 0.0], precision=1.0)
    tab.add("drag frame held at a pin's limit (100 pins)", fmt_ms(t_limit), f"{t_limit / t_plain:.2f}x",
            "<= 3x", t_limit / t_plain <= 3)
    tab.add("  (the drag reports)", (r.reason or "moved")[:60])
    tab.print()
    return tab


# -- many objects -------------------------------------------------------------

def objects_doc(objects: int, keyframes: int, frames: int, seed: int = 11) -> dict:
    """A version 2 scene document of ``objects`` objects of ``keyframes``
    keyframes each (random walks, staggered spans) over ``frames`` frames."""
    objs = []
    for k in range(objects):
        pts = walk(keyframes + 2, seed=seed + k)
        obj = {"name": f"object {k + 1}", "path": {"alpha": 0.5, "points": pts.tolist()},
               "speed": {"points": [list(p) for p in DEMO_SPEED_POINTS]}}
        if objects > 1:
            a = 0.5 * k / (objects - 1)
            obj["span"] = [a, a + 0.5]
        objs.append(obj)
    return {"format": "kfeditor-scene", "version": 2,
            "animation": {"frames": int(frames), "fps": 60.0, "loop": "loop"}, "objects": objs}


def _interleaved(a, b, rounds: int) -> tuple[float, float]:
    """Medians of ``a()`` and ``b()`` (each returns seconds) measured in turn,
    so a busy machine slows both alike."""
    ta, tb = [], []
    for _ in range(rounds):
        ta.append(a())
        tb.append(b())
    return float(np.median(ta)), float(np.median(tb))


class _Sink:
    """A text stream that keeps nothing (the trace's formatting is timed, not the disk)."""

    def write(self, text: str) -> int:
        return len(text)


def bench_objects(quick=False):
    """Issue 20, "Speed": in-process ratios in one run.  Tracing 50 objects
    of 200 keyframes over 1,000 frames against one object of 10,000
    keyframes over 50,000 frames (the same 50,000 rows), each from a scene
    just loaded (no cache warm: what ``kfeditor dump`` does after loading);
    loading and validating a 50-object file against one object with the
    same total of points.  The two sides are measured in turn (a busy
    machine slows both alike)."""
    import json
    import tempfile

    from kfeditor.core.scene.model import Scene, load_scene
    tab = Table("many objects")
    one, many = objects_doc(1, 10_000, 50_000), objects_doc(50, 200, 1_000)

    def traced(doc):
        scene = Scene.from_dict(doc)          # loaded afresh: no cache warm
        t0 = time.perf_counter()
        scene.write_trace(_Sink())
        return time.perf_counter() - t0

    traced(one), traced(many)                 # warm-up (imports, allocator)
    t1, t50 = _interleaved(lambda: traced(one), lambda: traced(many), 3 if quick else 9)
    tab.add("trace: 1 object, 10,000 keyframes, 50,000 frames", fmt_ms(t1), "1.0x")
    tab.add("trace: 50 objects x 200 keyframes, 1,000 frames", fmt_ms(t50), f"{t50 / t1:.2f}x", "<= 1.3x",
            t50 / t1 <= 1.3)
    one = objects_doc(1, 50 * 202 - 2, 1_000)         # the same 10,100 points as 50 x (200 + 2 virtual)
    with tempfile.TemporaryDirectory(prefix="kf-objects-") as tmp:
        f1, f50 = Path(tmp) / "one.json", Path(tmp) / "many.json"
        f1.write_text(json.dumps(one))
        f50.write_text(json.dumps(many))
        l1, l50 = _interleaved(lambda: median_time(lambda: load_scene(f1), repeat=3),
                               lambda: median_time(lambda: load_scene(f50), repeat=3), 5 if quick else 31)
    tab.add("load + validate: 1 object, 10,098 keyframes (10,100 points)", fmt_ms(l1), "1.0x")
    tab.add("load + validate: 50 objects x 200 keyframes", fmt_ms(l50), f"{l50 / l1:.2f}x", "<= 1.3x",
            l50 / l1 <= 1.3)
    tab.print()
    return tab


# -- memory ----------------------------------------------------------

MEMORY_BOUND_PER_FRAME = 1024       # bytes of peak memory a frame may add, beyond a fixed base
MEMORY_BOUND_PER_KEYFRAME = 2048    # bytes a keyframe may add
MEMORY_BOUND_PER_SPEED_POINT = 2048  # bytes a speed-curve point may add


def _memory_scene(path, keyframes: int, frames: int, objects: int = 1, speed_points: int = 0) -> None:
    """A scene file with ``keyframes`` keyframes of :func:`walk`, ``frames``
    frames and the demo speed curve, or one of ``speed_points`` points (a
    smooth ease, virtual points mirrored): a version 1 file of one object,
    or ``objects`` objects sharing the keyframes (:func:`objects_doc`)."""
    import json
    if objects > 1:
        Path(path).write_text(json.dumps(objects_doc(objects, keyframes // objects, frames, seed=7)))
        return
    pts = walk(keyframes + 2, seed=7)
    speed = [list(p) for p in DEMO_SPEED_POINTS]
    if speed_points:
        t = np.linspace(0.0, 1.0, speed_points)
        S = np.stack([t, 0.5 * t + 0.5 * t * t * (3 - 2 * t)], 1)
        speed = np.vstack([-S[1], S, 2.0 - S[-2]]).tolist()
    doc = {"format": "kfeditor-scene", "version": 1, "path": {"alpha": 0.0, "points": pts.tolist()},
           "speed": {"points": speed},
           "animation": {"frames": int(frames), "fps": 60, "loop": "loop"}}
    Path(path).write_text(json.dumps(doc))


_CHILD = ("import resource, sys\n"
          "from kfeditor.cli import main\n"
          "rc = main(sys.argv[1:])\n"
          "print('KFEDITOR_MAXRSS_KB', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, rc, file=sys.stderr)\n")


LAST_WALL = [0.0]        # wall time (s) of the last peak_rss_kb child
BEZIER_TIME_BOUND = 2.0  # export --motion bezier: time per keyframe at the larger size / at the smaller


def peak_rss_kb(args: list[str], gl: bool = False) -> int:
    """Peak resident memory (KB, ``ru_maxrss`` of a fresh child process) of
    ``kfeditor ARGS``; raises RuntimeError when the command fails.  ``gl``
    runs it with a software GL context (under xvfb-run when there is no
    display and EGL is not what the renderer uses)."""
    import os
    import subprocess
    cmd = [sys.executable, "-c", _CHILD, *args]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    if gl:
        env.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    LAST_WALL[0] = time.perf_counter() - t0
    for line in r.stderr.splitlines():
        if line.startswith("KFEDITOR_MAXRSS_KB"):
            _, kb, rc = line.split()
            if rc != "0":
                break
            return int(kb)
    raise RuntimeError(f"kfeditor {' '.join(args)} failed: {r.stderr.strip()[-300:]}")


def bench_memory(quick=False):
    """Peak RSS of dump, render (PNG) and export (SVG, Lottie) in child
    processes at 10k and 100k frames (100 keyframes), at 10k and 100k
    keyframes (120 frames) and at 20k and 200k speed points; the growth per
    frame / keyframe / speed point between the two sizes is checked against
    the issues' bounds (1 KB / 2 KB / 2 KB).  The base (interpreter, numpy,
    the first sizes) is what the 10k run costs.  Then the same for a scene
    of 50 objects: the keyframes shared among them, 1k and 10k
    frames (50 trace rows a frame: the bound is per frame of each object,
    1 KB)."""
    import tempfile
    tab = Table("peak memory (issues 7, 17 and 20): growth beyond a fixed base")
    sizes = (2_000, 20_000) if quick else (10_000, 100_000)
    commands = {
        "dump": lambda f, d: ["dump", f, "-o", str(d / "trace.json")],
        "render png": lambda f, d: ["render", f, "-o", str(d / "frame.png"), "--time", "0.37", "--size", "320x240"],
        "export svg": lambda f, d: ["export", f, "-o", str(d / "path.svg")],
        "export lottie": lambda f, d: ["export", f, "-o", str(d / "anim.json")],
        "export lottie --orient": lambda f, d: ["export", f, "-o", str(d / "anim.json"), "--orient"],
        "export lottie --motion bezier": lambda f, d: ["export", f, "-o", str(d / "anim.json"), "--motion", "bezier"],
    }
    many_frames = (200, 2_000) if quick else (1_000, 10_000)
    with tempfile.TemporaryDirectory(prefix="kf-mem-") as tmp:
        d = Path(tmp)
        for objects, what, bound, make, ns in (
                (1, "frame", MEMORY_BOUND_PER_FRAME, lambda n: (100, n), sizes),
                (1, "keyframe", MEMORY_BOUND_PER_KEYFRAME, lambda n: (n, 120), sizes),
                (1, "speed point", MEMORY_BOUND_PER_SPEED_POINT, lambda n: (100, 120, 1, 2 * n), sizes),
                (50, "frame", MEMORY_BOUND_PER_FRAME, lambda n: (100, n), many_frames),
                (50, "keyframe", MEMORY_BOUND_PER_KEYFRAME, lambda n: (n, 120), sizes)):
            files = []
            for n in ns:
                f = d / f"scene_{objects}_{what.replace(' ', '_')}_{n}.json"
                args = make(n)
                _memory_scene(f, *args[:2], objects=objects, speed_points=args[3] if len(args) > 3 else 0)
                files.append(str(f))
            rows = objects if what == "frame" else 1          # a frame of 50 objects is 50 rows
            unit = f"{what}{' x object' if rows > 1 else ''}"
            counts = [make(n)[3] if len(make(n)) > 3 else n for n in ns]
            for name, argv in commands.items():
                label = (f"{objects} object{'s' if objects > 1 else ''}, {name}: "
                         f"{what}s {counts[0]:,} -> {counts[1]:,}")
                try:
                    kb, wall = [], []
                    for f in files:
                        kb.append(peak_rss_kb(argv(f, d), gl=name.startswith("render")))
                        wall.append(LAST_WALL[0])
                except RuntimeError as exc:
                    tab.add(label, "n/a", "", f"<= {bound} B", None)
                    print(f"  ({name}: {exc})", file=sys.stderr)
                    continue
                per = (kb[1] - kb[0]) * 1024 / ((counts[1] - counts[0]) * rows)
                tab.add(f"{label} ({kb[0] / 1024:.0f} -> {kb[1] / 1024:.0f} MB)",
                        f"{per:.0f} B/{unit}", "", f"<= {bound} B", per <= bound)
                if name.endswith("bezier") and what == "keyframe" and objects == 1:   # issue 17: near-linear time
                    ratio = (wall[1] / counts[1]) / (wall[0] / counts[0])
                    tab.add(f"{name}: time per keyframe {counts[0]:,} -> {counts[1]:,} "
                            f"({wall[0]:.1f} -> {wall[1]:.1f} s)", f"{wall[1] / counts[1] * 1e3:.2f} ms",
                            f"{ratio:.2f}x", f"<= {BEZIER_TIME_BOUND:g}x", ratio <= BEZIER_TIME_BOUND)
    tab.print()
    return tab


READER_TIME_BOUND = 5.0      # check of a big accepted file: at most this many times json.loads of it
READER_MEMORY_BOUND = 1.5    # and at most this much of json.loads' peak memory
_SCENE_HEAD = ('{"format": "kfeditor-scene", "version": 1, "path": {"alpha": 0.0, "points": %s}, '
               '"speed": {"points": [[-1, -1], [0, 0], [1, 1], [2, 2]]}, '
               '"animation": {"frames": 120, "fps": 60, "loop": "loop"}%s}')


def _reader_files(d: Path, quick: bool) -> dict[str, Path]:
    """The three files of issue 17, item 1 (about 50 MB each; a tenth with
    --quick), written by a child process: Linux keeps a process's peak RSS
    across ``exec``, so a bench process that had built them would be every
    measured child's floor."""
    import os
    import subprocess
    code = ("import sys; from pathlib import Path; sys.path[:0] = [sys.argv[1], sys.argv[2]]; import bench; "
            "bench._write_reader_files(Path(sys.argv[3]), sys.argv[4] == '1')")
    subprocess.run([sys.executable, "-c", code, str(ROOT / "tools"), str(ROOT), str(d), "1" if quick else "0"],
                   check=True, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    return _write_reader_files(d, quick, write=False)


def _write_reader_files(d: Path, quick: bool, write: bool = True) -> dict[str, Path]:
    scale = 10 if quick else 1
    if not write:
        names = {"25M zeros in an unknown key": "zeros.json", "16M {} in an unknown key": "objects.json",
                 "10M path points": "points.json"}
        files = {k: d / v for k, v in names.items()}
        if quick:
            return {k.replace("25M", "2.5M").replace("16M", "1.6M").replace("10M", "1M"): v
                    for k, v in files.items()}
        return files
    files = {}
    f = d / "zeros.json"          # 25M zeros in an unknown top-level key
    f.write_text(_SCENE_HEAD % ("[]", ', "big": [' + ",".join(["0"] * (25_000_000 // scale)) + "]"))
    files["25M zeros in an unknown key"] = f
    f = d / "objects.json"        # 16M empty objects
    f.write_text(_SCENE_HEAD % ("[]", ', "big": [' + ",".join(["{}"] * (16_000_000 // scale)) + "]"))
    files["16M {} in an unknown key"] = f
    f = d / "points.json"         # 10M path points
    n = 10_000_000 // scale
    f.write_text(_SCENE_HEAD % ("[" + ",".join(f"[{i % 10},{i // 10 % 10}]" for i in range(n)) + "]", ""))
    files["10M path points"] = f
    if quick:
        return {k.replace("25M", "2.5M").replace("16M", "1.6M").replace("10M", "1M"): v for k, v in files.items()}
    return files


_JSON_CHILD = ("import json, resource, sys\n"
               "json.loads(open(sys.argv[1], 'rb').read())\n"
               "print('KFEDITOR_MAXRSS_KB', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, 0, file=sys.stderr)\n")


def _child_run(code: str, args: list[str]) -> tuple[float, int]:
    """Wall time (s) and peak RSS (KB) of ``python -c code args`` in a fresh process."""
    import os
    import subprocess
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", code, *args], cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    for line in r.stderr.splitlines():
        if line.startswith("KFEDITOR_MAXRSS_KB"):
            _, kb, rc = line.split()
            if rc == "0":
                return wall, int(kb)
    raise RuntimeError(f"{' '.join(args)} failed: {r.stderr.strip()[-300:]}")


def bench_reader(quick=False):
    """``kfeditor check`` of big accepted files against ``json.loads`` of the
    same bytes (each in a fresh process, medians of 3): time and peak memory
    ratios, bounded by issue 17, item 1."""
    import tempfile
    tab = Table("check of a big accepted file vs json.loads")
    repeat = 1 if quick else 3
    with tempfile.TemporaryDirectory(prefix="kf-reader-") as tmp:
        for what, f in _reader_files(Path(tmp), quick).items():
            base = [_child_run(_JSON_CHILD, [str(f)]) for _ in range(repeat)]
            mine = [_child_run(_CHILD, ["check", str(f)]) for _ in range(repeat)]
            bt, bm = float(np.median([b[0] for b in base])), float(np.median([b[1] for b in base]))
            mt, mm = float(np.median([m[0] for m in mine])), float(np.median([m[1] for m in mine]))
            size = f.stat().st_size / 1e6
            tab.add(f"check, {what} ({size:.0f} MB): time", f"{mt:.2f} s", f"{mt / bt:.2f}x",
                    f"<= {READER_TIME_BOUND:g}x, 10 s", mt / bt <= READER_TIME_BOUND and mt <= 10)
            tab.add(f"check, {what}: peak memory (json.loads {bm / 1024:.0f} MB)", f"{mm / 1024:.0f} MB",
                    f"{mm / bm:.2f}x", f"<= {READER_MEMORY_BOUND:g}x", mm / bm <= READER_MEMORY_BOUND)
    tab.print()
    return tab


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("section", nargs="?", default="all",
                    choices=["all", "core", "timing", "pins", "objects", "memory", "reader", "render", "ui"])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (smoke run)")
    args = ap.parse_args(argv)
    if args.section in ("all", "core"):
        bench_core(args.quick)
    if args.section in ("all", "core", "timing"):
        bench_timing(args.quick)
    if args.section in ("all", "pins"):
        bench_pins(args.quick)
    if args.section in ("all", "objects"):
        bench_objects(args.quick)
    if args.section in ("all", "memory"):
        bench_memory(args.quick)
    if args.section in ("all", "reader"):
        bench_reader(args.quick)
    # The GL sections run in their own process (a GL context and, without a
    # display, a virtual screen from xvfb-run), each printing its own table.
    if args.section in ("all", "render"):
        _run_gl([sys.executable, "-m", "kfeditor.render.bench"])
    if args.section in ("all", "ui"):
        quick_args = ["--frames", "40", "--warmup", "10"] if args.quick else []
        _run_gl([sys.executable, str(ROOT / "tools" / "bench_ui.py")] + quick_args)


def _run_gl(cmd):
    import os
    import shutil
    import subprocess
    env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1", PYTHONPATH=str(ROOT))
    if not env.get("DISPLAY") and shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24 -noreset"] + cmd
    sys.stdout.flush()
    subprocess.run(cmd, cwd=ROOT, env=env, check=False)

if __name__ == "__main__":
    main()
