"""CanvasRenderer: retained geometry, constant pixel sizes, state hygiene."""
import numpy as np
import pytest
from OpenGL import GL

from kfeditor.core.scene.model import Scene
from kfeditor.core.view import Ortho2D
from kfeditor.render import style
from kfeditor.render.headless import fit_view
from kfeditor.render.renderer import CanvasRenderer


@pytest.fixture
def path_r(gl):
    r = CanvasRenderer(kind="path")
    yield r
    r.release()


@pytest.fixture
def speed_r(gl):
    r = CanvasRenderer(kind="speed")
    yield r
    r.release()


def counts(r):
    return r.rebuild_count, r.layer_count, r.frame_count


def test_idle_frames_pan_and_playback_do_not_rebuild(path_r):
    scene = Scene.default()
    view = fit_view(scene, 320, 240)
    r = path_r
    tex = r.render(scene, view, 320, 240, time=0.2)
    assert GL.glIsTexture(tex)
    assert counts(r) == (1, 1, 1)
    for _ in range(5):                                     # idle: nothing at all
        assert r.render(scene, view, 320, 240, time=0.2) == tex
    assert counts(r) == (1, 1, 1)
    r.render(scene, view, 320, 240, time=0.6)             # playback: a frame, no rebuild, no layer
    assert counts(r) == (1, 1, 2)
    r.render(scene, view, 320, 240, time=0.6, selected=2, hover=0)
    assert counts(r) == (1, 1, 3)
    view.pan_pixels(15, -7)                                # pan: new layer, same VBOs
    r.render(scene, view, 320, 240, time=0.6)
    assert r.rebuild_count == 1 and r.layer_count == 2
    view.zoom_at((100, 100), 1.25)                         # zoom: rebuild
    r.render(scene, view, 320, 240, time=0.6)
    assert r.rebuild_count == 2
    scene.path.move(2, (10.0, 20.0))                       # edit: rebuild
    r.render(scene, view, 320, 240, time=0.6)
    assert r.rebuild_count == 3
    scene.speed.set_points([[-0.3, -0.3], [0, 0], [1, 1], [1.3, 1.3]])   # speed edit: not path geometry
    r.render(scene, view, 320, 240, time=0.6)
    assert r.rebuild_count == 3


def test_speed_window_rebuilds_only_for_speed_edits(speed_r):
    scene = Scene.default()
    view = Ortho2D(300, 200)
    view.fit(-0.3, -0.1, 1.3, 1.1, margin_px=10, uniform=False)
    r = speed_r
    r.render(scene, view, 300, 200, time=0.1)
    r.render(scene, view, 300, 200, time=0.5)
    r.render(scene, view, 300, 200, time=0.5)
    assert r.rebuild_count == 1 and r.frame_count == 2
    scene.path.move(2, (0.0, 0.0))
    r.render(scene, view, 300, 200, time=0.5)
    assert r.rebuild_count == 1
    assert scene.speed.move(2, (0.4, 0.35)).ok
    r.render(scene, view, 300, 200, time=0.5)
    assert r.rebuild_count == 2


def test_incremental_frames_equal_a_fresh_render(gl, path_r):
    # Playback redraws only dirty rectangles; after any sequence the picture
    # must equal what a brand-new renderer draws for the last frame.
    scene = Scene.default()
    view = fit_view(scene, 320, 240)
    for t in (0.0, 0.15, 0.5, 0.9, 0.62):
        path_r.render(scene, view, 320, 240, time=t, selected=1 if t > 0.4 else None)
    a = path_r.read_pixels()
    fresh = CanvasRenderer(kind="path")
    try:
        fresh.render(scene, view, 320, 240, time=0.62, selected=1)
        b = fresh.read_pixels()
    finally:
        fresh.release()
    assert np.array_equal(a, b)


def _orange_pixels(img):
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (r > 150) & (r - b > 60) & (g > 60)


def _blue_pixels(img):
    r, g, b = (img[..., i].astype(int) for i in range(3))
    return (b > 120) & (b - r > 60)


def test_markers_keep_their_pixel_size_when_zooming(path_r):
    scene = Scene.default()
    scene.path.set_points([[-50, 0], [0, 0], [50, 0]])
    sizes = []
    for zoom in (0.5, 1.0, 4.0):
        view = Ortho2D(200, 200, center=(0, 0), scale=(zoom, zoom))
        path_r.render(scene, view, 200, 200, time=None)
        mask = _orange_pixels(path_r.read_pixels())
        ys, xs = np.nonzero(mask)
        sizes.append((xs.max() - xs.min() + 1, ys.max() - ys.min() + 1))
        assert abs((xs.min() + xs.max()) / 2 - 100) <= 2          # centred on the keyframe
    assert all(abs(w - style.TEAPOT_SIZE_PX) <= 3 for w, _ in sizes)
    assert max(h for _, h in sizes) - min(h for _, h in sizes) <= 1


