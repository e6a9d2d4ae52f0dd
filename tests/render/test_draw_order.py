"""Nothing the user edits is hidden by what moves: the keyframe under the
blue teapot and the fixed (0, 0) under the speed window's time dot are drawn
on top of it; the fixed points look different from the free ones."""
import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.renderer import CanvasRenderer


def _orange(img):
    r, g, b = (img[..., k].astype(int) for k in range(3))
    return (r > 150) & (r - b > 70) & (g > 60)


def _fit(scene, w, h):
    v = Ortho2D(w, h)
    P = scene.path.points
    v.fit(*P.min(axis=0), *P.max(axis=0), margin_px=40)
    return v


def test_the_keyframe_under_the_blue_teapot_stays_visible(gl):
    scene = Scene.default()
    r = CanvasRenderer("path")
    try:
        view = _fit(scene, 400, 300)
        sx, sy = (int(round(c)) for c in view.world_to_screen(scene.path.points[1]))
        box = np.s_[sy - 10:sy + 10, sx - 15:sx + 15]
        r.render(scene, view, 400, 300, time=None)
        alone = _orange(r.read_pixels()[box]).sum()
        r.render(scene, view, 400, 300, time=0.0)     # the object sits on keyframe 1
        covered = _orange(r.read_pixels()[box]).sum()
        r.render(scene, view, 400, 300, time=0.5)     # away again: the picture is the same as without it there
        away = r.read_pixels()
        r.render(scene, view, 400, 300, time=None)
        none = r.read_pixels()
    finally:
        r.release()
    assert alone > 100 and covered >= 0.9 * alone
    assert np.array_equal(away[box], none[box])


def _speed_view(w, h):
    v = Ortho2D(w, h)
    v.fit(-0.35, -0.15, 1.35, 1.15, margin_px=12, uniform=False)
    return v


def test_fixed_speed_points_are_anchors_drawn_over_the_time_dot(gl):
    scene = Scene.default()
    r = CanvasRenderer("speed")
    try:
        view = _speed_view(400, 260)
        centre = [tuple(int(round(c)) for c in view.world_to_screen(p)) for p in scene.speed.points]
        r.render(scene, view, 400, 260, time=None)
        img = r.read_pixels()
        r.render(scene, view, 400, 260, time=0.0)      # the blue dot sits on (0, 0)
        dot = r.read_pixels()
    finally:
        r.release()
    fixed = np.array(style.FIXED_POINT_FILL[:3]) * 255
    free = np.array(style.SPEED_POINT_FILL[:3]) * 255
    n = len(scene.speed.points)
    for i in (1, n - 2):                      # (0, 0) and (1, 1): the fixed fill, also under the dot
        x, y = centre[i]
        assert np.abs(img[y, x, :3] - fixed).max() <= 12, i
        assert np.abs(dot[y, x, :3] - fixed).max() <= 12, i
    for i in range(2, n - 2):                 # free points keep their light fill
        x, y = centre[i]
        assert np.abs(img[y, x, :3] - free).max() <= 12, i
