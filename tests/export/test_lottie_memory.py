"""Lottie export in bounded memory (issue 7 item 8): per-frame keys are kept
as arrays (``FrameKeys``), the JSON text is streamed, the deviation replay
reads the arrays; the text is the same as the plain documents' and memory
grows by well under the issue's 1 KB a frame."""
import json
import tracemalloc

import numpy as np
import pytest

from kfeditor.cli import main
from kfeditor.core.curves.path import MotionPath
from kfeditor.core.defaults import DEFAULT_PATH_POINTS, DEMO_SPEED_POINTS
from kfeditor.core.scene import model as scene_module
from kfeditor.core.scene.model import Scene, load_scene
from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.export import lottie as L
from tests.tolerances import EXPORT_FRAMES_DEG, POSITION_TIGHT, ROUND_OFF

CUSP = [[0, 0], [10, 0], [0, 0], [10, 0], [0, 0]]
EASE_IN_OUT = [[-0.2, 1.0], [0.0, 0.0], [1.0, 1.0], [1.2, 0.0]]


def _pinned_doc(frames: int = 97) -> dict:
    """The demo scene with keyframe 3 pinned to speed point 3 (docs/scene-format.md)."""
    return {"format": "kfeditor-scene", "version": 1,
            "path": {"alpha": 0.0, "points": [[-380.0, -120.0], [-300.0, -150.0], [-150.0, 60.0],
                                              [0.0, -40.0], [140.0, 120.0], [300.0, 20.0],
                                              [360.0, -140.0]]},
            "speed": {"points": [[-0.3, 0.0], [0.0, 0.0], [0.35, 0.3], [0.65, 0.7], [1.0, 1.0], [1.3, 1.0]],
                      "pins": [{"keyframe": 3, "point": 3}]},
            "animation": {"frames": frames, "fps": 60.0, "loop": "loop"}}


