"""The canvases' right-click menu and pinning from the editor.

A right-click without a drag (a right drag pans) opens one menu per window:
on a point, Remove and Pin / Unpin; on the canvas, Insert here; always Fit
view, and in the Speed Curve window the easing presets.  What the menu
offers is worked out once, when it opens (``open_at``), not every frame.

Pinning (docs/scene-format.md, "Pins"):

- a speed point ``S[j]`` is pinned to the keyframe whose distance is
  nearest its own (``pin_candidate``), offered only when that pin would be
  valid;
- a keyframe ``P[i]`` is pinned at the current time (``pin_at_time``
  inserts the speed point, or moves the one already pinned).

P does the same from the keyboard on the hovered or selected point.  Every
change is a :mod:`kfeditor.core.editing.timed_edits` operation through the window's
``edit`` (one undo step); a refusal shows its reason in the status line.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui
from numpy.typing import ArrayLike

from kfeditor.core.editing import timed_edits as te
from kfeditor.core.edits import EditResult
from kfeditor.core.timing import pins as pn
from kfeditor.core.timing.presets import PRESETS, preset_points
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.imgui_ids import MODE_KEYS, mode_name
from kfeditor.ui.selection import remove_selection

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.ui.protocols import CurveWin


def pin_candidate(scene: "Scene", j: int) -> tuple[int | None, str]:
    """The keyframe speed point ``S[j]`` would be pinned to -- the unpinned
    interior keyframe whose distance is nearest ``S[j]``'s -- and ``""``;
    or ``(None, why not)`` when no such pin would be valid."""
    n, m = scene.path.n_points, scene.speed.n_points
    if not 2 <= j <= m - 3:
        return None, f"point {j} cannot be pinned (only points strictly between (0, 0) and (1, 1) can)"
    if pn.pin_of_point(scene.pins, j) is not None:
        return None, f"point {j} is already pinned"
    ks = np.array([i for i in range(2, n - 2) if pn.pin_of_keyframe(scene.pins, i) is None], dtype=np.int64)
    if not len(ks):
        return None, "no keyframe to pin to (only keyframes strictly between the first and the last can be pinned)"
    d = pn.distances_from_lengths(scene.path.segment_lengths, ks)
    i = int(ks[int(np.argmin(np.abs(d - scene.speed.points[j, 1])))])
    r = te.pin(scene.copy(), i, j)
    return (i, "") if r.ok else (None, r.reason)


def _refusal(win: CurveWin, r: EditResult, what: str, more: str = "") -> None:
    """``what: why``, the why said once (``EditResult.why``), then ``more``."""
    win.say(f"{what}: {r.why or r.reason}{more}", error=True)


def _edit_and_say(win: CurveWin, label: str, op: Callable[["Scene"], EditResult], what: str,
                  done: Callable[[], str]) -> EditResult:
    """Run ``op`` as the undoable edit ``label``; say ``done()`` (built after
    the edit) when it is applied, the refusal prefixed with ``what`` when not.
    Serves pinning a point, pinning a keyframe now and unpinning."""
    r = win.edit(label, op, report=False)
    if r:
        win.say(done())
    else:
        _refusal(win, r, what)
    return r


def span_time(win: CurveWin, t: float, what: str) -> tuple[float | None, EditResult | None]:
    """Global time ``t`` as the active object's local pin time
    (``span_axis.pin_time``), or the refusal, said in the window."""
    from kfeditor.ui.span_axis import pin_time
    local, refused = pin_time(win.app.scene, float(t), what)
    if refused is not None:
        win.say(refused.reason, error=True)
    return local, refused


def pin_point(win: CurveWin, j: int, i: int | None = None) -> EditResult:
    """Pin speed point ``j`` (to keyframe ``i``, default the candidate)."""
    scene = win.app.scene
    if i is None:
        i, why = pin_candidate(scene, j)
        if i is None:
            win.say(why if why.startswith("cannot") else f"cannot pin: {why}", error=True)
            return EditResult.refused(why)
    return _edit_and_say(win, "pin", lambda s: te.pin(s, i, j), "cannot pin",
                         lambda: f"point {j} pinned to keyframe {i}: "
                                 f"the object reaches it at t = {scene.speed.points[j, 0]:.4g}")


def pin_keyframe_now(win: CurveWin, i: int) -> EditResult:
    """Pin keyframe ``i`` at the current time (``timed_edits.pin_at_time``);
    a refusal also names the frames where the pin would hold."""
    g = win.app.time
    obj = win.app.scene
    N = obj.frames
    t, refused = span_time(win, g, f"cannot pin keyframe {i}")
    if refused is not None:
        return refused
    local = "" if t == g else f" (local time {t:.4g})"
    r = win.edit("pin at current time", lambda s: te.pin_at_time(s, i, t), report=False)
    if r:
        win.say(f"keyframe {i} pinned at t = {g:.4g}{local}")
        return r
    interior = 2 <= i <= obj.path.n_points - 3
    span = pin_frames(obj, i) if interior else None
    more = (f" (it holds at frames {span[0]} to {span[1]})" if span is not None
            else " (no frame holds it with the speed curve as it is)" if interior
            else "")
    _refusal(win, r, f"cannot pin keyframe {i} at frame {g * (N - 1):.4g}", more)
    return r


def pin_frames(obj: "Scene", i: int) -> tuple[int, int] | None:
    """The whole frames of the timeline (global time ``k / (frames - 1)``)
    at which keyframe ``P[i]`` of the active object could be pinned, as
    ``(first, last)``, or None: ``timed_edits.pin_frame_range`` where the
    object's span is the whole timeline, else its local time range taken to
    global frames and each end checked there."""
    import math

    from kfeditor.ui.span_axis import local_time_at, span_of, to_global
    a, b = span_of(obj)
    if (a, b) == (0.0, 1.0):
        return te.pin_frame_range(obj, i)
    rng = te.pin_time_range(obj, i)
    if rng is None:
        return None
    N = obj.frames
    lo = max(1, math.ceil(to_global(obj, rng[0]) * (N - 1) - 1e-9))
    hi = min(N - 2, math.floor(to_global(obj, rng[1]) * (N - 1) + 1e-9))

    def holds(k: int) -> bool:
        g = k / (N - 1)
        return a < g < b and te.pin_holds_at(obj, i, local_time_at(obj, g))
    while lo <= hi and not holds(lo):
        lo += 1
    while hi >= lo and not holds(hi):
        hi -= 1
    return (lo, hi) if lo <= hi else None


def unpin(win: CurveWin, i: int) -> EditResult:
    """Remove the pin on keyframe / point ``i`` of the window's curve."""
    where = {"keyframe": i} if win.kind == "path" else {"point": i}
    return _edit_and_say(win, "unpin", lambda s: te.unpin(s, **where), f"cannot unpin {win.noun} {i}",
                         lambda: f"unpinned {win.noun} {i}")


