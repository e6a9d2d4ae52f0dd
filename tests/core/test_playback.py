"""The playback clock: whole frames at fps, loop modes, scrubbing."""
import pytest

from kfeditor.core.scene.playback import Playback, Timeline


def frames_seen(pb, n):
    out = []
    for _ in range(n):
        pb.step(1)
        out.append(pb.frame)
    return out


def test_time_of_frame_k_is_k_over_n_minus_1():
    pb = Playback(Timeline(frames=5))
    for k in range(5):
        pb.seek_frame(k)
        assert pb.time == k / 4


def test_loop_wraps_to_zero():
    pb = Playback(Timeline(frames=4, loop="loop"))
    assert frames_seen(pb, 6) == [1, 2, 3, 0, 1, 2]


def test_pingpong_bounces_without_repeating_the_ends():
    pb = Playback(Timeline(frames=4, loop="pingpong"))
    assert frames_seen(pb, 8) == [1, 2, 3, 2, 1, 0, 1, 2]


def test_pingpong_two_frames():
    pb = Playback(Timeline(frames=2, loop="pingpong"))
    assert frames_seen(pb, 4) == [1, 0, 1, 0]


def test_once_stops_on_the_last_frame_and_play_restarts():
    pb = Playback(Timeline(frames=4, loop="once"))
    pb.play()
    assert pb.advance(10 / 60) == 3          # only 3 frames remain
    assert pb.frame == 3 and not pb.playing and pb.at_end
    pb.play()
    assert pb.frame == 0 and pb.playing


def test_advance_steps_whole_frames_and_keeps_the_remainder():
    pb = Playback(Timeline(frames=100, fps=10))
    assert pb.advance(0.5) == 0               # not playing: nothing happens
    pb.play()
    assert pb.advance(0.05) == 0              # half a frame
    assert pb.advance(0.05) == 1              # the half adds up
    assert pb.advance(0.25) == 2              # 2.5 frames: 2 now, 0.5 kept
    assert pb.advance(0.05) == 1
    assert pb.frame == 4


def test_advance_at_60fps_over_one_second_of_16ms_frames():
    pb = Playback(Timeline(frames=1000, fps=60))
    pb.play()
    stepped = sum(pb.advance(1 / 60) for _ in range(60))
    assert stepped == 60 and pb.frame == 60


def test_a_stall_does_not_jump_far():
    pb = Playback(Timeline(frames=1000, fps=60), max_catch_up=0.25)
    pb.play()
    assert pb.advance(10.0) <= 16


def test_pause_stop_toggle():
    pb = Playback(Timeline(frames=10, fps=10))
    pb.toggle()
    assert pb.playing
    pb.advance(0.35)
    assert pb.frame == 3
    pb.toggle()
    assert not pb.playing
    assert pb.advance(1.0) == 0 and pb.frame == 3
    pb.stop()
    assert pb.frame == 0 and not pb.playing and pb.time == 0.0


def test_scrub_is_continuous_and_play_continues_from_nearest_frame():
    pb = Playback(Timeline(frames=11, fps=10))
    pb.scrub(0.437)
    assert pb.time == pytest.approx(0.437) and pb.scrubbing
    pb.scrub(2.0)
    assert pb.time == 1.0
    pb.scrub(-1)
    assert pb.time == 0.0
    pb.scrub(0.437)
    pb.play()
    assert not pb.scrubbing and pb.frame == 4
    pb.advance(0.1)
    assert pb.frame == 5


def test_changing_frames_keeps_the_time():
    timeline = Timeline(frames=11)
    pb = Playback(timeline)
    pb.seek_frame(5)                          # t = 0.5
    timeline.frames = 101                     # the clock reads the timeline: no copy to re-sync
    assert pb.frame == 50 and pb.time == 0.5
    timeline.frames = 2
    assert pb.frame in (0, 1)


def test_fewer_frames_is_faster_motion():
    slow, fast = Playback(Timeline(frames=121, fps=60)), Playback(Timeline(frames=31, fps=60))
    for pb in (slow, fast):
        pb.play()
        pb.advance(0.25)
    assert fast.time > slow.time


def test_step_backwards():
    pb = Playback(Timeline(frames=5, loop="loop"))
    pb.step(-1)
    assert pb.frame == 4
    pb = Playback(Timeline(frames=5, loop="once"))
    pb.step(-3)
    assert pb.frame == 0


@pytest.mark.parametrize("bad", [dict(frames=1), dict(fps=0), dict(fps=float("nan")), dict(loop="bounce")])
def test_rejects_bad_settings(bad):
    with pytest.raises(ValueError):
        Playback(Timeline(**bad))


def test_the_clock_reads_the_scene_it_plays():
    from kfeditor.core.scene.model import Scene
    scene = Scene.default()
    scene.frames, scene.fps, scene.loop = 5, 10.0, "once"
    pb = Playback(scene)
    pb.play()
    assert pb.advance(0.2) == 2 and pb.frame == 2
    assert pb.advance(0.35) == 2 and pb.at_end and not pb.playing   # once: stops on frame 4
    scene.loop = "loop"                        # an edit of the scene, seen by the next step
    pb.play()
    assert pb.advance(0.1) == 1 and pb.frame == 0
    scene.fps = 20.0
    assert pb.advance(0.1) == 2 and pb.frame == 2
    scene.frames = 9                           # same time (0.5), nearest frame of the new count
    assert pb.frame == 4 and pb.time == 0.5


def test_pingpong_direction_is_forward_again_after_another_mode():
    timeline = Timeline(frames=4, loop="pingpong")
    pb = Playback(timeline)
    assert frames_seen(pb, 4) == [1, 2, 3, 2] and pb.direction == -1
    timeline.loop = "loop"
    assert frames_seen(pb, 2) == [3, 0] and pb.direction == 1
