"""Lottie export of an object's look (issue 22, SPEC section 7): shape
layers for the shape kinds, image assets embedded as data URIs, sizes on
screen or in scene units, and the rotation and mirroring keys replayed
against the trace (kfeditor's replay, and rlottie where it is installed)."""
import base64
import json
import math

import numpy as np
import pytest
from PIL import Image

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.look import ImageError, ObjectLook, Orient, Sprite, orientation
from kfeditor.core.scene.model import Scene
from kfeditor.export import lottie as L
from kfeditor.export import lottie_look
from kfeditor.export.lottie_replay import evaluate_property
from tests.tolerances import COORD_ROUND_OFF, EXPORT_FRAMES_DEG, ROUND_OFF

LOOP = [[0, -100], [0, -100], [100, 0], [0, 100], [-100, 0], [0, -100], [0, -100]]


def _scene(points=LOOP, frames=61):
    return Scene(MotionPath(points), frames=frames)


def _outline_extent(layer):
    pts = np.concatenate([np.asarray(it["ks"]["k"]["v"], np.float64)
                          for g in layer["shapes"] for it in g["it"] if it["ty"] == "sh"])
    return pts.min(axis=0), pts.max(axis=0)


def _fills(layer):
    return [it["c"]["k"][:3] for g in layer["shapes"] for it in g["it"] if it["ty"] == "fl"]


@pytest.mark.parametrize("kind", ["circle", "square", "triangle", "arrow"])
def test_shapes_are_shape_layers_of_the_sprites_size_and_colour(kind):
    sc = _scene()
    doc, fit = L.build_lottie(sc, look=ObjectLook(Sprite(kind, color=(0.8, 0.1, 0.3))))
    (layer,) = doc["layers"]
    assert layer["ty"] == 4 and layer["nm"] == "object" and layer["ao"] == 0     # named as the object (SPEC 6)
    assert _fills(layer) == [[0.8, 0.1, 0.3]]
    lo, hi = _outline_extent(layer)
    assert max(hi - lo) == pytest.approx(50.0)            # no size: 50 px on its larger side
    assert np.allclose((lo + hi) / 2, 0.0) and layer["ks"]["a"]["k"][:2] == [0.0, 0.0]   # anchored at the centre
    doc, fit = L.build_lottie(sc, look=ObjectLook(Sprite(kind, size=30.0)))
    lo, hi = _outline_extent(doc["layers"][0])
    assert max(hi - lo) == pytest.approx(30.0 * fit.scale)  # 30 scene units
    assert _fills(doc["layers"][0]) == [[0.16, 0.42, 0.92]]  # today's blue


def test_shapes_point_along_plus_x():
    doc, _ = L.build_lottie(_scene(), look=ObjectLook(Sprite("triangle")))
    v = np.asarray(doc["layers"][0]["shapes"][0]["it"][0]["ks"]["k"]["v"])
    tip = v[np.argmax(v[:, 0])]
    assert tip[1] == 0.0 and (v[:, 0] < tip[0]).sum() == 2


def test_teapot_keeps_its_pieces_and_takes_a_colour():
    doc, _ = L.build_lottie(_scene())
    layer = doc["layers"][0]
    lo, hi = _outline_extent(layer)
    assert max(hi - lo) <= 50.0 + COORD_ROUND_OFF                      # the silhouette's larger side (tight)
    assert max(hi - lo) > 49.0
    doc, _ = L.build_lottie(_scene(), look=ObjectLook(Sprite("teapot", color=(1.0, 0.0, 0.0))))
    fills = _fills(doc["layers"][0])
    assert [1.0, 0.0, 0.0] in fills and [0.72, 0.0, 0.0] in fills


def _png(path, w=40, h=20):
    a = np.zeros((h, w, 4), np.uint8)
    a[..., 0] = 255
    a[..., 3] = 255
    Image.fromarray(a, "RGBA").save(path)
    return path


def test_image_is_an_embedded_asset_in_a_precomposition(tmp_path):
    png = _png(tmp_path / "logo.png")
    look = ObjectLook(Sprite("image", image="logo.png", anchor=(0.25, 1.0), size=20.0), base_dir=str(tmp_path))
    doc, fit = L.build_lottie(_scene(), look=look)
    (layer,) = doc["layers"]
    assert layer["ty"] == 0 and layer["refId"] == "comp_0"
    assets = {a["id"]: a for a in doc["assets"]}
    img = assets["image_0"]
    assert (img["w"], img["h"], img["e"]) == (40, 20, 1)
    assert img["p"].startswith("data:image/png;base64,")
    assert base64.b64decode(img["p"].split(",", 1)[1]) == png.read_bytes()   # the file's bytes, undecoded
    inner = assets["comp_0"]["layers"][0]
    px = 20.0 * fit.scale
    assert inner["ty"] == 2 and inner["refId"] == "image_0"
    assert inner["ks"]["s"]["k"][:2] == pytest.approx([100 * px / 40] * 2)
    assert layer["ks"]["a"]["k"][:2] == pytest.approx([0.25 * px, 1.0 * px / 2])
    assert layer["w"] >= px and layer["h"] >= px / 2


