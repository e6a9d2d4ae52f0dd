"""Lottie export: document structure, the player-style evaluator, and a real
player (rlottie) rendering the object where kfeditor's trace says."""
import json
import math

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.scene.look import ObjectLook, Orient
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.export import lottie as L
from kfeditor.export import lottie_look, teapot
from tests.tolerances import (
    BEZIER_MOTION_PX,
    COORD_ROUND_OFF,
    EXPORT_FRAMES_DEG,
    EXPORT_FRAMES_PX,
    POSITION_TIGHT,
    ROUND_OFF,
    ULPS,
)

EASE_IN_OUT = [[-0.2, 1.0], [0.0, 0.0], [1.0, 1.0], [1.2, 0.0]]
LOOP = [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0], [100, 0], [100, 100]]
CUSP = [[0, 0], [10, 0], [0, 0], [10, 0], [0, 0]]


def make_scene(points=DEFAULT_PATH_POINTS, alpha=0.0, speed=DEMO_SPEED_POINTS, frames=48, fps=24.0):
    return Scene(MotionPath(points, alpha), SpeedCurve(speed), frames=frames, fps=fps)


SCENES = {
    "demo": lambda: make_scene(),
    "centripetal-ease": lambda: make_scene(alpha=0.5, speed=EASE_IN_OUT),
    "loop-chordal": lambda: make_scene(LOOP, alpha=1.0, frames=31),
    "cusp": lambda: make_scene(CUSP, frames=20),
    "random-100": lambda: make_scene((np.random.default_rng(5).normal(size=(102, 2)) * 300).tolist(),
                                     alpha=0.5, frames=200),
}


def trace_px(scene, fit):
    """kfeditor's own trace (what `dump` writes), mapped by the fit."""
    tr = scene.trace()["objects"][0]
    xy = np.array([[f["x"], f["y"]] for f in tr["frames"]], dtype=np.float64)
    return fit.to_px(xy), tr


# -- structure ---------------------------------------------------------------

def test_document_structure():
    sc = make_scene(frames=30, fps=25.0)
    doc, fit = L.build_lottie(sc, width=640, height=480)
    text = json.dumps(doc, allow_nan=False)
    back = json.loads(text)
    assert back["v"].startswith("5.") and back["fr"] == 25.0
    assert back["ip"] == 0 and back["op"] == 30 and (back["w"], back["h"]) == (640, 480)
    (layer,) = back["layers"]
    assert layer["ty"] == 4 and layer["ip"] == 0 and layer["op"] == 30
    keys = layer["ks"]["p"]["k"]
    assert [k["t"] for k in keys] == list(range(30))
    assert all("i" in k and "o" in k for k in keys[:-1])
    # the teapot turns along the path (SPEC section 7): rotation keyed from the trace, one key a frame
    r = layer["ks"]["r"]
    assert r["a"] == 1 and [k["t"] for k in r["k"]] == list(range(30))
    want = -np.degrees(sc.angle_at(np.arange(30) / 29))
    assert np.allclose([k["s"][0] for k in r["k"]], want, atol=COORD_ROUND_OFF)
    assert layer["ks"]["s"] == {"a": 0, "k": [100.0, 100.0, 100.0]}     # heading right: never mirrored
    assert layer["ao"] == 0
    names = [g["nm"] for g in layer["shapes"]]
    assert names == ["knob", "lid", "body", "spout", "handle"]
    assert [it["c"]["k"][:3] for g in layer["shapes"] for it in g["it"] if it["ty"] == "fl"][2] == list(teapot.BLUE)


def test_fit_keeps_path_and_object_inside():
    sc = make_scene()
    doc, fit = L.build_lottie(sc, width=800, height=600)
    ctrl = sc.path.bezier_segments().reshape(-1, 2)
    px = fit.to_px(np.concatenate([ctrl, sc.path.points]))
    from kfeditor.core.scene.look import DEFAULT_SPRITE
    from kfeditor.export import lottie_look
    r = lottie_look.radius(DEFAULT_SPRITE) * 50.0        # the teapot, 50 px wide, about its centroid
    assert 25.0 < r < 35.0
    assert (px[:, 0] >= r).all() and (px[:, 0] <= 800 - r).all()
    assert (px[:, 1] >= r).all() and (px[:, 1] <= 600 - r).all()
    # y flips: higher scene y is higher on screen (smaller Y)
    a, b = fit.to_px(np.array([[0.0, 0.0], [0.0, 10.0]]))
    assert b[1] < a[1] and a[0] == b[0]
    assert np.allclose(fit.to_scene(fit.to_px(sc.path.points)), sc.path.points, atol=ROUND_OFF)


