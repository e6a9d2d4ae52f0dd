"""Render benchmarks (called by ``tools/bench.py``; run under xvfb-run).

``bench_png_sequence`` measures, in one process and one GL context:

* ``clear_s``   baseline: clear an 800x600 RGBA8 framebuffer and read it back
                (``glReadPixels``), median per frame;
* ``draw_s``    one frame of the scene through ``CanvasRenderer`` (4x MSAA
                draw + resolve + read-back), median per frame;
* ``encode_s``  PNG encoding of that frame (the PNG-sequence compression level);

and the ratios ``draw_s / clear_s`` and ``(draw_s + encode_s) / clear_s``.

``bench_looks`` times drawing + read-back of ``--show objects`` and a
transparent background against the full picture; ``bench_expect`` a
120-frame PNG-folder render with and without ``--expect``.
"""
from __future__ import annotations

import io
import statistics
import time
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene


def scene_with_keyframes(n: int, seed: int = 1) -> Scene:
    """A scene whose path has ``n`` interpolated keyframes on a wandering curve."""
    from kfeditor.core.scene.model import Scene

    rng = np.random.default_rng(seed)
    k = np.arange(n + 2, dtype=np.float64)
    pts = np.stack([k * 40.0, 150.0 * np.sin(k * 0.45) + rng.normal(0, 20, n + 2)], axis=1)
    scene = Scene.default()
    scene.path.set_points(pts)
    return scene


