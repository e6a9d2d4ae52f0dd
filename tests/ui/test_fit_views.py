"""Default view and fit-to-view show every control point, virtual ones too,
so a new user can see and drag them; the speed view still frames [0,1]^2."""
import numpy as np

from kfeditor.render import style
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.windows import SPEED_MARGIN_PX, speed_fit_box
from tests.ui.harness import drag, needs_display, run_app, screenshot, to_screen


def test_speed_fit_box_is_the_unit_box_grown_to_the_points():
    demo = [[-0.3, 0.0], [0.0, 0.0], [0.35, 0.3], [0.65, 0.7], [1.0, 1.0], [1.3, 1.0]]
    assert speed_fit_box(demo) == (-0.3, 0.0, 1.3, 1.0)
    assert speed_fit_box([[-0.3, -0.9], [0, 0], [1, 1], [1.3, 1.9]]) == (-0.3, -0.9, 1.3, 1.9)
    assert speed_fit_box([[0.1, 0.2], [0, 0], [1, 1], [0.9, 0.8]]) == (0.0, 0.0, 1.0, 1.0)
    assert speed_fit_box(np.zeros((0, 2))) == (0.0, 0.0, 1.0, 1.0)


def inside_margin(window, world_points):
    """Smallest distance in pixels from any point to the canvas edge (negative: off-screen)."""
    cv = window.canvas
    s = cv.view.world_to_screen(np.asarray(world_points, dtype=np.float64))
    return float(np.min(np.concatenate([s[:, 0], s[:, 1], cv.view.width - s[:, 0], cv.view.height - s[:, 1]])))


def check_fitted(app):
    sp = app.scene.speed.points
    assert inside_margin(app.speed, sp) >= SPEED_MARGIN_PX - 1.0            # virtual points on screen
    assert inside_margin(app.speed, [[0, 0], [1, 1]]) >= SPEED_MARGIN_PX - 1.0
    # teapots keep their size in pixels: the whole marker fits, not only its centre
    assert inside_margin(app.keyframes, app.scene.path.points) >= style.TEAPOT_SIZE_PX / 2



@needs_display
def test_default_and_fit_show_virtual_points(tmp_path):
    seen = {}

    def body(ctx, app):
        sp = app.scene.speed.points
        assert sp[0][0] < 0 and sp[-1][0] > 1          # the demo's virtual points lie outside [0, 1]
        check_fitted(app)
        screenshot(ctx, "fit_default")
        # zoom in on both canvases, so the virtual points leave the view ...
        for w in (app.speed, app.keyframes):
            ctx.mouse_move_to_pos(to_screen(w, (0.5, 0.5) if w is app.speed else app.scene.path.points[2]))
            for _ in range(6):
                ctx.mouse_wheel_y(1.0)
                ctx.yield_()
        assert inside_margin(app.speed, sp) < 0 and inside_margin(app.keyframes, app.scene.path.points) < 0
        # ... and Fit brings them back
        ctx.item_click(f"//{L.SPEED_WINDOW}/{L.BTN_FIT}##speed")
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_FIT}##path")
        ctx.yield_()
        check_fitted(app)
        # a virtual speed point is reachable with the mouse: drag it down a bit
        before = np.array(app.scene.speed.points)
        drag(ctx, app.speed, before[-1], before[-1] + (0.0, -0.2))
        seen["moved"] = np.array(app.scene.speed.points[-1]) - before[-1]

    app = run_app(body, tmp_path)
    assert not app.exceptions
    assert seen["moved"][1] < -0.1