@pytest.mark.parametrize("name", sorted(SCENES))
def test_deviation_report_is_tiny(name):
    sc = SCENES[name]()
    doc, fit = L.build_lottie(sc, orient=True)
    rep = L.deviation_report(doc, fit, sc, orient=True)
    assert rep["max_deviation"] <= POSITION_TIGHT * max(sc.path_length, 1.0)
    assert rep["max_deviation_px"] <= EXPORT_FRAMES_PX * 800
    assert rep["max_angle_deviation_deg"] <= EXPORT_FRAMES_DEG


def test_orientation_keys_are_unwrapped():
    sc = make_scene(LOOP, frames=61, speed=[[-0.25, -0.25], [0, 0], [1, 1], [1.25, 1.25]])
    doc, _ = L.build_lottie(sc, orient=True)
    keys = doc["layers"][0]["ks"]["r"]["k"]
    r = np.array([k["s"][0] for k in keys])
    held = np.array([k.get("h") == 1 for k in keys])
    step = np.diff(r)
    assert np.abs(step[~held[:-1]]).max() < 90      # never the long way round
    # where the heading crosses the vertical the mirroring switches and the rotation
    # jumps by about a half turn: a hold key, switched with the scale's hold key
    assert held.sum() == 2 and (np.abs(step[held[:-1]]) > 150).all()
    sk = doc["layers"][0]["ks"]["s"]["k"]
    assert [k["t"] for k in sk] == [0.0] + [float(i + 1) for i in np.flatnonzero(held)]
    assert [k["s"][0] for k in sk] == [100.0, -100.0, 100.0] and [k.get("h") for k in sk] == [1, 1, None]
    # r = -degrees(rotation), rotation = heading - pi where mirrored: the heading's own
    # turn is r - 180 there.  The loop runs counterclockwise (scene y up, as the editor
    # shows it) and Lottie's rotation is clockwise-positive, so that turn is -360.
    mirrored = np.zeros(len(r), dtype=bool)
    mirrored[int(sk[1]["t"]):int(sk[2]["t"])] = True
    heading = np.unwrap(np.radians(r - 180.0 * mirrored))
    assert np.degrees(heading[-1] - heading[0]) == pytest.approx(-360.0, abs=1e-3)


def test_one_keyframe_and_empty_path():
    one = Scene(MotionPath([[0, 0], [5, 7], [9, 9]]), frames=10)
    doc, fit = L.build_lottie(one, width=400, height=300)
    p = doc["layers"][0]["ks"]["p"]
    assert p["a"] == 0 and np.allclose(p["k"][:2], fit.to_px(np.array([5.0, 7.0])), atol=ROUND_OFF)
    lone = Scene(MotionPath([[5, 7], [5, 7], [5, 7]]), frames=3)   # everything at one point
    doc1, fit1 = L.build_lottie(lone, width=400, height=300)
    assert fit1.scale == 1.0 and doc1["layers"][0]["ks"]["p"]["k"][:2] == [200.0, 150.0]
    rep = L.deviation_report(doc, fit, one, orient=False)
    assert rep["max_deviation"] <= ULPS and rep["max_angle_deviation_deg"] == 0.0
    empty = Scene(MotionPath(), frames=10)
    doc, fit = L.build_lottie(empty)
    assert doc["layers"] == [] and doc["op"] == 10
    assert L.deviation_report(doc, fit, empty, orient=True)["worst_frame"] is None


# -- the evaluator, against hand-computed values --------------------------------

def test_evaluator_semantics():
    lin = {"a": 1, "k": [{"t": 0, "s": [0, 0], "i": {"x": [1], "y": [1]}, "o": {"x": [0], "y": [0]}},
                          {"t": 10, "s": [10, 20], "h": 1, "i": {"x": [1], "y": [1]}, "o": {"x": [0], "y": [0]}},
                          {"t": 20, "s": [0, 0]}]}
    got = L.evaluate_property(lin, [-5, 0, 2.5, 10, 15, 20, 30])
    assert np.allclose(got, [[0, 0], [0, 0], [2.5, 5], [10, 20], [10, 20], [0, 0], [0, 0]])
    ease = {"a": 1, "k": [{"t": 0, "s": [0], "o": {"x": 0.42, "y": 0}, "i": {"x": 0.58, "y": 1}},
                          {"t": 1, "s": [100]}]}
    assert L.evaluate_property(ease, [0.5])[0, 0] == pytest.approx(50.0, abs=COORD_ROUND_OFF)
    # spatial tangents: a straight line with uneven handles still moves at constant speed
    sp = {"a": 1, "k": [{"t": 0, "s": [0, 0, 0], "to": [1, 0, 0], "ti": [-80, 0, 0],
                         "i": {"x": 1, "y": 1}, "o": {"x": 0, "y": 0}}, {"t": 4, "s": [100, 0, 0]}]}
    assert np.allclose(L.evaluate_property(sp, [0, 1, 2, 3, 4])[:, 0], [0, 25, 50, 75, 100], atol=COORD_ROUND_OFF)
    assert L.evaluate_property({"a": 0, "k": 7}, [1, 2]).tolist() == [[7.0], [7.0]]


