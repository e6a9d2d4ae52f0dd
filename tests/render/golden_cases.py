"""The scenes, sizes and times of the golden-image tests, shared by
tests/render/test_goldens.py and tools/update_goldens.py (which regenerates
tests/goldens/*.png on purpose; the tests never write goldens)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "assets" / "scenes"
GOLDENS = ROOT / "tests" / "goldens"

# Speed curves, one of each kind (all valid per SPEC section 1).
LINEAR = [[-0.25, -0.25], [0.0, 0.0], [1.0, 1.0], [1.25, 1.25]]
EASE_IN_OUT = [[-0.2, 1.0], [0.0, 0.0], [1.0, 1.0], [1.2, 0.0]]
DEMO = [[-0.3, 0.0], [0.0, 0.0], [0.35, 0.3], [0.65, 0.7], [1.0, 1.0], [1.3, 1.0]]
EASE_IN = [[-0.3, 0.0], [0.0, 0.0], [1.0, 1.0], [1.3, 1.9]]
EASE_OUT = [[-0.3, -0.9], [0.0, 0.0], [1.0, 1.0], [1.3, 1.0]]
SLOW_MIDDLE = [[-0.3, -0.45], [0.0, 0.0], [0.4, 0.45], [0.6, 0.55], [1.0, 1.0], [1.3, 1.45]]
SPEED_CURVES = {"linear": LINEAR, "ease_in_out": EASE_IN_OUT, "demo": DEMO, "ease_in": EASE_IN,
                "ease_out": EASE_OUT, "slow_middle": SLOW_MIDDLE}


def _scene_file(name):
    from kfeditor.core.scene.model import load_scene
    return load_scene(str(SCENES / f"{name}.json"))


def _thousand():
    from kfeditor.core.scene.model import Scene
    k = np.arange(1002, dtype=np.float64)
    a = k / 1001 * 6 * np.pi
    r = 40 + 0.25 * k
    scene = Scene.default()
    scene.path.set_points(np.stack([r * np.cos(a), r * np.sin(a)], axis=1))
    return scene


def _many():
    """Three staggered objects, a hidden fourth far away (left out of the
    fit), drawn at a time when each is somewhere else along its span."""
    from kfeditor.core.curves.path import MotionPath as Path
    from kfeditor.core.scene.model import SceneObject
    scene = _scene_file("three-dots")
    far = SceneObject("far", Path([[5000, 5000], [5100, 5000], [5200, 5100], [5300, 5000]]), visible=False)
    scene.add_object(far)
    return scene


def _with_speed(scene, points):
    result = scene.speed.set_points(points)
    assert result.ok, result.reason          # a refused curve would silently test the old one
    return scene


def path_cases():
    """``name -> (scene factory, (w, h), time or None)`` for path renders."""
    return {
        "path_empty": (lambda: _scene_file("empty"), (320, 240), 0.0),
        "path_one_keyframe": (lambda: _scene_file("one-keyframe"), (320, 240), 0.5),
        "path_demo_t0": (lambda: _scene_file("demo"), (480, 320), 0.0),
        "path_demo_t04": (lambda: _scene_file("demo"), (480, 320), 0.4),
        "path_loop": (lambda: _scene_file("loop"), (480, 320), 0.55),
        "path_cusp": (lambda: _scene_file("cusp"), (320, 240), 0.45),
        "path_ease_in_out": (lambda: _scene_file("ease-in-out"), (480, 320), 0.25),
        "path_1000_keyframes": (_thousand, (480, 480), 0.3),
        "path_three_objects": (_many, (480, 320), 0.45),
        "path_no_objects": (lambda: _objects([]), (320, 240), 0.5),
        # Same path and time, different speed curves: the blue teapot moves.
        **{f"path_speed_{k}": (lambda v=v: _with_speed(_scene_file("demo"), v), (320, 240), 0.3)
           for k, v in SPEED_CURVES.items()},
    }


def _objects(objs):
    from kfeditor.core.scene.model import Scene
    return Scene(objects=objs)


def _frames(scene, n):
    scene.frames = n
    return scene


def _pinned_demo(frames=120):
    scene = _scene_file("demo")
    scene.frames = frames
    scene.pins = [(2, 2)]               # keyframe 2 arrives at speed point 2's time
    return scene


def timing_cases():
    """``name -> (canvas kind, scene factory, (w, h), time, TimingOptions kwargs)``:
    the timing marks of issue 9 (frame dots, thinning, ghosts, pins, guides)."""
    return {
        "timing_frame_dots": ("path", lambda: _frames(_scene_file("demo"), 48), (480, 320), 0.4, {"frame_dots": True}),
        "timing_dots_10m_frames": ("path", lambda: _pinned_demo(10_000_000), (480, 320), 0.4,
                                   {"frame_dots": True}),
        "timing_ghosts": ("path", lambda: _scene_file("demo"), (480, 320), 0.62, {"ghosts": True, "ghost_step": 10}),
        "timing_pinned_path": ("path", _pinned_demo, (480, 320), 0.62, {"frame_dots": True, "pins": True}),
        "timing_speed_guides": ("speed", _pinned_demo, (400, 260), 0.3, {"guides": True, "pins": True}),
    }


def hidpi_cases():
    """``name -> (canvas kind, scene factory, 1x (w, h), time, TimingOptions kwargs)``:
    issue 16 item 7, both canvases at content scale 2 (twice the pixels,
    every marker and line twice as large, the same view): they must look
    like the 1x picture, only sharper (tests/render/test_hidpi.py)."""
    return {
        "hidpi_path_pinned": ("path", _pinned_demo, (480, 320), 0.4, {"frame_dots": True, "pins": True}),
        "hidpi_speed_pinned": ("speed", _pinned_demo, (400, 260), 0.3, {"guides": True, "pins": True}),
    }


def hidpi_view(kind, scene, w, h, px):
    """The view of the 1x ``w x h`` picture, ``px`` times the pixels."""
    from kfeditor.core.view import Ortho2D
    from kfeditor.render import headless
    v = headless.fit_view(scene, w, h) if kind == "path" else speed_view(w, h)
    return Ortho2D(w * px, h * px, v.center, v.scale * px)


def render_hidpi(name, px=2.0, sizes=None):
    """Case ``name`` of ``hidpi_cases`` at content scale ``px`` (``sizes``: the
    renderer's own scale, default ``px``): ``(H, W, 4)`` uint8."""
    from kfeditor.render import headless
    from kfeditor.render.renderer import CanvasRenderer
    from kfeditor.render.timing_marks import TimingOptions
    kind, factory, (w, h), t, opts = hidpi_cases()[name]
    headless._renderer()                 # the shared context, made current
    key = ("hidpi", kind)
    if key not in _speed:
        _speed[key] = CanvasRenderer(kind=kind, px_scale=px)
    r = _speed[key]
    r.px_scale = px if sizes is None else sizes
    r.timing = TimingOptions(**opts)
    scene = factory()
    view = hidpi_view(kind, scene, w, h, px)
    r.render(scene, view, int(view.width), int(view.height), time=t)
    return r.read_pixels()


IMAGES = ROOT / "assets" / "images"


def _look(kind="teapot", orient=None, **kw):
    from kfeditor.core.scene.look import ObjectLook, Orient, Sprite
    return ObjectLook(Sprite(kind, **kw), orient or Orient(), str(IMAGES))


def _orient(**kw):
    from kfeditor.core.scene.look import Orient
    return Orient(**kw)


def sprite_cases():
    """``name -> (scene factory, (w, h), time, Look factory)``: the sprites
    and orientations of issue 22.  Times keep away from the cusp and the
    joins (the loop heads left at 0.46, so an upright sprite is mirrored there)."""
    demo = lambda: _scene_file("demo")                      # noqa: E731
    cusp = lambda: _scene_file("cusp")                      # noqa: E731
    loop = lambda: _scene_file("loop")                      # noqa: E731 (heads left around t = 0.5)
    return {
        "sprite_circle": (demo, (320, 240), 0.62, lambda: _look("circle")),
        "sprite_square": (demo, (320, 240), 0.62, lambda: _look("square", size=120.0, color=(0.85, 0.2, 0.2))),
        "sprite_triangle": (demo, (320, 240), 0.3, lambda: _look("triangle", color=(0.2, 0.6, 0.3))),
        "sprite_arrow": (demo, (320, 240), 0.3, lambda: _look("arrow", size=200.0)),
        "sprite_teapot_red": (demo, (320, 240), 0.62, lambda: _look("teapot", size=220.0, color=(0.9, 0.25, 0.2))),
        "sprite_image_anchor": (demo, (320, 240), 0.3,
                                lambda: _look("image", image="logo.png", anchor=(0.0, 1.0), size=180.0)),
        "sprite_image_missing": (demo, (320, 240), 0.3, lambda: _look("image", image="no-such-file.png")),
        "orient_upright": (loop, (480, 360), 0.46, lambda: _look("image", image="logo.png")),
        "orient_not_upright": (loop, (480, 360), 0.46,
                               lambda: _look("image", orient=_orient(upright=False), image="logo.png")),
        "orient_offset": (demo, (320, 240), 0.3, lambda: _look("arrow", orient=_orient(offset=90.0))),
        "orient_fixed": (loop, (480, 360), 0.46,
                         lambda: _look("image", orient=_orient(along_path=False, offset=-30.0), image="logo.png")),
        "orient_arrow_cusp_before": (cusp, (320, 240), 0.42, lambda: _look("arrow", color=(0.85, 0.2, 0.2))),
        "orient_arrow_cusp_after": (cusp, (320, 240), 0.58, lambda: _look("arrow", color=(0.85, 0.2, 0.2))),
    }


def speed_cases():
    """``name -> (speed points, (w, h), time)`` for Speed Curve window renders."""
    return {f"speed_{k}": (v, (400, 260), 0.3) for k, v in SPEED_CURVES.items()}


def speed_view(w, h):
    from kfeditor.core.view import Ortho2D
    v = Ortho2D(w, h)
    v.fit(-0.35, -0.15, 1.35, 1.15, margin_px=12, uniform=False)
    return v


def _subsets():
    from itertools import combinations

    from kfeditor.render.look import LAYERS
    return [frozenset(c) for n in range(len(LAYERS) + 1) for c in combinations(LAYERS, n)]


def look_cases():
    """``name -> (scene factory, (w, h), time, show, background)``: ``render
    --show`` (every subset of the four layers) and ``--background`` (issue 19)."""
    from kfeditor.render.look import LAYERS, format_show

    cases = {}
    for show in _subsets():
        label = format_show(show).replace(",", "-") or "none"
        cases[f"look_show_{label}"] = (lambda: _scene_file("demo"), (240, 160), 0.4, show, None)
    cases["look_transparent_objects"] = (lambda: _scene_file("demo"), (320, 240), 0.4, frozenset({"objects"}),
                                         "transparent")
    cases["look_transparent_all"] = (lambda: _scene_file("loop"), (320, 240), 0.55, frozenset(LAYERS), "transparent")
    cases["look_background_color"] = (lambda: _scene_file("demo"), (240, 160), 0.4, frozenset(LAYERS), "#203040")
    return cases


def look_of(show, background):
    from kfeditor.render.look import Look, parse_background
    return Look(show, None if background is None else parse_background(background))


def render_case(name):
    """Render one case with the production renderer: ``(H, W, 4)`` uint8."""
    from kfeditor.render import headless
    pc, sc, tc, lc = path_cases(), speed_cases(), timing_cases(), look_cases()
    if name in hidpi_cases():
        return render_hidpi(name)
    oc = sprite_cases()
    if name in oc:
        factory, (w, h), t, object_look = oc[name]
        return headless.render_frame(factory(), w, h, time=t, object_look=object_look())
    if name in lc:
        factory, (w, h), t, show, background = lc[name]
        return headless.render_frame(factory(), w, h, time=t, look=look_of(show, background))
    if name in tc:
        from kfeditor.render.timing_marks import TimingOptions
        kind, factory, (w, h), t, opts = tc[name]
        if kind == "path":
            return headless.render_frame(factory(), w, h, time=t, timing=TimingOptions(**opts))
        r = speed_renderer()
        r.timing = TimingOptions(**opts)
        try:
            r.render(factory(), speed_view(w, h), w, h, time=t)
        finally:
            r.timing = TimingOptions()
        return r.read_pixels()
    if name in pc:
        factory, (w, h), t = pc[name]
        return headless.render_frame(factory(), w, h, time=t)
    points, (w, h), t = sc[name]
    from kfeditor.core.scene.model import Scene
    scene = _with_speed(Scene.default(), points)
    r = speed_renderer()
    r.render(scene, speed_view(w, h), w, h, time=t)
    return r.read_pixels()


_speed = {}


def speed_renderer():
    from kfeditor.render import headless
    from kfeditor.render.renderer import CanvasRenderer
    headless._renderer()                 # the shared context, made current
    if "r" not in _speed:
        _speed["r"] = CanvasRenderer(kind="speed")
    return _speed["r"]


def all_cases():
    return (sorted(path_cases()) + sorted(speed_cases()) + sorted(timing_cases()) + sorted(look_cases())
            + sorted(hidpi_cases()) + sorted(sprite_cases()))
