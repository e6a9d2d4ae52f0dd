"""speed_validity.surely_valid (a scene of many objects checks its speed
curves in one pass) never calls an invalid curve valid, and calls the
clearly valid ones valid; loading a scene uses it and still reports every
invalid curve of every object with its location."""
import numpy as np
import pytest

from kfeditor.core.defaults import DEFAULT_SPEED_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.errors import SceneError
from kfeditor.core.scene.model import Scene
from kfeditor.core.timing.speed_validity import problems, surely_valid


def random_curves(rng, n):
    out = []
    for _ in range(n):
        m = int(rng.integers(0, 5))
        inner = np.sort(rng.random((m, 2)), axis=0)
        if rng.random() < 0.3:
            inner = rng.random((m, 2))                     # often not monotone
        S = np.vstack([[rng.uniform(-0.5, 0.0), rng.uniform(-1, 0.5)], [0, 0], inner, [1, 1],
                       [rng.uniform(1.0, 1.5), rng.uniform(0.5, 2)]])
        if rng.random() < 0.1:
            S[1] = [0.0, 0.1]                              # the fixed start moved
        if rng.random() < 0.05:
            S[2, 0] = np.nan
        out.append(S)
    return out


def test_surely_valid_agrees_with_problems():
    rng = np.random.default_rng(20)
    curves = random_curves(rng, 400)
    ok = surely_valid(curves)
    valid = np.array([not problems(S) for S in curves])
    assert not (ok & ~valid).any()                 # never valid when problems() says not
    assert ok.sum() >= 0.9 * valid.sum() > 50      # and nearly every valid one found at once
    named = [np.asarray(DEFAULT_SPEED_POINTS, float), np.asarray(DEMO_SPEED_POINTS, float)]
    assert surely_valid(named).all()
    assert not surely_valid([np.zeros((3, 2)), np.zeros((0, 2))]).any()
    assert surely_valid([]).shape == (0,)


def test_a_scene_of_many_reports_each_bad_speed_curve():
    good = [list(p) for p in DEMO_SPEED_POINTS]
    bad = [[-0.2, 0], [0, 0], [0.6, 0.5], [0.4, 0.6], [1, 1], [1.2, 1]]      # time runs back
    objs = [{"name": f"o{i}", "speed": {"points": bad if i in (3, 17) else good}} for i in range(30)]
    doc = {"format": "kfeditor-scene", "version": 2, "objects": objs}
    with pytest.raises(SceneError) as exc:
        Scene.from_dict(doc)
    locs = sorted({p.location.split(".")[0] for p in exc.value.problems})
    assert locs == ["objects[17]", "objects[3]"]
    doc["objects"][3]["speed"]["points"] = good
    doc["objects"][17]["speed"]["points"] = good
    assert len(Scene.from_dict(doc).objects) == 30


def test_plain_object_only_passes_what_the_schema_passes():
    """validation._plain_object spares jsonschema for ordinary objects (whose
    point lists _fast_points has already checked and replaced by stand-ins):
    it must never pass an object the published schema refuses."""
    from kfeditor.core.scene import validation as V
    rng = np.random.default_rng(5)
    validator = V._get_validator("object")
    base = {"name": "ball", "path": {"alpha": 0.5, "points": [[0, 0]] * 4},
            "speed": {"points": [[0, 0]] * 4, "pins": [{"keyframe": 1, "point": 2}]},
            "span": [0.25, 0.75], "visible": False, "locked": True}
    odd = [None, True, 0, 1, -1, 2, 0.5, 1.5, float("nan"), "x", "", "a" * 65, [], [0], [0, 1], [0.5, 0.2],
           [1, 2, 3], {}, {"x": 1}, [[0, 0]], [[0, 0]] * 2, [[0, 0]] * 3, [{"keyframe": 1}],
           [{"keyframe": 1.0, "point": 2}], [{"keyframe": True, "point": 2}], (0.1, 0.2)]
    paths = [("name",), ("path",), ("path", "alpha"), ("path", "points"), ("speed",), ("speed", "points"),
             ("speed", "pins"), ("span",), ("visible",), ("locked",), ("sprite",)]
    passed = 0
    for _ in range(3000):
        o = json_copy(base)
        for _ in range(int(rng.integers(0, 3))):
            where = paths[int(rng.integers(len(paths)))]
            sec = o
            for k in where[:-1]:
                sec = sec.setdefault(k, {}) if isinstance(sec, dict) else {}
            if isinstance(sec, dict):
                if rng.random() < 0.2:
                    sec.pop(where[-1], None)
                else:
                    value = odd[int(rng.integers(len(odd)))]
                    if where[-1] == "points" and isinstance(value, (list, tuple)):
                        value = [[0, 0]] * len(value)      # _fast_points' stand-ins (items checked by numpy)
                    sec[where[-1]] = value
        if V._plain_object(o):
            passed += 1
            assert not list(validator.iter_errors(o)), o
    assert passed > 300
    assert V._plain_object(base) and not list(validator.iter_errors(base))


def json_copy(x):
    import copy
    return copy.deepcopy(x)
