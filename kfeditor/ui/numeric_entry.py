"""Typed values for the selected point, in each window's toolbar.

Keyframes window: x, y and the keyframe's arrival frame -- typing a frame
pins the keyframe there (``timed_edits.pin_at_time``: creates or moves its
pin).  Speed Curve window: time and distance (distance read-only for a
pinned point: it is its keyframe's).  A value applies when the field is
left (Enter or focus loss), validated like any edit of that point: refused
with the reason in the status line, one undo step each.  The fields show
the primary selected point (the one last clicked).  With several points
selected, a typed x / y (time / distance) moves all of them by the amount
it moves the primary, as dragging the primary would: one group edit, all
or nothing.  A typed frame pins the primary keyframe only.  Which point the
fields show is written before them ("keyframe 4 of 3 selected").

A relative entry: ``+10`` (or ``+=10``, ``-=10``) moves
every selected point by that many units along the field's axis (a frame:
the primary keyframe's arrival by that many frames); a plain number, also
a negative one, is the value itself.
"""
from __future__ import annotations

import re
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.editing import group_edits as ge
from kfeditor.core.editing import timed_edits as te
from kfeditor.core.timing import pins as pn
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.context_menu import pin_frames, span_time
from kfeditor.ui.toolbar import flow, text_w

if TYPE_CHECKING:
    from kfeditor.ui.protocols import CurveWin

ENTRY_FIELDS = {"path": ("x", "y", "frame"), "speed": ("time", "distance")}
RELATIVE = re.compile(r"^\s*(\+=?|-=)\s*(\S.*)$")


def parse_entry(text: str) -> tuple[float, bool]:
    """A typed field: ``(value, relative)``.  ``"12.5"`` and ``"-3"`` are
    values; ``"+10"``, ``"+=10"`` and ``"-=10"`` (``-10``) are changes.
    Raises ValueError (with what was wrong) for anything else."""
    m = RELATIVE.match(text)
    body = m.group(2) if m else text
    try:
        v = float(body.strip())
    except ValueError:
        raise ValueError(f"{text.strip()!r} is not a number (type a value, or +10 / -=10 to move by that much)"
                         ) from None
    if m and m.group(1) == "-=":
        v = -v
    return v, bool(m)


def field_id(kind: str, name: str) -> str:
    """The ImGui label of field ``name`` in window ``kind`` (for tests too)."""
    return L.NUM_FIELD.format(kind=kind, name=name)


