"""Selections in both editor windows.

A window keeps ``selection`` (a set of control-point indices) and
``primary`` (the point last clicked: the renderer rings it, the numeric
fields show it).  Click selects, Shift+click toggles, a drag that starts on
empty canvas draws a box (Shift: adds), Ctrl+A selects all, Esc clears; a
click on empty canvas (the mouse moved less than ``CLICK_SLOP_PX``)
deselects in the Select tool and inserts in the Add tool (``tools``).
Dragging a selected point moves the whole selection, arrows nudge it by
screen pixels (1, Shift: 10), Delete removes it -- each one undo step through
:mod:`kfeditor.core.editing.group_edits` (speed curve: all or nothing, drags stop
at the last valid offset).
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Iterable

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.core.editing import group_edits as ge
from kfeditor.render import style
from kfeditor.render.ring_sprite import ring_origin
from kfeditor.ui import imgui_ids as L
from kfeditor.ui import snapping, tools
from kfeditor.ui.canvas import rgba32

if TYPE_CHECKING:
    from kfeditor.ui.protocols import CurveWin

CLICK_SLOP_PX = 4.0
"""A press on empty canvas that moves less than this is a click (deselect / insert), farther a box."""
MAX_RINGS = 4000
"""Selection rings drawn as overlays at most (thinned to one per 2-pixel cell first)."""


def selectable(win: CurveWin) -> np.ndarray:
    """Indices a box or Ctrl+A may select: every control point of the path;
    on the speed curve all but the fixed (0, 0) and (1, 1)."""
    m = len(win.curve().points)
    idx = np.arange(m)
    if win.kind == "speed" and m >= 4:
        idx = idx[(idx != 1) & (idx != m - 2)]
    return idx


def set_selection(win: CurveWin, indices: Iterable[int], primary: int | None = None) -> None:
    win.selection = {int(i) for i in indices}
    if primary is None or primary not in win.selection:
        primary = max(win.selection) if win.selection else None
    win.primary = primary


def remember(win: CurveWin) -> tuple[int, list[int], int | None, np.ndarray]:
    """What :func:`restore` needs to keep the selection over an undo / redo."""
    P = np.asarray(win.curve().points)
    idx = sorted(i for i in win.selection if i < len(P))
    return len(P), idx, win.primary, P[idx].copy()


def restore(win: CurveWin, kept: tuple[int, list[int], int | None, np.ndarray]) -> None:
    """The selection after an undo / redo, where its points still exist: the
    same indices when the curve kept its number of points (the edit moved
    them), else the points found at the same coordinates."""
    n, idx, primary, xy = kept
    P = np.asarray(win.curve().points)
    if len(P) == n:
        set_selection(win, [i for i in idx if i < len(P)], primary)
        return
    chosen, new_primary = [], None
    for i, p in zip(idx, xy):
        hit = np.flatnonzero((P == p).all(axis=1))
        if len(hit):
            j = int(hit[np.argmin(np.abs(hit - i))])
            chosen.append(j)
            if i == primary:
                new_primary = j
    set_selection(win, chosen, new_primary)


def prune(win: CurveWin) -> None:
    """Drop indices the curve no longer has (an undo, a removal elsewhere)."""
    m = len(win.curve().points)
    if any(i >= m for i in win.selection):
        set_selection(win, [i for i in win.selection if i < m], win.primary)


def describe(win: CurveWin, i: int) -> str:
    m = len(win.curve().points)
    if win.kind == "path" and i in (0, m - 1):
        return (f"virtual keyframe {i}: drag to shape the end of the path (virtual keyframes cannot be removed;"
                " they go with the last keyframes)")
    if win.kind == "speed" and i in (1, m - 2):
        return f"point {i} is fixed at {'(0, 0)' if i == 1 else '(1, 1)'}"
    k = len(win.selection)
    more = f" ({k} selected: drag moves them all)" if k > 1 else ""
    return (f"{win.noun} {i}{more}: drag to move, arrows nudge 1 screen px (Shift: 10), Del removes, P pins,"
            " right-click for more")


def press_point(win: CurveWin, i: int, toggle: bool) -> None:
    """A left press on point ``i``: toggle it (Shift), or select it (keeping
    a selection it belongs to) and start dragging the selection."""
    if toggle:
        if i in win.selection:
            win.selection.discard(i)
            set_selection(win, win.selection, win.primary if win.primary != i else None)
            win.say(f"{win.noun} {i} left the selection ({len(win.selection)} selected)")
        else:
            win.selection.add(i)
            win.primary = i
            win.say(f"{win.noun} {i} added ({len(win.selection)} selected)")
        return
    if i not in win.selection:
        set_selection(win, [i], i)
    win.primary = i
    n = len(win.selection)
    win.app.begin_gesture(f"move {win.noun}" if n == 1 else f"move {n} {win.noun}s")
    win.drag = (i, win.curve().points[i] - win.canvas.mouse_world)
    win.say(describe(win, i))


def box_indices(win: CurveWin, a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Selectable points inside the screen box with corners ``a``, ``b`` (canvas pixels)."""
    P = win.curve().points
    idx = selectable(win)
    if len(idx) == 0:
        return idx
    S = win.canvas.view.world_to_screen(P[idx])
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    inside = ((S >= lo) & (S <= hi)).all(axis=1)
    return idx[inside]


