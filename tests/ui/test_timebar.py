"""Frames and seconds without a window: labels and axis ticks."""
import numpy as np

from kfeditor.ui import timebar
from tests.tolerances import COORD_ROUND_OFF, ULPS


def test_frame_labels_show_a_fraction_only_between_frames():
    assert timebar.frame_label(40 / 119, 120) == "f40"
    assert timebar.frame_label(40.25 / 119, 120) == "f40.25"
    assert timebar.format_time(0.5, "seconds", 121, 60.0) == "1.000 s"
    assert abs(timebar.seconds_of(1.0, 61, 24.0) - 2.5) < ULPS


def test_time_ticks_are_whole_units_and_far_enough_apart():
    px_per_t = 400.0
    for unit, frames, fps in (("frames", 120, 60.0), ("seconds", 120, 60.0), ("normalized", 120, 60.0),
                              ("frames", 10_000_000, 30.0), ("seconds", 3, 0.5)):
        ticks = timebar.time_ticks(unit, frames, fps, px_per_t)
        t = np.array([v for v, _ in ticks])
        assert len(t) >= 2 and t[0] == 0.0 and np.all((t >= 0) & (t <= 1))
        assert np.all(np.diff(t) * px_per_t >= 48.0 - COORD_ROUND_OFF)
        per_t = {"frames": frames - 1, "seconds": (frames - 1) / fps}.get(unit, 1.0)
        for v, label in ticks:
            value = float(label.rstrip("s"))
            digits = len(label.rstrip("s").partition(".")[2])
            # the timeline's end is labelled off the step too (issue 15), rounded to its decimals
            tol = 0.5 * 10.0 ** -digits if v == 1.0 else 1e-9 * max(per_t, 1.0)
            assert abs(value - v * per_t) <= tol
            if unit == "frames":
                assert value == int(value)
    # a zoomed-in frames axis never labels fractions of a frame
    ticks = timebar.time_ticks("frames", 10, 60.0, 100_000.0, 0.2, 0.5)
    assert [label for _, label in ticks] == ["2", "3", "4"]


def test_the_time_bar_draws_every_declared_numeric_timeline_field(monkeypatch):
    """Issue 18 item 1: the time bar's fields come from the declarations
    (a field declared on the timeline gets its control with nothing else
    written for it)."""
    from kfeditor.core.scene import fields as fl
    from kfeditor.ui.timebar import TimeFields
    assert [e.field.name for e in TimeFields().entries] == ["frames", "fps"]
    extra = fl.Field(("animation", "hold"), 0.0, fl.check_fps, {"type": "number"}, label="Hold", widget="float",
                     step=0.5, tooltip="seconds the last frame is held")
    monkeypatch.setattr(fl.TimelineFields, "hold", extra, raising=False)
    extra.__set_name__(fl.TimelineFields, "hold")
    try:
        entries = TimeFields().entries
        assert [e.field.name for e in entries] == ["frames", "fps", "hold"]
        assert entries[2].field.label == "Hold" and entries[2].field.widget == "float"
    finally:
        monkeypatch.undo()
        fl._FIELDS.clear()
