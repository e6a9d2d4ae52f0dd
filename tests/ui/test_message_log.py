"""The message log (View > Messages): what the status lines and the file
pop-ups said is kept after the line gives way to the hint."""
from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.message_log import MessageLog
from tests.ui.harness import click, key, needs_display, run_app, screenshot


def test_the_log_keeps_entries_in_order_and_drops_repeats():
    now = [100.0]
    log = MessageLog(limit=3, clock=lambda: now[0])
    log.add("Keyframes", "inserted  keyframe\n3")
    log.add("Keyframes", "inserted keyframe 3")            # the same, said again at once: kept once
    log.add("Keyframes", "")                               # nothing to keep
    now[0] += 2.0
    log.add("Keyframes", "inserted keyframe 3")            # a second later it is news again
    log.add("Speed Curve", "cannot insert: time goes back", error=True)
    assert [e.text for e in log.entries] == ["inserted keyframe 3"] * 2 + ["cannot insert: time goes back"]
    assert log.errors() == 1 and log.added == 4             # (a refreshed repeat counts: the window scrolls)
    log.add("File", "saved a.json")                        # the limit drops the oldest
    assert len(log.entries) == 3 and log.entries[-1].source == "File"
    lines = log.as_text().splitlines()
    assert len(lines) == 3 and "Speed Curve: refused/error: cannot insert" in lines[1]
    log.clear()
    assert not log.entries and log.as_text() == ""


def test_a_drag_is_one_entry_per_kind_and_does_not_push_older_ones_out():
    now = [0.0]
    log = MessageLog(limit=20, clock=lambda: now[0])
    log.add("File", "could not open walk.json: not a scene", error=True)
    for frame in range(600):                                # two drags, every frame a new position
        now[0] += 0.016
        gesture = 1 if frame < 300 else 2
        log.add("Speed Curve", f"point 2 at time {frame / 600:.3f}, distance 0.5", gesture=gesture)
        if frame % 7 == 0:
            log.add("Speed Curve", f"stopped at the last valid position ({frame})", error=True, gesture=gesture)
        if frame == 100:
            log.add("Keyframes", "saved a.json")              # another window meanwhile: kept
    texts = [e.text for e in log.entries]
    assert texts[0] == "could not open walk.json: not a scene"  # still there
    assert "saved a.json" in texts
    assert len(log.entries) == 6                            # the error, saved, 2 drags x (position, refusal)
    assert texts[-2:] == ["stopped at the last valid position (595)", "point 2 at time 0.998, distance 0.5"]
    for _ in range(100):                                    # one message said every frame: one entry
        now[0] += 0.016
        log.add("Keyframes", "nothing to paste")
    assert len(log.entries) == 7 and log.entries[-1].when == now[0]


@needs_display
def test_view_messages_shows_what_the_status_lines_said(tmp_path):
    seen = {}

    def body(ctx, app):
        w = app.speed
        click(ctx, w, (0.5, 0.95))                         # refused: time would run backwards
        refusal = w.status
        assert w.status_is_error and refusal
        k = app.keyframes
        click(ctx, k, app.scene.path.points[0])
        key(ctx, imgui.Key.delete)                         # a virtual keyframe: refused too
        app.session.fail("could not open walk.json: not a scene")
        texts = [(e.source, e.text, e.error) for e in app.log.entries]
        assert (L.SPEED_WINDOW, " ".join(refusal.split()), True) in texts
        assert any(s == L.KEYFRAMES_WINDOW and err for s, _, err in texts)
        assert ("File", "could not open walk.json: not a scene", True) in texts
        app.session.error_text = ""                        # (not the error pop-up here)
        ctx.menu_click(f"//{L.MAIN_MENU_BAR}/{L.MENU_VIEW}/{L.MENU_MESSAGES}")
        ctx.yield_(3)
        win = imgui.internal.find_window_by_name(L.WINDOW_MESSAGES)
        assert app.log.open and win is not None and win.active
        screenshot(ctx, "message_log")
        ctx.item_click(f"//{L.WINDOW_MESSAGES}/{L.BTN_COPY_LOG}")
        seen["clipboard"] = imgui.get_clipboard_text()
        ctx.item_click(f"//{L.WINDOW_MESSAGES}/{L.BTN_CLEAR_LOG}")
        ctx.yield_()
        seen["after_clear"] = len(app.log.entries)
        ctx.menu_click(f"//{L.MAIN_MENU_BAR}/{L.MENU_VIEW}/{L.MENU_MESSAGES}")
        ctx.yield_(2)
        seen["open"] = app.log.open
    run_app(body, tmp_path, tool="add")
    assert "refused/error" in seen["clipboard"] and "could not open walk.json" in seen["clipboard"]
    assert seen["after_clear"] == 0 and seen["open"] is False
