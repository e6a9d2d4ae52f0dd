"""What the canvases draw to show *when*, as arrays:
pure numpy, no GL (drawn by :mod:`kfeditor.render.timing_gl`).

Keyframes canvas
    *frame dots*: one dot per frame on the path (their spacing shows the
    speed), thinned to every ``k``-th frame where frames are denser than one
    per ``DOT_SPACING_PX`` along the path on screen; *ghosts*: faded copies of
    the object every ``ghost_step`` frames (thinned to at most ``MAX_GHOSTS``);
    *pin badges*: a diamond beside each pinned keyframe.
Speed Curve canvas
    a *guide* (horizontal line) at each keyframe's distance ``d_i``, a *tick*
    where it meets the curve, ``(t_i, d_i)``, and a diamond over each pinned
    speed point (its guide drawn stronger).

Everything is cached per scene revision (and the thinning step), so an idle
frame evaluates nothing; ``evaluations`` counts the samplings for tests.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from kfeditor.core.view import Ortho2D
from kfeditor.render import style

if TYPE_CHECKING:
    from kfeditor.core.curves.curve import Curve
    from kfeditor.core.scene.model import Scene

DOT_SPACING_PX = 2.0        # frame dots: at most one per this many pixels of path, on average
MAX_DOTS = 50_000           # and never more than this (a deep zoom on a long path)
MAX_GHOSTS = 100            # ghosts: at most this many
GUIDE_SPACING_PX = 3.0      # speed guides: at most one per this many pixel rows (pinned ones all drawn)
TICK_CELL_PX = 2.0          # speed ticks: at most one per cell of this many pixels


@dataclass
class TimingOptions:
    """Which timing marks a renderer draws (all off by default: ``kfeditor
    render`` and the older goldens draw none).  ``ghost_step``: frames
    between ghosts (>= 1)."""

    frame_dots: bool = False
    ghosts: bool = False
    ghost_step: int = 10
    pins: bool = False          # path: badges on pinned keyframes; speed: pinned points as diamonds
    guides: bool = False        # speed canvas: keyframe guides and ticks

    def key(self) -> tuple:
        return (self.frame_dots, self.ghosts, max(int(self.ghost_step), 1), self.pins, self.guides)


def nice_step(k: float) -> int:
    """The smallest of 1, 2, 5, 10, 20, 50, ... that is >= ``k`` (1 for ``k <= 1``)."""
    if not k > 1.0:
        return 1
    e = 10 ** math.floor(math.log10(k))
    for m in (1, 2, 5, 10):
        if m * e >= k - 1e-9 * k:
            return int(m * e)
    return int(10 * e)


def frame_dot_size(path_px: float, dots: int, px: float = 1.0) -> float:
    """Diameter in framebuffer pixels of the frame dots: ``FRAME_DOT_FILL``
    of their average spacing along ``path_px`` framebuffer pixels of path,
    within ``FRAME_DOT_SIZE_PX`` .. ``FRAME_DOT_MAX_PX`` logical pixels
    (times ``px``, the content scale): they grow as the view zooms in."""
    spacing = float(path_px) / px / max(int(dots) - 1, 1)
    if not math.isfinite(spacing):
        spacing = 0.0
    return px * min(max(style.FRAME_DOT_FILL * spacing, style.FRAME_DOT_SIZE_PX), style.FRAME_DOT_MAX_PX)


def dot_step(frames: int, path_px: float, spacing_px: float = DOT_SPACING_PX, max_dots: int = MAX_DOTS) -> int:
    """Every how many frames a frame dot is drawn: 1 while the ``frames``
    dots are at least ``spacing_px`` apart on average along ``path_px`` pixels
    of path, else a ``nice_step`` that makes them so (and keeps them under
    ``max_dots``).  The dot count is then at most about ``path_px / spacing_px``."""
    frames = max(int(frames), 1)
    fit = max(min(path_px / spacing_px, float(max_dots)), 1.0) if math.isfinite(path_px) else 1.0
    return nice_step(frames / fit)


def step_times(frames: int, k: int) -> np.ndarray:
    """``frame_times()[::k]`` without building the whole frame array."""
    n = int(frames)
    return np.arange(0, n, int(k), dtype=np.float64) / (n - 1)


def ordinal(k: int) -> str:
    """``1st``, ``2nd``, ``3rd``, ``4th``, ``11th``, ``50th``."""
    if 10 <= k % 100 <= 20:
        return f"{k}th"
    return f"{k}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th')}"


@dataclass
class Overlay:
    """The timing marks of one frame, in world coordinates (see the module doc)."""

    key: tuple
    dots: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    dot_step: int = 1
    ghost_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    ghost_angle: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ghost_step: int = 1
    badges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))       # pinned keyframes / points
    guides: np.ndarray = field(default_factory=lambda: np.zeros(0))            # d_i of free keyframes
    pinned_guides: np.ndarray = field(default_factory=lambda: np.zeros(0))     # d_i of pinned ones
    ticks: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))        # (t_i, d_i)

    def stats(self) -> dict:
        """Counts for tests and the HUD (steps 0 where nothing is drawn)."""
        return {"dots": len(self.dots), "dot_step": self.dot_step if len(self.dots) else 0,
                "ghosts": len(self.ghost_xy), "ghost_step": self.ghost_step if len(self.ghost_xy) else 0,
                "badges": len(self.badges), "guides": len(self.guides) + len(self.pinned_guides)}


@dataclass(frozen=True)
class KeyframeTiming:
    """Per interpolated keyframe ``P[index]``: arrival ``times``, ``distances``
    ``d_i`` and whether it is ``pinned``; ``pin_points``: speed point index
    of each pinned keyframe (``-1`` where not pinned)."""

    index: np.ndarray
    times: np.ndarray
    distances: np.ndarray
    pinned: np.ndarray
    pin_points: np.ndarray


class TimingMarks:
    """Caches what the marks need, per scene revision: one per renderer."""

    def __init__(self, px: float = 1.0) -> None:
        self.px = float(px)           # framebuffer pixels per logical pixel: thinning counts logical pixels
        self.evaluations = 0          # scene samplings done (dots, ghosts, keyframe times)
        self._cache: dict[str, tuple] = {}

    def _cached(self, name: str, key: tuple, make):
        hit = self._cache.get(name)
        if hit is not None and hit[0] == key:
            return hit[1]
        value = make()
        self.evaluations += 1
        self._cache[name] = (key, value)
        return value

    def keyframes(self, scene: Scene) -> KeyframeTiming:
        """Arrival times, distances and pins of every interpolated keyframe."""
        def make():
            n = scene.path.n_points
            idx = np.arange(1, n - 1) if n >= 3 else np.zeros(0, np.int64)
            times = np.asarray(scene.keyframe_times(), np.float64) if len(idx) else np.zeros(0)
            dist = np.asarray(scene.keyframe_distances(), np.float64) if len(idx) else np.zeros(0)
            pinned = np.zeros(len(idx), bool)
            points = np.full(len(idx), -1, np.int64)
            for p in scene.pins:
                if 1 <= p.keyframe <= len(idx):
                    pinned[p.keyframe - 1] = True
                    points[p.keyframe - 1] = p.point
            return KeyframeTiming(idx, times, dist, pinned, points)
        return self._cached("keyframes", (id(scene), scene.revision), make)

    def frame_dots(self, scene: Scene, k: int) -> np.ndarray:
        """``scene.sample(frame_times[::k])``, cached by ``(revision, k)``."""
        return self._cached("dots", (id(scene), scene.revision, int(k)),
                            lambda: np.asarray(scene.sample(step_times(scene.frames, k)), np.float64).reshape(-1, 2))

    def ghosts(self, scene: Scene, step: int) -> tuple[np.ndarray, np.ndarray]:
        """Positions and headings of the object every ``step`` frames."""
        def make():
            t = step_times(scene.frames, step)
            return (np.asarray(scene.sample(t), np.float64).reshape(-1, 2),
                    np.asarray(scene.angle_at(t), np.float64).reshape(-1))
        return self._cached("ghosts", (id(scene), scene.revision, int(step)), make)

    # -- per canvas ------------------------------------------------------------
    def key(self, kind: str, scene: Scene | Curve, curve: Curve, view: Ortho2D, opt: TimingOptions) -> tuple | None:
        """The marks' key for canvas ``kind`` (None: none drawn; a bare curve has no timing)."""
        if scene is curve or not hasattr(scene, "revision") or not hasattr(scene, "pins"):
            return None
        return self.path_key(scene, view, opt) if kind == "path" else self.speed_key(scene, view, opt)

    def path_key(self, scene: Scene, view: Ortho2D, opt: TimingOptions) -> tuple | None:
        """What the path canvas's marks depend on (compared every frame: cheap);
        None when it draws none."""
        pins = bool(opt.pins and scene.pins)
        if not (opt.frame_dots or opt.ghosts or pins) or scene.path.n_points < 3:
            return None
        # thinned by logical pixels: a 2x screen shows the dots a 1x one does, sharper
        k = dot_step(scene.frames, scene.path_length * view.px_per_unit / self.px) if opt.frame_dots else 0
        return ("path", id(scene), scene.revision, k, ghost_step(scene.frames, opt.ghost_step) if opt.ghosts else 0,
                pins)

    def path_overlay(self, scene: Scene, key: tuple) -> Overlay:
        k, g, pins = key[3], key[4], key[5]
        ov = Overlay(key=key, dot_step=max(k, 1), ghost_step=max(g, 1))
        if scene.path.n_points < 3:
            return ov
        if k:
            d = self.frame_dots(scene, k)
            ov.dots = d[np.isfinite(d).all(axis=1)]
        if g:
            xy, ang = self.ghosts(scene, g)
            ok = np.isfinite(xy).all(axis=1)
            ov.ghost_xy, ov.ghost_angle = xy[ok], np.where(np.isfinite(ang[ok]), ang[ok], 0.0)
        if pins and scene.pins:
            kt = self.keyframes(scene)
            ov.badges = np.asarray(scene.path.points, np.float64)[kt.index[kt.pinned]]
        return ov

    def speed_key(self, scene: Scene, view: Ortho2D, opt: TimingOptions) -> tuple | None:
        pins = bool(opt.pins and scene.pins)
        if not (opt.guides or pins) or scene.path.n_points < 3:
            return None
        return ("speed", id(scene), scene.revision, opt.guides, pins, float(view.scale[0]) / self.px,
                float(view.scale[1]) / self.px)

    def speed_overlay(self, scene: Scene, key: tuple) -> Overlay:
        guides, pins, sx, sy = key[3], key[4], key[5], key[6]
        ov = Overlay(key=key)
        if scene.path.n_points < 3:
            return ov
        kt = self.keyframes(scene)
        if guides:
            # at most one guide per GUIDE_SPACING_PX rows and one tick per TICK_CELL_PX cell (pinned: all)
            # (the first and last keyframes sit on the box's corners: no guide, no tick)
            free = ~kt.pinned
            free[[0, -1]] = False
            ov.guides = _one_per_cell(kt.distances[free][:, None], np.array([GUIDE_SPACING_PX / sy]))[:, 0]
            ov.pinned_guides = kt.distances[kt.pinned]
            ticks = np.stack([kt.times, kt.distances], axis=1)[1:-1]
            ov.ticks = _one_per_cell(ticks, np.array([TICK_CELL_PX / sx, TICK_CELL_PX / sy]))
        if pins and scene.pins:
            S = np.asarray(scene.speed.points, np.float64)
            j = np.array([p.point for p in scene.pins if 0 <= p.point < len(S)], np.int64)
            ov.badges = S[j] if len(j) else np.zeros((0, 2))
        return ov