def test_teapot_centroid_constant():
    from tools.teapot_centroid import union_centroid  # the one-off computation lives in tools/
    cx, cy, area = union_centroid(400)
    assert math.hypot(cx - teapot.CENTROID[0], cy - teapot.CENTROID[1]) < 2e-3
    assert 2.5 < area < 3.5


# -- a real player -----------------------------------------------------------

rlottie = pytest.importorskip("rlottie_python")


def render(doc, frame):
    anim = rlottie.LottieAnimation.from_data(json.dumps(doc))
    img = np.asarray(anim.render_pillow_frame(frame_num=frame), dtype=np.float64)
    return img  # (h, w, 4) RGBA, transparent background


def centroid(img):
    w = img[..., 3] / 255.0
    ys, xs = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    total = w.sum()
    assert total > 10, "object not drawn"
    return np.array([(w * (xs + 0.5)).sum() / total, (w * (ys + 0.5)).sum() / total]), w, xs + 0.5, ys + 0.5


def heading_deg(img):
    """Direction of the third-moment vector sum(w r |r|^2) about the
    centroid: it turns with the shape (no 180-degree ambiguity)."""
    c, w, xs, ys = centroid(img)
    rx, ry = xs - c[0], ys - c[1]
    r2 = rx * rx + ry * ry
    return math.degrees(math.atan2((w * ry * r2).sum(), (w * rx * r2).sum()))


def sample_frames(n, count=7):
    return sorted(set(np.linspace(0, n - 1, count).round().astype(int).tolist()))


@pytest.mark.parametrize("shape", ("teapot", "dot"))
@pytest.mark.parametrize("name", ("demo", "centripetal-ease", "loop-chordal", "cusp"))
def test_rlottie_renders_object_at_trace_position(name, shape):
    sc = SCENES[name]()
    doc, fit = L.build_lottie(sc, width=800, height=600, shape=shape, orient=(shape == "teapot"))
    want, _ = trace_px(sc, fit)
    worst = 0.0
    for f in sample_frames(sc.frames):
        got = centroid(render(doc, f))[0]
        worst = max(worst, float(np.linalg.norm(got - want[f])))
    assert worst < 1.0, f"rendered centroid {worst:.3f} px from the trace"
    assert worst < 0.25  # what it really is: antialiasing noise only


def test_rlottie_orientation_follows_trace_angle():
    sc = SCENES["loop-chordal"]()
    doc, fit = L.build_lottie(sc, width=800, height=600, look=ObjectLook(orient=Orient(upright=False)))
    still, _ = L.build_lottie(sc, width=800, height=600, look=ObjectLook(orient=Orient(along_path=False)))
    ref = heading_deg(render(still, 0))
    _, tr = trace_px(sc, fit)
    for f in sample_frames(sc.frames, 9):
        want = -math.degrees(tr["frames"][f]["angle"])
        got = heading_deg(render(doc, f)) - ref
        err = (got - want + 180.0) % 360.0 - 180.0
        assert abs(err) < 1.5, (f, got, want)


def test_rlottie_empty_path_renders_nothing():
    doc, _ = L.build_lottie(Scene(MotionPath(), frames=5), width=64, height=48)
    assert render(doc, 2)[..., 3].max() == 0


def test_rlottie_frame_count_and_rate():
    sc = make_scene(frames=37, fps=12.5)
    doc, _ = L.build_lottie(sc, width=64, height=48)
    anim = rlottie.LottieAnimation.from_data(json.dumps(doc))
    assert anim.lottie_animation_get_framerate() == pytest.approx(12.5)
    assert anim.lottie_animation_get_duration() == pytest.approx(37 / 12.5, rel=1e-6)


# -- the compact encoding: spatial Bezier keys at segment joins ------------------