def _scenes(tmp_path):
    pinned = tmp_path / "pinned.json"
    pinned.write_text(json.dumps(_pinned_doc()))
    return {
        "demo": Scene(MotionPath(DEFAULT_PATH_POINTS, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=48, fps=24.0),
        "ease": Scene(MotionPath(DEFAULT_PATH_POINTS, 0.5), SpeedCurve(EASE_IN_OUT), frames=33, fps=30.0),
        "cusp": Scene(MotionPath(CUSP, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=20, fps=24.0),
        "two-frames": Scene(MotionPath(DEFAULT_PATH_POINTS, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=2),
        "one-keyframe": Scene(MotionPath([[5.0, 5.0]] * 3, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=10),
        "empty": Scene(MotionPath(), frames=5),
        "pinned": load_scene(str(pinned)),
    }


@pytest.mark.parametrize("motion", L.MOTIONS)
@pytest.mark.parametrize("orient", [False, True])
def test_streamed_text_is_the_plain_documents_json(tmp_path, motion, orient):
    for name, sc in _scenes(tmp_path).items():
        compact, fit_c = L.build_lottie(sc, orient=orient, motion=motion, compact=True)
        plain, fit_p = L.build_lottie(sc, orient=orient, motion=motion)
        assert fit_c == fit_p
        want = json.dumps(plain, separators=(",", ":"), allow_nan=False)
        assert "".join(L.document_chunks(compact)) == want, name
        assert "".join(L.document_chunks(plain)) == want, name
        assert L.plain_document(compact) == plain, name


def test_compact_document_keeps_arrays_not_dicts():
    sc = Scene(MotionPath(DEFAULT_PATH_POINTS, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=50)
    doc, _ = L.build_lottie(sc, orient=True, compact=True)
    ks = doc["layers"][0]["ks"]
    for prop, width in ((ks["p"], 2), (ks["r"], 1)):
        keys = prop["k"]
        assert isinstance(keys, L.FrameKeys) and len(keys) == 50
        assert keys.values.shape == (50, width) and keys.values.dtype == np.float64


@pytest.mark.parametrize("block", [1, 3, 4096])
def test_frame_key_chunks_in_any_block_size(block):
    v = np.array([[0.1, -0.0, 3.0], [1e-300, 2.5e17, -7.25], [1.0 / 3.0, 2.0, 0.0], [4.0, 5.0, 6.0]])
    keys = L.FrameKeys(v[:, :2], pad=1)
    text = "".join(keys.chunks(block))
    assert text == json.dumps(keys.key_dicts(), separators=(",", ":"))
    back = json.loads(text)
    assert [k["s"] for k in back] == [[x, y, 0.0] for x, y in v[:, :2].tolist()]
    assert "i" not in back[-1] and all("o" in k for k in back[:-1])


def test_frame_keys_refuse_non_finite_values():
    with pytest.raises(ValueError, match="not JSON compliant"):
        L.FrameKeys(np.array([[0.0], [np.inf]]))


def test_evaluator_reads_frame_keys_as_it_reads_the_dicts():
    rng = np.random.default_rng(3)
    keys = L.FrameKeys(rng.normal(size=(40, 2)) * 100.0, pad=1)
    compact = {"a": 1, "k": keys}
    plain = {"a": 1, "k": keys.key_dicts()}
    # between frames, outside the keys, and at frames
    f = np.concatenate([[-3.0, -0.25, 0.0, 39.0, 39.5, 50.0], rng.uniform(0, 39, 200), np.arange(40.0)])
    got, got_tan = L.evaluate_property(compact, f, tangents=True)
    want, want_tan = L.evaluate_property(plain, f, tangents=True)
    assert np.array_equal(got, want)
    assert np.array_equal(got_tan, want_tan, equal_nan=True)
    rot = L.FrameKeys(rng.normal(size=(40, 1)) * 90.0)
    assert np.array_equal(L.evaluate_property({"a": 1, "k": rot}, f),
                          L.evaluate_property({"a": 1, "k": rot.key_dicts()}, f))


def test_report_from_arrays_equals_report_from_dicts(tmp_path):
    for name, sc in _scenes(tmp_path).items():
        for orient in (False, True):
            compact, fit = L.build_lottie(sc, orient=orient, compact=True)
            plain, _ = L.build_lottie(sc, orient=orient)
            one = L.deviation_report(compact, fit, sc, orient)
            assert one == L.deviation_report(plain, fit, sc, orient), name
            assert one == L.deviation_report(compact, fit, sc, orient, chunk=7), name


def test_pinned_scene_exports_the_dump_positions(tmp_path, capsys):
    scene = tmp_path / "pinned.json"
    scene.write_text(json.dumps(_pinned_doc()))
    out, rep, trace = tmp_path / "anim.json", tmp_path / "rep.json", tmp_path / "trace.json"
    assert main(["export", str(scene), "-o", str(out), "--orient", "--report", str(rep)]) == 0
    assert main(["dump", str(scene), "-o", str(trace)]) == 0
    doc, r, tr = json.loads(out.read_text()), json.loads(rep.read_text()), json.loads(trace.read_text())["objects"][0]
    f = r["fit"]
    fit = L.Fit(f["width"], f["height"], f["scale"], f["center"][0], f["center"][1])
    keys = doc["layers"][0]["ks"]["p"]["k"]
    assert [k["t"] for k in keys] == list(range(97))
    got = fit.to_scene(np.array([k["s"][:2] for k in keys]))
    want = np.array([[fr["x"], fr["y"]] for fr in tr["frames"]])
    assert np.max(np.linalg.norm(got - want, axis=1)) < POSITION_TIGHT * r["path_length"]
    # the pin holds (keyframe 3, the third interpolated one, at speed point 3's time)
    assert tr["keyframe_times"][2] == pytest.approx(0.65, abs=ROUND_OFF)
    assert r["max_deviation"] < POSITION_TIGHT * r["path_length"] and r["max_angle_deviation_deg"] < EXPORT_FRAMES_DEG


def _export_peak(tmp_path, frames: int, monkeypatch) -> int:
    """Peak traced bytes of ``export --orient --report`` once the scene is
    read (the reader's read buffer, up to the 64 MiB file limit, is a fixed
    cost that would hide everything else from a peak)."""
    sc = Scene(MotionPath(DEFAULT_PATH_POINTS, 0.0), SpeedCurve(DEMO_SPEED_POINTS), frames=frames, fps=60.0)
    scene = tmp_path / f"s{frames}.json"
    sc.save(str(scene))
    out, rep = tmp_path / f"a{frames}.json", tmp_path / f"r{frames}.json"
    real_load = scene_module.load_scene

    def load_then_reset(*args, **kwargs):
        loaded = real_load(*args, **kwargs)
        tracemalloc.reset_peak()
        return loaded

    monkeypatch.setattr(scene_module, "load_scene", load_then_reset)
    tracemalloc.start()
    try:
        assert main(["export", str(scene), "-o", str(out), "--orient", "--report", str(rep)]) == 0
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
        monkeypatch.setattr(scene_module, "load_scene", real_load)
    assert json.loads(rep.read_text())["keyframes"] == 2 * frames
    return peak


def test_export_memory_per_frame_is_bounded(tmp_path, capsys, monkeypatch):
    """Peak traced memory of the whole `export --orient` (build, report,
    write) at two frame counts, both past the sampling block so fixed-size
    buffers cancel: the growth is the per-frame cost (~32 B today: the
    position and angle arrays; ~1.3 KB with a dict per key).  The bound is
    a quarter of the issue's 1 KB and several times what is measured."""
    _export_peak(tmp_path, 3_000, monkeypatch)     # imports and caches outside the measurement
    small, large = 20_000, 80_000
    per_frame = ((_export_peak(tmp_path, large, monkeypatch) - _export_peak(tmp_path, small, monkeypatch))
                 / (large - small))
    assert per_frame < 256, f"{per_frame:.0f} bytes a frame"


def test_bezier_keys_stay_arrays_and_write_the_same_json():
    """Issue 17, item 2: ``--motion bezier`` keys are a BezierKeys array
    (about 100 bytes a key, not ~1.6 KB of dicts); its JSON, streamed, is
    the plain document's byte for byte, and the report reads the same keys."""
    rng = np.random.default_rng(5)
    pts = np.cumsum(rng.normal(0, 20, (300, 2)), 0)
    for orient in (False, True):
        scene = Scene(MotionPath(pts, 0.5), frames=90)
        compact, fit = L.build_lottie(scene, motion="bezier", orient=orient, compact=True)
        plain, _ = L.build_lottie(scene, motion="bezier", orient=orient)
        keys = compact["layers"][0]["ks"]["p"]["k"]
        assert isinstance(keys, L.BezierKeys) and len(keys) == len(plain["layers"][0]["ks"]["p"]["k"])
        assert "".join(L.document_chunks(compact)) == json.dumps(plain, separators=(",", ":"), allow_nan=False)
        assert L.deviation_report(compact, fit, scene, orient) == L.deviation_report(plain, fit, scene, orient)
        assert keys.values.nbytes / len(keys) <= 100


def _png(path, w: int = 40, h: int = 20):
    from PIL import Image
    a = np.zeros((h, w, 4), dtype=np.uint8)
    a[..., 0], a[..., 3] = 200, 255
    Image.fromarray(a, "RGBA").save(path)


def _staggered_scene(frames: int) -> Scene:
    """Objects with spans (hold keys at frame 0 and from t_out on), turning
    sprites (an arrow with an offset, an image, a triangle turned upside
    down, a square that never turns), a hidden one, an empty path, one that
    stands still: every key builder of ``--motion bezier``."""
    from kfeditor.core.scene.look import Orient, Sprite
    from kfeditor.core.scene.model import SceneObject
    rng = np.random.default_rng(11)
    walk = np.cumsum(rng.normal(0, 30, (80, 2)), 0)
    objs = [
        SceneObject("ball", MotionPath([[-200, 0], [-150, 0], [0, 120], [150, 0], [200, 0]], 0.5),
                    SpeedCurve(EASE_IN_OUT), span=(0.1, 0.6)),
        SceneObject("ghost", MotionPath([[900, 900], [950, 900], [1000, 950]]), visible=False),
        SceneObject("walker", MotionPath(walk, 0.5), SpeedCurve(DEMO_SPEED_POINTS), span=(0.35, 0.95)),
        SceneObject("nothing", MotionPath()),
        SceneObject("still", MotionPath([[0, -200], [10, -200], [20, -200]])),
        SceneObject("loop", MotionPath([[0, 0], [100, 0], [100, 100], [0, 100], [0, 0], [100, 0]], 0.5),
                    span=(0.0, 0.7)),
        SceneObject("late", MotionPath(walk[:40] * 0.5, 0.0), span=(0.5, 1.0)),
        SceneObject("plain", MotionPath(walk[40:] * 0.7, 0.5)),
    ]
    objs[0].sprite, objs[0].orient = Sprite("arrow", size=30.0), Orient(True, True, 15.0)
    objs[2].sprite = Sprite("image", image="logo.png", anchor=(0.25, 1.0), size=20.0)
    objs[5].sprite, objs[5].orient = Sprite("triangle", color=(0.8, 0.1, 0.3)), Orient(True, False, -30.0)
    objs[6].sprite, objs[6].orient = Sprite("square"), Orient(False, True, 10.0)
    return Scene(objects=objs, frames=frames, fps=20.0)


@pytest.mark.parametrize("frames", [40, 500])
@pytest.mark.parametrize("orient", [False, True])
@pytest.mark.parametrize("shape", ["teapot", "dot"])
def test_bezier_keys_of_objects_with_spans_and_sprites_write_the_same_json(tmp_path, frames, orient, shape):
    """The same for scene version 2: several objects moving during their
    spans (hold keys before and after), each turning by its sprite's
    orientation or ``--orient`` (rotation keys at the position keys and
    between, mirroring's scale hold keys), an image sprite: every key list
    of the layers stays an array (``BezierKeys`` for the position,
    ``TimedKeys`` for rotation and scale) and the text is the plain
    document's byte for byte."""
    _png(tmp_path / "logo.png")
    sc = _staggered_scene(frames)
    compact, fit = L.build_lottie(sc, motion="bezier", orient=orient, shape=shape, compact=True,
                                  base_dir=str(tmp_path))
    plain, fit_p = L.build_lottie(sc, motion="bezier", orient=orient, shape=shape, base_dir=str(tmp_path))
    assert fit == fit_p
    assert "".join(L.document_chunks(compact)) == json.dumps(plain, separators=(",", ":"), allow_nan=False)
    assert L.plain_document(compact) == plain
    assert L.deviation_report(compact, fit, sc, orient) == L.deviation_report(plain, fit, sc, orient)
    assert L.deviation_report(compact, fit, sc, orient, chunk=7) == L.deviation_report(plain, fit, sc, orient)
    kinds = {"p": set(), "r": set(), "s": set()}
    for lay, lay_p in zip(compact["layers"], plain["layers"]):
        for prop in kinds:
            keys, keys_p = lay["ks"][prop]["k"], lay_p["ks"][prop]["k"]
            if lay["ks"][prop]["a"]:
                assert not isinstance(keys, list) and len(keys) == len(keys_p), (lay["nm"], prop)
                kinds[prop].add(type(keys).__name__)
    # every kind of key list was written, and kept as arrays
    assert kinds == {"p": {"BezierKeys"}, "r": {"TimedKeys"}, "s": {"TimedKeys"}}
    by_name = {lay["nm"]: lay for lay in plain["layers"]}
    ball = by_name["ball"]["ks"]["p"]["k"]          # span [0.1, 0.6]: hold keys at 0 and from 0.6 on
    assert ball[0] == {"t": 0.0, "s": ball[1]["s"], "h": 1} and ball[-2]["h"] == 1
    assert ball[1]["t"] == pytest.approx(0.1 * (frames - 1)) and ball[-2]["t"] == pytest.approx(0.6 * (frames - 1))
    assert ball[-1] == {"t": float(frames - 1), "s": ball[-2]["s"]}


@pytest.mark.parametrize("block", [1, 2, 5, 4096])
def test_timed_keys_write_and_replay_as_their_dicts(block):
    rng = np.random.default_rng(2)
    t = np.cumsum(rng.uniform(0.01, 3.0, 12))
    values = rng.normal(size=(12, 1)) * 1e3
    values[3] = -0.0
    hold = rng.uniform(size=12) < 0.4
    hold[-1] = True                                    # the last key never holds
    keys = L.TimedKeys(t, values, hold)
    dicts = keys.key_dicts()
    assert "".join(keys.chunks(block)) == json.dumps(dicts, separators=(",", ":"))
    assert list(dicts[-1]) == ["t", "s"]
    assert all(("h" in d) == bool(h) and ("i" in d) != bool(h) for d, h in zip(dicts[:-1], hold[:-1]))
    f = np.concatenate([[-1.0, t[0], t[-1], t[-1] + 2.0], rng.uniform(t[0], t[-1], 300)])
    assert np.array_equal(L.evaluate_property({"a": 1, "k": keys}, f),
                          L.evaluate_property({"a": 1, "k": dicts}, f))
    with pytest.raises(ValueError, match="not JSON compliant"):
        L.TimedKeys([0.0, 1.0], [[0.0], [np.nan]])
