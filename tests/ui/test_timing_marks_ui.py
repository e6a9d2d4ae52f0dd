"""Timing you can see (issue 9 items 3-4, the drawing half): frame dots and
their thinning, ghosts, arrival labels, pinned keyframes, speed guides.

Each toggle is checked through what the painter / renderer report (counts,
steps, the label texts of the last frame), and the label texts against
frame numbers computed here from ``scene.keyframe_times()``."""
import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import needs_display, run_app, screenshot

pytestmark = needs_display

KW = f"//{L.KEYFRAMES_WINDOW}"


def demo_scene(frames=120, fps=60.0, pins=()):
    s = Scene.default()
    s.frames = frames
    s.fps = fps
    if pins:
        s.pins = pins
    return s


def expected_label(t, frames, fps):
    f = t * (frames - 1)
    r = round(f, 1)
    ftxt = f"f{int(r)}" if r == int(r) else f"f{r:.1f}"
    return f"{ftxt} · {f / fps:.2f} s"


def test_dots_ghosts_and_labels_toggle(tmp_path):
    seen = {}

    def body(ctx, app):
        p = app.keyframes.painter
        ctx.yield_(2)
        st = p.timing_stats
        # on by default: one dot per frame (120 frames on a path hundreds of pixels long)
        assert p.timing.frame_dots and st["dots"] == app.scene.frames and st["dot_step"] == 1
        assert st["ghosts"] == 0
        evals = st["evaluations"]
        ctx.yield_(10)                                  # idle frames evaluate nothing
        assert p.timing_stats["evaluations"] == evals
        assert any(s.startswith("dots: every frame") for s in app.keyframes.hud_lines())

        ctx.item_click(f"{KW}/{L.CHK_FRAME_DOTS}")
        ctx.yield_(2)
        assert not p.timing.frame_dots and p.timing_stats["dots"] == 0
        assert not any(s.startswith("dots:") for s in app.keyframes.hud_lines())

        ctx.item_click(f"{KW}/{L.CHK_GHOSTS}")
        ctx.yield_(2)
        st = p.timing_stats
        assert p.timing.ghosts and st["ghost_step"] == 10
        assert st["ghosts"] == len(range(0, app.scene.frames, 10))
        ctx.item_input_value(f"{KW}/{L.GHOST_STEP_INPUT}", 30)
        ctx.yield_(2)
        assert p.timing.ghost_step == 30 and p.timing_stats["ghosts"] == len(range(0, app.scene.frames, 30))
        ctx.item_click(f"{KW}/{L.CHK_FRAME_DOTS}")     # dots back on, with the ghosts
        ctx.yield_(2)
        screenshot(ctx, "timing_dots_ghosts")
        seen["labels"] = [(lab.index, lab.text) for lab in p.labels]

        ctx.item_click(f"{KW}/{L.CHK_ARRIVALS}")
        ctx.yield_(2)
        assert not p.show_arrivals and p.labels == []
        seen["ghosts_on"] = True

    app = run_app(body, tmp_path, scene=demo_scene())
    assert seen.get("ghosts_on")
    kt = app.scene.keyframe_times()
    n = app.scene.path.n_points
    want = [(i, expected_label(kt[i - 1], 120, 60.0)) for i in range(1, n - 1)]
    assert sorted(seen["labels"]) == want
    assert any("·" in t and t.startswith("f") for _, t in want)


def test_labels_follow_frames_fps_and_mark_pins(tmp_path):
    seen = {}

    def body(ctx, app):
        p = app.keyframes.painter
        ctx.yield_(2)
        seen["labels"] = {lab.index: (lab.text, lab.pinned) for lab in p.labels}
        seen["badges"] = p.timing_stats["badges"]
        seen["speed_guides"] = app.speed.painter.timing_stats["guides"]
        seen["guide_numbers"] = [(i, pinned) for i, _, pinned in app.speed.painter.guide_numbers]
        screenshot(ctx, "timing_pinned_labels")

    scene = demo_scene(frames=241, fps=24.0, pins=[(2, 2)])
    app = run_app(body, tmp_path, scene=scene)
    kt = app.scene.keyframe_times()
    labels = seen["labels"]
    n = app.scene.path.n_points
    assert set(labels) == set(range(1, n - 1))
    for i in range(1, n - 1):
        text, pinned = labels[i]
        assert text == expected_label(kt[i - 1], 241, 24.0)
        assert pinned == (i == 2)
    # the pinned keyframe arrives at its speed point's time: f84 at 0.35 of 240 frames
    assert labels[2][0] == "f84 · 3.50 s"
    assert seen["badges"] == 1
    assert seen["speed_guides"] == n - 4          # none for the first and last (the box corners)
    assert (2, True) in seen["guide_numbers"]


def test_ten_million_frames_are_thinned(tmp_path):
    seen = {}

    def body(ctx, app):
        p = app.keyframes.painter
        ctx.yield_(2)
        st = p.timing_stats
        v = app.keyframes.canvas.view
        path_px = app.scene.path_length * v.px_per_unit
        seen.update(st, path_px=path_px, hud=app.keyframes.hud_lines())

    app = run_app(body, tmp_path, scene=demo_scene(frames=10_000_000))
    k, dots = seen["dot_step"], seen["dots"]
    assert k > 1 and dots == len(range(0, 10_000_000, k))
    assert dots <= seen["path_px"] / 2 + 1                   # never more than one per 2 px of path
    assert dots >= seen["path_px"] / 2 / 10                  # and not thinned far more than needed
    th = {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th") if not 10 <= k % 100 <= 20 else "th"
    assert f"dots: every {k}{th} frame ({dots})" in seen["hud"]
    assert np.isfinite(app.scene.path_length)
