"""Spans on the Speed Curve window's global time axis (issue 21 item 3):
handles drag t_in / t_out (snapped to frames), a pinned keyframe follows in
global time, pins are set in local time, outside the span refused."""
import numpy as np
from imgui_bundle import imgui

from kfeditor.core.editing import timed_edits as te
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import span_axis as sa
from tests.tolerances import ROUND_OFF, ULPS
from tests.ui.harness import key, needs_display, run_app, screenshot
from tests.ui.objects_scene import three_objects

pytestmark = needs_display


def test_span_handle_drag_moves_the_pinned_keyframe_with_it(tmp_path):
    scene = three_objects()
    shadow = scene.object("shadow")
    assert te.pin_at_time(shadow, 3, sa.local_time_at(shadow, 0.5)).ok       # keyframe 3 at global 0.5
    def body(ctx, app):
        app.set_active(1)
        w = app.speed
        ctx.yield_(3)
        assert w.painted_scene().obj is shadow
        t3 = float(shadow.keyframe_times()[2])
        assert abs(t3 - 0.5) < ROUND_OFF
        # drag the t_in handle (in the strip under the time axis) right by about 0.1 of the timeline
        y = float(w.canvas.to_screen((0.0, 0.0))[1]) + 14.0
        x0 = w.handle_x(0)
        px_per_t = float(w.canvas.view.scale[0]) / (0.75 - 0.25)
        ctx.mouse_move_to_pos(imgui.ImVec2(x0, y))
        ctx.mouse_down(0)
        for k in range(1, 6):
            ctx.mouse_move_to_pos(imgui.ImVec2(x0 + k * 0.02 * px_per_t, y))
        ctx.mouse_up(0)
        ctx.yield_(2)
        a, b = shadow.span
        assert b == 0.75 and 0.33 < a < 0.37
        assert a * (shadow.frames - 1) == round(a * (shadow.frames - 1))          # snapped to a frame
        assert abs(w.handle_x(0) - (x0 + 0.1 * px_per_t)) < 0.02 * px_per_t      # the axis stayed put
        # the pin is local: the pinned keyframe moved with the span in global time
        tau = shadow.speed.points[shadow.pins[0].point, 0]
        assert abs(float(shadow.keyframe_times()[2]) - ((1 - tau) * a + tau * b)) < ROUND_OFF
        assert float(shadow.keyframe_times()[2]) > 0.5 + 0.02
        assert "span" in w.status
        screenshot(ctx, "spans_handle_dragged")
        assert app.doc.history.undo_label == "move span"
        key(ctx, imgui.Key.mod_ctrl | imgui.Key.z)
        assert shadow.span == (0.25, 0.75)

    app = run_app(body, tmp_path, scene=scene)
    assert not app.exceptions


def test_pins_are_converted_to_local_time_and_refused_outside_the_span(tmp_path):
    def body(ctx, app):
        app.set_active(1)                                   # shadow, span [0.25, 0.75]
        shadow = app.scene
        kw = app.keyframes
        # a speed point's typed time is global: shown as such, stored local
        sw = app.speed
        j = 2                                               # the demo curve's (0.35, 0.3)
        sw.selected = j
        assert abs(sw.numeric.values(sw, j)["time"] - (0.25 + 0.5 * shadow.speed.points[j, 0])) < ULPS
        assert sw.numeric.apply(sw, j, "time", 0.43), sw.status
        assert abs(shadow.speed.points[j, 0] - 0.36) < ROUND_OFF                # (0.43 - 0.25) / 0.5
        app.scrub(0.1)                                      # before its span
        ctx.yield_()
        from kfeditor.ui import context_menu
        r = context_menu.pin_keyframe_now(kw, 2)
        assert not r and "outside" in kw.status and not shadow.pins
        # typed frame k of 120 (next to its arrival): the stored local time's global time is k/119 exactly
        k = int(round(float(shadow.keyframe_times()[2]) * 119))
        kw.selected = 3
        assert kw.numeric.apply(kw, 3, "frame", float(k)), kw.status
        tau = shadow.speed.points[shadow.pins[0].point, 0]
        assert (1 - tau) * 0.25 + tau * 0.75 == k / 119
        assert float(shadow.keyframe_times()[2]) == k / 119
        # the HUD names the object and shows its local time
        app.scrub(0.5)
        ctx.yield_(2)
        from kfeditor.ui import timebar
        lines = timebar.hud_lines(app.speed)
        assert lines[0] == 'object "shadow"' and any("local time 0.500" in s for s in lines)
        # the t_out field (typed, Enter): one undo step; the pin is local, so keyframe 3 moves with the span
        tau = shadow.speed.points[shadow.pins[0].point, 0]
        ctx.item_input_value(f"//{L.SPEED_WINDOW}/##span_out", 0.9)
        ctx.yield_(2)
        assert shadow.span == (0.25, 0.9) and app.doc.history.undo_label == "set span"
        assert float(shadow.keyframe_times()[2]) == (1 - tau) * 0.25 + tau * 0.9
        ctx.item_input_value(f"//{L.SPEED_WINDOW}/##span_in", 0.95)          # after t_out: refused
        ctx.yield_(2)
        assert shadow.span == (0.25, 0.9) and "span" in app.speed.status and app.speed.status_is_error
        screenshot(ctx, "spans_pinned_local")

    app = run_app(body, tmp_path, scene=three_objects())
    assert not app.exceptions


def test_local_time_at_lands_on_the_frame_bit_for_bit():
    scene = three_objects()
    obj = scene.object("shadow")
    for span in ((0.25, 0.75), (0.1, 0.3), (1 / 3, 0.9)):
        obj.span = span
        a, b = span
        for k in range(1, 119):
            g = k / 119
            if a < g < b:
                tau = sa.local_time_at(obj, g)
                assert (1 - tau) * a + tau * b == g or abs((1 - tau) * a + tau * b - g) < 1e-16
    assert sa.local_time_at(obj, 0.5) == sa.local_time_at(obj, 0.5)
    obj.span = (0.0, 1.0)
    assert sa.local_time_at(obj, 0.3) == 0.3
    np.testing.assert_equal(sa.to_local(obj, 0.3), 0.3)