def test_jpeg_image(tmp_path):
    Image.new("RGB", (30, 60), (0, 120, 255)).save(tmp_path / "p.jpg")
    doc, _ = L.build_lottie(_scene(), look=ObjectLook(Sprite("image", image=str(tmp_path / "p.jpg"))))
    img = doc["assets"][0]
    assert img["p"].startswith("data:image/jpeg;base64,") and (img["w"], img["h"]) == (30, 60)


def test_bad_images_are_refused_before_reading(tmp_path):
    with pytest.raises(ImageError, match="no such image file"):
        L.build_lottie(_scene(), look=ObjectLook(Sprite("image", image="gone.png"), base_dir=str(tmp_path)))
    (tmp_path / "text.png").write_text("not an image")
    with pytest.raises(ImageError, match="not a PNG or JPEG"):
        L.build_lottie(_scene(), look=ObjectLook(Sprite("image", image="text.png"), base_dir=str(tmp_path)))


def _trace_orientation(sc, orient):
    t = sc.frame_times()
    return orientation(np.asarray(sc.angle_at(t)), orient)


@pytest.mark.parametrize("motion", ["frames", "bezier"])
@pytest.mark.parametrize("orient", [Orient(), Orient(upright=False), Orient(offset=30.0),
                                    Orient(along_path=False, offset=-45.0)])
def test_rotation_and_mirroring_replay_the_trace(motion, orient):
    sc = _scene(frames=90)
    doc, fit = L.build_lottie(sc, motion=motion, look=ObjectLook(Sprite("arrow"), orient))
    rep = L.deviation_report(doc, fit, sc, look=ObjectLook(Sprite("arrow"), orient))
    tol = EXPORT_FRAMES_DEG if motion == "frames" else lottie_look.ROTATION_TOL_DEG + EXPORT_FRAMES_DEG
    assert rep["max_angle_deviation_deg"] <= tol and rep["mirror_mismatches"] == 0
    ks = doc["layers"][0]["ks"]
    f = np.arange(sc.frames, dtype=np.float64)
    rot, mirrored = _trace_orientation(sc, orient)
    sx = evaluate_property(ks["s"], f)[:, 0]
    assert set(np.abs(sx)) == {100.0} and ((sx < 0) == mirrored).all()
    if orient.along_path and orient.upright:
        assert mirrored.any() and not mirrored.all()      # the loop heads left for a while
    # mirroring is switched by hold keys: never an x scale between -100 and 100
    half = evaluate_property(ks["s"], f[:-1] + 0.5)[:, 0]
    assert set(np.abs(half)) == {100.0}
    if ks["r"]["a"]:
        r = np.array([k["s"][0] for k in ks["r"]["k"]])
        held = np.array([k.get("h") == 1 for k in ks["r"]["k"]])
        assert (np.abs(np.diff(r))[~held[:-1]] < 90).all()    # unwrapped: no full turn between keys


def test_force_along_path_is_orient_option():
    sc = _scene()
    fixed = ObjectLook(Sprite("arrow"), Orient(along_path=False, offset=10.0))
    doc, fit = L.build_lottie(sc, look=fixed)
    r = doc["layers"][0]["ks"]["r"]
    assert r["a"] == 0 and r["k"] == pytest.approx(-10.0, abs=ROUND_OFF)
    doc, fit = L.build_lottie(sc, look=fixed, orient=True)
    assert doc["layers"][0]["ks"]["r"]["a"] == 1
    rep = L.deviation_report(doc, fit, sc, orient=True, look=fixed)
    assert rep["max_angle_deviation_deg"] < EXPORT_FRAMES_DEG and rep["mirror_mismatches"] == 0
    rot, _ = _trace_orientation(sc, Orient(True, True, 10.0))
    got = np.array([k["s"][0] for k in doc["layers"][0]["ks"]["r"]["k"]])
    assert np.allclose(np.mod(-got - np.degrees(rot) + 180, 360) - 180, 0, atol=EXPORT_FRAMES_DEG)


def test_a_v1_scene_now_turns_and_mirrors_its_teapot():
    sc = _scene()
    doc, fit = L.build_lottie(sc)
    ks = doc["layers"][0]["ks"]
    assert ks["r"]["a"] == 1 and ks["s"]["a"] == 1
    rep = L.deviation_report(doc, fit, sc)
    assert rep["max_angle_deviation_deg"] < EXPORT_FRAMES_DEG and rep["mirror_mismatches"] == 0


