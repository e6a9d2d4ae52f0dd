"""Toolbar layout: items flow left to right and wrap when the window is
narrow, and a status line too long for its window is shortened."""
from __future__ import annotations

from imgui_bundle import imgui


def text_w(text: str) -> float:
    return imgui.calc_text_size(text.split("##")[0]).x


def button_w(label: str) -> float:
    return text_w(label) + 2 * imgui.get_style().frame_padding.x


def radio_w(label: str) -> float:
    return imgui.get_frame_height() + imgui.get_style().item_inner_spacing.x + text_w(label)


def flow(width: float) -> None:
    """Put the next toolbar item (or group of ``width`` pixels) on the same
    line as the previous one if it fits, else at the start of the next line,
    so a narrow window wraps its toolbar instead of cutting it off."""
    imgui.same_line()
    if imgui.get_content_region_avail().x < width:
        imgui.new_line()


def wrap_text(text: str, width: float) -> list[str]:
    """``text`` broken at spaces into lines no wider than ``width`` pixels
    (a single word wider than that gets a line of its own)."""
    lines: list[str] = []
    line = ""
    for word in text.split():
        trial = f"{line} {word}" if line else word
        if line and text_w(trial) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    return lines + [line] if line or not lines else lines


def fit_text(text: str, width: float) -> str:
    """``text``, or its start with "..." when it is wider than ``width`` pixels."""
    full_w = text_w(text)
    if full_w <= width or not text:
        return text
    n = max(int(len(text) * width / full_w) - 2, 0)
    while n > 0 and text_w(text[:n] + "...") > width:
        n -= 1
    return text[:n].rstrip() + "..."
