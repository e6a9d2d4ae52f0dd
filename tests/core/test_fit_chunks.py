"""The arc-length row fit in cache-sized chunks: a level of many candidate
rows (a group move of scattered keyframes) is fitted a chunk at a time, with
the same rows as one call."""
import numpy as np

from kfeditor.core.curves import arc_rows
from kfeditor.core.curves.path import MotionPath
from tests.tolerances import ARC_ROW, ROUND_OFF


def spiky_path() -> MotionPath:
    # 600 keyframes 0.7 apart, every 10th pulled 40 units off the line: the
    # near-cusps need many rows per segment (several split levels)
    x = np.arange(602) * 0.7
    y = np.sin(x / 20.0) * 30.0
    y[2:600:10] += 40.0
    return MotionPath(np.stack([x, y], axis=1))


def test_chunked_fit_gives_the_same_rows(monkeypatch):
    C = spiky_path().coefficients
    segs = np.arange(len(C))
    whole, tol = arc_rows.build_rows(C, segs, None)
    calls = []
    fit = arc_rows._fit_rows

    def counted(C, seg, ua, ub):
        calls.append(len(seg))
        return fit(C, seg, ua, ub)

    monkeypatch.setattr(arc_rows, "_fit_rows", counted)
    monkeypatch.setattr(arc_rows, "FIT_CHUNK", 256)
    chunked, tol2 = arc_rows.build_rows(C, segs, None)
    assert max(calls) <= 256 and len(calls) > 10           # levels of more rows than that were split
    assert tol2 == tol
    assert np.array_equal(whole["seg"], chunked["seg"]) and np.array_equal(whole["ua"], chunked["ua"])
    for k in ("length", "coef", "ucoef"):
        np.testing.assert_allclose(chunked[k], whole[k], rtol=ROUND_OFF, atol=ROUND_OFF * tol / ARC_ROW)


def test_chunks_are_balanced(monkeypatch):
    # 599 rows in chunks of at most 256: three of about 200, none small enough for
    # the few-rows solve (other rounding than the rest of the level)
    C = spiky_path().coefficients
    calls = []
    fit = arc_rows._fit_rows
    monkeypatch.setattr(arc_rows, "_fit_rows", lambda C, seg, ua, ub: calls.append(len(seg)) or fit(C, seg, ua, ub))
    monkeypatch.setattr(arc_rows, "FIT_CHUNK", 256)
    seg = np.arange(len(C))
    assert len(seg) == 599
    length, coef, ucoef, err = arc_rows._fit_in_chunks(arc_rows._fit_rows, C, seg, np.zeros(599), np.ones(599))
    assert calls == [200, 200, 199]
    assert length.shape == (599,) and coef.shape == (2 * (arc_rows.DEG + 1), 599) and err.shape == (599,)
