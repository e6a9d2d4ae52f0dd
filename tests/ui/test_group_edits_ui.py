"""Issue 16 item 4: group edits say what they do -- the nudge's screen
pixels in the hint, which keyframe the numeric fields edit, relative entries
("+10" moves every selected keyframe by 10 units), paste in view and
selected, undo / redo keeping the selection where its points still exist."""
import numpy as np
import pytest
from imgui_bundle import imgui

from kfeditor.ui import clipboard
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.numeric_entry import field_id, parse_entry
from tests.tolerances import COORD_ROUND_OFF
from tests.ui.harness import click, key, move_to, needs_display, run_app, screenshot, world_tolerance

KW = f"//{L.KEYFRAMES_WINDOW}"


def test_parse_entry_values_and_changes():
    assert parse_entry("12.5") == (12.5, False)
    assert parse_entry(" -3 ") == (-3.0, False)          # a negative number is a value
    assert parse_entry("+10") == (10.0, True)
    assert parse_entry("+=2.5") == (2.5, True)
    assert parse_entry("-=4") == (-4.0, True)
    assert parse_entry("+-1") == (-1.0, True)
    with pytest.raises(ValueError, match="not a number"):
        parse_entry("ten")
    with pytest.raises(ValueError):
        parse_entry("+")


@needs_display
def test_fields_name_their_keyframe_and_take_relative_moves(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        click(ctx, w, P[2])
        click(ctx, w, P[3], mods=imgui.Key.mod_shift)
        click(ctx, w, P[4], mods=imgui.Key.mod_shift)
        assert w.selection == {2, 3, 4} and w.numeric.which(w) == "keyframe 4 of 3 selected"
        screenshot(ctx, "group_fields_which")
        ctx.item_input_value(f"{KW}/{field_id('path', 'x')}", "+10")
        ctx.yield_(2)
        Q = app.scene.path.points
        assert np.allclose(Q[2:5, 0], P[2:5, 0] + 10.0, atol=COORD_ROUND_OFF) and np.array_equal(Q[2:5, 1], P[2:5, 1])
        assert np.array_equal(Q[[1, 5]], P[[1, 5]])             # only the selection moved
        assert "by +10 in x" in w.status
        ctx.item_input_value(f"{KW}/{field_id('path', 'y')}", "-=5")
        ctx.yield_(2)
        Q = app.scene.path.points
        assert np.allclose(Q[2:5, 1], P[2:5, 1] - 5.0, atol=COORD_ROUND_OFF)
        ctx.item_input_value(f"{KW}/{field_id('path', 'x')}", "-3")    # a value: the primary goes there
        ctx.yield_(2)
        Q2 = app.scene.path.points
        assert Q2[4, 0] == -3.0 and np.allclose(Q2[2:4, 0] - Q[2:4, 0], -3.0 - Q[4, 0], atol=COORD_ROUND_OFF)
        ctx.item_input_value(f"{KW}/{field_id('path', 'x')}", "ten")
        ctx.yield_(2)
        assert w.status_is_error and "not a number" in w.status
        assert np.array_equal(app.scene.path.points, Q2)
        # the nudge says it moves by screen pixels
        move_to(ctx, w, (0.0, 280.0))
        ctx.yield_()
        assert "arrows nudge by 1 screen px (Shift: 10 px)" in w.hint_text()
        key(ctx, imgui.Key.right_arrow)
        assert w.status.startswith("nudged 3 keyframes by 1 screen px (")
        assert np.allclose(app.scene.path.points[2:5, 0] - Q2[2:5, 0], 1.0 / float(w.canvas.view.scale[0]))
    run_app(body, tmp_path)


@needs_display
def test_paste_lands_in_view_selected_and_undo_keeps_the_selection(tmp_path):
    def body(ctx, app):
        w = app.keyframes
        P = np.array(app.scene.path.points)
        n = len(P)
        click(ctx, w, P[2])
        click(ctx, w, P[3], mods=imgui.Key.mod_shift)
        text = clipboard.copy(w)
        # the view far away from the copied keyframes, the pointer on the other window
        w.canvas.view.center = np.array([5000.0, 5000.0])
        move_to(ctx, app.speed, (0.5, 0.5))
        ctx.yield_()
        assert clipboard.paste(w, text)
        ctx.yield_(2)
        Q = app.scene.path.points
        assert len(Q) == n + 2 and w.selection == {4, 5}       # pasted after the selection, selected
        assert w.canvas.shows(Q[[4, 5]])                         # in view
        assert "selected" in w.status
        screenshot(ctx, "group_paste_in_view")
        # undo / redo keep the selection where its points still exist
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)              # the paste goes: its points too
        assert app.scene.path.n_points == n and w.selection == set()
        w.fit()
        ctx.yield_()
        click(ctx, w, P[2])
        click(ctx, w, P[3], mods=imgui.Key.mod_shift)
        move_to(ctx, w, (0.0, 280.0))
        key(ctx, imgui.Key.right_arrow)                          # a nudge: same points, moved
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert w.selection == {2, 3} and w.primary == 3
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.y)
        assert w.selection == {2, 3}
        # an insert before them shifts their indices; undoing it finds them again
        w.tool = "add"
        click(ctx, w, (0.0, 280.0), mods=imgui.Key.mod_shift)  # at the start
        assert app.scene.path.n_points == n + 1
        click(ctx, w, app.scene.path.points[3])
        click(ctx, w, app.scene.path.points[4], mods=imgui.Key.mod_shift)
        before = np.array(app.scene.path.points[[3, 4]])
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert app.scene.path.n_points == n and w.selection == {2, 3}
        assert np.array_equal(app.scene.path.points[[2, 3]], before)
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.y)
        assert w.selection == {3, 4}
        assert np.allclose(app.scene.path.points[1], (0.0, 280.0), atol=world_tolerance(w))
    run_app(body, tmp_path)
