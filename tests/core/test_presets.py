"""Easing presets: valid by the exact test, shaped as named, one edit that removes pins."""
import numpy as np
import pytest

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.presets import PRESETS, preset_points
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.core.timing.speed_validity import invalid_segments


def slope(sc: SpeedCurve, t: float, h: float = 1e-4) -> float:
    """Central difference of distance over time (never at a segment join)."""
    a, b = max(t - h, 0.0), min(t + h, 1.0)
    d = sc.distance_at(np.array([a, b]))
    return float((d[1] - d[0]) / (b - a))


@pytest.mark.parametrize("name", list(PRESETS))
def test_every_preset_is_a_valid_speed_curve(name):
    S = np.array(preset_points(name))
    assert invalid_segments(S) == []
    sc = SpeedCurve(S)                       # construction runs the same exact test
    assert np.array_equal(sc.points[1], (0.0, 0.0)) and np.array_equal(sc.points[-2], (1.0, 1.0))


def test_the_required_presets_exist():
    names = set(PRESETS)
    for base in ("ease in", "ease out", "ease in-out"):
        assert base in names and f"{base} (strong)" in names
    assert {"linear", "slow in the middle"} <= names
    with pytest.raises(KeyError, match="unknown preset"):
        preset_points("bounce")


def test_presets_have_the_shape_their_names_say():
    c = {n: SpeedCurve(p) for n, p in PRESETS.items()}
    assert abs(slope(c["linear"], 0.31) - 1.0) < 1e-6
    for strength in ("", " (strong)"):
        ei, eo, eio = c["ease in" + strength], c["ease out" + strength], c["ease in-out" + strength]
        assert slope(ei, 0.013) < 0.5 < 1.5 < slope(ei, 0.987)
        assert slope(eo, 0.013) > 1.5 > 0.5 > slope(eo, 0.987)
        assert slope(eio, 0.013) < 0.5 and slope(eio, 0.987) < 0.5 and slope(eio, 0.49) > 1.0
    # the strong ones are stronger: slower at the slow end
    assert slope(c["ease in (strong)"], 0.013) < slope(c["ease in"], 0.013)
    assert slope(c["ease in-out (strong)"], 0.013) < slope(c["ease in-out"], 0.013)
    mid = c["slow in the middle"]
    assert slope(mid, 0.49) < 0.5 and slope(mid, 0.11) > 1.0 and slope(mid, 0.89) > 1.0


def test_a_preset_is_one_edit_that_removes_the_pins():
    scene = Scene.default()
    assert te.pin_at_time(scene, 3, 0.45).ok
    assert len(scene.pins) == 1 and scene.pins[0].keyframe == 3
    r = te.set_speed_points(scene, preset_points("ease in-out"))
    assert r.ok and r.removed_pins == 1 and "1 pin removed" in r.reason
    assert scene.pins == () and np.array_equal(scene.speed.points, np.array(PRESETS["ease in-out"]))
