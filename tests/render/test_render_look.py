"""`render --show` and `--background` (issue 19): the layers, today's
picture by default, straight alpha over a transparent background, and
what each output format does with it.  The pictures of every layer subset
are goldens (golden_cases.look_cases, checked by test_goldens)."""
import json

import numpy as np
import pytest
from PIL import Image, ImageSequence

from kfeditor.cli import main
from kfeditor.core.errors import UsageError
from kfeditor.render.look import LAYERS, Look, format_show, parse_background, parse_show, unpremultiply

from .golden_cases import SCENES, _scene_file, look_cases


def run(args, capsys):
    rc = main(["render", *map(str, args)])
    return rc, capsys.readouterr().err


@pytest.fixture
def scene_file(tmp_path):
    data = json.loads((SCENES / "demo.json").read_text())
    data["animation"]["frames"] = 5
    data["animation"]["fps"] = 25
    f = tmp_path / "scene.json"
    f.write_text(json.dumps(data))
    return f


# -- parsing (no GL) ------------------------------------------------------------
def test_parse_show():
    assert parse_show("grid,path,keyframes,objects") == frozenset(LAYERS)
    assert parse_show(" objects , path,objects") == {"objects", "path"}
    assert parse_show("") == frozenset()
    assert format_show(parse_show("objects,grid")) == "grid,objects"
    for bad, what in (("teapots", "unknown item 'teapots'"), ("grid,,path", "an empty item"),
                      ("Grid", "unknown item 'Grid'")):
        with pytest.raises(UsageError, match=what) as e:
            parse_show(bad)
        assert str(e.value).startswith(f"--show {bad}:") and "grid, path, keyframes, objects" in str(e.value)


def test_parse_background():
    assert parse_background("transparent") == (0, 0, 0, 0)
    assert parse_background("#FF0080") == (1.0, 0.0, 128 / 255, 1.0)
    for bad in ("red", "#12345", "#1234567", "ff0080", "#gg0000", ""):
        with pytest.raises(UsageError, match="not a colour"):
            parse_background(bad)
    with pytest.raises(ValueError, match="unknown layer"):
        Look(frozenset({"sprites"}))


def test_unpremultiply_exact_cases():
    px = np.array([[[0, 0, 0, 0], [1, 1, 0, 1], [10, 20, 30, 255], [64, 32, 0, 128], [255, 255, 255, 255]]],
                  np.uint8)
    out = unpremultiply(px.copy())
    assert out[0, 0].tolist() == [0, 0, 0, 0]
    assert out[0, 1].tolist() == [255, 255, 0, 1]
    assert out[0, 2].tolist() == [10, 20, 30, 255]        # opaque: unchanged
    assert out[0, 3].tolist() == [128, 64, 0, 128]        # 64 * 255 / 128 = 127.5 -> 128
    assert out[0, 4].tolist() == [255, 255, 255, 255]


# -- pictures ------------------------------------------------------------------------
def test_default_look_is_todays_picture_bit_for_bit(gl, scene_file, tmp_path, capsys):
    from kfeditor.render.headless import render_frame
    scene = _scene_file("demo")
    assert np.array_equal(render_frame(scene, 320, 240, 0.4), render_frame(scene, 320, 240, 0.4, look=Look()))
    # the command line: all four layers and the paper colour written out give the very same bytes
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run([scene_file, "-o", a, "--size", "320x240", "--time", "0.4"], capsys)[0] == 0
    assert run([scene_file, "-o", b, "--size", "320x240", "--time", "0.4",
                "--show", "objects,keyframes,path,grid", "--background", "#f6f5f1"], capsys)[0] == 0
    assert a.read_bytes() == b.read_bytes()


