#!/usr/bin/env python
"""Editor frame-time bench.  Run it under Xvfb:

    LIBGL_ALWAYS_SOFTWARE=1 xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python tools/bench_ui.py

Every scenario runs the real hello_imgui app (same window size, no window
multisampling: the editor's setting) with idling and vsync off, so frames
come back to back, and records the wall time between consecutive frames
(everything: our Python, ImGui, GL, swap).  Medians, as ratios to the
baseline measured in the same run:

  host       the baseline: the editor's own window (docking host, menu bar,
             both windows, its callbacks and settings) with nothing in the
             two windows
  idle       the editor on a 1,000-keyframe scene, nobody touching it
  drag       the editor on a 10,000-keyframe scene while a keyframe is dragged
             (synthetic mouse events: press on a keyframe, move every frame)
  playback   the editor playing a 1,000-keyframe scene; also reports the
             animation frames stepped per second against the scene's 60 fps
  speed drag (diagnostic) a speed point dragged on the 10,000-keyframe
             scene: the path stands, every frame dot on it moves
  zoom       the 1,000-keyframe scene at the fit, then zoomed in and out by
             240 wheel clicks (both clamps), the mouse circling the canvas
             centre: frame time as a ratio to the fit's, and the process's
             current RSS after 100 frames against the fit's (``--zoom-only``
             runs just these rows)

Three diagnostic rows time a bare hello_imgui frame whose GUI draws
nothing.  It used to be the baseline and was slower than the editor's host
with more in it: its default full-window ImGui window paints an opaque
``WindowBg`` over every pixel each frame, which on a software rasterizer is
most of the frame; with that background transparent (what the editor does
for its docking host, see kfeditor/ui/compositor.py) it costs as little as
no window at all.

Then, per scenario, where a frame's time goes: our GUI callbacks (without
the canvas renderer), the renderer, the background (clear + canvas blits),
ImGui's draw lists into GL, the swap, and the rest.  A software rasterizer
defers pixel work to the swap; a second run of the host and idle with
``glFinish`` after each GL stage charges it to the stage that queued it.

Targets: idle <= 1.5x host; drag < 50 ms; playback holds 60 fps; zoom ends <= 2x the fit's frame
time and <= 50 MB above its RSS.  The many-object rows (issue 21,
tools/bench_objects.py) come after the selection rows; ``--objects-only``
runs just them.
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

from kfeditor.core.scene.model import Scene  # noqa: E402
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
    p.renderer_backend_options.open_gl_options.anti_aliasing_samples = 0   # the editor's setting
    p.ini_disable = True


STAGES = ("gui", "renderer", "background", "imgui draw", "swap", "other")


class FrameClock:
    """Stamps hello_imgui's frame stages, in the order it calls them:
    ``pre_new_frame``, ``custom_background`` (clear + canvas blits: it runs
    right after ImGui's NewFrame, *before* the GUI, so it shows the pictures
    the previous frame's GUI collected), our GUI callbacks up to
    ``before_imgui_render`` (the canvas renderer inside them), ``before_swap``
    (ImGui's draw lists into GL), ``after_swap`` (present).  With ``finish`` a ``glFinish`` closes each GL
    stage, so a software rasterizer's deferred pixel work is charged to the
    stage that queued it, not to the swap (that run's total is a little
    higher; the headline medians are measured without it)."""

    def __init__(self, params: hello_imgui.RunnerParams, finish: bool, renderer_seconds=None):
        self.finish = finish
        self.renderer_seconds = renderer_seconds or (lambda: 0.0)
        self.rows: list[dict] = []
        self._t: dict = {}
        cb = params.callbacks
        prior = {k: getattr(cb, k) for k in ("before_imgui_render", "custom_background", "before_swap", "after_swap")}

        def call(name):
            f = prior[name]
            if callable(f):
                f()

        def gl_finish():
            if self.finish:
                from OpenGL import GL
                GL.glFinish()

        def before_imgui_render():
            call("before_imgui_render")
            self._t["gui_end"] = time.perf_counter()

        def custom_background():
            t0 = time.perf_counter()
            call("custom_background")
            gl_finish()
            self._t["bg"] = time.perf_counter() - t0

        def before_swap():
            call("before_swap")
            gl_finish()
            self._t["draw_end"] = time.perf_counter()

        def after_swap():
            call("after_swap")
            self._t["swap_end"] = time.perf_counter()

        cb.before_imgui_render = before_imgui_render
        cb.custom_background = custom_background
        cb.before_swap = before_swap
        cb.after_swap = after_swap

    def frame_start(self) -> None:
        t = self._t
        now = time.perf_counter()
        if {"start", "gui_end", "draw_end", "swap_end"} <= t.keys():
            bg = t.get("bg", 0.0)
            r = self.renderer_seconds() - t.get("r0", 0.0)
            self.rows.append({
                "gui": t["gui_end"] - t["start"] - bg - r,
                "renderer": r,
                "background": bg,
                "imgui draw": t["draw_end"] - t["gui_end"],
                "swap": t["swap_end"] - t["draw_end"],
                "other": now - t["swap_end"],
            })
        self._t = {"start": now, "r0": self.renderer_seconds()}

    def medians(self) -> dict:
        return {k: statistics.median(r[k] for r in self.rows) for k in STAGES} if self.rows else {}


def measure(params: hello_imgui.RunnerParams, frames: int, warmup: int, per_frame=None,
            clock: FrameClock | None = None) -> list[float]:
    """Run ``params`` for ``warmup + frames`` frames; returns frame intervals (s)."""
    stamps: list[float] = []
    count = {"n": 0}
    prior = params.callbacks.pre_new_frame

    def pre_new_frame():
        n = count["n"]
        if clock is not None and n >= warmup:
            clock.frame_start()
        if callable(prior):
            prior()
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


def bench_plain(frames, warmup, window_type=None, transparent=False):
    """A bare hello_imgui frame whose GUI draws nothing (diagnostic rows):
    its default full-window ImGui window paints an opaque ``WindowBg`` over
    the whole framebuffer every frame, the editor's host does not."""
    p = hello_imgui.RunnerParams()
    p.callbacks.show_gui = lambda: None
    if window_type is not None:
        p.imgui_window_params.default_imgui_window_type = window_type
    if transparent:
        # as the editor does it: at the end of every frame, for the next one's window
        def before_imgui_render():
            c = imgui.get_style().color_(imgui.Col_.window_bg)
            imgui.get_style().set_color_(imgui.Col_.window_bg, imgui.ImVec4(c.x, c.y, c.z, 0.0))
        p.callbacks.before_imgui_render = before_imgui_render
    _tune(p)
    return measure(p, frames, warmup)


def empty_host_app(data_dir) -> EditorApp:
    """The editor's own window (docking host, menu bar, both windows, its
    settings and callbacks) with nothing in the two windows."""
    app = EditorApp(Scene.default(), data_dir=data_dir, offer_recovery=False)
    app.keyframes.gui = lambda: None
    app.speed.gui = lambda: None
    return app


def run_app(app: EditorApp, frames, warmup, per_frame=None, finish=False):
    p = editor_params(app)
    clock = FrameClock(p, finish, lambda: sum(w.painter.render_seconds for w in app.windows()))
    dt = measure(p, frames, warmup, per_frame, clock)
    return dt, clock


def editor_params(app: EditorApp) -> hello_imgui.RunnerParams:
    p = app.runner_params(ini_disable=True)
    _tune(p)
    # the editor turns idling back on when not playing; keep frames back to back for timing
    app._update_idling = lambda: None
    return p


def bench_idle(n, frames, warmup, data_dir, finish=False):
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    dt, clock = run_app(app, frames, warmup, finish=finish)
    return dt, app, clock


def circle_drag(grab, radius: float, step: float, before=None):
    """A ``per_frame`` for :func:`measure`: after the layout settles, press
    on the screen point ``grab()`` and move round a ``radius`` px circle,
    ``step`` radians a frame (``before(i)`` first, every frame, when given)."""
    state = {"start": None}

    def per_frame(i):
        if before is not None:
            before(i)
        io = imgui.get_io()
        if i < 3:
            return  # layout settles first
        if state["start"] is None:
            state["start"] = grab()
            io.add_mouse_pos_event(*state["start"])
            return
        if i == 4:
            io.add_mouse_button_event(0, True)
            return
        a = step * (i - 4)          # a new position every frame
        x, y = state["start"] + radius * np.array([np.cos(a) - 1, np.sin(a)])
        io.add_mouse_pos_event(float(x), float(y))
    return per_frame


def bench_drag(n, frames, warmup, data_dir, timing: bool | None = None):
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    if timing is not None:
        set_timing(app, timing)
    state = {"counts": (0, 0)}
    k = n // 2

    def counts(i):
        r = app.keyframes.painter.renderer
        if r is not None:   # geometry updates, and how many of them were spliced in place
            state["counts"] = (r.rebuild_count, r.in_place_count)

    p0 = np.array(app.scene.path.points)
    per_frame = circle_drag(lambda: app.keyframes.canvas.to_screen(app.scene.path.points[k]), 30.0, 0.15, counts)
    dt, clock = run_app(app, frames, warmup, per_frame)
    P = app.scene.path.points
    # 10,000 keyframes are denser than a pixel: the press grabs k or a neighbour
    moved = len(P) == len(p0) and not np.array_equal(P, p0) and app.keyframes.drag is not None
    return dt, app, clock, moved, state["counts"]


def bench_speed_drag(n, frames, warmup, data_dir):
    """A speed point dragged round a small circle on an ``n``-keyframe
    scene: the path does not change, every frame dot on it does."""
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    p0 = np.array(app.scene.speed.points)
    per_frame = circle_drag(lambda: app.speed.canvas.to_screen(app.scene.speed.points[3]), 6.0, 0.3)
    dt, clock = run_app(app, frames, warmup, per_frame)
    S = app.scene.speed.points
    moved = len(S) == len(p0) and not np.array_equal(S, p0)
    return dt, moved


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
    dt, clock = run_app(app, frames, warmup, per_frame)
    wall = time.perf_counter() - started["t"]
    stepped = app.playback.frames_stepped - started["f"]
    return dt, app, clock, stepped / wall


def rss_mb() -> float:
    """The process's current resident memory (not the peak), MB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) / 1024
    return float("nan")


def bench_zoom(n, notches, frames, data_dir):
    """Issue 15 item 1: the Keyframes canvas zoomed by ``notches`` wheel
    clicks (one a frame; > 0 in, < 0 out, 0 the fit) about its centre, then
    ``frames`` frames with the mouse circling there (hover and insert
    preview worked out every frame).  Returns the frame times, the RSS after
    them (MB) and the scale reached."""
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    warmup = 6 + abs(notches) + 10
    out = {}

    def per_frame(i):
        io = imgui.get_io()
        c = app.keyframes.canvas
        x0, y0, x1, y1 = c.rect
        centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
        if i == 5:
            io.add_mouse_pos_event(*centre)
        elif 6 <= i < 6 + abs(notches):
            io.add_mouse_wheel_event(0.0, 1.0 if notches > 0 else -1.0)
        elif i >= warmup:
            a = 0.2 * i
            io.add_mouse_pos_event(float(centre[0] + 20 * np.cos(a)), float(centre[1] + 20 * np.sin(a)))
        if i == warmup + frames - 1:
            out["rss"] = rss_mb()
            out["scale"] = float(c.view.scale[0])
    dt, _ = run_app(app, frames, warmup, per_frame)
    return dt, out.get("rss", float("nan")), out.get("scale", float("nan"))


def zoom_case(n, notches, frames) -> dict:
    """One :func:`bench_zoom` in a fresh process (each editor a process of its
    own, as a user runs it: RSS then compares like with like)."""
    import json
    import subprocess
    out = subprocess.run([sys.executable, __file__, "--zoom-case", str(notches), "--idle-keyframes", str(n),
                          "--frames", str(frames)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def zoom_rows(n, frames, data_dir) -> list[tuple]:
    """Frame time and RSS at the fit and at both zoom clamps (240 wheel
    clicks each way): each end <= 2x the fit's frame time, RSS <= fit + 50 MB."""
    fit = zoom_case(n, 0, frames)
    rows = [(f"zoom: fit, {n} kf", fit["ms"], 1.0, f"RSS {fit['rss']:.0f} MB, {fit['scale']:.3g} px/unit (baseline)")]
    for name, notches in (("zoom: in 240 clicks", 240), ("zoom: out 240 clicks", -240)):
        z = zoom_case(n, notches, frames)
        ratio = z["ms"] / fit["ms"]
        ok = ratio <= 2.0 and z["rss"] - fit["rss"] <= 50.0
        rows.append((f"{name}, {n} kf", z["ms"], ratio,
                     f"x fit (<= 2x); RSS {z['rss'] - fit['rss']:+.0f} MB vs fit (<= +50); "
                     f"{z['scale']:.3g} px/unit  {'OK' if ok else 'FAIL'}"))
    return rows


def set_timing(app: EditorApp, on: bool) -> list[str]:
    """Frame dots, arrival labels, ghosts, speed guides and the velocity plot
    all on or all off; returns what this build has of them (the velocity
    plot is named only where the Speed Curve window has one)."""
    k, s = app.keyframes.painter, app.speed.painter
    k.timing.frame_dots = k.timing.ghosts = k.timing.pins = on
    k.show_arrivals = on
    s.timing.guides = s.timing.pins = on
    have = ["dots", "labels", "ghosts", "guides"]
    if hasattr(app.speed, "show_velocity"):
        app.speed.show_velocity = on
        have.append("velocity plot")
    return have


def bench_timing(n, frames_per_timeline, on, frames, warmup, data_dir):
    """The idle editor on an ``n``-keyframe scene of ``frames_per_timeline``
    frames with the timing marks on or off (:func:`set_timing`)."""
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    app.scene.frames = frames_per_timeline
    have = set_timing(app, on)
    dt, clock = run_app(app, frames, warmup)
    return dt, app, have


def med_ms(x):
    return 1000.0 * statistics.median(x)


def _dots_note(app: EditorApp) -> str:
    st = app.keyframes.painter.timing_stats
    return f"{st['dots']} dots, every {st['dot_step']} frame(s), {st['evaluations']} samplings"


def breakdown_line(name: str, clock: FrameClock) -> str:
    m = clock.medians()
    parts = "  ".join(f"{k} {1000 * m[k]:5.2f}" for k in STAGES)
    return f"{name:26s} {parts}   (sum {1000 * sum(m.values()):.2f})"


def selection_only(n: int, frames: int, warmup: int, data_dir: str) -> int:
    """``--selection-only``: the selection rows against the 1-key drag of the same run."""
    from bench_select import selection_rows
    host, _ = run_app(empty_host_app(data_dir), frames, warmup)
    drag, _, _, moved, counts = bench_drag(n, frames, warmup, data_dir)
    rows = [("empty editor host (baseline)", med_ms(host), 1.0, ""),
            (f"drag, {n} keyframes", med_ms(drag), med_ms(drag) / med_ms(host),
             f"moved: {moved}; path geometry {counts[1]} spliced, {counts[0] - counts[1]} full rebuilds"),
            *selection_rows(n, frames, warmup, data_dir, med_ms(drag), med_ms(host), run_app, wavy_scene, med_ms)]
    print(f"\nkfeditor selection bench ({WINDOW[0]}x{WINDOW[1]} window, medians of {frames} frames)")
    for name, ms, ratio, note in rows:
        print(f"{name:34s} {ms:10.2f} {ratio:7.2f}  {note}")
    return 0


def objects_only(frames: int, warmup: int, data_dir: str) -> int:
    """``--objects-only``: the many-object rows against the host of the same run."""
    from bench_objects import objects_rows
    host, _ = run_app(empty_host_app(data_dir), frames, warmup)
    rows = [("empty editor host (baseline)", med_ms(host), 1.0, ""),
            *objects_rows(frames, warmup, data_dir, run_app, circle_drag, med_ms, med_ms(host))]
    print(f"\nkfeditor many-objects bench ({WINDOW[0]}x{WINDOW[1]} window, medians of {frames} frames)")
    for name, ms, ratio, note in rows:
        print(f"{name:34s} {ms:10.2f} {ratio:7.2f}  {note}")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--warmup", type=int, default=30)
    ap.add_argument("--idle-keyframes", type=int, default=1000)
    ap.add_argument("--drag-keyframes", type=int, default=10_000)
    ap.add_argument("--selection-only", action="store_true",
                    help="only the host, the 1-key drag and the selection rows (their ratios need one run)")
    ap.add_argument("--zoom-only", action="store_true", help="only the deep-zoom rows (fit, both clamps)")
    ap.add_argument("--zoom-case", type=int, default=None, help=argparse.SUPPRESS)   # one zoom_case process
    ap.add_argument("--objects-only", action="store_true",
                    help="only the host and the many-object rows")
    args = ap.parse_args(argv)
    import tempfile
    data_dir = tempfile.mkdtemp(prefix="kfeditor-bench-")
    F, W = args.frames, args.warmup
    if args.zoom_case is not None:
        import json
        dt, rss, scale = bench_zoom(args.idle_keyframes, args.zoom_case, F, data_dir)
        print(json.dumps({"ms": med_ms(dt), "rss": rss, "scale": scale}))
        return 0
    if args.selection_only:
        return selection_only(args.drag_keyframes, F, W, data_dir)
    if args.zoom_only:
        print(f"\nkfeditor zoom bench ({WINDOW[0]}x{WINDOW[1]} window, medians of 100 frames after the zoom)")
        for name, ms, ratio, note in zoom_rows(args.idle_keyframes, 100, data_dir):
            print(f"{name:34s} {ms:10.2f} {ratio:7.2f}  {note}")
        return 0
    if args.objects_only:
        return objects_only(F, W, data_dir)

    plain = bench_plain(F, W)
    plain_clear = bench_plain(F, W, transparent=True)
    plain_none = bench_plain(F, W, window_type=hello_imgui.DefaultImGuiWindowType.no_default_window)
    host, host_clock = run_app(empty_host_app(data_dir), F, W)
    idle, idle_app, idle_clock = bench_idle(args.idle_keyframes, F, W, data_dir)
    drag, drag_app, drag_clock, moved, drag_counts = bench_drag(args.drag_keyframes, F, W, data_dir)
    play, play_app, play_clock, rate = bench_playback(args.idle_keyframes, F, W, data_dir)
    # the same two again with glFinish at each GL stage: where the pixels' time goes
    _, host_fin = run_app(empty_host_app(data_dir), F, W, finish=True)
    _, _, idle_fin = bench_idle(args.idle_keyframes, F, W, data_dir, finish=True)
    # issue 9: timing marks on vs off (10,000 frames), and dots on 10M vs 1,000 frames (thinning)
    t_off, _, _ = bench_timing(args.idle_keyframes, 10_000, False, F, W, data_dir)
    t_on, t_on_app, have = bench_timing(args.idle_keyframes, 10_000, True, F, W, data_dir)
    d_1k, d_1k_app, _ = bench_timing(args.idle_keyframes, 1_000, True, F, W, data_dir)
    d_10m, d_10m_app, _ = bench_timing(args.idle_keyframes, 10_000_000, True, F, W, data_dir)
    drag_off, _, _, moved_off, _ = bench_drag(args.drag_keyframes, F, W, data_dir, timing=False)
    sdrag, s_moved = bench_speed_drag(args.drag_keyframes, F, W, data_dir)
    # issue 15: deep zoom, at the fit and at both clamps (ratios to the fit of the same run)
    z_rows = zoom_rows(args.idle_keyframes, 100, data_dir)
    # issue 10: selections (tools/bench_select.py), as ratios to the 1-key drag above
    from bench_select import selection_rows
    select_rows = selection_rows(args.drag_keyframes, F, W, data_dir, med_ms(drag), med_ms(host), run_app,
                                 wavy_scene, med_ms)
    # issue 21: many objects (tools/bench_objects.py), ratios within this run
    from bench_objects import objects_rows
    object_rows = objects_rows(F, W, data_dir, run_app, circle_drag, med_ms, med_ms(host))

    e = med_ms(host)
    idle_ratio, drag_ms, play_ms = med_ms(idle) / e, med_ms(drag), med_ms(play)
    rows = [
        ("empty editor host (baseline)", e, 1.0, "docking host, menu bar, 2 empty windows, the editor's settings"),
        (f"idle, {args.idle_keyframes} keyframes", med_ms(idle), idle_ratio,
         f"<= 1.5x  {'OK' if idle_ratio <= 1.5 else 'FAIL'}"),
        (f"drag, {args.drag_keyframes} keyframes", drag_ms, drag_ms / e,
         f"< 50 ms  {'OK' if drag_ms < 50 and moved else 'FAIL'}"),
        (f"playback, {args.idle_keyframes} keyframes", play_ms, play_ms / e,
         f"<= 16.7 ms, {rate:.1f} anim fps  {'OK' if play_ms <= 1000 / 60 and rate >= 57 else 'FAIL'}"),
        ("idle, timing off, 10k frames", med_ms(t_off), med_ms(t_off) / e, "dots, labels, ghosts, guides off"),
        ("idle, timing on, 10k frames", med_ms(t_on), med_ms(t_on) / e,
         f"{med_ms(t_on) / med_ms(t_off):.2f}x off (<= 1.3x  {'OK' if med_ms(t_on) <= 1.3 * med_ms(t_off) else 'FAIL'})"
         f"; {', '.join(have)}{'' if 'velocity plot' in have else '; no velocity plot in this build'}"),
        ("idle, dots, 1,000 frames", med_ms(d_1k), med_ms(d_1k) / e, _dots_note(d_1k_app)),
        ("idle, dots, 10,000,000 frames", med_ms(d_10m), med_ms(d_10m) / e,
         f"{med_ms(d_10m) / med_ms(d_1k):.2f}x 1,000 frames; {_dots_note(d_10m_app)}"),
        (f"drag, {args.drag_keyframes} kf, timing off", med_ms(drag_off), med_ms(drag_off) / e,
         f"the drag row has the editor's defaults (dots, labels, guides on): {drag_ms / med_ms(drag_off):.2f}x this"
         f"{'' if moved_off else ' (did not move: FAIL)'}"),
        (f"drag a speed point, {args.drag_keyframes} kf", med_ms(sdrag), med_ms(sdrag) / e,
         "diagnostic: the path stands, its frame dots move" + ("" if s_moved else " (did not move: FAIL)")),
        *select_rows,
        *z_rows,
        *object_rows,
        ("diag: bare hello_imgui frame", med_ms(plain), med_ms(plain) / e, "opaque full-window ImGui window"),
        ("diag: bare, transparent WindowBg", med_ms(plain_clear), med_ms(plain_clear) / e, "same, no background fill"),
        ("diag: bare, no default window", med_ms(plain_none), med_ms(plain_none) / e, "nothing but the clear"),
    ]
    print(f"\nkfeditor editor bench ({WINDOW[0]}x{WINDOW[1]} window, no window MSAA, medians of {F} frames, "
          f"renderer: {idle_app.keyframes.painter.backend})")
    print(f"{'scenario':34s} {'median ms':>10s} {'x host':>7s}  target / note")
    for name, ms, ratio, note in rows:
        print(f"{name:34s} {ms:10.2f} {ratio:7.2f}  {note}")
    print("\nwhere a frame's time goes (medians per stage, ms; gui = our callbacks without the renderer,"
          " background = clear + canvas blits, imgui draw = ImGui's draw lists into GL, other = event"
          " polling and hello_imgui's own frame start):")
    print(breakdown_line("empty host", host_clock))
    print(breakdown_line("idle", idle_clock))
    print(breakdown_line("drag", drag_clock))
    print(breakdown_line("playback", play_clock))
    print("with glFinish after each GL stage (pixel work charged where it is queued):")
    print(breakdown_line("empty host, finished", host_fin))
    print(breakdown_line("idle, finished", idle_fin))
    print(f"\nidle: geometry rebuilds over the whole run: {sum(w.painter.rebuild_count for w in idle_app.windows())}"
          f" (all at start-up), pictures composed {sum(w.painter.render_calls for w in idle_app.windows())}; "
          f"p90 idle {1000 * float(np.percentile(idle, 90)):.2f} ms")
    print(f"drag: keyframe moved: {moved}; p90 drag {1000 * float(np.percentile(drag, 90)):.2f} ms; "
          f"path geometry updates {drag_counts[0]}, of them spliced in place {drag_counts[1]} "
          f"(full rebuilds {drag_counts[0] - drag_counts[1]}: start-up and the first frames)")
    print(f"playback: {rate:.1f} animation frames/s stepped (scene fps {play_app.scene.fps:g}); "
          f"p90 frame {1000 * float(np.percentile(play, 90)):.2f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
