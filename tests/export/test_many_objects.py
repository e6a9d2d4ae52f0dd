"""`kfeditor export` of a scene of several objects: one SVG group (with its
one path and its markers) and one Lottie layer per drawn object, hidden
ones left out, `--object` picking objects, Lottie layers replayed against
each object's trace (the replay, and rlottie playing each layer alone)."""
import copy
import json
import pathlib
import unicodedata
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from kfeditor.cli import main
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene, SceneObject, load_scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.export import lottie as L
from kfeditor.export.svg import svg_document
from tests.tolerances import BEZIER_MOTION_PX, COORD_ROUND_OFF, EXPORT_FRAMES_DEG, EXPORT_FRAMES_PX

ROOT = pathlib.Path(__file__).resolve().parents[2]
NS = {"s": "http://www.w3.org/2000/svg"}
EASE = [[-0.2, 1.0], [0.0, 0.0], [1.0, 1.0], [1.2, 0.0]]
ODD_NAME = 'a<b & "c" \u00e9'          # escaped in SVG, kept exactly in Lottie


def scene():
    """Staggered objects: a hidden one (index 1), one with an empty path
    (index 3), a one-keyframe one (index 4), a name to escape."""
    objs = [
        SceneObject("ball", MotionPath([[-200, 0], [-150, 0], [0, 120], [150, 0], [200, 0]], 0.5), SpeedCurve(EASE),
                    span=(0.1, 0.6)),
        SceneObject("ghost", MotionPath([[900, 900], [950, 900], [1000, 950], [1050, 900]]), visible=False),
        SceneObject(ODD_NAME, MotionPath([[-200, -100], [-150, -100], [0, -40], [150, -100], [200, -100]]),
                    span=(0.35, 0.95)),
        SceneObject("nothing", MotionPath()),
        SceneObject("still", MotionPath([[0, -200], [10, -200], [20, -200]])),
    ]
    return Scene(objects=objs, frames=40, fps=20.0)


def parse(text):
    return ET.fromstring(text)


# -- SVG -------------------------------------------------------------------------------

def test_svg_one_group_per_drawn_object_with_its_path_and_markers():
    sc = scene()
    root = parse(svg_document(sc))
    groups = root.findall("s:g", NS)
    assert [g.get("id") for g in groups] == ["obj-0", "obj-2", "obj-4"]        # K: index in objects
    assert [g.get("data-name") for g in groups] == ["ball", ODD_NAME, "still"]   # escaped, parsed back
    for g in groups:
        k = g.get("id")
        paths = g.findall(".//s:path", NS)
        assert [p.get("id") for p in paths] == [f"{k}-path"]
        ids = [e.get("id") for e in g.iter() if e.get("id") is not None and e is not g]
        assert ids and all(i.startswith(f"{k}-") for i in ids)
        assert g.find(f"s:g[@id='{k}-markers']/s:g[@id='{k}-keyframes']", NS) is not None
    assert len(root.findall(".//s:path", NS)) == 3                             # no other <path>
    all_ids = [e.get("id") for e in root.iter() if e.get("id")]
    assert len(all_ids) == len(set(all_ids))
    # each path is its object's: the numbers are the scene's
    ball = root.find("s:g[@id='obj-0']/s:path", NS).get("d")
    assert ball.startswith("M -150.0 0.0 C ")
    assert root.find("s:g[@id='obj-4']/s:path", NS).get("d") == "M 10.0 -200.0"
    circles = root.findall("s:g[@id='obj-2']//s:circle", NS)
    assert [(float(c.get("cx")), float(c.get("cy"))) for c in circles] == [(-150, -100), (0, -40), (150, -100)]


def test_svg_view_box_covers_the_drawn_objects_only():
    sc = scene()
    vx, vy, vw, vh = map(float, parse(svg_document(sc)).get("viewBox").split())
    for obj in sc.objects:
        pts = np.asarray(obj.path.points).reshape(-1, 2)
        if not len(pts):
            continue
        inside = (pts[:, 0] > vx).all() and (pts[:, 0] < vx + vw).all() and (pts[:, 1] > vy).all()\
            and (pts[:, 1] < vy + vh).all()
        assert inside == obj.visible, obj.name


