"""Issue 16 item 1: the Select (V) and Add (G) tools of both canvases.

Select: a click on empty canvas deselects (it never inserts, Shift+click
neither), a drag box-selects, a double-click inserts into the nearest
segment.  Add: a click inserts in the toolbar's mode, Shift / Ctrl / Alt +
click at the start / end / nearest.  Add is the tool while the path has
fewer than two keyframes; from two on a window starts in Select."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.scene.model import Scene
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import tools
from tests.ui.harness import click, key, move_to, needs_display, run_app, screenshot, world_tolerance

pytestmark = needs_display


def tool_button(ctx, window, tool):
    title = L.KEYFRAMES_WINDOW if window.kind == "path" else L.SPEED_WINDOW
    ctx.item_click(f"//{title}/{L.TOOL_BUTTON[tool].format(kind=window.kind)}")
    ctx.yield_()


def empty_spot(w, away_px=60.0):
    """A world point of the canvas at least ``away_px`` from every control point and segment sample."""
    P = np.asarray(w.curve().points)
    x0, y0, x1, y1 = w.canvas.rect
    S = w.canvas.to_screen(P)
    for fy in np.linspace(0.15, 0.85, 8):
        for fx in np.linspace(0.15, 0.85, 8):
            p = np.array([x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)])
            if np.min(np.hypot(*(S - p).T)) > away_px:
                return w.canvas.to_world(p)
    raise AssertionError("no empty spot")


def test_select_tool_clicks_deselect_double_click_inserts_nearest(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        assert w.tool == tools.SELECT and app.speed.tool == tools.SELECT   # demo: several keyframes
        P = np.array(app.scene.path.points)
        n = len(P)
        click(ctx, w, P[2])
        assert w.selection == {2}
        spot = empty_spot(w)
        move_to(ctx, w, spot)
        ctx.yield_()
        assert w.hint_text().startswith("1 selected") and "Select tool: click: deselect" in w.hint_text()
        assert w.preview.key is None                      # no insert preview in Select
        click(ctx, w, spot)
        assert w.selection == set() and app.scene.path.n_points == n     # deselected, nothing inserted
        click(ctx, w, P[3])
        click(ctx, w, spot, mods=imgui.Key.mod_shift)     # Shift+click on empty canvas: keeps, never inserts
        assert w.selection == {3} and app.scene.path.n_points == n
        for mods in (imgui.Key.mod_ctrl, imgui.Key.mod_alt):
            click(ctx, w, spot, mods=mods)
            assert app.scene.path.n_points == n
        assert not app.doc.dirty
        # a double-click inserts into the nearest segment
        mid = app.scene.path.evaluate(np.array([2]), np.array([0.4]))[0]
        target = mid + (6.0, 4.0)
        move_to(ctx, w, target)
        ctx.mouse_double_click(0)
        ctx.yield_()
        Q = app.scene.path.points
        assert len(Q) == n + 1
        i = int(np.argmin(np.hypot(*(Q - target).T)))
        assert np.allclose(Q[i], target, atol=world_tolerance(w)) and w.selection == {i}
        trial = Scene(path=MotionPath(P))                        # the nearest segment's insert, worked out directly
        assert te.insert_keyframe(trial, "nearest", Q[i]).index == i
        screenshot(ctx, "tools_select_double_click")
        key(ctx, imgui.Key.g)
        assert w.tool == tools.ADD
        key(ctx, imgui.Key.v)
        assert w.tool == tools.SELECT
    run_app(body, tmp_path)


def test_add_tool_click_inserts_in_mode_and_with_modifiers(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        n = app.scene.path.n_points
        tool_button(ctx, w, tools.ADD)
        assert w.tool == tools.ADD
        spot = empty_spot(w)
        move_to(ctx, w, spot)
        ctx.yield_()
        assert "Add tool: click: insert (end)" in w.hint_text()
        assert w.preview.key is not None and w.preview.ok   # where a click inserts
        screenshot(ctx, "tools_add_preview")
        click(ctx, w, spot)                               # the toolbar's mode: End
        Q = app.scene.path.points
        assert len(Q) == n + 1 and np.allclose(Q[-2], spot, atol=world_tolerance(w))
        spot2 = empty_spot(w)
        click(ctx, w, spot2, mods=imgui.Key.mod_shift)    # at the start
        Q = app.scene.path.points
        assert len(Q) == n + 2 and np.allclose(Q[1], spot2, atol=world_tolerance(w))
        tool_button(ctx, w, tools.SELECT)
        assert w.tool == tools.SELECT
    run_app(body, tmp_path)


def test_add_is_the_tool_below_two_keyframes(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        assert w.tool == tools.ADD                        # an empty path: Add
        move_to(ctx, w, (0.0, 0.0))
        key(ctx, imgui.Key.v)                             # refused, said why
        assert w.tool == tools.ADD and "Add stays the tool" in w.status
        click(ctx, w, (0.0, 0.0))
        click(ctx, w, (120.0, 40.0))
        assert app.scene.path.n_keyframes == 2 and w.tool == tools.ADD   # stays Add while adding
        key(ctx, imgui.Key.v)
        assert w.tool == tools.SELECT
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.BTN_CLEAR}##path")
        ctx.yield_(2)
        assert app.scene.path.n_points == 0 and w.tool == tools.ADD      # nothing to select: Add again
        screenshot(ctx, "tools_empty_path_add")
    run_app(body, tmp_path, scene=Scene(path=MotionPath(np.zeros((0, 2)))))


def beside_curve(w, after):
    """A point just above the speed curve, after time ``after``, 30 px from every control point."""
    sp = w.curve()
    S = w.canvas.to_screen(sp.points)
    near = [(t, float(sp.distance(t)) + 0.02) for t in np.linspace(after, 0.95, 30)]
    return next(p for p in near if np.min(np.hypot(*(S - w.canvas.to_screen(p)).T)) > 30)


def test_speed_window_tools(tmp_path):
    def body(ctx, app):
        w = app.speed
        assert w.tool == tools.SELECT
        m = app.scene.speed.n_points
        spot = (0.7, 0.2)
        click(ctx, w, app.scene.speed.points[2])
        assert w.selection == {2}
        click(ctx, w, spot)
        assert w.selection == set() and app.scene.speed.n_points == m
        move_to(ctx, w, spot)
        ctx.yield_()
        assert "double-click: insert into the segment at its time" in w.hint_text()
        move_to(ctx, w, beside_curve(w, 0.2))
        ctx.mouse_double_click(0)
        ctx.yield_()
        assert app.scene.speed.n_points == m + 1, (w.status, w.hover, w.selection)
        tool_button(ctx, w, tools.ADD)
        click(ctx, w, beside_curve(w, 0.2))
        assert app.scene.speed.n_points == m + 2
        screenshot(ctx, "tools_speed_add")
    run_app(body, tmp_path)
