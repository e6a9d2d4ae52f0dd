"""Deep zoom (issue 15 item 1): 240 wheel clicks in over the Keyframes
canvas and back out cost what is on screen, not what the zoom would make of
the whole path; F then fits at once."""
import numpy as np
from imgui_bundle import imgui
from PIL import Image

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.view import MAX_SCALE, MIN_SCALE, resolvable_max_scale
from kfeditor.render import style
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import ARTIFACTS, key, move_to, needs_display, run_app, screenshot

pytestmark = needs_display


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) / 1024
    return 0.0


def wheel(ctx, notches: int, dy: float) -> None:
    for _ in range(notches):
        ctx.mouse_wheel_y(dy)
        ctx.yield_()


def test_zoom_in_240_clicks_and_out_stays_bounded(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        C = app.scene.path.coefficients
        on_path = cr.evaluate(C[2], np.array([0.4]))[0]       # a point on the path, inside a segment
        move_to(ctx, w, on_path)                 # the wheel zooms about the cursor: onto the path
        ctx.yield_(2)
        fit_scale = float(w.canvas.view.scale[0])
        base = rss_mb()
        wheel(ctx, 240, 1.0)
        ctx.yield_(3)
        seen["in_scale"] = float(w.canvas.view.scale[0])
        geo = w.painter._renderer.geometry
        seen["in_vertices"] = len(geo.vertices)
        seen["in_rss"] = rss_mb() - base
        seen["preview"] = w.preview.key is not None and w.preview.ok
        # centre the view on a point of the path (the mouse, in whole pixels at the fit,
        # was up to a pixel of the fit off it: 1e5 pixels now): it is drawn there
        w.canvas.view.center[:] = on_path
        w.canvas.view.revision += 1
        ctx.yield_(3)
        seen["hud"] = " ".join(w.hud_lines())
        seen["centre_at"] = w.canvas.to_screen(on_path)
        seen["corner_at"] = np.array(w.canvas.rect[2:]) - 20
        screenshot(ctx, "deep_zoom_in")
        wheel(ctx, 480, -1.0)
        ctx.yield_(3)
        seen["out_scale"] = float(w.canvas.view.scale[0])
        seen["out_vertices"] = len(w.painter._renderer.geometry.vertices)
        seen["out_rss"] = rss_mb() - base
        screenshot(ctx, "deep_zoom_out")
        key(ctx, imgui.Key.f)                                 # over the canvas: Fit
        ctx.yield_(2)
        seen["fit_scale"] = float(w.canvas.view.scale[0])
        seen["fit0"] = fit_scale
        screenshot(ctx, "deep_zoom_fit")

    app = run_app(body, tmp_path)
    assert not app.exceptions
    assert seen["in_scale"] == MAX_SCALE                     # the clamp: float64 resolves the demo there
    assert seen["out_scale"] == MIN_SCALE
    assert "lines drawn 2048" not in seen["hud"]            # the HUD counts what is drawn
    img = np.asarray(Image.open(ARTIFACTS / "deep_zoom_in.png").convert("RGB")).astype(int)
    path_rgb = np.array(style.PATH_COLOR[:3]) * 255

    def path_like(at):
        x, y = (int(round(v)) for v in at)
        return bool((np.abs(img[y - 3:y + 4, x - 3:x + 4] - path_rgb).max(axis=-1) < 40).any())
    assert path_like(seen["centre_at"]), "the path is not drawn where it passes at the deepest zoom"
    assert not path_like(seen["corner_at"])
    assert seen["in_rss"] < 50 and seen["out_rss"] < 50, seen
    assert abs(seen["fit_scale"] - seen["fit0"]) < COORD_ROUND_OFF * seen["fit0"]


def test_zoom_limit_follows_the_scene_magnitude():
    assert resolvable_max_scale(600.0) == MAX_SCALE
    far = resolvable_max_scale(1e12)
    assert far < MAX_SCALE and far * 1e12 * 2.0 ** -52 <= 1 / 16 * (1 + 1e-12)
    assert resolvable_max_scale(0.0) == MAX_SCALE and resolvable_max_scale(float("nan")) == MAX_SCALE


class _Lines:
    def __init__(self):
        self.lines = []

    def add_line(self, a, b, col, width):
        self.lines.append(((a.x, a.y), (b.x, b.y)))


def test_insert_preview_dashes_only_what_is_on_the_canvas():
    from kfeditor.ui.insert_preview import DASH_PX, dashed
    line = np.array([[-1e9, 300.0], [0.0, 300.0], [1e9, -1e9]])      # a preview billions of px long
    dl = _Lines()
    dashed(dl, line, 0, clip=(0.0, 0.0, 800.0, 600.0))
    assert 0 < len(dl.lines) <= 800 / (2 * DASH_PX) + 4
    ends = np.array(dl.lines).reshape(-1, 2)
    assert ends[:, 0].min() >= 0 and ends[:, 0].max() <= 800 and ends[:, 1].min() >= 0 and ends[:, 1].max() <= 600
    # unclipped (a short polyline) the dashes are as before: DASH_PX on, DASH_PX off
    dl = _Lines()
    dashed(dl, np.array([[0.0, 0.0], [120.0, 0.0]]), 0)
    assert [round(a[0], 9) for a, _ in dl.lines] == [0.0, 12.0, 24.0, 36.0, 48.0, 60.0, 72.0, 84.0, 96.0, 108.0]
    assert all(abs(b[0] - a[0] - DASH_PX) < COORD_ROUND_OFF for a, b in dl.lines)


def test_speed_canvas_zoomed_to_the_clamp_stays_bounded(tmp_path):
    seen = {}

    def body(ctx, app):
        sw = app.speed
        move_to(ctx, sw, (0.5, float(app.scene.speed.distance(0.5))))
        ctx.yield_(2)
        base = rss_mb()
        wheel(ctx, 240, 1.0)
        ctx.yield_(3)
        seen["scale"] = sw.canvas.view.scale.copy()
        seen["vertices"] = len(sw.painter._renderer.geometry.vertices)
        seen["rss"] = rss_mb() - base
        screenshot(ctx, "deep_zoom_speed")

    app = run_app(body, tmp_path)
    assert not app.exceptions
    assert np.all(seen["scale"] == MAX_SCALE)
    assert seen["vertices"] < 60_000 and seen["rss"] < 50, seen
