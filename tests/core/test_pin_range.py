"""Where a pin could hold (issue 15 item 10), and refusals said once (item 7)."""
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.edits import EditResult
from kfeditor.core.scene.model import Scene


def demo48() -> Scene:
    s = Scene.default()
    s.frames = 48
    return s


def test_pin_frame_range_is_exactly_the_frames_that_hold():
    s = demo48()
    span = te.pin_frame_range(s, 3)
    assert span is not None
    lo, hi = span
    assert 1 <= lo < hi <= 46
    holds = [k for k in range(1, 47) if te.pin_holds_at(s, 3, k / 47)]
    assert holds == list(range(lo, hi + 1))
    assert not te.pin_holds_at(s, 3, 40 / 47)            # the frame 40 is outside
    assert s.pins == ()                                    # trials leave the scene alone


def test_pin_time_range_ends_hold_and_just_beyond_do_not():
    s = demo48()
    lo, hi = te.pin_time_range(s, 3)
    assert te.pin_holds_at(s, 3, lo) and te.pin_holds_at(s, 3, hi)
    assert not te.pin_holds_at(s, 3, lo - 1e-6) and not te.pin_holds_at(s, 3, hi + 1e-6)


def test_no_range_for_the_fixed_keyframes():
    s = demo48()
    assert te.pin_frame_range(s, 1) is None and te.pin_time_range(s, 5) is None


def test_why_is_said_once():
    s = demo48()
    r = te.pin_at_time(s, 3, 40 / 47)
    assert not r and r.reason.count("cannot pin") == 1 and "insert refused" in r.reason
    assert r.why.startswith("the curve from") and "refused" not in r.why and "cannot" not in r.why
    assert EditResult.refused("move refused: x").why == "x"
    assert EditResult.refused("cannot pin: cannot pin keyframe 3 at t = 0.5: insert refused: y").why == "y"
