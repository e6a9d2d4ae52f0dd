"""Headings to the promised accuracy: within 1e-6 rad of the exact tangent's
direction wherever the path's speed |P'(u)| is at least 1e-3 of its length
(docs/mathematics.md, "Accuracy"), against an independent reference."""
import numpy as np
import pytest

from kfeditor.core.curves.path import MotionPath
from kfeditor.core.scene.model import Scene
from tests.tolerances import ANGLE, HEADING_TANGENT_MIN

from .reference import seg_lengths, tangent_at_arclength


@pytest.mark.parametrize("alpha", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_angle_within_1e_6_where_the_path_moves(alpha, seed):
    rng = np.random.default_rng(seed)
    P = np.cumsum(rng.normal(0, 100, (9, 2)), axis=0)
    scene = Scene(MotionPath(P, alpha))
    C = scene.path.coefficients
    lengths = seg_lengths(C)
    L = lengths.sum()
    t = rng.random(24)
    d = scene.distance_at(t)
    got = scene.angle_at(t)
    checked = 0
    for di, a in zip(d, got):
        tan = tangent_at_arclength(C, lengths, di * L)
        if np.hypot(*tan) < HEADING_TANGENT_MIN * L:
            continue
        want = np.arctan2(tan[1], tan[0])
        assert abs(np.angle(np.exp(1j * (a - want)))) <= ANGLE
        checked += 1
    assert checked >= 15
