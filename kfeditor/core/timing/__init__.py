"""Timing: the speed curve, its validity and solving, presets, pins, and
when the object reaches each keyframe (``arrivals``).  Imports only curves
and the root of ``kfeditor.core``.

``kfeditor.core.timing`` was one module: its functions stay importable from
here (``from kfeditor.core.timing import keyframe_times``)."""
from kfeditor.core.timing.arrivals import arrival_times, keyframe_distances, keyframe_times, velocity

__all__ = ["arrival_times", "keyframe_distances", "keyframe_times", "velocity"]
