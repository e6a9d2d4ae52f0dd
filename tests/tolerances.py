"""Named tolerances of the tests, each tied to the bound it comes from.

"Promised" bounds are those of docs/mathematics.md, "Accuracy" (and the
sections it cites); a test that holds the code to one uses its name here.
A *test margin* is tighter than anything promised, on purpose: it checks
that a computation done two ways agrees to float rounding, so a regression
shows long before a promise breaks.  Where a bound scales with the path
length ``L`` (or a coordinate size), the test multiplies it in.
"""
from __future__ import annotations

# --- promised (docs/mathematics.md, "Accuracy") ---------------------------
POSITION = 1e-6              # position at t: within 1e-6 L of the exact arc-length position
DISTANCE = 1e-9              # distance(t): within 1e-9
KEYFRAME_DISTANCE = 1e-9     # keyframe distance d_i: "tests assert 1e-9 against a reference"
KEYFRAME_RESIDUAL = 1e-12    # keyframe time, residual: abs(distance(t_i) - d_i) <= 1e-12
RESIDUAL_SLOPE_MAX = 1e3     # ... stated "about 1e-15 where distance' <= 1e3" (steeper: the float t decides)
KEYFRAME_TIME = 1e-9         # keyframe time, error: within 1e-9 of the exact time where distance' >= 1e-3
KEYFRAME_SLOPE_MIN = 1e-3    # ... the slope from which that keyframe-time promise holds
VELOCITY = 1e-6             # velocity: within 1e-6 of the largest velocity in the trace
FINITE_DIFF_REL = 1e-7       # velocity: "tests assert 1e-7 relative against Richardson finite differences"
ANGLE = 1e-6                 # heading: within 1e-6 rad where abs(p'(u)) >= 1e-3 L
HEADING_TANGENT_MIN = 1e-3   # ... the tangent size (times L) from which the heading promise holds
HEADING_FINITE_DIFF = 1e-4   # heading: "the finite-difference test asserts 1e-4 rad"
ARC_ROW = 1e-10              # arc-length rows accepted at tol = 1e-10 L (the "Arc length" section)
DISTANCE_STATED = 1e-15      # SpeedCurve distance: "within about 1e-15 of the exact value" (as stated by the code)
HEAL = 1e-12                 # a pin's stored distance within 1e-12 of d_i is kept (docs/scene-format.md, pins)
TINY_REL = 1e-9              # tiny paths move like a scaled copy: lengths to 1e-9 relative (as stated)
TINY_SUBNORMAL_REL = 1e-6    # ... and 1e-6 relative for subnormal coordinates (as stated)
# The cusp window (1e-12 L, "heading at a cusp") is the code's own kfeditor.core.curves.stationary.CUSP_WINDOW, which
# the cusp tests import; tests/test_tolerances.py checks that it and the numbers above are what the docs say.

# --- test margins: tighter than promised, on purpose ------------------------
POSITION_TIGHT = 1e-9        # times L: positions whose computation is exact algebra on the arc rows (rows
#                              accepted at 1e-10 L), checked 1000x tighter than the 1e-6 L promise
ANGLE_TIGHT = 1e-9           # rad: a heading compared with its closed form, 1000x tighter than ANGLE
EXPORT_FRAMES_DEG = 1e-9     # degrees: Lottie --motion frames carries the trace's own angles ("up to the
#                              float rounding of the fit transform"), measured 0 to rounding
EXPORT_FRAMES_PX = 1e-9      # px (or scene units): the same for positions (demo scene measured 1.16e-13)
COORD_ROUND_OFF = 1e-9       # an absolute difference of coordinates or values of order 1 .. 1000 computed two
#                              ways by float algebra alone (no approximation): rounding with room to spare
ROUND_OFF = 1e-12            # a value of order 1 a few float operations from exact (thousands of ulps of room)
ULPS = 1e-15                 # a value of order 1 off by a handful of ulps at most (the same sums in another order)
TENS_OF_ULPS = 1e-14         # a value of order 1 within about 45 ulps (ulp(1) = 2.2e-16): a short chain of roundings
HUNDREDS_OF_ULPS = 1e-13     # ... within about 450 ulps: a cubic evaluated two ways, or vector vs scalar code
REAL_ROOT_IMAG = 1e-9        # reference root finding: a polynomial root counts as real below this imaginary part
BEZIER_MOTION_PX = 1e-5      # px: Lottie --motion bezier replayed by the exact player (export/lottie_replay.py);
#                              the docs promise nothing ("player-dependent"), this pins the fit's own accuracy
ROW_REMEASURE = 1e-7         # times the arc rows' tol: a segment's rows measured twice (deferred, then eager)
#                              by the same quadrature agree to rounding, far inside the rows' own tolerance
