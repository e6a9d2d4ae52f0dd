"""The canvas tools of both editor windows: Select (V) and Add (G), as in
After Effects (selection and pen tools), Blender and Godot's Path2D editor.

- **Select**: a click on empty canvas deselects (Shift: keeps the
  selection), a drag box-selects (Shift: adds), a double-click inserts into
  the nearest segment (the Speed Curve: the segment whose time span holds
  the click's time);
- **Add**: a click on empty canvas inserts in the toolbar's mode, Shift /
  Ctrl / Alt + click at the start / end / into the nearest segment, a drag
  box-selects; the insert preview shows where a click inserts.

In both, a press on a point selects and drags it, Shift+click toggles it.
Add is the tool while the curve has fewer than two keyframes (an empty
path has nothing to select); from two on, a window starts in Select
(``default_tool``: at start-up and after New / Open).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from imgui_bundle import imgui

from kfeditor.ui import imgui_ids as L
from kfeditor.ui.imgui_ids import MODE_KEYS, mode_name
from kfeditor.ui.toolbar import button_w, flow

if TYPE_CHECKING:
    from kfeditor.ui.protocols import CurveWin

SELECT, ADD = "select", "add"
KEYS = {SELECT: imgui.Key.v, ADD: imgui.Key.g}
ON_COLOR = imgui.ImVec4(0.20, 0.45, 0.85, 1.0)


def editable_count(win: CurveWin) -> int:
    """Keyframes the user placed (path) / points of the speed curve's
    segments ((0, 0) and (1, 1) included): what a Select would select."""
    return max(len(win.curve().points) - 2, 0)


def default_tool(win: CurveWin) -> str:
    """Add while the curve has fewer than two keyframes, else Select."""
    return ADD if editable_count(win) < 2 else SELECT


def follow_curve(win: CurveWin) -> None:
    """Once a curve has fewer than two keyframes (Clear, a removal, an
    undo), the tool is Add: there is nothing to select but a click adds."""
    if win.tool != ADD and editable_count(win) < 2:
        win.tool = ADD


def choose(win: CurveWin, tool: str) -> None:
    """The toolbar button or key V / G."""
    if tool == SELECT and editable_count(win) < 2:
        win.say(f"Add stays the tool while there are fewer than two {win.noun}s: click to add one", error=True)
        return
    if tool != win.tool:
        win.tool = tool
        win.preview.clear()
        win.pending = None
    win.say(f"{L.TOOL_NAMES[tool]} tool: {click_text(win)}")


def keys(win: CurveWin) -> None:
    """V: Select, G: Add (without Ctrl; P stays pin / unpin)."""
    io = imgui.get_io()
    if io.key_ctrl or io.key_alt:
        return
    for tool, key in KEYS.items():
        if imgui.is_key_pressed(key, False):
            choose(win, tool)


def click_text(win: CurveWin) -> str:
    """What a click on empty canvas does in the current tool (the hint line)."""
    if win.tool == SELECT:
        where = "the segment at its time" if win.kind == "speed" else "the nearest segment"
        return (f"click: deselect · drag: box select (Shift: add) · double-click: insert into {where}"
                " · G: Add tool")
    mode = mode_name(win.kind, MODE_KEYS[win.insert_mode])
    mods = "/".join(mode_name(win.kind, m) for m in ("start", "end", "nearest"))
    return (f"click: insert ({mode}); Shift/Ctrl/Alt+click: {mods} · drag: box select (Shift: add)"
            " · V: Select tool")


def toolbar(win: CurveWin, first_on_line: bool = True) -> None:
    """The two tool buttons, the current one lit."""
    for k, tool in enumerate((SELECT, ADD)):
        label = L.TOOL_BUTTON[tool].format(kind=win.kind)
        if k or not first_on_line:
            flow(button_w(label))
        on = win.tool == tool
        if on:                 # the current tool: lit like a pressed button, white text
            imgui.push_style_color(imgui.Col_.button, ON_COLOR)
            imgui.push_style_color(imgui.Col_.button_hovered, ON_COLOR)
            imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(1, 1, 1, 1))
        if imgui.button(label):
            choose(win, tool)
        if on:
            imgui.pop_style_color(3)
        imgui.set_item_tooltip(L.TOOL_TIPS[win.kind][tool])
