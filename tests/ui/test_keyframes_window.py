"""Keyframes window: insert in every mode, drag, remove, clear, reset."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.defaults import DEFAULT_PATH_POINTS
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import click, context_click, drag, key, needs_display, run_app, screenshot, world_tolerance

pytestmark = needs_display


def test_insert_in_every_mode_drag_and_remove(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.keyframes
        P0 = np.array(app.scene.path.points)
        n0 = len(P0)
        tol = world_tolerance(w)
        # toolbar mode End (the default): plain click appends before the end virtual point
        click(ctx, w, (250.0, -100.0))
        P = app.scene.path.points
        assert len(P) == n0 + 1 and np.allclose(P[-2], (250, -100), atol=tol)
        # Shift+click: at the start
        click(ctx, w, (-320.0, 100.0), mods=imgui.Key.mod_shift)
        P = app.scene.path.points
        assert len(P) == n0 + 2 and np.allclose(P[1], (-320, 100), atol=tol)
        # Ctrl+click: at the end
        click(ctx, w, (300.0, 150.0), mods=imgui.Key.mod_ctrl)
        P = app.scene.path.points
        assert np.allclose(P[-2], (300, 150), atol=tol)
        # toolbar Nearest: near the middle of the chord keyframe(0,-40) -> (140,120)
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.MODE_NEAREST}##path")
        before = np.array(app.scene.path.points)
        mid = (before[5] + before[6]) / 2 + (0.0, 8.0)
        click(ctx, w, mid)
        P = app.scene.path.points
        assert len(P) == len(before) + 1 and np.allclose(P[6], mid, atol=tol)
        # toolbar Start
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.MODE_START}##path")
        click(ctx, w, (-200.0, 200.0))
        assert np.allclose(app.scene.path.points[1], (-200, 200), atol=tol)
        # Alt+click: into the nearest segment whatever the toolbar says
        before = np.array(app.scene.path.points)
        mid = (before[4] + before[5]) / 2 + (0.0, -6.0)
        click(ctx, w, mid, mods=imgui.Key.mod_alt)
        P = app.scene.path.points
        assert len(P) == len(before) + 1 and np.allclose(P[5], mid, atol=tol)
        steps_before_drag = app.doc.history.position
        seen["inserted"] = np.array(app.scene.path.points)
        screenshot(ctx, "keyframes_inserted")

        # drag keyframe 3 by (+40, -60): one undo step for the whole gesture
        P = np.array(app.scene.path.points)
        a = P[3]
        drag(ctx, w, a, a + (40.0, -60.0), steps=6)
        assert np.allclose(app.scene.path.points[3], a + (40, -60), atol=tol)
        assert app.doc.history.position == steps_before_drag + 1
        # right-click, Remove
        n = len(app.scene.path.points)
        context_click(ctx, w, app.scene.path.points[2], L.CTX_REMOVE)
        assert len(app.scene.path.points) == n - 1
        # select (click on it) then Delete removes
        target = np.array(app.scene.path.points[2])
        move_to_click = target
        click(ctx, w, move_to_click)
        assert w.selected == 2
        ctx.window_focus(f"//{L.KEYFRAMES_WINDOW}")
        key(ctx, imgui.Key.delete)
        assert len(app.scene.path.points) == n - 2
        # a virtual keyframe cannot be removed: a reason, nothing changes
        n = len(app.scene.path.points)
        context_click(ctx, w, app.scene.path.points[0], L.CTX_REMOVE)
        assert len(app.scene.path.points) == n and w.status_is_error
        seen["final"] = np.array(app.scene.path.points)
        screenshot(ctx, "keyframes_edited")

    app = run_app(body, tmp_path, tool="add")
    assert "final" in seen
    assert not app.exceptions


def test_clear_reset_and_insert_into_empty_path(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_CLEAR}##path")
        assert app.scene.path.n_points == 0
        click(ctx, w, (0.0, 0.0))
        assert app.scene.path.n_keyframes == 1
        click(ctx, w, (100.0, 50.0))
        assert app.scene.path.n_keyframes == 2
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_RESET}##path")
        assert np.allclose(app.scene.path.points, DEFAULT_PATH_POINTS)
        ctx.menu_click(f"//##MainMenuBar/{L.MENU_EDIT}/{L.MENU_CLEAR_PATH}")
        assert app.scene.path.n_points == 0

    app = run_app(body, tmp_path)
    assert not app.exceptions
