"""Ortho2D: the one mapping between world (scene units, y up) and screen
(pixels, y down) shared by both editor canvases and the headless renderer.

Pure Python + numpy, no GL: tests use it without a context.  The x and y
scales may differ (the speed curve shows [0, 1] x [0, 1] in a wide window).
"""
from __future__ import annotations

import numpy as np


class Ortho2D:
    """World <-> screen mapping for a viewport of ``width x height`` pixels.

    ``center`` is the world point at the viewport centre; ``scale`` is
    pixels per world unit along (x, y).  Screen coordinates are relative to
    the viewport's top-left corner, y growing downwards.
    """

    MIN_SCALE = 1e-6
    MAX_SCALE = 1e6

    def __init__(self, width=800, height=600, center=(0.0, 0.0), scale=(1.0, 1.0)):
        self.width = float(width)
        self.height = float(height)
        self.center = np.array(center, dtype=np.float64)
        self.scale = np.array(np.broadcast_to(np.asarray(scale, dtype=np.float64), (2,)))
        self.revision = 0  # bumps whenever the scale changes (geometry density depends on it)

    # -- mapping -----------------------------------------------------------
    def world_to_screen(self, pts):
        """``(N, 2)`` world -> ``(N, 2)`` screen pixels (also accepts ``(2,)``)."""
        p = np.asarray(pts, dtype=np.float64)
        sx = (p[..., 0] - self.center[0]) * self.scale[0] + self.width / 2
        sy = self.height / 2 - (p[..., 1] - self.center[1]) * self.scale[1]
        return np.stack([sx, sy], axis=-1)

    def screen_to_world(self, pts):
        p = np.asarray(pts, dtype=np.float64)
        wx = (p[..., 0] - self.width / 2) / self.scale[0] + self.center[0]
        wy = (self.height / 2 - p[..., 1]) / self.scale[1] + self.center[1]
        return np.stack([wx, wy], axis=-1)

    def pixels_to_world_length(self, px):
        """A length in pixels as world units along x (for hit radii)."""
        return float(px) / float(self.scale[0])

    @property
    def px_per_unit(self) -> float:
        """The smaller of the two scales: the density curves are drawn at."""
        return float(min(self.scale[0], self.scale[1]))

    def world_bounds(self):
        """``(xmin, ymin, xmax, ymax)`` of the visible world rectangle."""
        hw = self.width / 2 / self.scale[0]
        hh = self.height / 2 / self.scale[1]
        return (self.center[0] - hw, self.center[1] - hh, self.center[0] + hw, self.center[1] + hh)

    def projection_matrix(self) -> np.ndarray:
        """4x4 float64 orthographic matrix (row-major, for ``M @ [x, y, 0, 1]``)
        taking world coordinates to GL clip space with y up."""
        xmin, ymin, xmax, ymax = self.world_bounds()
        m = np.eye(4)
        m[0, 0] = 2.0 / (xmax - xmin)
        m[1, 1] = 2.0 / (ymax - ymin)
        m[2, 2] = -1.0
        m[0, 3] = -(xmax + xmin) / (xmax - xmin)
        m[1, 3] = -(ymax + ymin) / (ymax - ymin)
        return m

    # -- navigation --------------------------------------------------------
    def resize(self, width, height):
        self.width, self.height = float(max(width, 1)), float(max(height, 1))

    def pan_pixels(self, dx, dy):
        """Move the view so world content follows the mouse by (dx, dy) pixels."""
        self.center[0] -= dx / self.scale[0]
        self.center[1] += dy / self.scale[1]

    def zoom_at(self, screen_pt, factor, axes=(True, True)):
        """Zoom by ``factor`` keeping the world point under ``screen_pt`` fixed."""
        before = self.screen_to_world(screen_pt)
        for i in (0, 1):
            if axes[i]:
                self.scale[i] = float(np.clip(self.scale[i] * factor, self.MIN_SCALE, self.MAX_SCALE))
        after = self.screen_to_world(screen_pt)
        self.center += before - after
        self.revision += 1

    def fit(self, xmin, ymin, xmax, ymax, margin_px=40.0, uniform=True):
        """Show the world box with ``margin_px`` pixels of margin on every side."""
        w = max(xmax - xmin, 1e-9)
        h = max(ymax - ymin, 1e-9)
        aw = max(self.width - 2 * margin_px, 1.0)
        ah = max(self.height - 2 * margin_px, 1.0)
        sx, sy = aw / w, ah / h
        if uniform:
            sx = sy = min(sx, sy)
        self.scale[:] = np.clip([sx, sy], self.MIN_SCALE, self.MAX_SCALE)
        self.center[:] = ((xmin + xmax) / 2, (ymin + ymax) / 2)
        self.revision += 1

    def fit_points(self, pts, margin_px=40.0, min_extent=100.0):
        """Fit ``(N, 2)`` points; an empty set or a single point gets a box of
        ``min_extent`` world units around it."""
        p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
        if len(p) == 0:
            c = np.zeros(2)
            lo, hi = c - min_extent / 2, c + min_extent / 2
        else:
            lo, hi = p.min(axis=0), p.max(axis=0)
            c = (lo + hi) / 2
            ext = np.maximum(hi - lo, min_extent)
            lo, hi = c - ext / 2, c + ext / 2
        self.fit(lo[0], lo[1], hi[0], hi[1], margin_px=margin_px, uniform=True)