def bench_png_sequence(n_keyframes: int = 100, size: tuple[int, int] = (800, 600), frames: int = 40,
                       warmup: int = 5) -> dict:
    from OpenGL import GL
    from PIL import Image

    from kfeditor.render import command, headless
    from kfeditor.render.gl import TextureTarget

    scene = scene_with_keyframes(n_keyframes)
    w, h = size
    r = headless._renderer()
    fb = TextureTarget(w, h)

    def clear_once():
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fb.fbo)
        GL.glViewport(0, 0, w, h)
        GL.glClearColor(0.5, 0.5, 0.5, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        return fb.read()

    view = headless.fit_view(scene, w, h)
    times = np.linspace(0, 1, frames + warmup)
    clear, draw, enc = [], [], []
    for i, t in enumerate(times):
        t0 = time.perf_counter()
        clear_once()
        t1 = time.perf_counter()
        r.render(scene, view, w, h, time=float(t))
        img = r.read_pixels()
        t2 = time.perf_counter()
        buf = io.BytesIO()
        Image.fromarray(img, "RGBA").convert("RGB").save(buf, format="PNG",
                                                         compress_level=command.SEQ_COMPRESS_LEVEL)
        t3 = time.perf_counter()
        if i >= warmup:
            clear.append(t1 - t0)
            draw.append(t2 - t1)
            enc.append(t3 - t2)
    fb.delete()
    c, d, e = (statistics.median(x) for x in (clear, draw, enc))
    return {"keyframes": n_keyframes, "size": f"{w}x{h}", "frames": frames,
            "clear_s": c, "draw_s": d, "encode_s": e,
            "draw_ratio": d / c, "draw_encode_ratio": (d + e) / c,
            "rebuilds": r.rebuild_count}


def bench_animation(kind: str, n_keyframes: int = 100, size: tuple[int, int] = (800, 600), frames: int = 60) -> dict:
    """Time split of a whole ``.gif`` / ``.mp4`` / PNG-directory render."""
    import os
    import tempfile

    from kfeditor.render import command

    scene = scene_with_keyframes(n_keyframes)
    scene.frames = frames
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out." + kind if kind != "dir" else "frames")
        t0 = time.perf_counter()
        stats = command.render_to(scene, out, kind, size)
        stats["total_s"] = time.perf_counter() - t0
    stats["kind"] = kind
    return stats


SPRITE_KINDS = ("teapot", "circle", "square", "triangle", "arrow", "image")


def bench_sprites(frames: int = 120, size: tuple[int, int] = (800, 600), warmup: int = 5) -> dict:
    """Drawing and reading back ``frames`` frames of the demo scene with the
    object drawn as each sprite kind (the image a 512 x 512 PNG), median
    per frame, against the same with today's teapot; and the image
    uploads and decodes those frames cost (one each)."""
    import os
    import tempfile

    from PIL import Image

    from kfeditor.core.scene.look import ObjectLook, Sprite
    from kfeditor.core.scene.model import Scene
    from kfeditor.render import headless

    scene = Scene.default()
    w, h = size
    r = headless._renderer()
    view = headless.fit_view(scene, w, h)
    out: dict = {"frames": frames, "size": f"{w}x{h}", "per_frame_s": {}}
    with tempfile.TemporaryDirectory() as d:
        png = os.path.join(d, "sprite512.png")
        yy, xx = np.mgrid[0:512, 0:512]
        rgba = np.stack([xx % 256, yy % 256, (xx + yy) % 256, np.full_like(xx, 255)], axis=-1).astype(np.uint8)
        Image.fromarray(rgba, "RGBA").save(png)
        painter = r.sprite_painter()
        up0, dec0 = painter.images.uploads, painter.images.decodes
        times = np.linspace(0.0, 1.0, frames + warmup)
        for kind in SPRITE_KINDS:
            r.object_look = ObjectLook(Sprite(kind, image=png) if kind == "image" else Sprite(kind))
            per = []
            for i, t in enumerate(times):
                t0 = time.perf_counter()
                r.render(scene, view, w, h, time=float(t))
                r.read_pixels()
                if i >= warmup:
                    per.append(time.perf_counter() - t0)
            out["per_frame_s"][kind] = statistics.median(per)
        r.object_look = ObjectLook()
        out["uploads"] = painter.images.uploads - up0
        out["decodes"] = painter.images.decodes - dec0
    base = out["per_frame_s"]["teapot"]
    out["ratio"] = {k: v / base for k, v in out["per_frame_s"].items()}
    out["all_kinds_vs_teapots"] = sum(out["per_frame_s"].values()) / (len(SPRITE_KINDS) * base)
    return out
def bench_sprite_objects(n_objects: int = 6, frames: int = 120, size: tuple[int, int] = (800, 600),
                         kinds: tuple[str, ...] = SPRITE_KINDS, warmup: int = 5) -> dict:
    """Drawing and reading back ``frames`` frames with ``--show objects`` of
    ``n_objects`` objects drawn as ``kinds`` (cycled; the image a 512 x 512
    PNG) against the same objects as teapots (the targets: six kinds
    <= 1.3x six teapots; 50 images <= 1.3x 50 teapots), median per frame,
    each variant first in turn; and the image uploads and decodes."""
    import os
    import tempfile

    from PIL import Image

    from kfeditor.core.scene.look import Sprite
    from kfeditor.core.scene.model import SceneObject
    from kfeditor.render import headless
    from kfeditor.render.look import Look

    w, h = size
    objs = {"teapots": [], "sprites": []}
    with tempfile.TemporaryDirectory() as d:
        png = os.path.join(d, "sprite512.png")
        yy, xx = np.mgrid[0:512, 0:512]
        rgba = np.stack([xx % 256, yy % 256, (xx + yy) % 256, np.full_like(xx, 255)], axis=-1).astype(np.uint8)
        Image.fromarray(rgba, "RGBA").save(png)
        for i in range(n_objects):
            base = scene_with_keyframes(12, seed=i + 1)
            pts = np.array(base.objects[0].path.points) + (0.0, 120.0 * i)
            for name in objs:
                from kfeditor.core.curves.path import MotionPath
                o = SceneObject(f"o{i}", MotionPath(pts))
                if name == "sprites":
                    kind = kinds[i % len(kinds)]
                    o.sprite = Sprite(kind, image=png) if kind == "image" else Sprite(kind)
                objs[name].append(o)
        r = headless._renderer()
        painter = r.sprite_painter()
        up0, dec0 = painter.images.uploads, painter.images.decodes
        view = headless.fit_view(objs["teapots"], w, h)
        look = Look(frozenset({"objects"}))
        times = np.linspace(0.0, 1.0, frames + warmup)
        samples: dict[str, list[float]] = {name: [] for name in objs}
        for i, t in enumerate(times):
            for name in (list(objs) if i % 2 == 0 else list(objs)[::-1]):
                t0 = time.perf_counter()
                next(headless.render_frames(objs[name], [float(t)], w, h, view=view, look=look))
                if i >= warmup:
                    samples[name].append(time.perf_counter() - t0)
        out = {name: statistics.median(v) for name, v in samples.items()}
        out.update(objects=n_objects, frames=frames, size=f"{w}x{h}", ratio=out["sprites"] / out["teapots"],
                   uploads=painter.images.uploads - up0, decodes=painter.images.decodes - dec0)
    return out


def bench_looks(n_keyframes: int = 100, size: tuple[int, int] = (800, 600), frames: int = 40,
                warmup: int = 5) -> dict:
    """Drawing + read-back per frame (median, no encoding) of the full
    picture, ``--show objects``, a transparent background and both, frames
    interleaved so every look sees the same machine; ratios to the full
    picture."""
    from kfeditor.render import headless
    from kfeditor.render.look import LAYERS, Look

    scene = scene_with_keyframes(n_keyframes)
    w, h = size
    r = headless._renderer()
    view = headless.fit_view(scene, w, h)
    clear = (0.0, 0.0, 0.0, 0.0)
    looks = {"full": Look(), "objects": Look(frozenset({"objects"})),
             "transparent": Look(frozenset(LAYERS), clear), "objects_transparent": Look(frozenset({"objects"}), clear)}
    # one renderer per look, as a render keeps one look for all its frames (switching would redraw the static layer)
    from kfeditor.render.renderer import CanvasRenderer
    renderers = {name: (r if name == "full" else CanvasRenderer(kind="path")) for name in looks}
    for name, look in looks.items():
        renderers[name].look = look
    samples: dict[str, list[float]] = {name: [] for name in looks}
    straight = {name: headless.StraightFrames() for name in looks}
    try:
        names = list(looks)
        for i, t in enumerate(np.linspace(0, 1, frames + warmup)):
            for name in names[i % 4:] + names[:i % 4]:      # each look first in turn: no order bias
                look = looks[name]
                rr = renderers[name]
                t0 = time.perf_counter()
                rr.render(scene, view, w, h, time=float(t))
                if look.transparent:
                    straight[name].read(rr)
                else:
                    rr.read_pixels()
                if i >= warmup:
                    samples[name].append(time.perf_counter() - t0)
    finally:
        r.look = Look()
        for rr in renderers.values():
            if rr is not r:
                rr.release()
    med = {name: statistics.median(v) for name, v in samples.items()}
    return {"keyframes": n_keyframes, "size": f"{w}x{h}", "frames": frames,
            **{f"{k}_s": v for k, v in med.items()},
            **{f"{k}_ratio": v / med["full"] for k, v in med.items() if k != "full"}}


def bench_expect(n_keyframes: int = 100, size: tuple[int, int] = (800, 600), frames: int = 120,
                 repeats: int = 3) -> dict:
    """A ``frames``-frame PNG-folder render with and without ``--expect``
    (the golden: the same render's folder), runs interleaved, medians of
    the total time; and the time the comparison itself took."""
    import os
    import tempfile

    from kfeditor.render import command
    from kfeditor.render.compare import Expectation

    scene = scene_with_keyframes(n_keyframes)
    scene.frames = frames
    plain, expect, compare = [], [], []
    with tempfile.TemporaryDirectory() as d:
        golden = os.path.join(d, "golden")
        command.render_to(scene, golden, "dir", size)
        for _ in range(repeats):
            t0 = time.perf_counter()
            command.render_to(scene, os.path.join(d, "plain"), "dir", size)
            plain.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            with Expectation(golden, frames) as ex:
                stats = command.render_to(scene, os.path.join(d, "checked"), "dir", size, expect=ex)
            expect.append(time.perf_counter() - t0)
            compare.append(stats["compare_s"])
            if not ex.ok:
                raise RuntimeError("the render differs from itself: " + "; ".join(ex.report("bench")))
    p, e = statistics.median(plain), statistics.median(expect)
    return {"frames": frames, "size": f"{size[0]}x{size[1]}", "plain_s": p, "expect_s": e, "ratio": e / p,
            "compare_s": statistics.median(compare)}


def main() -> None:
    from OpenGL import GL

    from kfeditor.render.headless import _renderer

    _renderer()
    print(f"GL: {GL.glGetString(GL.GL_RENDERER).decode()}")
    r = bench_png_sequence()
    print("PNG sequence, {keyframes} keyframes, {size}: clear+readback {c:.2f} ms, "
          "draw+readback {d:.2f} ms ({dr:.2f}x), PNG encode {e:.2f} ms, draw+encode {der:.2f}x".format(
              c=r["clear_s"] * 1e3, d=r["draw_s"] * 1e3, e=r["encode_s"] * 1e3,
              dr=r["draw_ratio"], der=r["draw_encode_ratio"], **r))
    for n, kinds in ((6, SPRITE_KINDS), (50, ("image",))):
        so = bench_sprite_objects(n, kinds=kinds)
        print(f"{n} objects as {'/'.join(kinds)}, --show objects, {so['frames']} frames {so['size']}: "
              f"teapots {so['teapots'] * 1e3:.2f} ms, sprites {so['sprites'] * 1e3:.2f} ms "
              f"({so['ratio']:.2f}x, target <= 1.3x); image uploads {so['uploads']}, decodes {so['decodes']}")
    sp = bench_sprites()
    print(f"sprites, {sp['frames']} frames each, {sp['size']} (draw + readback, median per frame): "
          + ", ".join(f"{k} {v * 1e3:.2f} ms ({sp['ratio'][k]:.2f}x)" for k, v in sp["per_frame_s"].items())
          + f"; the six kinds / six teapots {sp['all_kinds_vs_teapots']:.2f}x (target <= 1.3x); "
          f"image uploads {sp['uploads']}, decodes {sp['decodes']}")
    lk = bench_looks(frames=120)
    print("looks, {keyframes} keyframes, {size}, draw+readback per frame (no encoding): full {f:.2f} ms, "
          "--show objects {o:.2f} ms ({or_:.2f}x), transparent {t:.2f} ms ({tr:.2f}x), "
          "objects on transparent {ot:.2f} ms ({otr:.2f}x)".format(
              f=lk["full_s"] * 1e3, o=lk["objects_s"] * 1e3, or_=lk["objects_ratio"], t=lk["transparent_s"] * 1e3,
              tr=lk["transparent_ratio"], ot=lk["objects_transparent_s"] * 1e3,
              otr=lk["objects_transparent_ratio"], **lk))
    ex = bench_expect()
    print(f"--expect, {ex['frames']}-frame PNG folder, {ex['size']}: without {ex['plain_s']:.2f} s, "
          f"with {ex['expect_s']:.2f} s ({ex['ratio']:.3f}x; comparing took {ex['compare_s']:.3f} s of it)")
    for kind in ("gif", "mp4", "dir"):
        s = bench_animation(kind)
        print(f"{kind}: {s['frames']} frames, total {s['total_s']:.2f} s, draw {s['draw_s']:.2f} s, "
              f"encode {s['encode_s']:.2f} s (for dir: time waiting on the encoder threads), "
              f"per frame {s['total_s'] / s['frames'] * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
