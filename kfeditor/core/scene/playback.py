"""The playback clock: which frame of the animation is showing.

Pure Python, no GUI, no wall clock of its own: the editor calls
``advance(dt)`` once per GUI frame with the seconds that passed, and the
clock steps *whole* animation frames at ``fps`` (docs/mathematics.md: ``animation.frames =
N`` divides the timeline, frame ``k`` is at ``t = k / (N - 1)``).  Fewer
frames therefore means faster motion at the same fps.

Loop modes (``kfeditor.core.defaults.LOOP_MODES``):

``once``      0, 1, ..., N-1, then stops on the last frame.
``loop``      0, 1, ..., N-1, 0, 1, ...
``pingpong``  0, 1, ..., N-1, N-2, ..., 1, 0, 1, ...  (period 2(N-1)).

Scrubbing sets a continuous time ``t`` in [0, 1] (the timeline follows the
mouse exactly); the next step continues from the nearest whole frame.

The clock owns no settings: ``frames``, ``fps`` and ``loop`` are read from a
timeline (the editor passes its ``Scene``; ``Timeline`` is a stand-alone
one), so an edit of the scene is seen by the next step without copying.
The clock keeps the *time* of its current frame, so a different frame count
continues from the nearest frame at the same time.
"""
from __future__ import annotations

import math
from typing import Protocol

from kfeditor.core.scene.fields import TimelineFields


class TimelineSettings(Protocol):
    """What the clock reads each time it needs it (a ``Scene`` has these)."""

    @property
    def frames(self) -> int: ...

    @property
    def fps(self) -> float: ...

    @property
    def loop(self) -> str: ...


class Timeline(TimelineFields):
    """Stand-alone timeline settings, declared and checked exactly as the
    scene's (the same :class:`~kfeditor.core.scene.fields.Field` declarations)."""

    def __init__(self, frames: int = 120, fps: float = 60.0, loop: str = "loop"):
        self._values: dict = {}
        self._own_revision = 0
        self.frames = frames
        self.fps = fps
        self.loop = loop


class Playback:
    """Play / pause / stop, stepping and scrubbing over ``timeline.frames`` frames.

    ``max_catch_up`` (seconds) bounds how much late time one ``advance`` may
    turn into frames, so a stalled GUI does not jump half the animation.
    """

    def __init__(self, timeline: TimelineSettings | None = None, max_catch_up: float = 0.25):
        self.timeline: TimelineSettings = timeline if timeline is not None else Timeline()
        self._t = 0.0               # time of the current whole frame, or the scrubbed time
        self._scrubbed = False
        self.direction = 1          # +1 / -1; only pingpong goes backwards
        self.playing = False
        self.frames_stepped = 0     # total whole frames stepped by play / step (for tests and HUD)
        self._acc = 0.0             # seconds not yet turned into frames
        self.max_catch_up = float(max_catch_up)

    # -- settings (the timeline's) ---------------------------------------------
    @property
    def frames(self) -> int:
        return int(self.timeline.frames)

    @property
    def fps(self) -> float:
        return float(self.timeline.fps)

    @property
    def loop(self) -> str:
        return self.timeline.loop

    # -- state ---------------------------------------------------------------
    @property
    def frame(self) -> int:
        """The current whole frame, 0 .. frames-1 (nearest to the kept time)."""
        last = self.frames - 1
        return min(max(int(round(self._t * last)), 0), last)

    @frame.setter
    def frame(self, k: int) -> None:
        self._t = int(k) / (self.frames - 1)
        self._scrubbed = False

    @property
    def time(self) -> float:
        """Normalized time ``t`` in [0, 1] of what is showing."""
        if self._scrubbed:
            return self._t
        return self.frame / (self.frames - 1)

    @property
    def scrubbing(self) -> bool:
        return self._scrubbed

    @property
    def at_end(self) -> bool:
        return not self._scrubbed and self.frame == self.frames - 1

    # -- transport -----------------------------------------------------------
    def play(self) -> None:
        """Start (or resume).  ``once`` at its last frame starts over."""
        self._settle_scrub()
        if self.loop == "once" and self.frame == self.frames - 1:
            self.frame = 0
        self.playing = True
        self._acc = 0.0

    def pause(self) -> None:
        self.playing = False
        self._acc = 0.0

    def toggle(self) -> None:
        self.pause() if self.playing else self.play()

    def stop(self) -> None:
        """Pause and go back to frame 0."""
        self.playing = False
        self.frame = 0
        self.direction = 1
        self._acc = 0.0

    def scrub(self, t: float) -> None:
        """Show time ``t`` (clamped to [0, 1]) exactly, without changing
        whether the clock is playing."""
        t = float(t)
        if not math.isfinite(t):
            return
        self._t = min(max(t, 0.0), 1.0)
        self._scrubbed = True
        self._acc = 0.0

    def seek_frame(self, k: int) -> None:
        self.frame = min(max(int(k), 0), self.frames - 1)
        self._acc = 0.0

    def step(self, n: int = 1) -> int:
        """Move ``n`` whole frames (negative: backwards) following the loop
        mode.  Returns how many frames were actually stepped (``once``
        stops at either end and pauses at the last frame)."""
        self._settle_scrub()
        n = int(n)
        if n == 0:
            return 0
        frames, loop, frame = self.frames, self.loop, self.frame
        last = frames - 1
        if loop != "pingpong":
            self.direction = 1
        if loop == "once":
            target = min(max(frame + n, 0), last)
            moved = abs(target - frame)
            self.frame = target
            if target == last and n > 0:
                self.playing = False
        elif loop == "loop":
            self.frame = (frame + n) % frames
            moved = abs(n)
        else:  # pingpong: walk a phase around a cycle of 2 * last
            period = 2 * last
            phase = frame if self.direction > 0 else period - frame
            phase = (phase + n) % period
            if phase < last:
                self.frame, self.direction = phase, 1
            elif phase == last:
                self.frame, self.direction = last, -1
            else:
                self.frame, self.direction = period - phase, -1
            moved = abs(n)
        self.frames_stepped += moved
        return moved

    def advance(self, dt: float) -> int:
        """Let ``dt`` seconds pass.  While playing, steps the whole frames
        that are due at ``fps`` and keeps the remainder for the next call.
        Returns the number of frames stepped."""
        if not self.playing or not (dt > 0):
            return 0
        fps = self.fps
        self._acc = min(self._acc + float(dt), self.max_catch_up + 1.0 / fps)
        due = int(math.floor(self._acc * fps + 1e-9))
        if due <= 0:
            return 0
        self._acc = max(self._acc - due / fps, 0.0)
        return self.step(due)

    def _settle_scrub(self) -> None:
        if self._scrubbed:
            self.frame = self.frame
