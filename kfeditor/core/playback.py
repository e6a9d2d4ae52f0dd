"""The playback clock: which frame of the animation is showing.

Pure Python, no GUI, no wall clock of its own: the editor calls
``advance(dt)`` once per GUI frame with the seconds that passed, and the
clock steps *whole* animation frames at ``fps`` (SPEC: ``animation.frames =
N`` divides the timeline, frame ``k`` is at ``t = k / (N - 1)``).  Fewer
frames therefore means faster motion at the same fps.

Loop modes (``kfeditor.core.defaults.LOOP_MODES``):

``once``      0, 1, ..., N-1, then stops on the last frame.
``loop``      0, 1, ..., N-1, 0, 1, ...
``pingpong``  0, 1, ..., N-1, N-2, ..., 1, 0, 1, ...  (period 2(N-1)).

Scrubbing sets a continuous time ``t`` in [0, 1] (the timeline follows the
mouse exactly); the next step continues from the nearest whole frame.
"""
from __future__ import annotations

import math

from kfeditor.core.defaults import LOOP_MODES


class Playback:
    """Play / pause / stop, stepping and scrubbing over ``frames`` frames.

    ``max_catch_up`` (seconds) bounds how much late time one ``advance`` may
    turn into frames, so a stalled GUI does not jump half the animation.
    """

    def __init__(self, frames: int = 120, fps: float = 60.0, loop: str = "loop",
                 max_catch_up: float = 0.25):
        self._frames = 2
        self._fps = 60.0
        self._loop = "loop"
        self.frame = 0              # current whole frame, 0 .. frames-1
        self.direction = 1          # +1 / -1; only pingpong goes backwards
        self.playing = False
        self.frames_stepped = 0     # total whole frames stepped by play / step (for tests and HUD)
        self._scrub_t: float | None = None
        self._acc = 0.0             # seconds not yet turned into frames
        self.frames = frames
        self.fps = fps
        self.loop = loop
        self.max_catch_up = float(max_catch_up)

    # -- settings ------------------------------------------------------------
    @property
    def frames(self) -> int:
        return self._frames

    @frames.setter
    def frames(self, n: int) -> None:
        """Change the frame count keeping the current time (nearest frame)."""
        n = int(n)
        if n < 2:
            raise ValueError(f"frames must be >= 2, got {n}")
        t = self.time
        self._frames = n
        self.frame = min(max(int(round(t * (n - 1))), 0), n - 1)
        self._acc = 0.0

    @property
    def fps(self) -> float:
        return self._fps

    @fps.setter
    def fps(self, value: float) -> None:
        value = float(value)
        if not (value > 0 and math.isfinite(value)):
            raise ValueError(f"fps must be > 0, got {value}")
        self._fps = value

    @property
    def loop(self) -> str:
        return self._loop

    @loop.setter
    def loop(self, mode: str) -> None:
        if mode not in LOOP_MODES:
            raise ValueError(f"loop must be one of {', '.join(LOOP_MODES)}, got {mode!r}")
        self._loop = mode
        if mode != "pingpong":
            self.direction = 1

    # -- state ---------------------------------------------------------------
    @property
    def time(self) -> float:
        """Normalized time ``t`` in [0, 1] of what is showing."""
        if self._scrub_t is not None:
            return self._scrub_t
        return self.frame / (self._frames - 1)

    @property
    def scrubbing(self) -> bool:
        return self._scrub_t is not None

    @property
    def at_end(self) -> bool:
        return self._scrub_t is None and self.frame == self._frames - 1

    # -- transport -----------------------------------------------------------
    def play(self) -> None:
        """Start (or resume).  ``once`` at its last frame starts over."""
        self._settle_scrub()
        if self._loop == "once" and self.frame == self._frames - 1:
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
        self._scrub_t = None
        self.frame = 0
        self.direction = 1
        self._acc = 0.0

    def scrub(self, t: float) -> None:
        """Show time ``t`` (clamped to [0, 1]) exactly, without changing
        whether the clock is playing."""
        t = float(t)
        if not math.isfinite(t):
            return
        t = min(max(t, 0.0), 1.0)
        self._scrub_t = t
        self.frame = int(round(t * (self._frames - 1)))
        self._acc = 0.0

    def seek_frame(self, k: int) -> None:
        self._scrub_t = None
        self.frame = min(max(int(k), 0), self._frames - 1)
        self._acc = 0.0

    def step(self, n: int = 1) -> int:
        """Move ``n`` whole frames (negative: backwards) following the loop
        mode.  Returns how many frames were actually stepped (``once``
        stops at either end and pauses at the last frame)."""
        self._settle_scrub()
        n = int(n)
        if n == 0:
            return 0
        last = self._frames - 1
        if self._loop == "once":
            target = min(max(self.frame + n, 0), last)
            moved = abs(target - self.frame)
            self.frame = target
            if target == last and n > 0:
                self.playing = False
        elif self._loop == "loop":
            self.frame = (self.frame + n) % self._frames
            moved = abs(n)
        else:  # pingpong: walk a phase around a cycle of 2 * last
            period = 2 * last
            phase = self.frame if self.direction > 0 else period - self.frame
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
        self._acc = min(self._acc + float(dt), self.max_catch_up + 1.0 / self._fps)
        due = int(math.floor(self._acc * self._fps + 1e-9))
        if due <= 0:
            return 0
        self._acc = max(self._acc - due / self._fps, 0.0)
        return self.step(due)

    def _settle_scrub(self) -> None:
        if self._scrub_t is not None:
            self.frame = int(round(self._scrub_t * (self._frames - 1)))
            self._scrub_t = None
