"""Narrow windows: the toolbars wrap instead of cutting items off, and a
status line too long for the window is shortened with "..." (full text in
a tooltip)."""

from kfeditor.ui import imgui_ids as L
from tests.ui.harness import needs_display, run_app, screenshot

pytestmark = needs_display

KEYFRAMES_ITEMS = [f"{m}##path" for m in L.INSERT_MODES] \
    + [f"{b}##path" for b in (L.BTN_CLEAR, L.BTN_RESET, L.BTN_FIT)] + [L.ALPHA_COMBO]
SPEED_ITEMS = [L.BTN_PLAY + L.BTN_PLAY_PAUSE, L.BTN_STOP, L.LOOP_COMBO, f"{L.FRAMES_INPUT}/-", f"{L.FRAMES_INPUT}/+"] \
    + [f"{L.SPEED_MODE_NAMES[m]}##speed" for m in L.INSERT_MODES] \
    + [f"{b}##speed" for b in (L.BTN_CLEAR, L.BTN_RESET, L.BTN_FIT)]


def test_toolbars_wrap_in_a_narrow_window(tmp_path):
    seen = {}

    def body(ctx, app):
        for window, items in ((L.KEYFRAMES_WINDOW, KEYFRAMES_ITEMS), (L.SPEED_WINDOW, SPEED_ITEMS)):
            win = ctx.window_info(f"//{window}").window
            right = win.pos.x + win.size.x
            rows = set()
            for item in items:
                info = ctx.item_info(f"//{window}/{item}")
                assert info.id_ != 0, f"{item} not found in {window}"
                r = info.rect_full
                assert r.max.x <= right + 0.5, f"{window}/{item} is cut off ({r.max.x:.0f} > {right:.0f})"
                rows.add(round(r.min.y))
            seen[window] = len(rows)
        for w in app.windows():
            assert w.canvas.view.height > 100          # the canvas keeps most of the window
        screenshot(ctx, "toolbar_narrow")
        # the toolbar still works after wrapping
        ctx.item_click(f"//{L.KEYFRAMES_WINDOW}/{L.MODE_START}##path")
        assert app.keyframes.insert_mode == L.MODE_START

    app = run_app(body, tmp_path, window_size=(620, 560))
    assert not app.exceptions
    assert seen[L.KEYFRAMES_WINDOW] >= 2 and seen[L.SPEED_WINDOW] >= 3   # it did wrap


def test_fit_text(tmp_path):
    def body(ctx, app):
        from kfeditor.ui.toolbar import fit_text
        from kfeditor.ui.toolbar import text_w as _text_w
        s = "a long message " * 20
        short = fit_text(s, 200.0)
        assert short.endswith("...") and _text_w(short) <= 200.0 and s.startswith(short[:-3])
        assert fit_text("ok", 200.0) == "ok"

    run_app(body, tmp_path)