def test_each_layer_adds_its_own_pixels(gl):
    # what a layer alone draws is drawn, at the same pixels, in the full picture
    from kfeditor.render.headless import render_frame
    scene = _scene_file("demo")
    full = render_frame(scene, 320, 240, 0.4).astype(int)
    paper = render_frame(scene, 320, 240, 0.4, look=Look(frozenset())).astype(int)
    assert (paper == paper[0, 0]).all()
    for layer in LAYERS:
        alone = render_frame(scene, 320, 240, 0.4, look=Look(frozenset({layer}))).astype(int)
        drawn = np.abs(alone - paper).max(axis=2) > 40      # clearly drawn by this layer
        assert drawn.sum() > 50, layer
        others = render_frame(scene, 320, 240, 0.4, look=Look(frozenset(LAYERS) - {layer})).astype(int)
        assert not np.array_equal(others, full), f"{layer} adds nothing"


def test_transparent_edges_keep_straight_alpha(gl):
    """The object alone over a transparent background, composited over the
    paper, is the object alone drawn on the paper: at its antialiased
    edges too (premultiplied colour stored as straight would darken them)."""
    from kfeditor.render import style
    from kfeditor.render.headless import render_frame
    scene = _scene_file("demo")
    objects = frozenset({"objects"})
    clear = render_frame(scene, 320, 240, 0.4, look=Look(objects, (0.0, 0.0, 0.0, 0.0))).astype(np.float64)
    opaque = render_frame(scene, 320, 240, 0.4, look=Look(objects)).astype(np.float64)
    a = clear[..., 3:] / 255.0
    paper = np.round(np.array(style.BACKGROUND[:3]) * 255)
    comp = clear[..., :3] * a + paper * (1 - a)
    edge = (clear[..., 3] > 0) & (clear[..., 3] < 255)
    assert edge.sum() >= 30                                  # the teapot's outline is antialiased
    assert (clear[..., 3] == 255).sum() > 300 and (clear[..., 3] == 0).sum() > 0.9 * 320 * 240
    err = np.abs(comp - opaque[..., :3]).max(axis=2)
    assert err[edge].max() <= 2.5 and err.max() <= 2.5
    # the test can fail: reading the colours as premultiplied misses at the edges
    wrong = clear[..., :3] + paper * (1 - a)
    assert np.abs(wrong - opaque[..., :3]).max(axis=2)[edge].max() > 20
    assert np.all(clear[clear[..., 3] == 0][:, :3] == 0)


def test_premultiplied_colour_never_exceeds_alpha(gl):
    # what unpremultiply relies on (a pixel of alpha 0 holds colour 0)
    from kfeditor.render.headless import _renderer, fit_view
    scene = _scene_file("loop")
    r = _renderer()
    r.look = Look(frozenset(LAYERS), (0.0, 0.0, 0.0, 0.0))
    try:
        r.render(scene, fit_view(scene, 320, 240), 320, 240, time=0.55)
        raw = r.read_pixels()
    finally:
        r.look = Look()
    assert (raw[..., :3] <= raw[..., 3:]).all()
    assert ((raw[..., 3] > 0) & (raw[..., 3] < 255)).sum() > 100


def test_transparent_frames_patched_per_frame_equal_whole_frames(gl):
    """A transparent animation converts only what each frame changed
    (headless.StraightFrames); every frame equals the whole frame converted."""
    from kfeditor.render.headless import fit_view, render_frame, render_frames
    scene = _scene_file("demo")
    times = [0.0, 0.1, 0.1, 0.35, 0.6, 1.0]
    for show in (frozenset(LAYERS), frozenset({"objects", "path"})):
        look = Look(show, (0.0, 0.0, 0.0, 0.0))
        view = fit_view(scene, 240, 160)
        seq = list(render_frames(scene, times, 240, 160, view=view, look=look))
        for t, img in zip(times, seq):
            assert np.array_equal(img, render_frame(scene, 240, 160, t, view=view, look=look)), t
        assert not np.array_equal(seq[0], seq[3])
        # another render in between (the shared renderer, another look and size): never a stale patch
        it = render_frames(scene, times, 240, 160, view=view, look=look)
        for k, img in enumerate(it):
            assert np.array_equal(img, seq[k]), k
            render_frame(scene, 200, 100, 0.9)


