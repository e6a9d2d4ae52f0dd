"""Issue 16 item 7: the canvases at a content scale of 2 look like the 1x
ones, only sharper.  Rendered at 2x (twice the pixels, every pixel size of
``style`` twice as large) and box-filtered down by 2, a picture matches the
1x render of the same view almost everywhere; the same render with the 1x
sizes (the bug: markers and lines stay at 1x) does not."""
import numpy as np
import pytest

from .golden_cases import hidpi_cases, render_hidpi

pytestmark = pytest.mark.usefixtures("gl")


def halve(img: np.ndarray) -> np.ndarray:
    """2x2 box filter: ``(2H, 2W, 4)`` -> ``(H, W, 4)`` float."""
    a = img.astype(np.float64)
    return 0.25 * (a[0::2, 0::2] + a[1::2, 0::2] + a[0::2, 1::2] + a[1::2, 1::2])


def far_fraction(a: np.ndarray, b: np.ndarray, tol: float = 48.0) -> float:
    """Fraction of pixels whose colour differs by more than ``tol`` in a channel."""
    return float((np.abs(a[..., :3] - b[..., :3].astype(np.float64)).max(axis=2) > tol).mean())


@pytest.mark.parametrize("name", sorted(hidpi_cases()))
def test_scale_2_is_the_1x_picture_sharper(name):
    one = render_hidpi(name, px=1.0)
    two = render_hidpi(name, px=2.0)
    assert two.shape[:2] == (2 * one.shape[0], 2 * one.shape[1])
    matched = far_fraction(halve(two), one)
    # the bug this guards against: twice the pixels with every size still at 1x
    unscaled = far_fraction(halve(render_hidpi(name, px=2.0, sizes=1.0)), one)
    print(name, matched, unscaled)
    assert matched < 0.01, f"{name}: {matched:.2%} of the pixels differ from the 1x picture"
    assert unscaled > 4 * matched
