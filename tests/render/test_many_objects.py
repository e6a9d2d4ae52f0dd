"""`kfeditor render` of a scene of several objects (or none): every visible
object drawn, in drawing order, hidden ones left out of the picture and the
fit, `--object` picking objects (hidden too); the pictures of the goldens
path_three_objects and path_no_objects are in test_goldens."""
import json

import numpy as np
import pytest
from PIL import Image

from kfeditor.cli import main
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene, SceneObject, load_scene
from kfeditor.render import headless
from kfeditor.render.canvas_geometry import CanvasGeometry
from kfeditor.render.canvas_kinds import PathCanvas
from kfeditor.render.renderer import CanvasRenderer

from .golden_cases import SCENES

BOX = [[0, 0], [100, 0], [200, 80], [300, 0], [400, 0]]


def three():
    return load_scene(str(SCENES / "three-dots.json"))


def with_hidden():
    sc = three()
    far = SceneObject("far", MotionPath([[5000, 5000], [5100, 5000], [5200, 5100], [5300, 5000]]), visible=False)
    assert sc.add_object(far, index=1).ok           # hidden, in the middle of the drawing order
    return sc


def ink(img):
    """Pixels that are neither the background nor a grid line: drawn objects."""
    rgb = img[..., :3].astype(int)
    return (np.abs(rgb - rgb[0, 0]).max(axis=2) > 40).sum()


def test_hidden_object_is_left_out_of_picture_and_fit(gl):
    a = headless.render_frame(with_hidden(), 480, 320, time=0.45)
    b = headless.render_frame(three(), 480, 320, time=0.45)
    assert np.array_equal(a, b)
    va, vb = headless.fit_view(with_hidden(), 480, 320), headless.fit_view(three(), 480, 320)
    assert np.array_equal(va.center, vb.center) and np.array_equal(va.scale, vb.scale)


def test_named_hidden_object_is_drawn_and_fitted(gl):
    sc = with_hidden()
    far = sc.object("far")
    img = headless.render_frame([far], 320, 240, time=0.5)
    assert np.array_equal(img, headless.render_frame(far, 320, 240, time=0.5))   # one object: the one path
    assert ink(img) > 500
    v = headless.fit_view([far], 320, 240)
    assert 5000 < v.center[0] < 5300


def test_no_objects_is_the_grid_of_an_empty_path(gl):
    none = headless.render_frame(Scene(objects=[]), 320, 240, time=0.5)
    empty = headless.render_frame(Scene(MotionPath()), 320, 240, time=0.5)
    assert np.array_equal(none, empty)
    only_hidden = Scene(objects=[SceneObject("h", MotionPath(BOX), visible=False)])
    assert np.array_equal(headless.render_frame(only_hidden, 320, 240, time=0.5), empty)


def test_layers_draw_one_object_as_the_single_path_does(gl):
    """The list path (an object plus an empty one) draws what the one-object
    path draws, bit for bit (the same origin, draws and keyframes over the teapot)."""
    sc = Scene(objects=[SceneObject("a", MotionPath(BOX)), SceneObject("empty", MotionPath())])
    a, empty = sc.objects
    view = headless.fit_view([a], 400, 240)
    single = headless.render_frame(a, 400, 240, time=0.3, view=view)
    many = headless.render_frame([a, empty], 400, 240, time=0.3, view=view)
    assert np.array_equal(many, single)


def test_every_object_moves_on_its_span(gl):
    """Between t = 0.05 and 0.1 only the first dot moves (span [0, 0.6]);
    the second and third wait at their paths' starts (spans from 0.2 and
    0.4): the two frames differ only around the first."""
    sc = three()
    objs = sc.objects
    view = headless.fit_view(sc, 480, 320)
    f0, f1 = (headless.render_frame(sc, 480, 320, time=t, view=view) for t in (0.05, 0.1))
    changed = np.argwhere(np.abs(f0.astype(int) - f1.astype(int)).max(axis=2) > 0)

    def near(world):
        x, y = view.world_to_screen(world)
        return (np.hypot(changed[:, 1] - x, changed[:, 0] - y) < 20).any()

    assert near(objs[0].sample([0.1])[0]) and near(objs[0].sample([0.05])[0])
    assert not near(objs[1].sample([0.0])[0]) and not near(objs[2].sample([0.0])[0])
    f2 = headless.render_frame(sc, 480, 320, time=0.3, view=view)     # now the second moves too
    changed = np.argwhere(np.abs(f1.astype(int) - f2.astype(int)).max(axis=2) > 0)
    assert near(objs[1].sample([0.3])[0]) and not near(objs[2].sample([0.0])[0])


def test_build_many_keeps_drawing_order_and_each_build():
    sc = with_hidden()
    objs = sc.objects
    view = headless.fit_view(objs, 480, 320)
    canvas = PathCanvas()
    geo = canvas.build_many([o.path for o in objs], view)
    assert len(geo.parts) == len(objs) and not geo.built
    for obj, part in zip(objs, geo.parts):
        alone = canvas.build(obj.path, view, CanvasGeometry())
        assert [s[1:] for s in part.strips] == [s[1:] for s in alone.strips]
        assert {k: v[1] for k, v in part.groups.items()} == {k: v[1] for k, v in alone.groups.items()}
        for first, count, *_ in part.strips:
            assert 0 <= first and first + count <= len(geo.vertices)
    firsts = [p.strips[0][0] for p in geo.parts if p.strips]
    assert firsts == sorted(firsts)                 # object after object in one buffer