def track_press_on_canvas(win: CurveWin) -> None:
    """After a press on empty canvas (``win.pending``): past ``CLICK_SLOP_PX``
    it becomes a box; on release the box selects, a click inserts."""
    p = win.pending
    if p is None:
        return
    cv = win.canvas
    if cv.left_down:
        if win.box is None and np.hypot(*(cv.mouse_local - p["local"])) > CLICK_SLOP_PX * cv.px:
            win.box = {"start": p["local"].copy(), "add": p["add"]}
        if win.box is not None:
            win.box["end"] = cv.mouse_local.copy()
        return
    win.pending = None
    if win.box is not None:
        box, win.box = win.box, None
        inside = box_indices(win, box["start"], box.get("end", box["start"]))
        chosen = (win.selection | set(inside.tolist())) if box["add"] else set(inside.tolist())
        set_selection(win, chosen, win.primary)
        win.say(f"{len(win.selection)} {win.noun}s selected" if win.selection else "nothing selected")
        return
    if p.get("tool") == "select":              # Select: a click on empty canvas deselects
        if not p["add"] and win.selection:
            set_selection(win, [])
            win.say("nothing selected")
        return
    win.click_insert(p["world"], p["mode"])


def draw_box(win: CurveWin, dl: imgui.ImDrawList) -> None:
    if win.box is None or "end" not in win.box:
        return
    o = win.canvas.origin
    a, b = win.box["start"] + o, win.box["end"] + o
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    dl.add_rect_filled(imgui.ImVec2(*lo), imgui.ImVec2(*hi), rgba32(style.SELECTED_COLOR, 0.08))
    dl.add_rect(imgui.ImVec2(*lo), imgui.ImVec2(*hi), rgba32(style.SELECTED_COLOR, 0.8), thickness=win.canvas.px)