def _one_per_cell(points: np.ndarray, cell: np.ndarray) -> np.ndarray:
    """``points`` (N, D) keeping the first one in each grid cell of size ``cell``."""
    if len(points) < 2:
        return points
    q = np.floor(points / cell).astype(np.int64)
    _, first = np.unique(q, axis=0, return_index=True)
    return points[np.sort(first)]


def split_key(okey: tuple | None) -> tuple[tuple | None, tuple | None]:
    """A marks key's part drawn in the renderer's multisampled pass (ghosts)
    and the part drawn after the resolve (frame dots, pin badges, the speed
    canvas's guides, ticks and pinned points), so an edit that moves those
    every frame redraws only a rectangle of the multisampled layer, or none
    of it (the speed canvas during a path drag)."""
    if okey is None:
        return None, None
    if okey[0] != "path":
        return None, okey
    ghosts = okey[:3] + (okey[4],) if okey[4] else None
    post = okey[:4] + (okey[5],) if okey[3] or okey[5] else None
    return ghosts, post


def ghost_step(frames: int, step: int, max_ghosts: int = MAX_GHOSTS) -> int:
    """``step`` (>= 1), or a multiple of it that keeps the ghosts under ``max_ghosts``."""
    step = max(int(step), 1)
    count = (int(frames) - 1) // step + 1
    m = 1 if count <= max_ghosts else math.ceil(count / max_ghosts)
    while (int(frames) - 1) // (step * m) + 1 > max_ghosts:
        m += 1
    return step * m
