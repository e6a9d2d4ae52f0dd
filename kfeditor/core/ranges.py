"""Integer ranges strung together without a Python loop: the segments of
an edit's dirty ranges, a table's rows of some segments, a polyline's
samples of some runs."""
from __future__ import annotations

import numpy as np


def concat_ranges(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The integers of every ``[lo[k], hi[k])``, concatenated in order
    (an empty range, or one with ``hi < lo``, adds nothing); int64."""
    lo = np.asarray(lo, dtype=np.int64)
    ln = np.maximum(np.asarray(hi, dtype=np.int64) - lo, 0)
    at = np.cumsum(ln) - ln
    return np.repeat(lo - at, ln) + np.arange(int(ln.sum()), dtype=np.int64)
