"""The batched validity test (many segments at once, as pinned edits need)
gives exactly the per-segment exact answer."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kfeditor.core.timing.speed_validity import invalid_segments, segment_valid


def _reference(S):
    return [k for k in range(len(S) - 3) if not segment_valid(S, k)]


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(4, 40), st.sampled_from(["free", "rounded", "uniform-x"]))
def test_batched_matches_per_segment(seed, m, kind):
    rng = np.random.default_rng(seed)
    S = np.cumsum(rng.normal(0.1, 0.1, (m, 2)), axis=0)
    if kind == "rounded":
        S = np.round(S, 1)          # exact ties: touching zero, flat stretches
    elif kind == "uniform-x":
        S[:, 0] = np.arange(m) * 0.1   # straight runs in time: rounding-noise quadratics
    assert invalid_segments(S) == _reference(S)
    ks = sorted(set(rng.integers(0, max(m - 3, 1), 12).tolist()))
    assert invalid_segments(S, ks) == [k for k in _reference(S) if k in ks]


def test_near_boundary_cases_in_a_batch():
    # a long straight run (decided by the floor bound) with an ease-in-out
    # start whose slope touches 0 exactly (decided exactly), and one dip
    t = np.linspace(0.0, 1.0, 12)
    S = np.vstack([[-0.2, 1.0], np.column_stack([t, t]), [1.2, 1.2]])
    assert invalid_segments(S) == _reference(S) == [0]      # the virtual (-0.2, 1) makes it dip
    S[0, 1] = S[2, 1]    # distance slope (S[2] - S[0]) / 2 is exactly 0 at the start: valid
    assert invalid_segments(S) == _reference(S) == []