def draw_rings(win: CurveWin, dl: imgui.ImDrawList) -> int:
    """Rings around the selected points other than the primary one (the
    renderer rings that one), visible ones only, one per 2-pixel cell.
    Returns how many were drawn."""
    others = [i for i in win.selection if i != win.primary]
    if not others:
        return 0
    P = win.curve().points
    m = len(P)
    idx = np.array(sorted(others), dtype=np.int64)
    idx = idx[idx < m]
    S = win.canvas.to_screen(P[idx])
    x0, y0, x1, y1 = win.canvas.rect
    vis = (S[:, 0] >= x0 - 20) & (S[:, 0] <= x1 + 20) & (S[:, 1] >= y0 - 20) & (S[:, 1] <= y1 + 20)
    idx, S = idx[vis], S[vis]
    if len(idx) > 64:
        _, first = np.unique(np.floor(S / 2.0).astype(np.int64), axis=0, return_index=True)
        keep = np.sort(first)[:MAX_RINGS]
        idx, S = idx[keep], S[keep]
    col = rgba32(style.SELECTED_COLOR)
    k = win.canvas.px
    big = (0.5 * (style.TEAPOT_SIZE_PX + 10.0) if win.kind == "path" else 0.5 * style.RING_SIZE_PX) * k
    small = 0.5 * style.RING_SIZE_PX * k
    # One textured quad per ring (render.ring_sprite): an ImGui circle is a
    # hundred-odd triangles, which a thousand rings make slow on a software
    # rasterizer; without a picture (no GL) the circles are drawn.
    tex = win.painter.ring_texture(big, 2.0 * k)
    for i, (x, y) in zip(idx.tolist(), S.tolist()):
        if i in (0, m - 1):                      # virtual keyframes: squares
            dl.add_rect(imgui.ImVec2(x - small, y - small), imgui.ImVec2(x + small, y + small), col, thickness=2.0 * k)
        elif tex is not None:
            x0, y0 = ring_origin(x, y, tex[1])
            dl.add_image(imgui.ImTextureRef(tex[0]), imgui.ImVec2(x0, y0), imgui.ImVec2(x0 + tex[1], y0 + tex[1]),
                         imgui.ImVec2(0, 0), imgui.ImVec2(1, 1), col)
        else:
            dl.add_circle(imgui.ImVec2(x, y), big, col, thickness=2.0 * k)
    return len(idx)


# -- edits of the selection ------------------------------------------------------------


def _sorted(win: CurveWin) -> list[int]:
    return sorted(win.selection)


def _precision(win: CurveWin) -> float:
    return 1.0 / float(max(win.canvas.view.scale))


def _group_drag_op(win: CurveWin):
    return ge.drag_keyframes if win.kind == "path" else ge.drag_speed_points


def group_drag_to(win: CurveWin, anchor: int, target: ArrayLike) -> None:
    """Drag the selection so point ``anchor`` goes to ``target`` (as far as it may)."""
    idx, prec = _sorted(win), _precision(win)
    off = np.asarray(target, dtype=np.float64) - win.curve().points[anchor]
    op = _group_drag_op(win)
    # Each frame of a path drag measures the lengths it changed and fits
    # arc-table rows only where a query lands; the gesture's end completes
    # the table (App.edit, App.end_gesture).
    r = win.edit(f"move {win.noun}s", lambda s: op(s, idx, off, prec), report=False, defer_rows=win.kind == "path")
    if not r.ok:
        why = r.reason.replace("move refused: ", "")
        win.say(f"cannot move the selection: {why}", error=True)
    elif r.reason:
        win.say(r.reason, error=True)
    else:
        p = win.curve().points[anchor]
        win.say(f"{len(idx)} {win.noun}s moved ({win.noun} {anchor} at {p[0]:.4g}, {p[1]:.4g})")


def nudge(win: CurveWin, dx_px: float, dy_px: float) -> None:
    """Move the selection by a screen offset (y up), one undo step,
    stopped at the last valid offset like a drag."""
    idx, prec = _sorted(win), _precision(win)
    sc = win.canvas.view.scale
    off = np.array([dx_px / float(sc[0]), dy_px / float(sc[1])])
    op = _group_drag_op(win)
    r = win.edit(f"nudge {win.noun}s", lambda s: op(s, idx, off, prec), report=False)
    if not r.ok:
        win.say(f"cannot nudge: {r.reason.replace('move refused: ', '')}", error=True)
    elif r.reason:
        win.say(r.reason, error=True)
    else:
        d = abs(dx_px + dy_px)
        units = float(np.hypot(*off))
        win.say(f"nudged {len(idx)} {win.noun}{'s' if len(idx) > 1 else ''} by {d:g} screen px"
                f" ({units:.3g} {'units' if win.kind == 'path' else 'in ' + ('time' if dx_px else 'distance')})")