class NumericFields:
    """The fields of one window; ``typed`` holds values not applied yet."""

    def __init__(self) -> None:
        self.typed: dict[str, str] = {}
        self._times_key = None
        self._times: np.ndarray = np.zeros(0)

    def arrival_frame(self, win: CurveWin, i: int) -> float | None:
        """Arrival frame ``T * (N - 1)`` of control point ``i`` (None: virtual)."""
        scene = win.app.scene
        n = scene.path.n_points
        if not 1 <= i <= n - 2:
            return None
        key = win.app.scene_key()
        if key != self._times_key:
            self._times_key, self._times = key, np.asarray(scene.keyframe_times())
        if i - 1 >= len(self._times):
            return None
        return float(self._times[i - 1]) * (scene.frames - 1)

    def values(self, win: CurveWin, i: int) -> dict[str, float | None]:
        p = win.curve().points[i]
        if win.kind == "path":
            return {"x": float(p[0]), "y": float(p[1]), "frame": self.arrival_frame(win, i)}
        from kfeditor.ui.span_axis import to_global
        return {"time": to_global(win.app.scene, float(p[0])), "distance": float(p[1])}   # time: global

    def read_only(self, win: CurveWin, i: int | None, name: str, value: float | None) -> bool:
        if i is None or value is None:
            return True
        if win.kind == "speed":
            m = len(win.curve().points)
            if i in (1, m - 2):
                return True                       # (0, 0) and (1, 1) are fixed
            return name == "distance" and pn.pin_of_point(win.app.scene.pins, i) is not None
        return False

    def apply_text(self, win: CurveWin, i: int, name: str, text: str) -> bool:
        """Apply what was typed into field ``name`` (a value or ``+10``)."""
        try:
            v, relative = parse_entry(text)
        except ValueError as exc:
            win.say(f"cannot set {name}: {exc}", error=True)
            return False
        return self.apply(win, i, name, v, relative=relative)

    def apply(self, win: CurveWin, i: int, name: str, value: float, relative: bool = False) -> bool:
        """Apply a typed value (``relative``: a change of every selected
        point): one undo step, or a refusal with the reason."""
        scene = win.app.scene
        v = float(value)
        if not np.isfinite(v):
            win.say(f"cannot set {name}: {value} is not a finite number", error=True)
            return False
        if relative and name == "frame":
            now = self.arrival_frame(win, i)
            if now is None:
                win.say(f"cannot set {name}: {win.noun} {i} has no arrival frame", error=True)
                return False
            v = now + v
        elif relative:
            return self._apply_group(win, self.group(win, i), name, 0 if name in ("x", "time") else 1, None, v)
        if win.kind == "path" and name == "frame":
            return self._apply_frame(win, i, v)
        if win.kind == "speed" and name == "time" and tuple(scene.span) != (0.0, 1.0):
            from kfeditor.ui.span_axis import local_time_at, to_local
            a, b = scene.span
            v = local_time_at(scene, v) if a <= v <= b else to_local(scene, v)   # typed in global time
        p = np.array(win.curve().points[i], dtype=np.float64)
        axis = 0 if name in ("x", "time") else 1
        group = self.group(win, i)
        if len(group) > 1:
            return self._apply_group(win, group, name, axis, v)
        p[axis] = v
        if win.kind == "path":
            r = win.edit(f"set keyframe {name}", lambda s: te.move_keyframe(s, i, p), refused=f"cannot set {name}")
        else:
            return self._apply_speed(win, i, name, axis, p)
        if r:
            win.say_done(f"{win.noun} {i}: {name} {v:g}", r)
        return bool(r)

    @staticmethod
    def _apply_frame(win: CurveWin, i: int, v: float) -> bool:
        """Pin keyframe ``i`` at frame ``v`` of the timeline (global time; the
        pin is stored in the object's local time); where it cannot hold
        there, at the nearest frame where it can, saying why and which
        frames hold."""
        from kfeditor.ui.span_axis import local_time_at
        scene = win.app.scene
        N = scene.frames
        t, refused = span_time(win, v / (N - 1), f"cannot pin keyframe {i} at frame {v:g}")
        if refused is not None:
            return False
        trial = te.pin_at_time(scene.copy(), i, t)
        if not trial:
            span = pin_frames(scene, i)
            if span is None:
                win.say(f"cannot pin keyframe {i} at frame {v:g}: {trial.why}; no frame holds it with the "
                        f"speed curve as it is (move its neighbouring speed points, or pin it to a speed point "
                        f"with P)", error=True)
                return False
            k = int(min(max(v, span[0]), span[1]))
            tk = local_time_at(scene, k / (N - 1))
            r = win.edit(f"pin keyframe {i} at frame {k}", lambda s: te.pin_at_time(s, i, tk),
                         refused=f"cannot pin keyframe {i} at frame {k}")
            if r:
                win.say(f"keyframe {i} cannot arrive at frame {v:g} ({trial.why}): pinned at frame {k}, the "
                        f"nearest that holds (frames {span[0]} to {span[1]})", error=True)
            return bool(r)
        r = win.edit(f"pin keyframe {i} at frame {v:g}", lambda s: te.pin_at_time(s, i, t),
                     refused=f"cannot pin keyframe {i} at frame {v:g}")
        if r:
            win.say_done(f"keyframe {i} pinned at frame {v:g} (t = {t:.4g})", r)
        return bool(r)

    @staticmethod
    def _apply_speed(win: CurveWin, i: int, name: str, axis: int, p: np.ndarray) -> bool:
        """Set a speed point's time or distance; where that would break the
        curve, the nearest valid value on the way there (as a drag stops),
        saying so."""
        v = float(p[axis])
        trial = te.move_speed_point(win.app.scene.copy(), i, p)
        if trial:
            r = win.edit(f"set point {name}", lambda s: te.move_speed_point(s, i, p), refused=f"cannot set {name}")
            if r:
                win.say_done(f"point {i}: {name} {v:g}", r)
            return bool(r)
        was = float(win.curve().points[i][axis])
        r = win.edit(f"set point {name}", lambda s: te.drag_speed_point(s, i, p), refused=f"cannot set {name} {v:g}")
        if not r:
            return False
        got = float(win.curve().points[i][axis])
        if got == was:
            win.say(f"cannot set {name} {v:g}: {trial.why} (no valid value between it and {was:.6g})", error=True)
            return False
        win.say(f"{name} {v:g} would break the curve ({trial.why}): set to {got:.6g}, the nearest valid value",
                error=True)
        return True

    @staticmethod
    def group(win: CurveWin, i: int) -> list[int]:
        """The points a typed coordinate moves: the primary ``i`` first, then
        the rest of the selection."""
        m = len(win.curve().points)
        return [i, *sorted(j for j in win.selection if j != i and 0 <= j < m)]

    def _apply_group(self, win: CurveWin, group: list[int], name: str, axis: int, v: float | None,
                     delta: float | None = None) -> bool:
        """Move ``group`` by what takes its first point's coordinate ``axis``
        to ``v``; that point lands on ``v`` exactly (``p + (v - p)`` may not).
        With ``v`` None: by ``delta``."""
        i = group[0]
        if v is None:
            v = float(win.curve().points[i][axis]) + float(delta)
        else:
            delta = v - float(win.curve().points[i][axis])
        off = np.zeros(2)
        off[axis] = delta
        if not np.isfinite(delta):
            win.say(f"cannot set {name}: the move is too large", error=True)
            return False
        move = ge.move_keyframes if win.kind == "path" else ge.move_speed_points
        place = te.move_keyframe if win.kind == "path" else te.move_speed_point

        def op(s):
            r = move(s, group, off)
            pts = s.path.points if win.kind == "path" else s.speed.points
            if r and pts[i][axis] != v:                 # the last bit: set the typed value itself
                exact = np.array(pts[i], dtype=np.float64)
                exact[axis] = v
                place(s, i, exact)
            return r
        what = f"{len(group)} {win.noun}s" if len(group) > 1 else f"{win.noun} {i}"
        r = win.edit(f"move {what} ({name})", op, refused=f"cannot move {what}")
        if r:
            win.say_done(f"moved {what} by {delta:+g} in {name}", r)
        return bool(r)

    @staticmethod
    def which(win: CurveWin) -> str:
        """What the toolbar writes before the fields: the point they edit
        ("keyframe 4 of 3 selected"), or "" with nothing selected."""
        i, k = win.selected, len(win.selection)
        if i is None:
            return ""
        return f"{win.noun} {i}" + (f" of {k} selected" if k > 1 else "")

    def gui(self, win: CurveWin) -> None:
        """The fields, on the toolbar (disabled while nothing is selected)."""
        i = win.selected
        if i is not None and i >= len(win.curve().points):
            i = None
        vals = self.values(win, i) if i is not None else dict.fromkeys(ENTRY_FIELDS[win.kind])
        sp = imgui.get_style().item_spacing.x
        w = imgui.calc_text_size("-00000.000").x + 12
        if i is not None:                     # which point the fields edit
            k = len(win.selection)
            which = self.which(win)
            flow(text_w(which))
            imgui.text_disabled(which)
            imgui.set_item_tooltip("The fields show this point (the one last clicked); type +10 or -=10 to move"
                                   + (" every selected point" if k > 1 else " it") + " by that much")
        for name in ENTRY_FIELDS[win.kind]:
            value = vals[name]
            flow(text_w(name) + sp + w)
            imgui.text_disabled(name) if i is None else imgui.text(name)
            imgui.same_line()
            imgui.set_next_item_width(w)
            ro = self.read_only(win, i, name, value)
            imgui.begin_disabled(ro)
            fmt = "%.4f" if win.kind == "speed" else "%.2f"
            shown = self.typed.get(name, fmt % (value if value is not None else 0.0))
            changed, text = imgui.input_text(field_id(win.kind, name), shown, imgui.InputTextFlags_.auto_select_all)
            if changed:
                self.typed[name] = text
            if imgui.is_item_deactivated_after_edit() and name in self.typed and i is not None:
                typed = self.typed.pop(name)
                if typed.strip() != shown_value(fmt, value):
                    self.apply_text(win, i, name, typed)
            elif not imgui.is_item_active():
                self.typed.pop(name, None)
            imgui.end_disabled()
            tip = {"x": "x of the selected keyframe (Enter applies)", "y": "y of the selected keyframe",
                   "frame": "arrival frame: typing one pins the keyframe there",
                   "time": "time of the selected point", "distance": "distance (read-only when pinned)"}[name]
            if i is not None and name != "frame" and len(win.selection) > 1:
                tip += f"\n{len(win.selection)} selected: all move by the same amount (+10: each by 10)"
            elif name != "frame":
                tip += "\n+10 or -=10: move by that much"
            imgui.set_item_tooltip(tip)


def shown_value(fmt: str, value: float | None) -> str:
    """The text a field shows for ``value`` (typing it again changes nothing)."""
    return fmt % (value if value is not None else 0.0)
