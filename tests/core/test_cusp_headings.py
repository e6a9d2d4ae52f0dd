"""Headings at cusps (SPEC section 1, "At a cusp"), checked against closed
forms: where the tangent vanishes the heading is the direction of travel
arriving there, at distance 0 the direction leaving; a query within
1e-12 * path_length of the cusp (a few ulps either side, as rounding on
another CPU may put it) gets the same answer.  Lottie's --orient turns the
same way at an exact half turn however rounding placed the headings.

Expected values are closed forms of the Catmull-Rom cubics, compared with
a tolerance of 1e-12 rad (the headings are computed from a direction that
is exact up to a few ulps, then atan2, whose last bit differs between
numpy's SIMD implementations)."""
import math

import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.curves.stationary import CUSP_WINDOW
from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.export import lottie as L
from tests.render.golden_cases import SCENES
from tests.tolerances import ANGLE, EXPORT_FRAMES_DEG, TENS_OF_ULPS

ATOL = 1e-12
NEAR = 1e-8     # just outside the window the tangent is tiny (~1e-2 for 1e-9 L): its rounding leaves ~1e-12 rad
LINEAR = [[-0.25, -0.25], [0.0, 0.0], [1.0, 1.0], [1.25, 1.25]]


def ulps_around(d, k=4):
    """``d`` and the ``k`` doubles either side of it (clipped to [0, 1])."""
    out = [d]
    lo = hi = d
    for _ in range(k):
        lo, hi = np.nextafter(lo, -1.0), np.nextafter(hi, 2.0)
        out += [lo, hi]
    return np.clip(np.array(out), 0.0, 1.0)


def window_around(d):
    """Offsets inside the cusp window (relative to the path length)."""
    return np.clip(d + np.array([-0.9, -0.5, -1e-3, 1e-3, 0.5, 0.9]) * CUSP_WINDOW, 0.0, 1.0)


def line_back_and_forth(theta, r=100.0):
    """Out along heading ``theta`` from the origin to ``r`` and straight back:
    the tangent at the far keyframe is (P3 - P1) / 2 = 0, at distance 0.5."""
    e = np.array([math.cos(theta), math.sin(theta)])
    return MotionPath([-r * e, 0 * e, r * e, 0 * e, -r * e])


def angle_close(got, want, tol=ATOL):
    """Equal as headings (mod 2 pi), within ``tol``."""
    got = np.asarray(got, dtype=np.float64)
    return np.abs((got - want + math.pi) % (2 * math.pi) - math.pi).max() <= tol


def test_straight_back_and_forth_arrives_at_0_and_leaves_at_pi():
    path = line_back_and_forth(0.0)
    # The cusp is at exactly half the length (the path is symmetric).
    assert path.cumulative_lengths[1] == pytest.approx(path.length / 2, rel=TENS_OF_ULPS)
    at = path.angle_at_distance(np.concatenate([ulps_around(0.5), window_around(0.5)]))
    assert np.abs(at).max() <= ATOL, at                   # arriving: +x
    before = path.angle_at_distance([0.1, 0.3, 0.5 - 1e-9])
    after = path.angle_at_distance([0.5 + 1e-9, 0.7, 0.9, 1.0])
    assert np.abs(before).max() <= NEAR
    # Travelling along -x is +pi (never -pi, whatever the sign of a zero dy).
    assert np.abs(after - math.pi).max() <= NEAR, after


def test_back_and_forth_at_30_degrees():
    theta = math.radians(30.0)
    path = line_back_and_forth(theta)
    at = path.angle_at_distance(np.concatenate([ulps_around(0.5), window_around(0.5)]))
    assert angle_close(at, theta), at
    assert angle_close(path.angle_at_distance([0.5 - 1e-9, 0.25]), theta, NEAR)
    assert angle_close(path.angle_at_distance([0.5 + 1e-9, 0.75]), theta - math.pi, NEAR)


def test_golden_cusp_scene_at_its_singular_time():
    # assets/scenes/cusp.json: 0.5 * L equals the cusp's arc length to within
    # rounding, and which side rounding picks differs between CPUs.  Segment
    # (0,0),(100,0),(200,100),(100,0) ends with p'(1) = 0 and
    # p''(1) = 6 P1 + 2 m1 - 6 P2 = (-400, -500): arriving along (400, 500).
    scene = load_scene(str(SCENES / "cusp.json"))
    arriving = math.atan2(500.0, 400.0)
    assert angle_close(scene.angle_at([0.5]), arriving)
    assert angle_close(scene.path.angle_at_distance(np.concatenate([ulps_around(0.5), window_around(0.5)])),
                       arriving)
    # Leaving, the path runs back along (-400, -500), mirrored about the
    # same point: just after the window it heads that way.
    assert abs(scene.path.angle_at_distance([0.5 + 1e-9])[0] - math.atan2(-500.0, -400.0)) < ANGLE
    # The trace (what dump writes) says the same at the frame on the cusp.
    scene.frames = 3
    frames = scene.trace()["objects"][0]["frames"]
    assert frames[1]["time"] == 0.5 and angle_close(frames[1]["angle"], arriving)


