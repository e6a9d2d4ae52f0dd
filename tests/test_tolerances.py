"""The named tolerances of tests/tolerances.py are the bounds the docs
state: a promise changed in docs/mathematics.md (or in the code constant
that implements it) fails here until the tests' constant follows."""
from __future__ import annotations

import pathlib

import pytest

from kfeditor.core.curves.arc_rows import DEFAULT_RELATIVE_TOL
from kfeditor.core.curves.stationary import CUSP_WINDOW
from kfeditor.core.timing.pins import HEAL_TOLERANCE
from tests import tolerances as tol

DOCS = pathlib.Path(__file__).resolve().parents[1] / "docs"

# (constant, its value as the docs write it, a phrase of the "Accuracy" table or section that says it)
PROMISES = [
    ("POSITION", "1e-6", "| position at `t` | within `{} L` of the exact arc-length position"),
    ("ARC_ROW", "1e-10", "rows accepted at `{} L`"),
    ("DISTANCE", "1e-9", "| distance `distance(t)` | within `{}`"),
    ("DISTANCE_STATED", "1e-15", "within `1e-9` | about `{}` (`SpeedCurve`)"),
    ("KEYFRAME_DISTANCE", "1e-9", "tests assert `{}` against a reference"),
    ("KEYFRAME_RESIDUAL", "1e-12", "`abs(distance(t_i) - d_i) <= {}`"),
    ("RESIDUAL_SLOPE_MAX", "1e3", "about `1e-15` where `distance' <= {}`"),
    ("KEYFRAME_TIME", "1e-9", "| keyframe time: error | within `{}` of the exact time"),
    ("KEYFRAME_SLOPE_MIN", "1e-3", "of the exact time where `distance' >= {}`"),
    ("VELOCITY", "1e-6", "| velocity | within `{}` of the largest velocity in the trace"),
    ("FINITE_DIFF_REL", "1e-7", "tests assert `{}` relative against Richardson finite differences"),
    ("ANGLE", "1e-6", "| heading | within `{}` rad"),
    ("HEADING_TANGENT_MIN", "1e-3", "rad where `abs(p'(u)) >= {} L`"),
    ("HEADING_FINITE_DIFF", "1e-4", "the finite-difference test asserts `{}` rad"),
    ("TINY_REL", "1e-9", "lengths to `{}` relative"),
    ("TINY_SUBNORMAL_REL", "1e-6", "`{}` for subnormal coordinates"),
]


@pytest.mark.parametrize(("name", "text", "phrase"), PROMISES, ids=[p[0] for p in PROMISES])
def test_each_promised_tolerance_is_the_documented_one(name, text, phrase):
    maths = (DOCS / "mathematics.md").read_text(encoding="utf-8")
    assert phrase.format(text) in maths, f"docs/mathematics.md no longer says {phrase.format(text)!r}"
    assert getattr(tol, name) == float(text)


def test_the_code_constants_are_the_documented_ones():
    maths = (DOCS / "mathematics.md").read_text(encoding="utf-8")
    assert "any query within `1e-12 L`" in maths and CUSP_WINDOW == 1e-12
    fmt = (DOCS / "scene-format.md").read_text(encoding="utf-8")
    assert "A stored distance within `1e-12` of `d_i` is kept" in fmt and HEAL_TOLERANCE == tol.HEAL
    assert DEFAULT_RELATIVE_TOL == tol.ARC_ROW


def test_test_margins_are_no_looser_than_the_promises_they_tighten():
    assert tol.POSITION_TIGHT < tol.POSITION and tol.POSITION_TIGHT > tol.ARC_ROW
    assert tol.ANGLE_TIGHT < tol.ANGLE
    assert tol.ROUND_OFF < tol.DISTANCE and tol.ULPS < tol.ROUND_OFF