def test_sized_sprite_stays_inside_the_composition():
    sc = _scene()
    doc, fit = L.build_lottie(sc, width=400, height=400, look=ObjectLook(Sprite("square", size=80.0)))
    pos = evaluate_property(doc["layers"][0]["ks"]["p"], np.arange(sc.frames))[:, :2]
    half = 80.0 * fit.scale * math.sqrt(0.5)
    assert (pos - half >= 0).all() and (pos + half <= 400).all()


# -- a real player ---------------------------------------------------------------

rlottie = pytest.importorskip("rlottie_python")


def _render(doc, frame):
    anim = rlottie.LottieAnimation.from_data(json.dumps(doc))
    return np.asarray(anim.render_pillow_frame(frame_num=frame), dtype=np.float64)


def _centroid(img):
    w = img[..., 3] / 255.0
    ys, xs = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    assert w.sum() > 10, "nothing drawn"
    return np.array([(w * (xs + 0.5)).sum() / w.sum(), (w * (ys + 0.5)).sum() / w.sum()])


@pytest.mark.parametrize("kind", ["circle", "square", "triangle", "arrow"])
def test_rlottie_draws_shapes_where_the_trace_says(kind):
    sc = _scene(frames=40)
    look = ObjectLook(Sprite(kind, size=40.0))
    doc, fit = L.build_lottie(sc, width=400, height=400, look=look)
    want = fit.to_px(sc.sample(sc.frame_times()))
    for f in (3, 17, 30):
        img = _render(doc, f)
        c = _centroid(img)
        if kind in ("circle", "square"):
            assert np.linalg.norm(c - want[f]) < 0.3
        else:     # the centroid of a triangle or an arrow lies on its axis, ahead of or behind the box centre
            rot, mir = _trace_orientation(sc, look.orient)
            axis = np.array([math.cos(rot[f]), -math.sin(rot[f])]) * (-1 if mir[f] else 1)
            off = c - want[f]
            assert abs(off[0] * axis[1] - off[1] * axis[0]) < 0.4        # on the axis


def test_rlottie_mirrors_the_teapot_heading_left():
    """The loop heads left at frame 30: drawn mirrored, the teapot's handle
    (the left of its silhouette) leads; not upright, it is upside down."""
    sc = _scene(frames=61)
    up, fit = L.build_lottie(sc, width=400, height=400)
    down, _ = L.build_lottie(sc, width=400, height=400, look=ObjectLook(orient=Orient(upright=False)))
    a, b = _render(up, 30), _render(down, 30)
    # the same silhouette, flipped top to bottom: the lid's dark blue above the centre in one, below in the other
    def lid_side(img):
        dark = (img[..., 3] > 200) & (img[..., 2] > 120) & (img[..., 2] < 200) & (img[..., 1] < 80)
        ys = np.nonzero(dark)[0]
        return np.sign(ys.mean() - _centroid(img)[1])
    assert lid_side(a) == -1 and lid_side(b) == 1


def test_rlottie_draws_the_embedded_image(tmp_path):
    _png(tmp_path / "logo.png", 40, 40)
    sc = _scene(frames=40)
    doc, fit = L.build_lottie(sc, width=400, height=400,
                              look=ObjectLook(Sprite("image", image="logo.png"), base_dir=str(tmp_path)))
    img = _render(doc, 12)
    if img[..., 3].max() == 0:
        pytest.skip("this rlottie build does not decode embedded images")
    want = fit.to_px(sc.sample(sc.frame_times()))[12]
    assert np.linalg.norm(_centroid(img) - want) < 0.6
    red = (img[..., 0] > 200) & (img[..., 3] > 200)
    assert 1500 < red.sum() < 2600                # a 50 x 50 px square (turned): 2500 px


def test_one_image_file_shown_by_several_objects_is_embedded_once(tmp_path):
    from kfeditor.core.scene.model import SceneObject
    _png(tmp_path / "logo.png")
    objs = []
    for i, size in enumerate((None, 30.0, 60.0)):
        o = SceneObject(f"o{i}", MotionPath([[0, 10 * i], [10, 10 * i], [20, 10 * i + 5], [30, 10 * i]]))
        o.sprite = Sprite("image", size=size, image="logo.png")
        objs.append(o)
    sc = Scene(objects=objs)
    doc, _ = L.build_lottie(sc, base_dir=str(tmp_path))
    images = [a for a in doc["assets"] if "p" in a]
    comps = [a for a in doc["assets"] if "layers" in a]
    assert len(images) == 1 and len(comps) == 3 and len(doc["layers"]) == 3
    assert {c["layers"][0]["refId"] for c in comps} == {images[0]["id"]}
    scales = sorted(c["layers"][0]["ks"]["s"]["k"][0] for c in comps)
    assert len(set(scales)) == 3                   # each precomposition its object's size
