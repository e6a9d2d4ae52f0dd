"""Typed values for the selected point (issue 10 item 3), in each window's toolbar.

Keyframes window: x, y and the keyframe's arrival frame -- typing a frame
pins the keyframe there (``timed_edits.pin_at_time``: creates or moves its
pin).  Speed Curve window: time and distance (distance read-only for a
pinned point: it is its keyframe's).  A value applies when the field is
left (Enter or focus loss), validated like any edit of that point: refused
with the reason in the status line, one undo step each.  The fields show
the primary selected point (the one last clicked).  With several points
selected, a typed x / y (time / distance) moves all of them by the amount
it moves the primary, as dragging the primary would: one group edit, all
or nothing.  A typed frame pins the primary keyframe only.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core import group_edits as ge
from kfeditor.core import pins as pn
from kfeditor.core import timed_edits as te
from kfeditor.ui import labels as L
from kfeditor.ui.toolbar import flow, text_w

if TYPE_CHECKING:
    from kfeditor.ui.curve_window import CurveWindow

FIELDS = {"path": ("x", "y", "frame"), "speed": ("time", "distance")}


def field_id(kind: str, name: str) -> str:
    """The ImGui label of field ``name`` in window ``kind`` (for tests too)."""
    return L.NUM_FIELD.format(kind=kind, name=name)


class NumericFields:
    """The fields of one window; ``typed`` holds values not applied yet."""

    def __init__(self) -> None:
        self.typed: dict[str, float] = {}
        self._times_key = None
        self._times: np.ndarray = np.zeros(0)

    def arrival_frame(self, win: "CurveWindow", i: int) -> float | None:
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

    def values(self, win: "CurveWindow", i: int) -> dict[str, float | None]:
        p = win.curve().points[i]
        if win.kind == "path":
            return {"x": float(p[0]), "y": float(p[1]), "frame": self.arrival_frame(win, i)}
        return {"time": float(p[0]), "distance": float(p[1])}

    def read_only(self, win: "CurveWindow", i: int | None, name: str, value: float | None) -> bool:
        if i is None or value is None:
            return True
        if win.kind == "speed":
            m = len(win.curve().points)
            if i in (1, m - 2):
                return True                       # (0, 0) and (1, 1) are fixed
            return name == "distance" and pn.pin_of_point(win.app.scene.pins, i) is not None
        return False

    def apply(self, win: "CurveWindow", i: int, name: str, value: float) -> bool:
        """Apply a typed value: one undo step, or a refusal with the reason."""
        v = float(value)
        if not np.isfinite(v):
            win.say(f"cannot set {name}: {value} is not a finite number", error=True)
            return False
        if win.kind == "path" and name == "frame":
            return self._apply_frame(win, i, v)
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
    def _apply_frame(win: "CurveWindow", i: int, v: float) -> bool:
        """Pin keyframe ``i`` at frame ``v``; where it cannot hold there, at
        the nearest frame where it can, saying why and which frames hold."""
        scene = win.app.scene
        N = scene.frames
        trial = te.pin_at_time(scene.copy(), i, v / (N - 1))
        if not trial:
            span = te.pin_frame_range(scene, i)
            if span is None:
                win.say(f"cannot pin keyframe {i} at frame {v:g}: {trial.why}; no frame holds it with the "
                        f"speed curve as it is (move its neighbouring speed points, or pin it to a speed point "
                        f"with P)", error=True)
                return False
            k = int(min(max(v, span[0]), span[1]))
            r = win.edit(f"pin keyframe {i} at frame {k}", lambda s: te.pin_at_time(s, i, k / (N - 1)),
                         refused=f"cannot pin keyframe {i} at frame {k}")
            if r:
                win.say(f"keyframe {i} cannot arrive at frame {v:g} ({trial.why}): pinned at frame {k}, the "
                        f"nearest that holds (frames {span[0]} to {span[1]})", error=True)
            return bool(r)
        t = v / (N - 1)
        r = win.edit(f"pin keyframe {i} at frame {v:g}", lambda s: te.pin_at_time(s, i, t),
                     refused=f"cannot pin keyframe {i} at frame {v:g}")
        if r:
            win.say_done(f"keyframe {i} pinned at frame {v:g} (t = {t:.4g})", r)
        return bool(r)

    @staticmethod
    def _apply_speed(win: "CurveWindow", i: int, name: str, axis: int, p: np.ndarray) -> bool:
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
    def group(win: "CurveWindow", i: int) -> list[int]:
        """The points a typed coordinate moves: the primary ``i`` first, then
        the rest of the selection."""
        m = len(win.curve().points)
        return [i, *sorted(j for j in win.selection if j != i and 0 <= j < m)]

    def _apply_group(self, win: "CurveWindow", group: list[int], name: str, axis: int, v: float) -> bool:
        """Move ``group`` by what takes its first point's coordinate ``axis``
        to ``v``; that point lands on ``v`` exactly (``p + (v - p)`` may not)."""
        i = group[0]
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
        what = f"{len(group)} {win.noun}s"
        r = win.edit(f"move {what} ({name})", op, refused=f"cannot move {what}")
        if r:
            win.say_done(f"moved {what} by {delta:+g} in {name}", r)
        return bool(r)

    def gui(self, win: "CurveWindow") -> None:
        """The fields, on the toolbar (disabled while nothing is selected)."""
        i = win.selected
        if i is not None and i >= len(win.curve().points):
            i = None
        vals = self.values(win, i) if i is not None else dict.fromkeys(FIELDS[win.kind])
        sp = imgui.get_style().item_spacing.x
        w = imgui.calc_text_size("-00000.000").x + 12
        for name in FIELDS[win.kind]:
            value = vals[name]
            flow(text_w(name) + sp + w)
            imgui.text_disabled(name) if i is None else imgui.text(name)
            imgui.same_line()
            imgui.set_next_item_width(w)
            ro = self.read_only(win, i, name, value)
            imgui.begin_disabled(ro)
            shown = self.typed.get(name, value if value is not None else 0.0)
            fmt = "%.4f" if win.kind == "speed" else ("%.2f" if name == "frame" else "%.2f")
            changed, v = imgui.input_double(field_id(win.kind, name), float(shown), 0.0, 0.0, fmt)
            if changed:
                self.typed[name] = float(v)
            if imgui.is_item_deactivated_after_edit() and name in self.typed and i is not None:
                typed = self.typed.pop(name)
                if value is None or typed != value:
                    self.apply(win, i, name, typed)
            elif not imgui.is_item_active():
                self.typed.pop(name, None)
            imgui.end_disabled()
            tip = {"x": "x of the selected keyframe (Enter applies)", "y": "y of the selected keyframe",
                   "frame": "arrival frame: typing one pins the keyframe there",
                   "time": "time of the selected point", "distance": "distance (read-only when pinned)"}[name]
            if i is not None and name != "frame" and len(win.selection) > 1:
                tip += f"\n{len(win.selection)} selected: all move by the same amount"
            imgui.set_item_tooltip(tip)
