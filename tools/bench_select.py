"""Selection rows of ``tools/bench_ui.py``: box-selecting
all of a big path, dragging 1,000 selected contiguous keyframes and 1,000
scattered over the path, as ratios to the single-keyframe drag of the same
run.  Imported by ``bench_ui.main`` (run that, not this).

Every drag row moves the pointer round the same 30 px circle as the
single-keyframe drag.  Dragged that far, each of 1,000 scattered keyframes
becomes a spike up to 60 px tall between neighbours 0.07 px apart: the
picture itself grows about tenfold (a curve of ~130,000 line segments by the
original design's subdivision rule, and ~60,000 arc-table rows for its
near-cusps), so the row also reports where that frame's time goes (the
arc-table refit, which runs inside the Keyframes renderer when the frame
dots ask for the path length, and the renderer as a whole) and a diagnostic row drags the same
selection round a 3 px circle, where the picture stays as complex as the
single-keyframe drag's and what is measured is the incremental update.
"""
from __future__ import annotations

import time

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.curves import arclength
from kfeditor.ui.app import EditorApp


class _ArcClock:
    """Seconds spent refitting arc-table rows (both kinds of update), while on."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self._saved = {}

    def __enter__(self) -> "_ArcClock":
        for name in ("update_segments", "update_segment_set"):
            f = self._saved[name] = getattr(arclength.ArcTable, name)

            def timed(table, *a, _f=f, **k):
                t0 = time.perf_counter()
                try:
                    return _f(table, *a, **k)
                finally:
                    self.seconds += time.perf_counter() - t0
            setattr(arclength.ArcTable, name, timed)
        return self

    def __exit__(self, *exc) -> None:
        for name, f in self._saved.items():
            setattr(arclength.ArcTable, name, f)


def bench_box_select(n: int, frames: int, warmup: int, data_dir: str, run_app, wavy_scene):
    """A rubber band over the whole canvas, pressed, swept for 20 frames,
    released (all ``n`` keyframes selected, their rings drawn), again."""
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    seen = {"max": 0}

    def per_frame(i: int) -> None:
        io = imgui.get_io()
        cv = app.keyframes.canvas
        seen["max"] = max(seen["max"], len(app.keyframes.selection))
        if i < 3:
            return
        x0, y0, x1, y1 = cv.rect
        k = (i - 3) % 24
        if k == 0:
            io.add_mouse_pos_event(x0 + 2, y0 + 2)
        elif k == 1:
            io.add_mouse_button_event(0, True)
        elif k < 22:
            f = (k - 1) / 20.0
            io.add_mouse_pos_event(x0 + 2 + f * (x1 - x0 - 4), y0 + 2 + f * (y1 - y0 - 4))
        elif k == 22:
            io.add_mouse_button_event(0, False)

    dt, _clock = run_app(app, frames, warmup, per_frame)
    return dt, app, seen["max"]


def bench_group_drag(n: int, group: np.ndarray, frames: int, warmup: int, data_dir: str, run_app, wavy_scene,
                     radius: float = 30.0):
    """Drag keyframe ``group[len // 2]`` with ``group`` selected (the press
    may grab a neighbour: it joins the selection) round a ``radius`` px circle.
    Returns frame times, points moved, full rebuilds, spliced rebuilds and
    the per-frame medians of the arc refit and the Keyframes renderer (s)."""
    app = EditorApp(wavy_scene(n), data_dir=data_dir, offer_recovery=False)
    k = int(group[len(group) // 2])
    state = {"start": None, "counts": None, "last": (0, 0), "arc": [], "render": []}
    w = app.keyframes
    arc = _ArcClock()

    def per_frame(i: int) -> None:
        io = imgui.get_io()
        r = w.painter.renderer
        if r is not None:              # (released when the app closes: read the counters while it runs)
            state["last"] = (r.rebuild_count, r.in_place_count)
        state["arc"].append(arc.seconds)
        state["render"].append(w.painter.render_seconds)
        if i < 3:
            return
        if state["start"] is None:
            state["start"] = w.canvas.to_screen(app.scene.path.points[k])
            io.add_mouse_pos_event(*state["start"])
            return
        if i == 4:
            io.add_mouse_button_event(0, True)
            return
        if i == 5 and w.drag is not None:
            w.set_selection(set(group.tolist()) | {w.drag[0]}, w.drag[0])
            state["counts"] = state["last"]
        a = (4.5 / radius) * (i - 4)    # about 4.5 px a frame, whatever the circle (0.15 rad on 30 px)
        x, y = state["start"] + radius * np.array([np.cos(a) - 1, np.sin(a)])
        io.add_mouse_pos_event(float(x), float(y))

    p0 = np.array(app.scene.path.points)
    with arc:
        dt, _clock = run_app(app, frames, warmup, per_frame)
    P = app.scene.path.points
    moved = int(np.sum((P != p0).any(axis=1))) if len(P) == len(p0) else 0
    # rebuild_count counts every geometry update, in_place_count the spliced ones
    (r0, p0_), (r1, p1) = state["counts"] or (0, 0), state["last"]
    tail = slice(-frames, None)                     # the measured frames
    arc_s = float(np.median(np.diff(state["arc"])[tail]))
    render_s = float(np.median(np.diff(state["render"])[tail]))
    return dt, moved, (r1 - r0) - (p1 - p0_), p1 - p0_, arc_s, render_s


def selection_rows(n: int, frames: int, warmup: int, data_dir: str, one_key_ms: float, host_ms: float,
                   run_app, wavy_scene, med_ms) -> list[tuple[str, float, float, str]]:
    """The three rows, each against ``one_key_ms`` (the single-keyframe drag)."""
    rows = []
    box, box_app, most = bench_box_select(n, frames, warmup, data_dir, run_app, wavy_scene)
    r = med_ms(box) / one_key_ms
    rows.append((f"box-select all, {n} kf", med_ms(box), med_ms(box) / host_ms,
                 f"{r:.2f}x 1-key drag (< 3x  {'OK' if r < 3 else 'FAIL'}); up to {most} selected, "
                 f"{box_app.keyframes.rings_drawn} rings drawn last frame"))
    mid = n // 2
    contiguous = np.arange(mid - 500, mid + 500)
    scattered = np.linspace(2, n - 1, 1000).astype(np.int64)
    for name, group, bar, radius in (("contiguous", contiguous, 3.0, 30.0), ("scattered", scattered, 5.0, 30.0),
                                     ("scattered, 3 px circle", scattered, None, 3.0)):
        dt, moved, full, spliced, arc_s, render_s = bench_group_drag(n, group, frames, warmup, data_dir, run_app,
                                                                     wavy_scene, radius)
        r = med_ms(dt) / one_key_ms
        verdict = (f"< {bar:g}x  {'OK' if r < bar and moved >= 1000 else 'FAIL'}" if bar is not None
                   else "diagnostic")
        rows.append((f"drag 1,000 {name} kf of {n}", med_ms(dt), med_ms(dt) / host_ms,
                     f"{r:.2f}x 1-key drag ({verdict}); {moved} points moved; path geometry {spliced} spliced, "
                     f"{full} full rebuilds; per frame: arc refit {1000 * arc_s:.1f} ms, "
                     f"Keyframes renderer {1000 * render_s:.1f} ms"))
    return rows