def test_blue_teapot_sits_at_the_animated_position(path_r):
    scene = Scene.default()
    view = fit_view(scene, 400, 300)
    for t in (0.0, 0.37, 1.0):
        path_r.render(scene, view, 400, 300, time=t)
        ys, xs = np.nonzero(_blue_pixels(path_r.read_pixels()))
        assert len(xs) > 120          # at t = 0 and 1 the keyframe under it is drawn on top (draw_order)
        sx, sy = view.world_to_screen(scene.sample([t])[0])
        # the box of its pixels (its middle may be under the keyframe drawn on top)
        assert abs((xs.min() + xs.max()) / 2 - sx) < 8 and abs((ys.min() + ys.max()) / 2 - sy) < 8


def test_path_line_is_wider_than_one_pixel(path_r):
    scene = Scene.default()
    scene.path.set_points([[-300, 0], [-200, 0], [200, 0], [300, 0]])
    view = Ortho2D(400, 100, center=(0, 0), scale=(1, 1))
    path_r.render(scene, view, 400, 100, time=None)
    col = path_r.read_pixels()[:, 100, :3].astype(int)        # between the teapots
    dark = col.sum(axis=1) < 300
    assert 2 <= dark.sum() <= 5                               # ~3 px, antialiased edges excluded
    assert np.nonzero(dark)[0].min() >= 47 and np.nonzero(dark)[0].max() <= 53


def test_empty_and_one_point_scenes_render(path_r, speed_r):
    for points in ([], [[-1, 0], [0, 0], [1, 0]]):
        scene = Scene.default()
        scene.path.set_points(points)
        view = fit_view(scene, 64, 48)
        path_r.render(scene, view, 64, 48, time=0.5)
        img = path_r.read_pixels()
        assert img.shape == (48, 64, 4) and img.dtype == np.uint8 and (img[..., 3] == 255).all()


def test_gl_state_is_restored(gl, path_r):
    fbo = GL.glGenFramebuffers(1)
    tex = GL.glGenTextures(1)
    GL.glBindTexture(GL.GL_TEXTURE_2D, tex)
    GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA8, 8, 8, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, None)
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
    GL.glFramebufferTexture2D(GL.GL_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_TEXTURE_2D, tex, 0)
    GL.glViewport(1, 2, 3, 4)
    GL.glEnable(GL.GL_SCISSOR_TEST)
    GL.glDisable(GL.GL_BLEND)
    try:
        path_r.render(Scene.default(), Ortho2D(50, 40), 50, 40, time=0.3, selected=1)
        path_r.read_pixels()
        assert int(GL.glGetIntegerv(GL.GL_DRAW_FRAMEBUFFER_BINDING)) == fbo
        assert [int(v) for v in GL.glGetIntegerv(GL.GL_VIEWPORT)] == [1, 2, 3, 4]
        assert GL.glIsEnabled(GL.GL_SCISSOR_TEST) and not GL.glIsEnabled(GL.GL_BLEND)
        assert int(GL.glGetIntegerv(GL.GL_TEXTURE_BINDING_2D)) == tex
    finally:
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        GL.glDeleteFramebuffers(1, [fbo])
        GL.glDeleteTextures(1, [tex])


def test_resize_reallocates(path_r):
    scene = Scene.default()
    view = fit_view(scene, 100, 80)
    path_r.render(scene, view, 100, 80, time=0.0)
    assert path_r.read_pixels().shape == (80, 100, 4)
    path_r.render(scene, view, 130, 70, time=0.0)
    assert path_r.read_pixels().shape == (70, 130, 4)
    assert (view.width, view.height) == (130, 70)


def test_bad_kind_and_size(gl):
    with pytest.raises(ValueError):
        CanvasRenderer(kind="nope")
    r = CanvasRenderer(kind="path")
    try:
        with pytest.raises(ValueError):
            r.render(Scene.default(), Ortho2D(), 0, 10)
    finally:
        r.release()


def _dense_scene(n=2000):
    k = np.arange(n + 2, dtype=np.float64)
    t = k / (n + 1) * 10 * np.pi
    scene = Scene.default()
    scene.path.set_points(np.stack([np.linspace(-300, 300, n + 2), 120 * np.sin(t)], axis=1))
    return scene