def test_svg_of_named_objects_and_of_none():
    sc = scene()
    root = parse(svg_document([sc.object("ghost")]))
    assert [g.get("id") for g in root.findall("s:g", NS)] == ["obj-1"]
    root = parse(svg_document(Scene(objects=[])))
    assert root.findall(".//s:path", NS) == [] and root.findall("s:g", NS) == []
    vx, vy, vw, vh = map(float, root.get("viewBox").split())
    assert vw > 0 and vh > 0


def test_objects_of_no_scene_take_their_place_in_the_list():
    a = SceneObject("a", MotionPath([[0, 0], [1, 0], [2, 1], [3, 0]]))
    b = SceneObject("b", MotionPath([[0, 5], [1, 5], [2, 6], [3, 5]]))
    root = parse(svg_document([a, b]))
    assert [g.get("id") for g in root.findall("s:g", NS)] == ["obj-0", "obj-1"]
    doc, _ = L.build_lottie(a, objects=[a, b])
    assert [(lay["nm"], lay["ind"]) for lay in doc["layers"]] == [("b", 2), ("a", 1)]


# -- Lottie ------------------------------------------------------------------------------

def test_lottie_layers_named_and_topmost_first():
    sc = scene()
    doc, _ = L.build_lottie(sc, width=400, height=300)
    assert [lay["nm"] for lay in doc["layers"]] == ["still", ODD_NAME, "ball"]   # last drawn first
    assert [lay["ind"] for lay in doc["layers"]] == [5, 3, 1]
    assert all(lay["ip"] == 0 and lay["op"] == 40 for lay in doc["layers"])   # visible the whole time
    named, _ = L.build_lottie(sc, objects=[sc.object("ghost"), sc.object("ball")])
    assert [lay["nm"] for lay in named["layers"]] == ["ball", "ghost"]
    empty, _ = L.build_lottie(Scene(objects=[]))
    assert empty["layers"] == []


def _trace_px(sc, fit):
    tr = sc.trace()
    return {o["name"]: fit.to_px(np.array([[f["x"], f["y"]] for f in o["frames"]])) for o in tr["objects"]
            if o["frames"][0]["x"] is not None}


@pytest.mark.parametrize("motion", ("frames", "bezier"))
@pytest.mark.parametrize("orient", (False, True))
def test_lottie_replayed_against_each_objects_trace(motion, orient):
    sc = scene()
    doc, fit = L.build_lottie(sc, width=800, height=600, motion=motion, orient=orient)
    want = _trace_px(sc, fit)
    frames = np.arange(sc.frames, dtype=np.float64)
    for lay in doc["layers"]:
        got = L.evaluate_property(lay["ks"]["p"], frames)[:, :2]
        tol = EXPORT_FRAMES_PX if motion == "frames" else BEZIER_MOTION_PX
        assert np.abs(got - want[lay["nm"]]).max() < tol, lay["nm"]
    rep = L.deviation_report(doc, fit, sc, orient=orient)
    assert [o["name"] for o in rep["objects"]] == ["ball", ODD_NAME, "still"]    # drawing order
    assert [o["layer"] for o in rep["objects"]] == [2, 1, 0]
    assert rep["max_deviation_px"] < BEZIER_MOTION_PX and rep["worst_object"] in ("ball", ODD_NAME, "still")
    # rotation keyed from each object's trace (a key a frame; bezier: at the position keys and where
    # 0.5 deg would be missed), mirroring as hold keys of the x scale (SPEC section 7)
    from kfeditor.export.lottie_look import ROTATION_TOL_DEG
    assert rep["max_angle_deviation_deg"] < (1e-6 if motion == "frames" else ROTATION_TOL_DEG + EXPORT_FRAMES_DEG)
    assert rep["mirror_mismatches"] == 0


@pytest.mark.parametrize("motion", ("frames", "bezier"))
def test_lottie_object_holds_still_outside_its_span(motion):
    sc = scene()
    ball = sc.object("ball")             # span [0.1, 0.6] of 40 frames: moves from frame 3.9 to 23.4
    doc, fit = L.build_lottie(sc, motion=motion)
    lay = next(lay for lay in doc["layers"] if lay["nm"] == "ball")
    f = np.arange(40, dtype=np.float64)
    p = L.evaluate_property(lay["ks"]["p"], f)[:, :2]
    start, end = fit.to_px(ball.path.position_at_distance([0.0, 1.0]))
    assert np.array_equal(p[f <= 3], np.repeat(start[None], 4, axis=0))
    assert np.array_equal(p[f >= 24], np.repeat(end[None], 16, axis=0))
    assert len({tuple(r) for r in p[4:24]}) == 20                          # moving in between
    if motion == "bezier":
        keys = lay["ks"]["p"]["k"]
        assert keys[0]["t"] == 0.0 and keys[0].get("h") == 1 and keys[-1]["t"] == 39.0
        assert keys[1]["t"] == pytest.approx(0.1 * 39) and keys[-2]["t"] == pytest.approx(0.6 * 39)