def test_cusp_inside_a_segment():
    # Collinear along x: x'(u) = 1 + 4u - 6u^2 vanishes at u* = (2 + sqrt 10) / 6
    # inside segment 0, where the path turns back (y is 0 throughout).
    path = MotionPath([[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [-2.0, 0.0], [-3.0, 0.0]])
    u = (2.0 + math.sqrt(10.0)) / 6.0
    assert abs(1 + 4 * u - 6 * u * u) < TENS_OF_ULPS
    x_turn = u + 2 * u * u - 2 * u ** 3                  # x(u*), the arc length to the turn
    d = x_turn / path.length
    pos, _ = path.arc_table.stationary_points()
    assert np.abs(pos - x_turn).min() <= 1e-3 * CUSP_WINDOW * path.length
    at = path.angle_at_distance(np.concatenate([ulps_around(d), window_around(d)]))
    assert np.abs(at).max() <= ATOL, at
    assert np.abs(path.angle_at_distance([d + 1e-6, 0.9]) - math.pi).max() <= NEAR


def test_cusp_at_the_start_takes_the_leaving_direction():
    # P0 == P2: the tangent at P1 (distance 0) is (P2 - P0) / 2 = 0.  Leaving,
    # p(u) ~ P1 + a2 u^2 with a2 = 3 (P2 - P1) - m2 = (200, -25).
    path = MotionPath([[100.0, 0.0], [0.0, 0.0], [100.0, 0.0], [200.0, 50.0]])
    leaving = math.atan2(-25.0, 200.0)
    d = np.concatenate([[0.0, 5e-324, 1e-300], ulps_around(0.0)[1:], np.array([0.5, 0.9]) * CUSP_WINDOW])
    assert angle_close(path.angle_at_distance(d), leaving)
    scene = Scene(path, SpeedCurve(LINEAR), frames=5)
    assert angle_close(scene.angle_at([0.0]), leaving)
    assert angle_close(scene.trace()["objects"][0]["frames"][0]["angle"], leaving)


def test_cusp_at_the_end_takes_the_arriving_direction():
    # P3 == P1: the tangent at P2 (distance 1) vanishes; p''(1) = 2 m1 + 6 (P1 - P2)
    # with m1 = (P2 - P0) / 2 = (100, 15): (-400, 30), arriving along (400, -30).
    path = MotionPath([[-100.0, -30.0], [0.0, 0.0], [100.0, 0.0], [0.0, 0.0]])
    arriving = math.atan2(-30.0, 400.0)
    d = np.concatenate([ulps_around(1.0), 1.0 - np.array([0.5, 0.9]) * CUSP_WINDOW])
    assert angle_close(path.angle_at_distance(d), arriving)


def test_coincident_keyframe_turn_arrives_from_the_previous_segment():
    # Chordal, with the turn keyframe doubled: the zero-length segment between
    # the copies has no direction; the heading there is the one arriving on
    # the segment before (along +x), not the one leaving (along -x).
    pts = [[-100.0, 0.0], [0.0, 0.0], [100.0, 0.0], [100.0, 0.0], [0.0, 0.0], [-100.0, 0.0]]
    for alpha in (0.5, 1.0):
        path = MotionPath(pts, alpha)
        seg = path.segment_lengths
        assert seg[1] == 0.0
        d = path.cumulative_lengths[1] / path.length
        assert np.abs(path.angle_at_distance(np.concatenate([ulps_around(d), window_around(d)]))).max() <= ATOL
        assert np.abs(path.angle_at_distance([d + 1e-6]) - math.pi).max() <= NEAR


def test_a_smooth_path_has_no_stationary_points():
    k = np.arange(12, dtype=np.float64)
    path = MotionPath(np.stack([k * 30.0, 20.0 * np.sin(k)], axis=1))
    assert len(path.arc_table.stationary_points()[0]) == 0


# -- Lottie --orient: the same turn at an exact half turn ----------------------

@pytest.mark.parametrize("after", [math.pi, -math.pi, np.nextafter(math.pi, 0.0), np.nextafter(-math.pi, 0.0),
                                   math.pi + 1e-12, -math.pi - 1e-12])
def test_unwrap_turns_one_way_at_a_half_turn(after):
    # A reversal from heading 0: whichever way rounding (or the sign of a
    # zero) put the new heading around +-pi, the rotation grows by pi.
    got = L.unwrap_headings(np.array([0.0, 0.0, after, after]))
    assert got[:2].tolist() == [0.0, 0.0]
    assert np.abs(got[2:] - math.pi).max() <= 1e-11


def test_unwrap_keeps_the_short_way_elsewhere():
    a = np.array([3.0, -3.0, 3.0, 0.5, -2.0])         # steps of ~0.28 rad across +-pi, then 2.5
    got = L.unwrap_headings(a)
    assert np.allclose(np.diff(got), [2 * math.pi - 6.0, 6.0 - 2 * math.pi, -2.5, -2.5])
    assert got[0] == 3.0
    assert L.unwrap_headings(np.array([1.0])).tolist() == [1.0]
    # A half turn just short of the tie turns the short way, as np.unwrap does.
    near = np.array([0.0, -(math.pi - 1e-6)])
    assert np.allclose(L.unwrap_headings(near), np.unwrap(near))


@pytest.mark.parametrize("theta", [0.0, math.pi, math.pi / 2, -math.pi / 2])
def test_lottie_orient_turns_the_same_way_at_a_reversal(theta):
    # Five frames on a straight back-and-forth: t = 0.5 is on the cusp.  The
    # rotation keys (r = -degrees(angle)) hold the arriving heading there and
    # then turn by +180 degrees in scene angle: r drops by 180.
    # (Not upright, so the reversal is a turn; upright, a heading to the left is mirrored instead.)
    from kfeditor.core.scene.look import ObjectLook, Orient
    scene = Scene(line_back_and_forth(theta), SpeedCurve(LINEAR), frames=5)
    turning = ObjectLook(orient=Orient(upright=False))
    doc, fit = L.build_lottie(scene, orient=True, shape="dot", look=turning)
    r = np.array([k["s"][0] for k in doc["layers"][0]["ks"]["r"]["k"]])
    assert np.abs(np.diff(r) - np.array([0.0, 0.0, -180.0, 0.0])).max() < EXPORT_FRAMES_DEG, r
    rep = L.deviation_report(doc, fit, scene, orient=True, look=turning)
    assert rep["max_angle_deviation_deg"] <= EXPORT_FRAMES_DEG
    doc, fit = L.build_lottie(scene, shape="dot")          # upright: the same on every machine too
    rep = L.deviation_report(doc, fit, scene)
    assert rep["max_angle_deviation_deg"] <= EXPORT_FRAMES_DEG and rep["mirror_mismatches"] == 0


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
def test_random_turn_backs_arrive_the_way_they_came(alpha):
    # Random walks made to turn back at keyframe j (P[j+1] = P[j-1] makes the
    # tangent at P[j] vanish for every alpha).  Every query in the window
    # gives one and the same heading, the one the path had just before
    # (finite difference over 1e-6 L, so within ~1e-3 rad), and not the
    # reversed one it has just after.
    rng = np.random.default_rng(int(alpha * 10) + 3)
    for _ in range(5):
        P = np.cumsum(rng.normal(0, 30, (9, 2)), axis=0)
        j = int(rng.integers(2, 6))
        P[j + 1] = P[j - 1]
        path = MotionPath(P, alpha)
        d = path.cumulative_lengths[j - 1] / path.length
        got = path.angle_at_distance(np.concatenate([ulps_around(d), window_around(d)]))
        assert np.all(got == got[0]), got
        a, b = path.position_at_distance([d - 1e-6, d - 1e-7])
        before = math.atan2(b[1] - a[1], b[0] - a[0])
        assert angle_close(got[0], before, 1e-2), (got[0], before)
        a, b = path.position_at_distance([d + 1e-7, d + 1e-6])
        after = math.atan2(b[1] - a[1], b[0] - a[0])
        assert not angle_close(got[0], after, 1.0)


def test_no_golden_renders_the_object_on_a_cusp_or_a_join():
    # A golden at a singular time compares a picture that one rounding step
    # decides (the old path_cusp at t = 0.5 failed on AVX2 machines).  Every
    # path golden keeps the object at least 1e-6 of the length away from a
    # segment join and from a stationary point (t = 0 on a smooth start is fine).
    from tests.render.golden_cases import path_cases
    for name, (factory, _size, t) in path_cases().items():
        for obj in factory().objects:           # every object of a scene of several
            _check_not_singular(name, obj, t)


def _check_not_singular(name, obj, t):
    path = obj.path
    if path.n_segments == 0 or path.length == 0.0:
        return
    d = float(obj.distance_at([t])[0])
    cusps = path.arc_table.stationary_points()[0] / path.arc_table.length
    assert np.all(np.abs(cusps - d) > 1e-6), (name, obj.name, t)
    if 0.0 < d < 1.0 and path.n_segments > 1:       # (one segment has no join)
        assert np.abs(path.cumulative_lengths[1:-1] / path.length - d).min() > 1e-6, (name, obj.name, t)
