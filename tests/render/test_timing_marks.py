"""Timing marks (issue 9 items 3-4): thinning rules, caching, the label
text, and that a keyframe drag with frame dots on (a partial redraw of the
multisampled layer, dots and sprites re-composited) gives the same picture
as a full redraw."""
import numpy as np
import pytest

from kfeditor.core.scene.model import Scene
from kfeditor.core.view import Ortho2D
from kfeditor.render.timing_marks import (
    TimingMarks,
    TimingOptions,
    dot_step,
    ghost_step,
    nice_step,
    ordinal,
    step_times,
)
from kfeditor.ui.timing_overlay import arrival_labels, arrival_text, frame_text


def wavy(n, frames=120):
    t = np.linspace(0, 6 * np.pi, n + 2)
    pts = np.stack([np.linspace(-300, 300, n + 2), 120 * np.sin(t)], axis=1)
    s = Scene.default()
    s.path.set_points(pts)
    s.frames = frames
    return s


def test_nice_steps_and_ordinals():
    assert [nice_step(k) for k in (0.3, 1, 1.01, 2, 2.5, 7, 10, 11, 49, 51, 4999)] == \
        [1, 1, 2, 2, 5, 10, 10, 20, 50, 100, 5000]
    assert [ordinal(k) for k in (1, 2, 3, 4, 11, 12, 13, 21, 22, 50, 101, 112)] == \
        ["1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "50th", "101st", "112th"]


@pytest.mark.parametrize("frames", [2, 120, 1000, 10_000, 123_457, 10_000_000])
@pytest.mark.parametrize("path_px", [37.0, 900.0, 5000.0])
def test_dot_count_never_exceeds_one_per_two_pixels(frames, path_px):
    k = dot_step(frames, path_px)
    count = len(step_times(frames, k))
    assert count <= max(path_px / 2.0, 1.0) + 1
    if k > 1:                                   # thinned, but by less than the next nice step would
        assert count >= path_px / 2.0 / 5.0 - 1
    else:
        assert frames <= path_px / 2.0


def test_step_times_equal_frame_times_slice():
    s = wavy(5, frames=1001)
    assert np.array_equal(step_times(1001, 7), s.frame_times()[::7])


def test_ghost_step_caps_the_count():
    assert ghost_step(120, 10) == 10
    for frames, step in ((10_000, 10), (10_000_000, 3), (1001, 1)):
        g = ghost_step(frames, step)
        assert g % step == 0 and len(range(0, frames, g)) <= 100


def test_marks_are_cached_per_revision_and_step():
    s = wavy(8, frames=10_000_000)
    m = TimingMarks()
    v = Ortho2D(800, 600)
    opt = TimingOptions(frame_dots=True, ghosts=True)
    key = m.path_key(s, v, opt)
    ov = m.path_overlay(s, key)
    assert 1 < len(ov.dots) <= s.path_length / 2 + 1 and len(ov.ghost_xy) <= 100
    n = m.evaluations
    assert m.path_overlay(s, m.path_key(s, v, opt)).dots.shape == ov.dots.shape and m.evaluations == n
    s.path.move(3, s.path.points[3] + (5.0, 0.0))
    m.path_overlay(s, m.path_key(s, v, opt))
    assert m.evaluations > n                      # an edit: sampled again
    np.testing.assert_allclose(ov.dots[1], wavy(8, 10_000_000).sample([ov.dot_step / (10_000_000 - 1)])[0])


def test_label_text():
    assert frame_text(40 / 119, 120) == "f40"
    assert frame_text(40.5 / 119, 120) == "f40.5"
    assert frame_text(40.0000001 / 119, 120) == "f40"
    assert arrival_text(40 / 119, 120, 60.0) == "f40 · 0.67 s"
    assert arrival_text(1.0, 10_000_000, 1000.0) == "f9999999 · 10000.00 s"


def test_labels_hidden_when_crowded():
    s = wavy(5)
    m = TimingMarks()
    kt = m.keyframes(s)
    v = Ortho2D(800, 600)
    v.fit_points(s.path.points, margin_px=40)
    labels = arrival_labels(kt, s.path.points, v, s.frames, s.fps)
    assert [lab.index for lab in labels] == list(range(1, 6))
    assert [lab.text for lab in labels] == [arrival_text(t, 120, s.fps) for t in s.keyframe_times()]
    v.scale = v.scale / 50                        # zoomed far out: all within 12 px of each other
    assert arrival_labels(kt, s.path.points, v, s.frames, s.fps) == []
    big = wavy(300)
    v2 = Ortho2D(20000, 20000)
    v2.fit_points(big.path.points, margin_px=40)
    assert arrival_labels(m.keyframes(big), big.path.points, v2, 120, 60.0) == []    # > 200 on screen


def test_drag_with_dots_matches_a_full_redraw(gl):
    from kfeditor.render import headless
    from kfeditor.render.renderer import CanvasRenderer
    s = wavy(40, frames=600)
    s.pins = [(10, 2)] if s.speed.n_points > 4 else ()
    view = headless.fit_view(s, 400, 300)
    r = CanvasRenderer(kind="path")
    r.timing = TimingOptions(frame_dots=True, pins=True)
    r.render(s, view, 400, 300, time=0.37)
    partial0 = r.partial_layer_count
    for _ in range(3):
        s.path.move(20, s.path.points[20] + (3.0, -2.0))
        r.render(s, view, 400, 300, time=0.37)
    assert r.partial_layer_count == partial0 + 3       # the multisampled layer was patched, not redrawn
    got = r.read_pixels()
    fresh = CanvasRenderer(kind="path")
    fresh.timing = TimingOptions(frame_dots=True, pins=True)
    fresh.render(s, view, 400, 300, time=0.37)
    want = fresh.read_pixels()
    d = np.abs(got.astype(int) - want.astype(int)).max(axis=2)
    assert (d > 8).mean() < 1e-3, (d > 8).sum()
    assert r.timing_stats["dots"] == fresh.timing_stats["dots"] > 100
    for x in (r, fresh):
        x.release()


def test_marks_alone_changing_leave_the_multisampled_picture_as_it_is(gl):
    # A speed-curve edit moves the path canvas's frame dots and nothing else
    # on it; a path edit moves the speed canvas's keyframe guides and nothing
    # else there.  Neither redraws the multisampled picture (no curve strip
    # drawn again), and both equal a fresh render.
    from kfeditor.core.view import Ortho2D
    from kfeditor.render import headless
    from kfeditor.render.renderer import CanvasRenderer
    s = wavy(40, frames=600)
    cases = (("path", headless.fit_view(s, 400, 300), TimingOptions(frame_dots=True),
              lambda: s.speed.move(2, s.speed.points[2] + (0.0, 0.01))),
             ("speed", Ortho2D(400, 300, center=(0.5, 0.5), scale=(300, 220)), TimingOptions(guides=True),
              lambda: s.path.move(20, s.path.points[20] + (3.0, -2.0))))
    for kind, view, opt, edit in cases:
        r = CanvasRenderer(kind=kind)
        r.timing = opt
        r.render(s, view, 400, 300, time=0.37)
        strips = []
        r._draw_strips = lambda *a, _f=r._draw_strips, _seen=strips: (_seen.append(1), _f(*a))
        partial0, layers0 = r.partial_layer_count, r.layer_count
        for _ in range(3):
            assert edit().ok
            r.render(s, view, 400, 300, time=0.37)
        assert r.layer_count == layers0 + 3 and r.partial_layer_count == partial0 + 3 and not strips, kind
        fresh = CanvasRenderer(kind=kind)
        fresh.timing = opt
        fresh.render(s, view, 400, 300, time=0.37)
        assert np.array_equal(r.read_pixels(), fresh.read_pixels()), kind
        for x in (r, fresh):
            x.release()
