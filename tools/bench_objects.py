"""Many-object rows of ``tools/bench_ui.py``, each a
ratio of two scenarios measured in the same run, with one fixed Keyframes
view (the box every scene here fits in):

- idle: 50 visible objects of 200 keyframes against one object of 10,000
  keyframes (target <= 1.5x);
- drag: a keyframe of one of 50 objects dragged round the usual 30 px
  circle, against the same drag in a scene holding only that object
  (target <= 1.2x); the other objects' paths must stay cached: the row
  counts their tessellations during the drag (target 0);
- playback: 50 objects of 200 keyframes against one object of 200
  keyframes (target <= 2x); the moving objects are one batched draw list.

Run ``bench_ui.py --objects-only`` (or the whole bench).
"""
from __future__ import annotations

import time

import numpy as np

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene, SceneObject
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.ui.app import EditorApp

BOX = (-650.0, -300.0, 650.0, 300.0)      #: the fixed Keyframes view (world units)
SPEED = [[-0.3, 0], [0, 0], [0.35, 0.3], [0.65, 0.7], [1, 1], [1.3, 1]]


def wavy_points(n: int, k: int = 0, count: int = 1) -> np.ndarray:
    """``n`` keyframes (+2 virtual) of a wave across the box; object ``k`` of
    ``count`` gets its own band of it."""
    t = np.linspace(0, 12 * np.pi, n + 2)
    band = 480.0 / count
    y0 = -240.0 + band * (k + 0.5) if count > 1 else 0.0
    amp = 200.0 if count == 1 else 0.45 * band
    y = y0 + amp * (np.sin(t + k) + 0.2 * np.sin(7.3 * t)) / 1.2
    return np.stack([np.linspace(-600, 600, n + 2), y], axis=1)


def objects_scene(count: int, n: int, only: int | None = None) -> Scene:
    """``count`` objects of ``n`` keyframes (or, with ``only``, just object ``only`` of them)."""
    ks = range(count) if only is None else [only]
    return Scene(objects=[SceneObject(f"object {k}", MotionPath(wavy_points(n, k, count)), SpeedCurve(SPEED))
                          for k in ks])


def fixed_view(app: EditorApp) -> EditorApp:
    kw = app.keyframes
    kw.fit = lambda: kw.canvas.fit_box(*BOX, margin_px=20.0)
    return app


def objects_rows(frames: int, warmup: int, data_dir: str, run_app, circle_drag, med_ms, host_ms: float) -> list:
    """The rows ``(name, ms, x host, note)`` for ``bench_ui``'s table."""
    def app_of(scene, active=None) -> EditorApp:
        app = fixed_view(EditorApp(scene, data_dir=data_dir, offer_recovery=False))
        if active is not None:
            app.set_active(active)
        return app

    big = SceneObject("big", MotionPath(wavy_points(10_000)), SpeedCurve(SPEED))
    one_big, _ = run_app(app_of(Scene(objects=[big])), frames, warmup)
    many_app = app_of(objects_scene(50, 200))
    many, _ = run_app(many_app, frames, warmup)
    drawn = many_app.keyframes.others.drawn

    def drag(app):
        kw = app.keyframes
        obj = app.scene
        state = {}

        def before(i):
            if i == warmup:
                state["t0"] = kw.others.tessellations
        per_frame = circle_drag(lambda: kw.canvas.to_screen(obj.path.points[100]), 30.0, 0.15, before)
        p0 = np.array(obj.path.points)
        dt, _ = run_app(app, frames, warmup, per_frame)
        moved = not np.array_equal(obj.path.points, p0)
        return dt, moved, kw.others.tessellations - state.get("t0", 0)

    d_one, moved_one, _ = drag(app_of(objects_scene(50, 200, only=25)))
    d_many, moved_many, rebuilt = drag(app_of(objects_scene(50, 200), active=25))

    def play(scene):
        app = app_of(scene)
        app.doc.scene.frames = 100_000

        def per_frame(i):
            if i == warmup - 1:
                app.playback.play()
        t0 = time.perf_counter()
        dt, _ = run_app(app, frames, warmup, per_frame)
        return dt, time.perf_counter() - t0

    p_one, _ = play(objects_scene(1, 200))
    p_many, _ = play(objects_scene(50, 200))

    r_idle = med_ms(many) / med_ms(one_big)
    r_drag = med_ms(d_many) / med_ms(d_one)
    r_play = med_ms(p_many) / med_ms(p_one)
    ok = lambda c: "OK" if c else "FAIL"  # noqa: E731
    return [
        ("idle, 1 object of 10,000 kf", med_ms(one_big), med_ms(one_big) / host_ms, "issue 21 baseline"),
        ("idle, 50 objects of 200 kf", med_ms(many), med_ms(many) / host_ms,
         f"{r_idle:.2f}x 1 of 10,000 (<= 1.5x  {ok(r_idle <= 1.5)}); {drawn} drawn dimmed"),
        ("drag, 1 object of 200 kf", med_ms(d_one), med_ms(d_one) / host_ms,
         "issue 21 baseline" + ("" if moved_one else " (did not move: FAIL)")),
        ("drag, 1 of 50 objects of 200 kf", med_ms(d_many), med_ms(d_many) / host_ms,
         f"{r_drag:.2f}x alone (<= 1.2x  {ok(r_drag <= 1.2)}); other paths rebuilt during the drag: {rebuilt}"
         f" ({ok(rebuilt == 0)})" + ("" if moved_many else " (did not move: FAIL)")),
        ("playback, 1 object of 200 kf", med_ms(p_one), med_ms(p_one) / host_ms, "issue 21 baseline"),
        ("playback, 50 objects of 200 kf", med_ms(p_many), med_ms(p_many) / host_ms,
         f"{r_play:.2f}x 1 object (<= 2x  {ok(r_play <= 2.0)}); one draw list"),
    ]