def remove_selection(win: CurveWin) -> None:
    """Delete: the selection as one undo step (one point: the window's own remove)."""
    idx = _sorted(win)
    if not idx:
        return
    if len(idx) == 1:
        win.remove(idx[0])
        return
    win.end_drag()
    op = ge.remove_keyframes if win.kind == "path" else ge.remove_speed_points
    r = win.edit(f"remove {len(idx)} {win.noun}s", lambda s: op(s, idx), refused="cannot remove the selection")
    if r:
        win.reset_interaction()
        win.say(r.reason or f"removed {len(idx)} {win.noun}s")
        if win.kind == "path" and win.curve().n_points == 0:
            win.fit()                        # nothing left to keep in view: the empty view, as Clear shows it


def select_all(win: CurveWin) -> None:
    set_selection(win, selectable(win), win.primary)
    win.say(f"{len(win.selection)} {win.noun}s selected")


def keys(win: CurveWin) -> None:
    """Ctrl+A, Esc, arrows (nudge; with nothing selected they step frames,
    see ``timebar.frame_keys``), Delete -- for the window the keys go to."""
    io = imgui.get_io()
    pressed = imgui.is_key_pressed
    if io.key_ctrl and pressed(imgui.Key.a, False):
        select_all(win)
    if pressed(imgui.Key.escape, False):
        set_selection(win, [])
        win.box = win.pending = None
    if win.selection and not io.key_ctrl and win.drag is None:
        step = 10.0 if io.key_shift else 1.0
        for k, d in ((imgui.Key.left_arrow, (-step, 0.0)), (imgui.Key.right_arrow, (step, 0.0)),
                     (imgui.Key.up_arrow, (0.0, step)), (imgui.Key.down_arrow, (0.0, -step))):
            if pressed(k):
                nudge(win, *d)
    if win.selection and (pressed(imgui.Key.delete) or pressed(imgui.Key.backspace)):
        remove_selection(win)


# -- the window's per-frame parts ---------------------------------------------------------


def drag_step(win: CurveWin) -> None:
    """One frame of a held drag: the grabbed point follows the mouse
    (snapped when snapping is on), the rest of the selection with it."""
    i, off = win.drag
    target = win.canvas.mouse_world + off
    snapping_now = snapping.active(win)
    if snapping_now:
        target, win.guides = snapping.snap(win, target, exclude=win.selection)
    else:
        win.guides = []
    if not win.canvas.mouse_moved and (not snapping_now or (
            win._snapped_at is not None and np.array_equal(win._snapped_at, target))):
        return
    win._snapped_at = np.array(target) if snapping_now else None
    if len(win.selection) > 1:
        group_drag_to(win, i, target)
    else:
        win.drag_to(i, target)


def paint_overlays(win: CurveWin) -> None:
    """Over the picture: the other selected points' rings, the rubber band,
    snapping guides and the insert preview."""
    dl = imgui.get_window_draw_list()
    cv = win.canvas
    dl.push_clip_rect(imgui.ImVec2(*cv.rect[:2]), imgui.ImVec2(*cv.rect[2:]), True)
    win.rings_drawn = draw_rings(win, dl)
    draw_box(win, dl)
    if win.guides and win.drag is not None and win.drag[0] < len(win.curve().points):
        snapping.draw_guides(win, dl, win.guides, win.curve().points[win.drag[0]])
    win.preview.draw(win, dl)
    dl.pop_clip_rect()


def hint(win: CurveWin) -> str:
    """What the mouse and keys do where the pointer is."""
    if win.hover is not None and win.hover < len(win.curve().points):
        return describe(win, win.hover) + " · Shift+click: add / remove · Ctrl+drag: snap"
    tool = f"{L.TOOL_NAMES[win.tool]} tool: {tools.click_text(win)}"
    if win.canvas.hovered:
        k = len(win.selection)
        what = (f"{k} selected: arrows nudge by 1 screen px (Shift: 10 px), Del removes, Ctrl+C copies, Esc clears · "
                if k else "")
        # the window's general hint without what the tool text just said (a drag here box-selects)
        said = ("click: insert", "shift/ctrl/alt+click", "drag: move")
        rest = " · ".join(p for p in win.hint.split(" · ") if not p.lower().startswith(said))
        return f"{what}{tool} · Ctrl+A: all · Ctrl+V: paste · " + rest
    return f"{tool} · {win.hint}"