def is_pinned(win: CurveWin, i: int) -> bool:
    pins = win.app.scene.pins
    return (pn.pin_of_keyframe(pins, i) if win.kind == "path" else pn.pin_of_point(pins, i)) is not None


def toggle_pin(win: CurveWin, i: int) -> EditResult:
    """The P key: unpin a pinned point / keyframe, pin an unpinned one."""
    if is_pinned(win, i):
        return unpin(win, i)
    return pin_keyframe_now(win, i) if win.kind == "path" else pin_point(win, i)


def apply_preset(win: CurveWin, name: str) -> EditResult:
    """Replace the speed curve by preset ``name``: one undo step; the pins go."""
    points = preset_points(name)
    win.end_drag()
    win.reset_interaction()
    r = win.app.edit(f"preset {name}", lambda s: te.set_speed_points(s, points), window=win,
                     refused=f"cannot apply {name}")
    if r:
        win.say_done(f"speed curve: {name}", r)
    return r


# -- the menu ----------------------------------------------------------------------------


def open_at(win: CurveWin, index: int | None, world: ArrayLike) -> None:
    """Open the menu of ``win`` for point ``index`` (None: the canvas at ``world``)."""
    menu = {"index": index, "world": np.array(world, dtype=np.float64), "pin_to": None, "why": ""}
    if index is not None and win.kind == "speed" and not is_pinned(win, index):
        menu["pin_to"], menu["why"] = pin_candidate(win.app.scene, index)
    win.menu = menu
    if index is not None and index not in win.selection:
        win.selected = index                     # a point of the selection keeps the selection
    imgui.open_popup(L.CTX_MENU)


def gui(win: CurveWin) -> None:
    """Draw the menu while it is open (call every frame inside the window)."""
    if not imgui.begin_popup(L.CTX_MENU):
        return
    if imgui.is_key_pressed(imgui.Key.escape, False):
        imgui.close_current_popup()
        imgui.end_popup()
        return
    menu = getattr(win, "menu", None) or {"index": None, "world": np.zeros(2), "pin_to": None, "why": ""}
    i = menu["index"]
    if i is not None and i >= len(win.curve().points):
        i = None                                   # the curve changed under the menu (undo)
    if i is not None:
        imgui.text_disabled(f"{win.noun} {i}")
        k = len(win.selection) if i in win.selection else 1
        if imgui.menu_item(L.CTX_REMOVE if k == 1 else f"Remove {k} {win.noun}s{L.CTX_REMOVE[6:]}", "Del",
                           False)[0]:
            remove_selection(win) if k > 1 else win.remove(i)
        if is_pinned(win, i):
            if win.kind == "path" and imgui.menu_item(f"Move pin to current time{L.CTX_PIN_NOW}", "", False)[0]:
                pin_keyframe_now(win, i)
            if imgui.menu_item(L.CTX_UNPIN, "P", False)[0]:
                unpin(win, i)
        elif win.kind == "path":
            if imgui.menu_item(f"Pin at current time (t = {win.app.time:.3f}){L.CTX_PIN_NOW}", "P", False)[0]:
                pin_keyframe_now(win, i)
        else:
            k = menu["pin_to"]
            label = f"Pin to keyframe {k}" if k is not None else "Pin to keyframe"
            if imgui.menu_item(f"{label}{L.CTX_PIN_TO}", "P", False, k is not None)[0]:
                pin_point(win, i, k)
            if k is None and menu["why"]:
                imgui.set_item_tooltip(menu["why"])
    else:
        mode = MODE_KEYS[win.insert_mode]
        if imgui.menu_item(f"Insert {win.noun} here ({mode_name(win.kind, mode)}){L.CTX_INSERT}", "", False)[0]:
            r = win.insert(menu["world"], mode)
            win.app.end_gesture()
            if r:
                win.selected = r.index
                win.say_done(f"inserted {win.noun} {r.index} ({mode_name(win.kind, mode)})", r)
    imgui.separator()
    if imgui.menu_item(L.CTX_FIT, "F", False)[0]:
        win.fit()
    if win.kind == "speed" and imgui.begin_menu(L.CTX_PRESETS):
        for name in PRESETS:
            if imgui.menu_item(name, "", False)[0]:
                apply_preset(win, name)
        imgui.end_menu()
    imgui.end_popup()
