"""SVG and Lottie export of paths at the edges of float64 (issue 7, item 7):
a subnormal-sized path wrote ``width="inf"`` SVG and crashed Lottie export
(an infinite px-per-unit scale); 1e-170-sized Bezier motion was off by
~10 px (Bezier speeds computed with underflowing squares)."""
import json
import math
import re

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.export import lottie as L
from kfeditor.export import lottie_look, svg
from tests.tolerances import COORD_ROUND_OFF, POSITION, POSITION_TIGHT, TINY_REL

BASE = np.array(DEFAULT_PATH_POINTS, dtype=np.float64)
SCALES = [1e-170, 1e-300, 1e-310, 1e-318]


def _scene(scale, alpha=0.5, frames=40):
    return Scene(MotionPath(BASE * scale, alpha), SpeedCurve(DEMO_SPEED_POINTS), frames=frames, fps=24.0)


def _attrs(text, name):
    return [float(v) for v in re.findall(rf'\s{name}="([^"]*)"', text)]


@pytest.mark.parametrize("scale", SCALES)
def test_svg_of_a_tiny_path_is_finite_and_keeps_the_aspect(scale):
    path = _scene(scale).path
    text = svg.svg_document(path)
    assert "inf" not in text and "nan" not in text
    width, height = _attrs(text, "width")[0], _attrs(text, "height")[0]
    assert width == pytest.approx(1000.0) and 0 < height <= 1000.0
    vb = [float(v) for v in re.search(r'viewBox="([^"]*)"', text).group(1).split()]
    assert height / width == pytest.approx(vb[3] / vb[2], rel=TINY_REL)
    for name in ("stroke-width", "r"):
        assert all(v > 0 and math.isfinite(v) for v in _attrs(text, name))
    # the Beziers as written match the core's evaluation (relative to the size)
    # (plus a few steps of the subnormal grid, 5e-324 each)
    assert svg.max_bezier_deviation(path) <= POSITION_TIGHT * path.length + 1e-322


def test_display_size_is_unchanged_for_ordinary_drawings():
    assert svg.display_size(300.0, 200.0) == (300.0, 200.0)
    assert svg.display_size(8000.0, 2000.0) == (1000.0, 250.0)
    w, h = svg.display_size(1e-310, 5e-311)           # subnormal: would be inf with 1000 / big
    assert w == 1000.0 and h == pytest.approx(500.0, rel=TINY_REL)


@pytest.mark.parametrize("motion", ["frames", "bezier"])
@pytest.mark.parametrize("scale", SCALES)
def test_lottie_of_a_tiny_path_is_valid_and_follows_the_trace(scale, motion):
    scene = _scene(scale)
    doc, fit = L.build_lottie(scene, orient=True, shape="dot", motion=motion)
    text = json.dumps(doc, allow_nan=False)          # raised on NaN / inf before
    assert "Infinity" not in text
    rep = L.deviation_report(doc, fit, scene, orient=True)
    json.dumps(rep, allow_nan=False)
    assert math.isfinite(fit.scale) and fit.scale > 0
    # the fit uses the room of the composition whatever the path's size
    px = fit.to_px(scene.sample(np.linspace(0, 1, 101)))
    assert np.isfinite(px).all()
    assert px[:, 0].max() - px[:, 0].min() > 300
    # Bezier motion depends on the player's arc length; kfeditor's evaluator
    # is exact, so both encodings follow the trace closely
    assert rep["max_deviation_px"] < (1e-6 if motion == "frames" else 1e-3)
    # rotation: a key a frame, or (bezier) keys at the position keys and where needed between
    assert rep["max_angle_deviation_deg"] < (1e-3 if motion == "frames" else lottie_look.ROTATION_TOL_DEG + 1e-6)
    assert fit.as_dict().get("scale_exp2", 0) == fit.exp2
    if scale < 1e-305:
        assert fit.exp2 > 0     # a scale that would overflow is split into scale * 2**exp2


def test_fit_of_an_ordinary_path_has_no_exponent():
    scene = _scene(1.0)
    _doc, fit = L.build_lottie(scene, shape="dot")
    assert fit.exp2 == 0 and "scale_exp2" not in fit.as_dict()
    xy = scene.sample([0.3])
    np.testing.assert_allclose(fit.to_scene(fit.to_px(xy)), xy, rtol=0, atol=COORD_ROUND_OFF)


def test_fit_round_trip_for_a_subnormal_path():
    scene = _scene(1e-315)
    _doc, fit = L.build_lottie(scene, shape="dot")
    xy = scene.sample(np.array([0.2, 0.7]))
    back = fit.to_scene(fit.to_px(xy))
    assert np.abs(back - xy).max() <= POSITION * scene.path_length
    assert fit.length_px(scene.path_length) > 100