rlottie = pytest.importorskip("rlottie_python")


def test_rlottie_plays_each_layer_where_its_trace_says():
    sc = scene()
    doc, fit = L.build_lottie(sc, width=400, height=300, shape="dot")
    want = _trace_px(sc, fit)
    for lay in doc["layers"]:
        alone = copy.deepcopy(doc)
        alone["layers"] = [lay]
        anim = rlottie.LottieAnimation.from_data(json.dumps(alone))
        for f in (0, 3, 10, 17, 25, 33, 39):
            img = np.asarray(anim.render_pillow_frame(frame_num=f), dtype=np.float64)
            w = img[..., 3] / 255.0
            ys, xs = np.mgrid[0:img.shape[0], 0:img.shape[1]]
            got = np.array([(w * (xs + 0.5)).sum(), (w * (ys + 0.5)).sum()]) / w.sum()
            assert np.linalg.norm(got - want[lay["nm"]][f]) < 0.5, (lay["nm"], f)


# -- the command ----------------------------------------------------------------------

@pytest.fixture
def scene_file(tmp_path):
    f = tmp_path / "many.json"
    scene().save(str(f))
    return f


def run(*argv):
    return main([str(a) for a in argv])


def test_export_svg_and_report_per_object(scene_file, tmp_path):
    out, rep = tmp_path / "a.svg", tmp_path / "r.json"
    assert run("export", scene_file, "-o", out, "--report", rep) == 0
    root = parse(out.read_text(encoding="utf-8"))
    assert [g.get("id") for g in root.findall("s:g", NS)] == ["obj-0", "obj-2", "obj-4"]
    r = json.loads(rep.read_text())
    assert r["version"] == 2 and [o["name"] for o in r["objects"]] == ["ball", ODD_NAME, "still"]
    assert [o["index"] for o in r["objects"]] == [0, 2, 4]
    assert r["max_bezier_deviation"] < COORD_ROUND_OFF and r["objects"][2]["segments"] == 0


def test_export_lottie_with_objects_named(scene_file, tmp_path, capsys):
    out, rep = tmp_path / "a.json", tmp_path / "r.json"
    decomposed = unicodedata.normalize("NFD", ODD_NAME)            # one name after NFC
    assert decomposed != ODD_NAME
    assert run("export", scene_file, "-o", out, "--report", rep, "--object", decomposed,
               "--object", "ghost") == 0
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert [lay["nm"] for lay in doc["layers"]] == [ODD_NAME, "ghost"]    # stored names, scene order reversed
    r = json.loads(rep.read_text())
    assert [o["name"] for o in r["objects"]] == ["ghost", ODD_NAME]
    err = capsys.readouterr().err
    assert err.startswith("lottie: 2 layers, 40 frames at 20 fps, max deviation from the trace ")


@pytest.mark.parametrize("fmt", ("svg", "json"))
def test_export_unknown_object_exits_2_listing_names(scene_file, tmp_path, capsys, fmt):
    out = tmp_path / f"a.{fmt}"
    assert run("export", scene_file, "-o", out, "--object", "ball", "--object", "Ball") == 2
    err = capsys.readouterr().err
    assert not out.exists() and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert err.startswith("kfeditor export: --object: ") and '"Ball"' in err
    assert all(json.dumps(o.name, ensure_ascii=False) in err for o in load_scene(str(scene_file)).objects)


def test_export_sample_three_dots(tmp_path):
    src = ROOT / "assets" / "scenes" / "three-dots.json"
    out, rep = tmp_path / "dots.json", tmp_path / "r.json"
    assert run("export", src, "-o", out, "--report", rep) == 0
    doc = json.loads(out.read_text())
    assert [lay["nm"] for lay in doc["layers"]] == ["dot 3", "dot 2", "dot 1"]
    assert json.loads(rep.read_text())["max_deviation_px"] < 1e-6
