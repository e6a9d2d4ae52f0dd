"""Issue 16 item 6: frame dots are drawn over the path and under the keyframes."""
import numpy as np

from kfeditor.render import style


def test_dots_are_over_the_path_and_under_the_keyframes(gl):
    """A keyframe's centre looks the same with and without frame dots (the
    teapot is over them); a dot away from the keyframes is drawn over the path."""
    from kfeditor.core.scene.model import Scene
    from kfeditor.render import headless
    from kfeditor.render.timing_marks import TimingOptions
    scene = Scene.default()
    scene.frames = 30
    view = headless.fit_view(scene, 480, 320)
    plain = headless.render_frame(scene, 480, 320, time=None, view=view).astype(int)
    dotted = headless.render_frame(scene, 480, 320, time=None, view=view,
                                   timing=TimingOptions(frame_dots=True)).astype(int)
    P = scene.path.points
    S = view.world_to_screen(P[2:-2])                   # interior keyframes (not the first and last)
    for x, y in np.round(S).astype(int):
        assert np.abs(dotted[y - 2:y + 3, x - 2:x + 3] - plain[y - 2:y + 3, x - 2:x + 3]).max() <= 2
    t = scene.frame_times()
    mid = scene.sample(t[[7, 12, 19]])                  # frames between keyframes, on the path
    colour = np.array(style.FRAME_DOT_COLOR[:3]) * 255
    near = 0
    for x, y in np.round(view.world_to_screen(mid)).astype(int):
        if np.min(np.hypot(*(S - (x, y)).T)) > 25:
            near += 1
            assert np.abs(dotted[y, x, :3] - colour).max() < 40, (x, y, dotted[y, x])
    assert near >= 1
