"""What the editor said, kept: every status-line message and refusal of
both windows, every file error and every exception caught in a frame, with
its time and where it was said.  A status line gives way to the hint after a
few seconds (``CurveWindow.MESSAGE_SECONDS``); View > Messages shows the
log, newest last, with Copy and Clear.

:class:`MessageLog` holds the entries and uses no imgui (tested on its
own); :func:`log_window` draws it.
"""
from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L

ERROR_COLOR = (0.95, 0.42, 0.40, 1.0)     # light red: readable on the window's dark background


@dataclass(frozen=True)
class Entry:
    when: float          # seconds since the epoch
    source: str          # the window (or "File", "Editor") that said it
    text: str
    error: bool
    gesture: int | None = None   # said during this gesture (a drag): see MessageLog.add

    def line(self, mark_errors: bool = True) -> str:
        """``HH:MM:SS  source: text``; ``mark_errors``: refusals and errors
        say so in words (on screen their colour does)."""
        mark = "refused/error: " if self.error and mark_errors else ""
        return f"{time.strftime('%H:%M:%S', time.localtime(self.when))}  {self.source}: {mark}{self.text}"


class MessageLog:
    """The last ``limit`` messages, oldest first."""

    def __init__(self, limit: int = 500, clock: Callable[[], float] = time.time) -> None:
        self.entries: deque[Entry] = deque(maxlen=limit)
        self.clock = clock
        self.added = 0            # entries added or refreshed (the window scrolls to the end on a change)
        self.open = False         # the Messages window is shown
        self.shown = -1           # ``added`` when the window last scrolled to the end

    def add(self, source: str, text: str, error: bool = False, gesture: int | None = None) -> None:
        """Keep ``text`` (an empty one is not kept).

        A drag says where the point is, or why it stopped, every frame:
        messages said during one ``gesture`` (an id) keep only the latest of
        each kind (message, refusal) per window, so a long drag is one or two
        entries and does not push older ones out.  The same text again
        within a second from the same place only refreshes its time."""
        text = " ".join(str(text).split())
        if not text:
            return
        now = self.clock()
        n = len(self.entries)
        for k in range(n - 1, max(n - 8, 0) - 1, -1):    # (a gesture's entries are among the last few)
            e = self.entries[k]
            same_gesture = gesture is not None and e.gesture == gesture
            repeat = k == n - 1 and e.text == text and now - e.when < 1.0
            if e.source == source and e.error == error and (same_gesture or repeat):
                del self.entries[k]                      # replaced by the latest word, at the end
                break
        self.entries.append(Entry(now, source, text, error, gesture))
        self.added += 1

    def errors(self) -> int:
        return sum(e.error for e in self.entries)

    def as_text(self) -> str:
        """Every entry, one per line (what Copy puts on the clipboard)."""
        return "\n".join(e.line() for e in self.entries)

    def clear(self) -> None:
        self.entries.clear()


def log_window(log: MessageLog) -> None:
    """The Messages window, while ``log.open``: a floating window of its own
    (closed with its x or Esc), newest entry last and scrolled into view."""
    if not log.open:
        return
    imgui.set_next_window_size(imgui.ImVec2(640, 300), imgui.Cond_.first_use_ever)
    vp = imgui.get_main_viewport()
    imgui.set_next_window_pos(imgui.ImVec2(vp.pos.x + vp.size.x * 0.5, vp.pos.y + vp.size.y * 0.5),
                              imgui.Cond_.first_use_ever, imgui.ImVec2(0.5, 0.5))
    imgui.set_next_window_bg_alpha(1.0)
    visible, log.open = imgui.begin(L.WINDOW_MESSAGES, True, imgui.WindowFlags_.no_docking)
    if visible:
        n = len(log.entries)
        imgui.text_disabled(f"{n} message{'s' if n != 1 else ''}, {log.errors()} refused or failed")
        imgui.same_line()
        if imgui.small_button(L.BTN_COPY_LOG):
            imgui.set_clipboard_text(log.as_text())
        imgui.same_line()
        if imgui.small_button(L.BTN_CLEAR_LOG):
            log.clear()
        imgui.separator()
        imgui.begin_child("##entries", imgui.ImVec2(0, 0))
        imgui.push_text_wrap_pos(0.0)                 # long reasons wrap at the window's edge
        for e in log.entries:
            if e.error:
                imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(*ERROR_COLOR))
            imgui.text_unformatted(e.line(mark_errors=False))
            if e.error:
                imgui.pop_style_color()
        imgui.pop_text_wrap_pos()
        if log.added != log.shown:                     # something new: show it
            imgui.set_scroll_here_y(1.0)
            log.shown = log.added
        imgui.end_child()
        if imgui.is_window_focused(imgui.FocusedFlags_.root_and_child_windows) and \
                imgui.is_key_pressed(imgui.Key.escape, False):
            log.open = False
    imgui.end()
