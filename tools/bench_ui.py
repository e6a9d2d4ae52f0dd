#!/usr/bin/env python
"""Editor frame-time bench (issue 3, "Speed").  Run it under Xvfb:

    LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python tools/bench_ui.py

Every scenario runs the real hello_imgui app (same window size) with idling
and vsync off, so frames come back to back, and records the wall time
between consecutive frames (everything: our Python, ImGui, GL, swap).
Medians, as ratios to an empty imgui frame measured in the same run:

  empty      a hello_imgui window whose GUI draws nothing
  idle       the editor on a 1,000-keyframe scene, nobody touching it
  drag       the editor on a 10,000-keyframe scene while a keyframe is dragged
             (synthetic mouse events: press on a keyframe, move every frame)
  playback   the editor playing a 1,000-keyframe scene; also reports the
             animation frames stepped per second against the scene's 60 fps

Targets: idle <= 1.5x empty; drag < 50 ms; playback holds 60 fps.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path as FsPath

sys.path.insert(0, str(FsPath(__file__).resolve().parents[1]))
os.environ.setdefault("LIBGL_ALWAYS_SOFTWARE", "1")

import numpy as np  # noqa: E402
from imgui_bundle import hello_imgui, imgui, immapp  # noqa: E402

from kfeditor.core.scene import Scene  # noqa: E402
from kfeditor.ui.app import EditorApp  # noqa: E402

WINDOW = (1500, 860)


def wavy_scene(n: int) -> Scene:
    t = np.linspace(0, 12 * np.pi, n + 2)
    pts = np.stack([np.linspace(-600, 600, n + 2), 200 * np.sin(t) + 40 * np.sin(7.3 * t)], axis=1)
    return Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": pts.tolist()},
                            "speed": {"points": [[-0.3, 0], [0, 0], [0.35, 0.3], [0.65, 0.7], [1, 1], [1.3, 1]]}})


def _tune(p: hello_imgui.RunnerParams) -> None:
    p.fps_idling.enable_idling = False
    p.fps_idling.vsync_to_monitor = False
    p.app_window_params.window_geometry.size = WINDOW
    p.ini_disable = True


def measure(params: hello_imgui.RunnerParams, frames: int, warmup: int, per_frame=None) -> list[float]:
    """Run ``params`` for ``warmup + frames`` frames; returns frame intervals (s)."""
    stamps: list[float] = []
    count = {"n": 0}
    prior = params.callbacks.pre_new_frame

    def pre_new_frame():
        if callable(prior):
            prior()
        n = count["n"]
        if per_frame is not None:
            per_frame(n)
        if n >= warmup:
            stamps.append(time.perf_counter())
        count["n"] = n + 1
        if n >= warmup + frames:
            params.app_shall_exit = True

    params.callbacks.pre_new_frame = pre_new_frame
    immapp.run(params)
    return list(np.diff(stamps))


def bench_empty(frames, warmup, samples=None):
    """An empty hello_imgui frame; ``samples``: the window's multisampling
    (None: hello_imgui's default, 8; the editor uses 0)."""
    p = hello_imgui.RunnerParams()
    p.callbacks.show_gui = lambda: None
    _tune(p)
    if samples is not None:
        p.renderer_backend_options.open_gl_options.anti_aliasing_samples = samples
    return measure(p, frames, warmup)


def bench_docked_empty(frames, warmup, data_dir):
    """The same docking host, menu bar and two windows, with nothing in them."""
    app = EditorApp(Scene.default(), data_dir=data_dir, offer_recovery=False)
    app.keyframes.gui = lambda: None
    app.speed.gui = lambda: None
    return measure(editor_params(app), frames, warmup)


def editor_params(app: EditorApp) -> hello_imgui.RunnerParams:
    p = app.runner_params(ini_disable=True)
    _tune(p)
    # the editor turns idling back on when not playing; keep frames back to back for timing
    app._update_idling = lambda: None
    return p


def bench_idle(n, frames, warmup, data_dir):
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    dt = measure(editor_params(app), frames, warmup)
    rebuilds = sum(w.painter.rebuild_count for w in app.windows())
    return dt, app, rebuilds


def bench_drag(n, frames, warmup, data_dir):
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    state = {"start": None}
    k = n // 2

    def per_frame(i):
        io = imgui.get_io()
        cv = app.keyframes.canvas
        if i < 3:
            return  # layout settles first
        if state["start"] is None:
            state["start"] = cv.to_screen(app.scene.path.points[k])
            io.add_mouse_pos_event(*state["start"])
            return
        if i == 4:
            io.add_mouse_button_event(0, True)
            return
        # a small circle around the start point, a new position every frame
        a = 0.15 * (i - 4)
        x, y = state["start"] + 30 * np.array([np.cos(a) - 1, np.sin(a)])
        io.add_mouse_pos_event(float(x), float(y))

    p0 = np.array(app.scene.path.points)
    dt = measure(editor_params(app), frames, warmup, per_frame)
    P = app.scene.path.points
    # 10,000 keyframes are denser than a pixel: the press grabs k or a neighbour
    moved = len(P) == len(p0) and not np.array_equal(P, p0) and app.keyframes.drag is not None
    return dt, app, moved


def bench_playback(n, frames, warmup, data_dir):
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    app.scene.frames = 100_000          # long timeline: no wrap while measuring
    started = {}

    def per_frame(i):
        if i == warmup - 1:
            app.playback.play()
        if i == warmup:
            started["t"] = time.perf_counter()
            started["f"] = app.playback.frames_stepped
    p = editor_params(app)
    dt = measure(p, frames, warmup, per_frame)
    wall = time.perf_counter() - started["t"]
    stepped = app.playback.frames_stepped - started["f"]
    return dt, app, stepped / wall


def med_ms(x):
    return 1000.0 * statistics.median(x)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--warmup", type=int, default=30)
    ap.add_argument("--idle-keyframes", type=int, default=1000)
    ap.add_argument("--drag-keyframes", type=int, default=10_000)
    ap.add_argument("--default-msaa", action="store_true",
                    help="only time an empty frame with hello_imgui's default window multisampling")
    args = ap.parse_args(argv)
    import tempfile
    data_dir = tempfile.mkdtemp(prefix="kfeditor-bench-")

    # The editor's window has no multisampling (see EditorApp.runner_params);
    # the baseline for its ratios is an empty frame with the same setting.
    # (hello_imgui cannot change the setting between runs in one process:
    # `--default-msaa` measures the empty frame at hello_imgui's default
    # instead, on its own.)
    if args.default_msaa:
        e = med_ms(bench_empty(args.frames, args.warmup))
        print(f"empty imgui frame, hello_imgui default window MSAA (8x): {e:.2f} ms")
        return 0
    empty = bench_empty(args.frames, args.warmup, samples=0)
    docked = bench_docked_empty(args.frames, args.warmup, data_dir)
    idle, idle_app, idle_rebuilds = bench_idle(args.idle_keyframes, args.frames, args.warmup, data_dir)
    drag, drag_app, moved = bench_drag(args.drag_keyframes, args.frames, args.warmup, data_dir)
    play, play_app, rate = bench_playback(args.idle_keyframes, args.frames, args.warmup, data_dir)
    e = med_ms(empty)
    rows = [
        ("empty imgui frame (no window MSAA)", e, 1.0, "baseline (the editor's window setting)"),
        ("empty docking host + 2 windows", med_ms(docked), med_ms(docked) / e, "(second baseline)"),
        (f"idle, {args.idle_keyframes} keyframes", med_ms(idle), med_ms(idle) / e,
         f"<= 1.5x  {'OK' if med_ms(idle) / e <= 1.5 else 'FAIL'}"),
        (f"drag, {args.drag_keyframes} keyframes", med_ms(drag), med_ms(drag) / e,
         f"< 50 ms  {'OK' if med_ms(drag) < 50 and moved else 'FAIL'}"),
        (f"playback, {args.idle_keyframes} keyframes", med_ms(play), med_ms(play) / e,
         f"<= 16.7 ms, {rate:.1f} anim fps  {'OK' if med_ms(play) <= 1000 / 60 and rate >= 57 else 'FAIL'}"),
    ]
    print(f"\nkfeditor editor bench ({WINDOW[0]}x{WINDOW[1]} window, medians of {args.frames} frames, "
          f"renderer: {idle_app.keyframes.painter.backend})")
    print(f"{'scenario':34s} {'median ms':>10s} {'x empty':>8s}  target")
    for name, ms, ratio, target in rows:
        print(f"{name:34s} {ms:10.2f} {ratio:8.2f}  {target}")
    for name, a, n in (("idle", idle_app, len(idle)), ("drag", drag_app, len(drag)), ("playback", play_app, len(play))):
        f = max(a.frame_index, 1)
        rs = sum(w.painter.render_seconds for w in a.windows())
        print(f"{name}: per frame, editor GUI callbacks {1000 * (a.gui_seconds - rs) / f:.2f} ms"
              f" + CanvasRenderer {1000 * rs / f:.2f} ms (averages over the run)")
    print(f"\nidle: geometry rebuilds over the whole run: {idle_rebuilds} (all at start-up); "
          f"p90 idle {1000 * float(np.percentile(idle, 90)):.2f} ms")
    print(f"drag: keyframe moved: {moved}; p90 drag {1000 * float(np.percentile(drag, 90)):.2f} ms; "
          f"path rebuilds (renderer) {drag_app.keyframes.painter.rebuild_count}")
    print(f"playback: {rate:.1f} animation frames/s stepped (scene fps {play_app.scene.fps:g}); "
          f"p90 frame {1000 * float(np.percentile(play, 90)):.2f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
