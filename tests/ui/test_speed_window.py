"""Speed Curve window: checked edits, drag that stops, undo / redo."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.timing.speed import SpeedCurve
from kfeditor.ui import imgui_ids as L
from tests.ui.harness import click, context_click, drag, key, needs_display, run_app, screenshot, world_tolerance

pytestmark = needs_display


def dense_valid(points) -> bool:
    """Independent check on a dense sample: time increases, distance never decreases."""
    sc = SpeedCurve(points)
    u = np.linspace(0, 1, 400)
    for k in range(sc.n_segments):
        q = sc.evaluate(np.full(len(u), k), u)
        if np.any(np.diff(q[:, 0]) <= 0) or np.any(np.diff(q[:, 1]) < -1e-12):
            return False
    return True


def test_refused_edits_change_nothing_and_say_why(tmp_path):
    def body(ctx, app):
        w = app.speed
        before = np.array(app.scene.speed.points)
        # an insert that would make time run backwards: refused
        click(ctx, w, (0.5, 0.95))
        assert np.array_equal(app.scene.speed.points, before)
        assert w.status_is_error and "cannot insert" in w.status
        # the fixed (0, 0) cannot be dragged or removed
        drag(ctx, w, (0.0, 0.0), (0.2, 0.3))
        assert np.array_equal(app.scene.speed.points, before)
        context_click(ctx, w, (0.0, 0.0), L.CTX_REMOVE)
        assert np.array_equal(app.scene.speed.points, before) and w.status_is_error
        screenshot(ctx, "speed_refused")
        assert app.doc.history.position == 0 and not app.doc.dirty

        # dragging a point up too far stops at the last valid position
        drag(ctx, w, before[2], (0.35, 0.98), steps=8)
        p = app.scene.speed.points[2]
        assert 0.3 < p[1] < 0.98 and abs(p[0] - 0.35) < world_tolerance(w, 2)
        assert "stopped" in w.status
        assert dense_valid(app.scene.speed.points)
        assert app.doc.history.position == 1          # one step for the whole drag
        screenshot(ctx, "speed_drag_stopped")

        # a valid insert into the nearest segment, then remove it from the context menu
        on_curve = (0.8, app.scene.speed.distance(0.8))
        assert app.scene.speed.copy().insert_nearest(on_curve).ok     # precondition
        click(ctx, w, on_curve)
        assert len(app.scene.speed.points) == len(before) + 1
        context_click(ctx, w, app.scene.speed.points[3], L.CTX_REMOVE)
        assert len(app.scene.speed.points) == len(before)

    app = run_app(body, tmp_path, tool="add")
    assert not app.exceptions


def test_undo_redo_with_keys_and_menu(tmp_path):
    def body(ctx, app):
        kw, sw = app.keyframes, app.speed
        s0 = np.array(app.scene.speed.points)
        p0 = np.array(app.scene.path.points)
        drag(ctx, sw, s0[3], s0[3] + (0.0, 0.05))          # step 1: speed
        s1 = np.array(app.scene.speed.points)
        click(ctx, kw, (0.0, 150.0))                       # step 2: path insert
        p2 = np.array(app.scene.path.points)
        assert len(p2) == len(p0) + 1 and not np.array_equal(s1, s0)
        assert app.doc.dirty and "*" in app.title

        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(app.scene.path.points, p0)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(app.scene.speed.points, s0)
        assert not app.doc.dirty                           # back to the opened state
        ctx.yield_(2)
        assert "*" not in app.title
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.mod_shift | imgui.Key.z)
        assert np.array_equal(app.scene.speed.points, s1)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.y)
        assert np.array_equal(app.scene.path.points, p2)
        ctx.menu_click(f"//##MainMenuBar/{L.MENU_EDIT}/{L.MENU_UNDO}")
        assert np.array_equal(app.scene.path.points, p0)
        ctx.menu_click(f"//##MainMenuBar/{L.MENU_EDIT}/{L.MENU_REDO}")
        assert np.array_equal(app.scene.path.points, p2)
        # a new edit after undo drops the redo tail
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        ctx.item_click(f"//{L.SPEED_WINDOW}/{L.BTN_RESET}##speed")
        assert not app.doc.history.can_redo
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert np.array_equal(app.scene.speed.points, s1)

    app = run_app(body, tmp_path, tool="add")
    assert not app.exceptions