def test_idle_and_playback_frames_rebuild_nothing(gl):
    sc = three()
    objs = sc.objects
    headless._renderer()
    r = CanvasRenderer(kind="path")
    try:
        view = headless.fit_view(objs, 320, 200)
        r.render(objs, view, 320, 200, time=0.1)
        counts = (r.rebuild_count, r.layer_count, r.frame_count)
        r.render(objs, view, 320, 200, time=0.1)                # idle: nothing at all
        assert (r.rebuild_count, r.layer_count, r.frame_count) == counts
        r.render(objs, view, 320, 200, time=0.2)                # playback: one frame, no rebuild
        assert (r.rebuild_count, r.layer_count, r.frame_count) == (counts[0], counts[1], counts[2] + 1)
        objs[1].path.set_points(np.asarray(objs[1].path.points) + [0.0, 10.0])
        r.render(objs, view, 320, 200, time=0.2)                # an edit: rebuilt
        assert r.rebuild_count == counts[0] + 1
        r.render(objs[0], view, 320, 200, time=0.2)             # then one object again: its own build
        assert r.rebuild_count == counts[0] + 2
    finally:
        r.release()


# -- the command ---------------------------------------------------------------------

@pytest.fixture
def scene_file(tmp_path):
    sc = with_hidden()
    sc.frames = 8
    f = tmp_path / "many.json"
    sc.save(str(f))
    return f


def run(args, capsys):
    rc = main(["render", *map(str, args)])
    return rc, capsys.readouterr().err


def test_render_command_draws_every_visible_object(gl, scene_file, tmp_path, capsys):
    out = tmp_path / "a.png"
    rc, err = run([scene_file, "-o", out, "--size", "480x320", "--time", "0.45"], capsys)
    assert rc == 0, err
    got = np.asarray(Image.open(out).convert("RGBA"))
    assert np.array_equal(got, headless.render_frame(three(), 480, 320, time=0.45))


def test_render_command_object_option(gl, scene_file, tmp_path, capsys):
    out = tmp_path / "b.png"
    # repeatable, NFC-compared, scene order whatever the option order; hidden ones drawn
    rc, err = run([scene_file, "-o", out, "--size", "320x240", "--time", "0.5",
                   "--object", "far", "--object", "dot 1"], capsys)
    assert rc == 0, err
    sc = load_scene(str(scene_file))
    want = headless.render_frame([sc.object("dot 1"), sc.object("far")], 320, 240, time=0.5)
    assert np.array_equal(np.asarray(Image.open(out).convert("RGBA")), want)


def test_render_command_gif_of_many(gl, scene_file, tmp_path, capsys):
    out = tmp_path / "a.gif"
    rc, err = run([scene_file, "-o", out, "--size", "160x120", "--quiet"], capsys)
    assert rc == 0, err
    assert Image.open(out).n_frames == 8


@pytest.mark.parametrize("names", (["ghost"], ["dot 1", "Dot 2"]))
def test_render_unknown_object_exits_2_listing_names(scene_file, tmp_path, capsys, names):
    out = tmp_path / "c.png"
    args = [scene_file, "-o", out]
    for n in names:
        args += ["--object", n]
    rc, err = run(args, capsys)
    assert rc == 2 and not out.exists()
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "--object" in err and json.dumps(names[-1]) in err
    assert all(json.dumps(n) in err for n in ("dot 1", "far", "dot 2", "dot 3"))


@pytest.mark.parametrize("show", ["path", "keyframes", "grid,path,keyframes"])
def test_show_without_objects_draws_no_moving_object_of_any_object(gl, show):
    """Of several objects, a --show without "objects" is the same picture at
    every time (only the moving objects move), and one with "objects" alone
    changes with the time and holds no path or keyframe (SPEC section 7)."""
    from kfeditor.render.look import Look, parse_show
    look = Look(show=parse_show(show))
    a = headless.render_frame(three(), 480, 320, time=0.2, look=look)
    b = headless.render_frame(three(), 480, 320, time=0.8, look=look)
    assert np.array_equal(a, b)


def test_show_objects_alone_of_several_objects(gl):
    from kfeditor.render.look import Look, parse_show
    only = Look(show=parse_show("objects"))
    a = headless.render_frame(three(), 480, 320, time=0.2, look=only)
    b = headless.render_frame(three(), 480, 320, time=0.8, look=only)
    assert not np.array_equal(a, b)
    nothing = headless.render_frame(three(), 480, 320, time=None, look=only)
    assert ink(nothing) == 0                        # no path, no keyframe: the moving objects are all
    full = headless.render_frame(three(), 480, 320, time=0.2)
    assert ink(a) < ink(full)