@pytest.mark.parametrize("which", ["middle", "first_keyframe", "end_virtual"])
def test_drag_redraws_a_rectangle_and_equals_a_fresh_render(gl, path_r, which):
    # A drag (moves of one point, view unchanged) redraws the static layer only
    # inside the changed rectangle; the picture must equal a full redraw, also
    # where the marker de-duplication and the handle lines are involved.
    scene = _dense_scene()
    view = fit_view(scene, 360, 240)
    n = scene.path.n_points
    i = {"middle": n // 2, "first_keyframe": 1, "end_virtual": n - 1}[which]
    p0 = np.array(scene.path.points[i])
    path_r.render(scene, view, 360, 240, time=0.3)
    layers = path_r.partial_layer_count
    for k in range(1, 9):
        a = 0.7 * k
        assert scene.path.move(i, p0 + 25 * np.array([np.cos(a) - 1, np.sin(a)])).ok
        path_r.render(scene, view, 360, 240, time=0.3, selected=i, hover=None)
    assert path_r.partial_layer_count == layers + 8          # every drag frame was a rectangle
    a = path_r.read_pixels()
    fresh = CanvasRenderer(kind="path")
    try:
        fresh.render(scene, view, 360, 240, time=0.3, selected=i)
        b = fresh.read_pixels()
    finally:
        fresh.release()
    diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    assert (diff > 0).sum() == 0, f"{(diff > 0).sum()} pixels differ, max {diff.max()}"


def test_other_edits_redraw_the_whole_layer(gl, path_r):
    scene = Scene.default()
    view = fit_view(scene, 200, 160)
    path_r.render(scene, view, 200, 160, time=None)
    before = path_r.partial_layer_count
    scene.path.set_alpha(0.5)                                 # every segment changes
    path_r.render(scene, view, 200, 160, time=None)
    scene.path.insert_end((30.0, 40.0))                       # point count changes
    path_r.render(scene, view, 200, 160, time=None)
    assert path_r.partial_layer_count == before


def test_drag_re_tessellates_in_place(gl, path_r):
    # Moving interior keyframes without a zoom updates a sub-range of the
    # strip VBO; the picture still equals a fresh full build.
    scene = _dense_scene(3000)
    view = fit_view(scene, 300, 200)
    path_r.render(scene, view, 300, 200, time=None)
    before = path_r.in_place_count
    p0 = np.array(scene.path.points[1500])
    for k in range(1, 7):
        assert scene.path.move(1500, p0 + (0.0, 3.0 * k)).ok
        path_r.render(scene, view, 300, 200, time=None)
    assert scene.path.move(700, scene.path.points[700] + (2.0, -1.0)).ok      # a second point, far away
    path_r.render(scene, view, 300, 200, time=None)
    assert path_r.in_place_count - before == 7
    a = path_r.read_pixels()
    fresh = CanvasRenderer(kind="path")
    try:
        fresh.render(scene, view, 300, 200, time=None)
        assert np.array_equal(a, fresh.read_pixels())
    finally:
        fresh.release()


@pytest.mark.parametrize("which", ["contiguous", "scattered"])
def test_group_drag_splices_and_equals_a_full_rebuild(gl, path_r, which):
    # A selection dragged (many runs of touched segments): the strip is
    # spliced in place every frame, a contiguous group redraws only its
    # rectangle, and every picture equals that of a renderer that rebuilds
    # all its geometry each frame (the same origin: a fresh renderer would
    # centre its own and round differently).
    scene = _dense_scene(3000)
    view = fit_view(scene, 300, 200)
    n = scene.path.n_points
    idx = np.arange(1400, 1500) if which == "contiguous" else np.arange(10, n - 10, 30)
    p0 = np.array(scene.path.points)
    full = CanvasRenderer(kind="path")
    full.canvas.update_in_place = lambda *a: None
    try:
        for r in (path_r, full):
            r.render(scene, view, 300, 200, time=0.3)
        placed, partial = path_r.in_place_count, path_r.partial_layer_count
        for k in range(1, 6):
            assert scene.path.move_many(idx, p0[idx] + (2.0 * k, -3.0 * k)).ok
            for r in (path_r, full):
                r.render(scene, view, 300, 200, time=0.3, selected=int(idx[0]))
            assert np.array_equal(path_r.read_pixels(), full.read_pixels()), k
        assert path_r.in_place_count - placed == 5 and full.in_place_count == 0
        assert path_r.partial_layer_count - partial == (5 if which == "contiguous" else 0)
    finally:
        full.release()


def test_settle_after_a_group_drag_redraws_no_pixel_of_the_layer(gl, path_r):
    # Path.settle gives a new revision of the same points: the geometry is
    # kept and the changed rectangle is empty (no full redraw on release).
    n = 1000
    t = np.linspace(0, 12 * np.pi, n + 2)
    s = Scene.default()
    assert s.path.set_points(np.stack([np.linspace(-600, 600, n + 2), 200 * np.sin(t)], axis=1)).ok
    view = fit_view(s, 400, 300)
    path_r.render(s, view, 400, 300, time=0.3)
    idx = np.arange(5, n - 3, 5)
    s.path.defer_rows = True
    assert s.path.move_many(idx, s.path.points[idx] + (0.0, 3.0)).ok
    path_r.render(s, view, 400, 300, time=0.3)
    before = path_r.read_pixels()
    layers, partial, rebuilds = path_r.layer_count, path_r.partial_layer_count, path_r.rebuild_count
    s.path.settle()
    path_r.render(s, view, 400, 300, time=0.3)
    assert path_r.layer_count == layers + 1 and path_r.partial_layer_count == partial + 1
    assert path_r.rebuild_count == rebuilds + 1 and path_r.in_place_count >= 1
    assert np.array_equal(path_r.read_pixels(), before)
