"""Edge cases of the path and the speed curve: headings from the exact cubic, stopped
segments, tolerance after shrinking edits, NaN times, precision where the
time slope vanishes at an end, malformed point arrays."""

import numpy as np
import pytest

from kfeditor.core.curves import catmull_rom as cr
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed import SpeedCurve
from tests.tolerances import ANGLE_TIGHT, POSITION_TIGHT, ROUND_OFF, ULPS

from .reference import exact_distance


def test_heading_is_exact_at_the_ends_and_accurate_inside():
    p = MotionPath([[0, 0], [1, 1], [2, 0], [3, 1]])
    a = p.angle_at_distance([0.0, 1.0])
    assert a[0] == 0.0 and abs(a[1]) < ULPS
    rng = np.random.default_rng(4)
    P = np.cumsum(rng.normal(0, 30, (30, 2)), 0)
    path = MotionPath(P)
    C = path.coefficients
    # Headings at the keyframes themselves (row ends): exact tangent of the cubic.
    cum = path.cumulative_lengths
    d = cum[1:-1] / path.length
    got = path.angle_at_distance(d)
    exact = [np.arctan2(*cr.derivative(C[k + 1], np.array([0.0]))[0][::-1]) for k in range(len(d))]
    assert np.allclose(np.angle(np.exp(1j * (got - exact))), 0, atol=ANGLE_TIGHT)


def test_heading_where_the_cubic_stops_at_a_coincident_point():
    for pts in ([(0, -1), (0, 0), (0, 1), (0, 1), (0, 2)], [(0, -1), (0, 0), (0, 0), (0, 1), (0, 2)]):
        angles = [f["angle"] for f in Scene(MotionPath(pts, 0.5)).trace(3)["objects"][0]["frames"]]
        assert np.allclose(angles, np.pi / 2), (pts, angles)


def test_accuracy_holds_after_edits_shrink_the_path():
    p = MotionPath([(-1e6, 0), (0, 0), (1e6, 0), (2e6, 0)])
    _ = p.length
    for i, xy in [(0, (-1, 3)), (1, (0, 0)), (2, (1, 0)), (3, (0, -3))]:
        p.move(i, xy)
    fresh = MotionPath(p.points.copy())
    d = np.linspace(0, 1, 101)
    err = np.abs(p.position_at_distance(d) - fresh.position_at_distance(d)).max()
    assert err <= POSITION_TIGHT * p.length


def test_nan_times_give_nan_not_an_index_error():
    sc = SpeedCurve()
    out = sc.distance_at([0.5, np.nan])
    assert out[0] == pytest.approx(0.5) and np.isnan(out[1])
    assert np.isnan(sc.distance(float("nan")))


def test_precision_where_the_time_slope_vanishes_at_an_end():
    sc = SpeedCurve([[1, -0.2], [0, 0], [1, 1], [0, 1.2]])   # x'(0) = x'(1) = 0
    for t in (1 - 2 ** -53, 1 - 1e-12, 2 ** -40, 1e-9):
        exact = float(exact_distance(sc.points, t))
        assert abs(sc.distance_at([t])[0] - exact) <= ROUND_OFF, t
        assert abs(sc.distance(t) - exact) <= ROUND_OFF, t


def test_malformed_points_are_refused():
    with pytest.raises(ValueError):
        MotionPath([[0, 0, 0], [1, 1, 1]])
    with pytest.raises(ValueError):
        MotionPath([[0, 0], [5e7, 0], [1, 1]])
    assert MotionPath([]).n_points == 0


def test_second_keyframe_may_coincide_with_the_first():
    p = MotionPath([[2, 2]] * 3)
    assert p.insert_end([2, 2]).ok and p.n_keyframes == 2 and p.length == 0.0


def test_precision_where_the_time_slope_vanishes_inside_a_segment():
    # x'(u) = 4.5 (u - 2/3)^2 on segment 0: it touches 0 at t = 4/9.
    sc = SpeedCurve([(-3.5, -0.5), (0, 0), (0.5, 0.5), (1, 1), (1.5, 1.5)])
    ts = np.linspace(4 / 9 - 1e-5, 4 / 9 + 1e-5, 21)
    got = sc.distance_at(ts)
    for t, d in zip(ts, got):
        exact = float(exact_distance(sc.points, t))
        assert abs(d - exact) <= ROUND_OFF
        assert abs(sc.distance(t) - exact) <= ROUND_OFF
    assert np.all(np.diff(got) >= 0)


def test_a_nan_does_not_hide_the_other_problems(tmp_path):
    import kfeditor
    f = tmp_path / "many.json"
    f.write_text('{"format": "kfeditor-scene", "version": 1, "path": {"alpha": 2, '
                 '"points": [[0, 0], [1, "x"], [2, 2], [NaN, 3]]}, "animation": {"fps": 0}}')
    with pytest.raises(kfeditor.SceneError) as info:
        kfeditor.load_scene(str(f))
    locations = {p.location for p in info.value.problems}
    assert {"path.alpha", "path.points[1][1]", "path.points[3][0]", "animation.fps"} <= locations
