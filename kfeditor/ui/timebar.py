"""Frames and seconds in the Speed Curve window.

- the time axis is labelled in normalized time, frames or seconds (a
  toolbar combo); frame ``k`` is at ``t = k / (N - 1)`` and at
  ``k / fps`` seconds, so the animation lasts ``(N - 1) / fps`` seconds;
- Frames and fps are fields that apply when their edit ends (Enter, or the
  field losing focus after an edit; the Frames +/- buttons at once), each
  one undo step, a bad value refused with its reason;
- scrubbing snaps to whole frames unless Alt is held, so the HUD's time and
  its frame label always agree;
- frame keys (``frame_keys``): PageUp / PageDown one frame back / on (Shift:
  ten), the same with Left / Right while nothing is selected, Home / End the
  first / last frame.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from imgui_bundle import imgui

from kfeditor.core.edits import EditResult
from kfeditor.core.scene.fields import Field, TimelineFields, fields_of
from kfeditor.render.geometry import nice_step
from kfeditor.ui import canvas_text
from kfeditor.ui import imgui_ids as L
from kfeditor.ui.toolbar import flow, text_w

if TYPE_CHECKING:
    from kfeditor.core.scene.model import Scene
    from kfeditor.ui.protocols import App, SpeedWin

UNITS = ("normalized", "frames", "seconds")
MAX_FRAMES = 10_000_000


def scene_setting(name: str, value: object) -> Callable[["Scene"], EditResult]:
    """An edit operation that sets one animation setting of the scene
    (``frames``, ``fps``, ``loop``); a value the scene refuses is a refusal.
    Serves the time bar's fields and the Speed window's loop menu."""
    def operation(scene: "Scene") -> EditResult:
        try:
            setattr(scene, name, value)
        except (TypeError, ValueError) as exc:
            return EditResult.refused(str(exc))
        return EditResult(True)
    operation.timeline_only = True      # type: ignore[attr-defined]  # allowed while the object is locked
    return operation


def seconds_of(t: float, frames: int, fps: float) -> float:
    """Seconds from the start at normalized time ``t``."""
    return float(t) * (frames - 1) / fps


def frame_label(t: float, frames: int) -> str:
    """``f40``, or ``f40.25`` with its fraction when ``t`` is between frames."""
    f = float(t) * (frames - 1)
    r = round(f)
    return f"f{r}" if abs(f - r) < 1e-9 * max(frames, 1) else f"f{f:.2f}"


def format_time(t: float, unit: str, frames: int, fps: float) -> str:
    if unit == "frames":
        return frame_label(t, frames)
    if unit == "seconds":
        return f"{seconds_of(t, frames, fps):.3f} s"
    return f"t {t:.3f}"


def time_ticks(unit: str, frames: int, fps: float, px_per_t: float, lo: float = 0.0,
               hi: float = 1.0, min_px: float = 48.0) -> list[tuple[float, str]]:
    """Tick positions (normalized time in [lo, hi] within [0, 1]) and labels
    for the time axis in ``unit``, at least ``min_px`` pixels apart."""
    lo, hi = max(lo, 0.0), min(hi, 1.0)
    if not (px_per_t > 0 and hi >= lo):
        return []
    per_t = {"frames": frames - 1, "seconds": (frames - 1) / fps}.get(unit, 1.0)
    step = nice_step(min_px / px_per_t * per_t)           # in the unit
    if unit == "frames":
        step = max(step, 1.0)
    k0, k1 = math.ceil(lo * per_t / step - 1e-9), math.floor(hi * per_t / step + 1e-9)
    out = []
    for k in range(k0, min(k1, k0 + 400) + 1):
        v = k * step
        text = canvas_text.fmt(v, step)     # as many decimals as the step needs (0.0001 apart at 1000x)
        label = text if unit != "seconds" else f"{text}s"
        out.append((min(v / per_t, 1.0), label))
    if hi >= 1.0 and (not out or out[-1][0] < 1.0):
        # the end of the timeline is labelled even off the step (47 of 48 frames, 1.96 s,
        # rounded to a tenth of the step), the step's last ticks making room for it
        while len(out) > 1 and (1.0 - out[-1][0]) * px_per_t < min_px:
            out.pop()
        text = canvas_text.fmt(per_t, step if float(per_t / step).is_integer() else step / 10)
        out.append((1.0, text if unit != "seconds" else f"{text}s"))
    return out


# -- scrubbing and frame keys ----------------------------------------------------------


def scrub(app: App, t: float) -> None:
    """Scrub to ``t``: the nearest whole frame, or exactly ``t`` with Alt held."""
    if imgui.get_io().key_alt:
        app.scrub(t)
    else:
        pb = app.playback
        app.playback.seek_frame(int(round(min(max(float(t), 0.0), 1.0) * (pb.frames - 1))))


def step_frames(app: App, n: int) -> None:
    """``n`` frames on (negative: back) from the shown one, clamped to the timeline."""
    pb = app.playback
    pb.seek_frame(pb.frame + int(n))


def frame_keys(app: App) -> None:
    """PageUp / PageDown, Left / Right (nothing selected), Home / End."""
    io = imgui.get_io()
    if io.want_text_input or io.key_ctrl:
        return
    n = 10 if io.key_shift else 1
    nothing_selected = all(w.selected is None for w in app.windows())
    pressed = imgui.is_key_pressed
    if pressed(imgui.Key.page_up) or (nothing_selected and pressed(imgui.Key.left_arrow)):
        step_frames(app, -n)
    elif pressed(imgui.Key.page_down) or (nothing_selected and pressed(imgui.Key.right_arrow)):
        step_frames(app, n)
    elif pressed(imgui.Key.home, False):
        app.playback.seek_frame(0)
    elif pressed(imgui.Key.end, False):
        app.playback.seek_frame(app.playback.frames - 1)


# -- the toolbar part ------------------------------------------------------------------


class FieldEntry:
    """One declared field of the timeline as a toolbar control: its
    :class:`~kfeditor.core.scene.fields.Field` says the kind (``widget``:
    ``"int"`` or ``"float"``), the label, the step of the - / + buttons,
    the range (its schema) and the tooltip, so a new field needs no widget
    of its own.  A typed value applies when the edit ends (Enter, the focus
    leaving, or a - / + click), as one undoable edit; a value the field
    refuses is said in the status line."""

    def __init__(self, field: Field) -> None:
        self.field = field
        self.typed: float | None = None          # typed, not applied yet

    def _width(self) -> float:
        if self.field.widget == "int":
            return imgui.calc_text_size("0000000").x + 2 * imgui.get_frame_height() + 24
        return imgui.calc_text_size("000.000").x + 16

    def _apply(self, win: SpeedWin, value: float) -> None:
        scene = win.app.scene
        name = self.field.name
        if value != getattr(scene, name):
            r = win.app.edit(name, scene_setting(name, value), window=win, refused=f"cannot set {name}")
            if r:
                win.say(f"{name} {value:g}: the animation lasts {seconds_of(1.0, scene.frames, scene.fps):.3f} s")

    def gui(self, win: SpeedWin) -> None:
        f = self.field
        w = self._width()
        flow(text_w(f.label) + imgui.get_style().item_spacing.x + w)
        imgui.text(f.label)
        imgui.same_line()
        imgui.set_next_item_width(w)
        shown = self.typed if self.typed is not None else getattr(win.app.scene, f.name)
        if f.widget == "int":
            step = int(f.step or 1)
            changed, v = imgui.input_int(f"##{f.name}", int(shown), step, 10 * step)
            lo, hi = f.schema.get("minimum", -math.inf), f.schema.get("maximum", math.inf)
            v = int(min(max(v, lo), hi))
        else:
            changed, v = imgui.input_double(f"##{f.name}", float(shown), 0.0, 0.0, "%g")
            v = float(v)
        typing = imgui.is_item_active()
        if changed:
            self.typed = v
            if not typing:                       # the - / + buttons: the edit ended with the click
                self._apply(win, v)
                self.typed = None
        if imgui.is_item_deactivated_after_edit() and self.typed is not None:
            self._apply(win, self.typed)
            self.typed = None
        elif not typing and not changed:
            self.typed = None
        imgui.set_item_tooltip(f.tooltip[:1].upper() + f.tooltip[1:])


class TimeFields:
    """The timeline's declared numeric fields (frames, fps), one
    :class:`FieldEntry` each, then the current frame and time."""

    def __init__(self) -> None:
        self.entries = [FieldEntry(f) for f in fields_of(TimelineFields) if f.widget in ("int", "float")]

    def gui(self, win: SpeedWin) -> None:
        scene = win.app.scene
        for entry in self.entries:
            entry.gui(win)

        pb = win.app.playback
        now, total = seconds_of(win.app.time, scene.frames, scene.fps), seconds_of(1.0, scene.frames, scene.fps)
        info = f"frame {pb.frame}/{pb.frames - 1} · {now:.2f} / {total:.2f} s"
        flow(text_w(info))
        imgui.text_disabled(info)
        imgui.set_item_tooltip("Current frame and time / duration ((frames - 1) / fps seconds)")


def units_combo(win: SpeedWin) -> None:
    w = imgui.calc_text_size("normalized").x + 36
    flow(text_w("Axis") + imgui.get_style().item_spacing.x + w)
    imgui.text("Axis")
    imgui.same_line()
    imgui.set_next_item_width(w)
    if imgui.begin_combo(L.TIME_UNITS_COMBO, win.time_units):
        for u in UNITS:
            if imgui.selectable(u, u == win.time_units)[0]:
                win.time_units = u
        imgui.end_combo()
    imgui.set_item_tooltip("Label the time axis in normalized time, frames or seconds")


def velocity_at_playhead(win: SpeedWin) -> float:
    """The object's speed now (units/s), cached by scene and time."""
    app = win.app
    key = (app.scene_key(), app.time)
    cache = win._velocity_now
    if cache is None or cache[0] != key:
        v = float(app.scene.velocity_at(np.array([app.time]))[0])
        cache = win._velocity_now = (key, v)
    return cache[1]


def hud_lines(win: SpeedWin) -> list[str]:
    app = win.app
    scene, t = app.scene, app.time
    v = velocity_at_playhead(win)
    vs = "inf" if math.isinf(v) else f"{v:.1f}"
    a, b = scene.span
    tau = float(scene.local_time([t])[0])
    local = [] if (a, b) == (0.0, 1.0) else [f"local time {tau:.3f}   span [{a:.4g}, {b:.4g}]"]
    return [*canvas_text.active_lines(app),
            f"time {t:.3f}   {frame_label(t, scene.frames)}   {seconds_of(t, scene.frames, scene.fps):.3f} s",
            *local,
            f"distance {scene.speed.distance(tau):.3f}   velocity {vs} units/s",
            f"curve segments {scene.speed.n_segments}"]
