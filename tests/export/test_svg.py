"""SVG export of the path, checked with an independent reader (svgpathtools)."""
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS
from kfeditor.export.svg import max_bezier_deviation, path_data, svg_document
from tests.tolerances import COORD_ROUND_OFF, ROUND_OFF

svgpathtools = pytest.importorskip("svgpathtools")
NS = {"s": "http://www.w3.org/2000/svg"}

CASES = {
    "default": DEFAULT_PATH_POINTS,
    "loop": [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0], [100, 0], [100, 100]],
    "cusp": [[0, 0], [10, 0], [0, 0], [10, 0], [0, 0]],
    "coincident": [[0, 0], [10, 0], [10, 0], [20, 5], [20, 5], [30, 0]],
    "coincident-virtual": [[0, 0], [0, 0], [10, 10], [20, 0], [20, 0]],
    "tiny": [[0, 0], [1e-4, 2e-4], [3e-4, -1e-4], [5e-4, 0], [6e-4, 1e-4]],
    "huge": [[-9e6, 1e6], [-5e6, -5e6], [0, 8e6], [5e6, -7e6], [9e6, 9e6]],
    "random": (np.random.default_rng(7).normal(size=(30, 2)) * 250).tolist(),
}


def _parse(text):
    root = ET.fromstring(text)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    return root


@pytest.mark.parametrize("alpha", (0.0, 0.5, 1.0))
@pytest.mark.parametrize("name", sorted(CASES))
def test_svgpathtools_length_matches_path_length(name, alpha):
    p = MotionPath(CASES[name], alpha)
    root = _parse(svg_document(p))
    paths = root.findall(".//s:path", NS)
    assert len(paths) == 1
    d = paths[0].get("d")
    parsed = svgpathtools.parse_path(d)
    assert len(parsed) == p.n_segments
    L = p.length
    got = sum(seg.length(error=1e-13) for seg in parsed)
    assert got == pytest.approx(L, rel=1e-6, abs=ROUND_OFF * max(1.0, np.abs(p.points).max()))
    # the start and every segment end are the keyframes
    P = p.points
    assert parsed[0].start == complex(*P[1])
    for k, seg in enumerate(parsed):
        assert abs(seg.end - complex(*P[k + 2])) <= ROUND_OFF * max(1.0, np.abs(P).max())


@pytest.mark.parametrize("alpha", (0.0, 0.5, 1.0))
def test_written_numbers_round_trip_exactly(alpha):
    p = MotionPath(CASES["random"], alpha)
    nums = [float(t) for t in path_data(p).replace("M", " ").replace("C", " ").split()]
    ctrl = p.bezier_segments()
    want = [*ctrl[0, 0]] + [v for c in ctrl for v in c[1:].ravel()]
    assert nums == [float(v) for v in want]            # repr: bit-exact
    assert max_bezier_deviation(p) < COORD_ROUND_OFF * np.abs(p.points).max()


def test_svgpathtools_points_match_core_evaluation():
    p = MotionPath(CASES["loop"], 0.5)
    parsed = svgpathtools.parse_path(path_data(p))
    u = np.linspace(0, 1, 17)
    for k, seg in enumerate(parsed):
        got = np.array([[seg.point(t).real, seg.point(t).imag] for t in u])
        assert np.allclose(got, p.evaluate(k, u), rtol=0, atol=1e-10)


def test_markers_and_view_box():
    p = MotionPath(DEFAULT_PATH_POINTS, 0.0)
    root = _parse(svg_document(p))
    kf = root.find(".//s:g[@id='obj-0-keyframes']", NS)
    virt = root.find(".//s:g[@id='obj-0-virtual-keyframes']", NS)
    circles = kf.findall("s:circle", NS)
    rects = virt.findall("s:rect", NS)
    P = np.asarray(DEFAULT_PATH_POINTS)
    assert [(float(c.get("cx")), float(c.get("cy"))) for c in circles] == [tuple(q) for q in P[1:-1]]
    assert len(rects) == 2
    for r, q in zip(rects, (P[0], P[-1])):
        cx = float(r.get("x")) + float(r.get("width")) / 2
        cy = float(r.get("y")) + float(r.get("height")) / 2
        assert math.isclose(cx, q[0], abs_tol=COORD_ROUND_OFF) and math.isclose(cy, q[1], abs_tol=COORD_ROUND_OFF)
    # the markers are the object's, beside its path; no transform anywhere
    assert root.find("s:g[@id='obj-0']/s:path[@id='obj-0-path']", NS) is not None
    assert root.find("s:g[@id='obj-0']/s:g[@id='obj-0-markers']//s:circle", NS) is not None
    assert all(el.get("transform") is None for el in root.iter())
    # the viewBox contains every control point and the whole curve
    vx, vy, vw, vh = map(float, root.get("viewBox").split())
    dense = np.concatenate([p.evaluate(k, np.linspace(0, 1, 200)) for k in range(p.n_segments)])
    allp = np.concatenate([dense, P])
    assert (allp[:, 0] > vx).all() and (allp[:, 0] < vx + vw).all()
    assert (allp[:, 1] > vy).all() and (allp[:, 1] < vy + vh).all()


def test_empty_path_gives_valid_svg_without_path():
    root = _parse(svg_document(MotionPath()))
    assert root.findall(".//s:path", NS) == []
    assert root.findall(".//s:circle", NS) == [] and root.findall(".//s:rect", NS) == []
    vx, vy, vw, vh = map(float, root.get("viewBox").split())
    assert vw > 0 and vh > 0


def test_one_keyframe_gives_degenerate_path():
    p = MotionPath([[0, 0], [12.5, -3.25], [20, 0]])
    root = _parse(svg_document(p))
    d = root.find(".//s:path", NS).get("d")
    assert d == "M 12.5 -3.25"
    parsed = svgpathtools.parse_path(d)
    assert len(parsed) == 0 and p.length == 0.0
    assert len(root.findall(".//s:circle", NS)) == 1 and len(root.findall(".//s:rect", NS)) == 2


def test_title_is_escaped():
    text = svg_document(MotionPath(DEFAULT_PATH_POINTS), title='a<b & "c"')
    assert _parse(text).find("s:title", NS).text == 'a<b & "c"'