def test_transparent_goldens_are_transparent_around_the_object():
    cases = look_cases()
    assert {"objects"} == set(cases["look_transparent_objects"][3])
    img = np.asarray(Image.open(SCENES.parents[1] / "tests" / "goldens" / "look_transparent_objects.png"))
    assert img.shape[2] == 4 and img[0, 0, 3] == 0 and (img[..., 3] == 255).any()


def test_background_colour_fills_the_paper(gl, scene_file, tmp_path, capsys):
    out = tmp_path / "c.png"
    assert run([scene_file, "-o", out, "--size", "64x48", "--show", "objects", "--background", "#102030"],
               capsys)[0] == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (48, 64, 3) and img[0, 0].tolist() == [16, 32, 48]


def test_transparent_png_folder_and_gif(gl, scene_file, tmp_path, capsys):
    d, g = tmp_path / "frames", tmp_path / "a.gif"
    args = ["--size", "160x120", "--show", "objects,path", "--background", "transparent", "--quiet"]
    assert run([scene_file, "-o", f"{d}/", *args], capsys)[0] == 0
    pngs = sorted(d.iterdir())
    assert [p.name for p in pngs] == [f"frame_{k:05d}.png" for k in range(5)]
    rgba = [np.asarray(Image.open(p)) for p in pngs]
    assert all(im.shape == (120, 160, 4) for im in rgba)
    assert rgba[2][0, 0, 3] == 0 and ((rgba[2][..., 3] > 0) & (rgba[2][..., 3] < 255)).any()

    assert run([scene_file, "-o", g, *args], capsys)[0] == 0
    with Image.open(g) as im:
        assert im.n_frames == 5 and im.info["transparency"] == 255
        frames = [np.asarray(f.convert("RGBA")) for f in ImageSequence.Iterator(im)]
    for png, gif in zip(rgba, frames):
        # one transparent index, exactly where the render's alpha is below 128 (frames are whole:
        # nothing of the frame before shows through)
        assert np.array_equal(gif[..., 3] == 0, png[..., 3] < 128)
        solid = png[..., 3] >= 128
        err = np.abs(gif[solid][:, :3].astype(int) - png[solid][:, :3]).max(axis=1)
        assert np.percentile(err, 95) <= 12 and err.max() < 96      # one 255-colour palette from frame 0


def test_mp4_refuses_transparent(scene_file, tmp_path, capsys):
    rc, err = run([scene_file, "-o", tmp_path / "a.mp4", "--background", "transparent"], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1
    assert err.startswith("--background transparent: MP4") and "Traceback" not in err
    assert list(tmp_path.iterdir()) == [scene_file]


@pytest.mark.parametrize("extra, message", [
    (["--show", "teapots"], "--show teapots: unknown item 'teapots'"),
    (["--show", "grid;path"], "--show grid;path: unknown item"),
    (["--background", "#12345"], "--background #12345: not a colour"),
    (["--background", "blue"], "--background blue: not a colour"),
])
def test_bad_look_options_exit_2_with_one_line(scene_file, tmp_path, capsys, extra, message):
    rc, err = run([scene_file, "-o", tmp_path / "a.png", *extra], capsys)
    assert rc == 2 and err.strip().splitlines() == [err.strip()] and err.startswith(message)
    assert list(tmp_path.iterdir()) == [scene_file]


def test_show_may_be_repeated(gl, scene_file, tmp_path, capsys):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert run([scene_file, "-o", a, "--size", "96x64", "--show", "path,objects"], capsys)[0] == 0
    assert run([scene_file, "-o", b, "--size", "96x64", "--show", "objects", "--show", "path"], capsys)[0] == 0
    assert a.read_bytes() == b.read_bytes()