@pytest.mark.parametrize("name", sorted(SCENES))
def test_bezier_motion_matches_trace_for_an_exact_player(name):
    sc = SCENES[name]()
    doc, fit = L.build_lottie(sc, orient=True, motion="bezier")
    layer = doc["layers"][0]
    assert layer["ao"] == 0                                       # rotation keyed, no auto-orient
    rep = L.deviation_report(doc, fit, sc, orient=True)
    assert rep["encoding"].startswith("spatial Bezier")
    assert rep["max_deviation_px"] < BEZIER_MOTION_PX
    assert rep["max_angle_deviation_deg"] <= lottie_look.ROTATION_TOL_DEG + EXPORT_FRAMES_DEG
    assert rep["mirror_mismatches"] == 0
    assert "frames_without_direction" not in rep
    keys = layer["ks"]["p"]["k"]
    assert keys[0]["t"] == 0.0 and keys[-1]["t"] == sc.frames - 1
    if layer["ks"]["r"]["a"]:            # (the cusp scene's rotation is constant: mirrored, then not)
        rk = layer["ks"]["r"]["k"]
        assert rk[0]["t"] == 0.0 and rk[-1]["t"] == sc.frames - 1
        assert {k["t"] for k in keys} <= {k["t"] for k in rk}      # a rotation key at every position key
    for k in keys[:-1]:
        assert 0 <= k["o"]["x"][0] <= 1 and 0 <= k["i"]["x"][0] <= 1


def test_bezier_keys_do_not_grow_with_frames():
    short, long_ = make_scene(frames=48), make_scene(frames=6000)
    a, _ = L.build_lottie(short, motion="bezier")
    b, fit = L.build_lottie(long_, motion="bezier")
    assert len(a["layers"][0]["ks"]["p"]["k"]) == len(b["layers"][0]["ks"]["p"]["k"]) < 40
    assert len(b["layers"][0]["ks"]["r"]["k"]) < 3 * len(a["layers"][0]["ks"]["r"]["k"]) < 300   # rotation too
    per_frame, _ = L.build_lottie(long_, motion="frames")
    assert len(json.dumps(b)) * 50 < len(json.dumps(per_frame))
    assert L.deviation_report(b, fit, long_, orient=False)["max_deviation_px"] < BEZIER_MOTION_PX


def test_bezier_motion_with_coincident_keyframes():
    pts = [[0, 0], [0, 0], [50, 0], [50, 0], [100, 40], [150, 0], [150, 0]]
    for alpha in (0.0, 0.5):
        sc = make_scene(pts, alpha=alpha, speed=EASE_IN_OUT, frames=40)
        doc, fit = L.build_lottie(sc, motion="bezier")
        assert L.deviation_report(doc, fit, sc, orient=False)["max_deviation_px"] < BEZIER_MOTION_PX


@pytest.mark.parametrize("name", ("demo", "loop-chordal", "cusp", "random-100"))
def test_rlottie_bezier_motion_within_1px(name):
    sc = SCENES[name]()
    doc, fit = L.build_lottie(sc, width=800, height=600, shape="dot", motion="bezier")
    want, _ = trace_px(sc, fit)
    worst = max(float(np.linalg.norm(centroid(render(doc, f))[0] - want[f]))
                for f in sample_frames(sc.frames, 13))
    assert worst < 1.0, f"rlottie {worst:.3f} px from the trace"


def test_rlottie_bezier_rotation_keys():
    sc = SCENES["loop-chordal"]()
    doc, fit = L.build_lottie(sc, width=800, height=600, motion="bezier", look=ObjectLook(orient=Orient(upright=False)))
    still, _ = L.build_lottie(sc, width=800, height=600, look=ObjectLook(orient=Orient(along_path=False)))
    ref = heading_deg(render(still, 0))
    _, tr = trace_px(sc, fit)
    for f in sample_frames(sc.frames, 9):     # includes the first and the last frame
        want = -math.degrees(tr["frames"][f]["angle"])
        err = (heading_deg(render(doc, f)) - ref - want + 180.0) % 360.0 - 180.0
        assert abs(err) < 2.0, (f, err)


def test_report_in_chunks_equals_one_pass():
    sc = SCENES["centripetal-ease"]()
    for motion in L.MOTIONS:
        doc, fit = L.build_lottie(sc, orient=True, motion=motion)
        one = L.deviation_report(doc, fit, sc, orient=True)
        many = L.deviation_report(doc, fit, sc, orient=True, chunk=7)
        assert one == many
