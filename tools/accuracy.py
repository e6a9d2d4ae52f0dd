#!/usr/bin/env python3
"""Measure how far kfeditor's positions are from the exact arc-length
positions (the "measured" column of docs/mathematics.md, "Accuracy").

For seeded random paths (uniform, centripetal and chordal; smooth and with
near-coincident keyframes) it compares ``MotionPath.position_at_distance`` with
an independent reference (tests/core/reference.py: dense composite
Gauss-Legendre quadrature split at the speed minima, and bisection on it),
and prints the largest error as a fraction of the path length.

    .venv/bin/python tools/accuracy.py [--paths 6] [--samples 30] [--seed 7]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path as FsPath

import numpy as np

ROOT = FsPath(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kfeditor.core.curves import catmull_rom as cr  # noqa: E402
from kfeditor.core.curves.path import MotionPath  # noqa: E402
from tests.core import reference as ref  # noqa: E402


def random_points(rng: np.random.Generator, n: int, kind: str) -> np.ndarray:
    pts = np.cumsum(rng.normal(0, 100, size=(n, 2)), axis=0)
    if kind == "close":
        k = rng.integers(1, n - 2)
        pts[k + 1] = pts[k] + rng.normal(0, 1e-3, 2)       # a near-coincident pair
    return pts


def measure(paths: int, samples: int, seed: int) -> list[tuple[str, float, float]]:
    rng = np.random.default_rng(seed)
    rows = []
    for alpha in (0.0, 0.5, 1.0):
        for kind in ("smooth", "close"):
            worst = 0.0
            for _ in range(paths):
                pts = random_points(rng, int(rng.integers(5, 9)), kind)
                path = MotionPath(pts, alpha=alpha)
                C = cr.segment_coefficients(pts, alpha)
                lengths = ref.seg_lengths(C)
                L = float(lengths.sum())
                d = np.sort(rng.uniform(0, 1, samples))
                got = path.position_at_distance(d)
                want = np.array([ref.point_at_arclength(C, lengths, x * L) for x in d])
                worst = max(worst, float(np.max(np.hypot(*(got - want).T))) / L)
            rows.append((f"alpha {alpha:g}, {kind}", worst, path.length))
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--paths", type=int, default=6, help="random paths per kind (default 6)")
    ap.add_argument("--samples", type=int, default=30, help="positions per path (default 30)")
    ap.add_argument("--seed", type=int, default=7, help="random seed (default 7)")
    a = ap.parse_args()
    rows = measure(a.paths, a.samples, a.seed)
    print(f"{'paths':<22} {'max |error| / L':>16}")
    for name, worst, _ in rows:
        print(f"{name:<22} {worst:16.2e}")
    print(f"{'all':<22} {max(w for _, w, _ in rows):16.2e}   (promised: 1e-6)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
