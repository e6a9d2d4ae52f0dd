"""Idle frames cost no geometry, exceptions are survived, recovery, quit."""
import importlib.util
import time

import numpy as np

from kfeditor.core.scene.model import Scene
from kfeditor.ui import document
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.document import RecoveryStore
from tests.ui.harness import click, needs_display, run_app, screenshot

pytestmark = needs_display
HAVE_RENDERER = importlib.util.find_spec("kfeditor.render.renderer") is not None


def big_scene(n):
    t = np.linspace(0, 8 * np.pi, n + 2)
    pts = np.stack([t * 40, 150 * np.sin(t)], axis=1)
    return Scene.from_dict({"format": "kfeditor-scene", "version": 1, "path": {"points": pts.tolist()}})


def test_idle_frames_do_not_rebuild_geometry(tmp_path):
    out = {}

    def body(ctx, app):
        ctx.yield_(5)
        painters = [w.painter for w in app.windows()]
        out["backend"] = [p.backend for p in painters]
        before = [(p.rebuild_count, p.render_calls) for p in painters]
        f0 = app.frame_index
        ctx.yield_(40)
        out["frames"] = app.frame_index - f0
        out["same"] = before == [(p.rebuild_count, p.render_calls) for p in painters]
        # an edit does rebuild (the counter is alive)
        click(ctx, app.keyframes, (0.0, 300.0))
        out["after_edit"] = painters[0].rebuild_count > before[0][0]

    run_app(body, tmp_path, tool="add", scene=big_scene(1000))
    assert out["frames"] >= 40
    assert out["same"]
    if HAVE_RENDERER and out["backend"][0] == "gl":
        assert out["after_edit"]


def test_exception_in_a_frame_is_shown_and_the_scene_kept(tmp_path):
    out = {}

    def body(ctx, app):
        click(ctx, app.keyframes, (0.0, 150.0))
        points = np.array(app.scene.path.points)
        calls = {"n": 0}
        original = app.keyframes.hud_lines

        def broken():
            calls["n"] += 1
            if calls["n"] == 1:
                raise RuntimeError("boom (test)")
            return original()
        app.keyframes.hud_lines = broken
        ctx.yield_(4)
        screenshot(ctx, "safety_exception")
        assert len(app.exceptions) == 1 and "boom (test)" in app.exceptions[0]
        assert np.array_equal(app.scene.path.points, points)
        assert app.recovery.file.exists()
        ctx.item_click(f"//{L.POPUP_EXCEPTION}/{L.BTN_OK}")
        click(ctx, app.keyframes, (60.0, 150.0))          # still editing
        out["n"] = app.scene.path.n_keyframes

    run_app(body, tmp_path, tool="add")
    assert out["n"] == 7


def test_recovery_written_after_a_pause_and_offered_at_next_start(tmp_path, monkeypatch):
    monkeypatch.setattr(document, "RECOVERY_DELAY_S", 0.3)

    def first(ctx, app):
        assert not app.recovery.file.exists()
        click(ctx, app.keyframes, (0.0, 150.0))
        t0 = time.monotonic()
        while not app.recovery.file.exists() and time.monotonic() - t0 < 5:
            ctx.yield_()
        assert app.recovery.file.exists()

    a = run_app(first, tmp_path, tool="add")
    edited = np.array(a.scene.path.points)
    assert RecoveryStore(tmp_path / "data").read() is not None   # left behind: the app exited dirty

    def second(ctx, app):
        ctx.yield_(2)
        screenshot(ctx, "safety_recovery_offer")
        ctx.item_click(f"//{L.POPUP_RECOVERY}/{L.BTN_RESTORE}")
        assert np.array_equal(app.scene.path.points, edited)
        assert app.doc.dirty

    run_app(second, tmp_path, offer_recovery=True)


def test_quit_with_unsaved_changes_asks_first(tmp_path):
    def body(ctx, app):
        click(ctx, app.keyframes, (0.0, 150.0))
        assert app.confirm_exit() is False               # the window's close button is held back
        ctx.yield_(3)
        ctx.item_click(f"//{L.POPUP_UNSAVED}/{L.BTN_CANCEL}")
        ctx.yield_(2)
        assert not app.params.app_shall_exit and app.doc.dirty
        # File > Quit asks too; Discard then exits (recorded here, so the test can finish first)
        exits = []
        app.exit_now = lambda: exits.append(True)
        ctx.menu_click(f"//{L.MAIN_MENU_BAR}/{L.MENU_FILE}/{L.MENU_QUIT}")
        ctx.item_click(f"//{L.POPUP_UNSAVED}/{L.BTN_DISCARD}")
        assert exits == [True]

    run_app(body, tmp_path, tool="add")
