"""Golden images: the production renderer vs tests/goldens/*.png.

Tolerance: a pixel differs when any channel differs by more than
``CHANNEL_TOL``; a case fails when more than ``MAX_BAD_FRACTION`` of its
pixels differ (antialiasing and driver rounding move a few edge pixels).
On failure, actual / expected / diff images go to test-artifacts/goldens/.
Regenerate on purpose with ``xvfb-run -a tools/update_goldens.py``.
"""
import numpy as np
import pytest
from PIL import Image

from .golden_cases import GOLDENS, ROOT, all_cases, render_case

CHANNEL_TOL = 8
MAX_BAD_FRACTION = 0.0025
ARTIFACTS = ROOT / "test-artifacts" / "goldens"


def shown(img):
    """What a picture shows: colour weighted by alpha, and alpha (opaque
    pictures unchanged).  A transparent golden's faint edge pixels keep
    straight colour, which one level of alpha swings by many levels; their
    weighted colour does not."""
    img = img.astype(np.int16)
    if (img[..., 3] == 255).all():
        return img
    out = img.copy()
    out[..., :3] = (img[..., :3] * img[..., 3:] + 127) // 255
    return out


def compare(actual, expected):
    """``(fraction of differing pixels, max channel difference)`` of what they show."""
    if actual.shape != expected.shape:
        return 1.0, 255
    d = np.abs(shown(actual) - shown(expected))
    return float((d.max(axis=2) > CHANNEL_TOL).mean()), int(d.max())


def test_compare_detects_a_change():
    a = np.full((50, 50, 4), 200, np.uint8)
    b = a.copy()
    b[10:20, 10:20, 0] = 0           # 4% of the pixels
    assert compare(a, a) == (0.0, 0)
    assert compare(a, b)[0] > MAX_BAD_FRACTION
    c = a.copy()
    c[..., 1] += CHANNEL_TOL         # within tolerance everywhere
    assert compare(a, c)[0] == 0.0
    # transparent pictures: faint pixels compare by what they show, alpha itself exactly as any channel
    t = np.zeros((50, 50, 4), np.uint8)
    t[..., 3] = 3
    t[..., 2] = 255
    u = t.copy()
    u[..., 2] = 100                  # straight colour far off at alpha 3: shows the same
    assert compare(t, u)[0] == 0.0
    v = t.copy()
    v[:10, :10, 3] = 3 + CHANNEL_TOL + 1
    assert compare(t, v)[0] > MAX_BAD_FRACTION


@pytest.mark.parametrize("name", all_cases())
def test_golden(gl, name):
    golden = GOLDENS / f"{name}.png"
    assert golden.exists(), f"missing {golden}; create it with tools/update_goldens.py {name}"
    actual = render_case(name)
    expected = np.asarray(Image.open(golden).convert("RGBA"))
    bad, worst = compare(actual, expected)
    if bad > MAX_BAD_FRACTION:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        Image.fromarray(actual, "RGBA").save(ARTIFACTS / f"{name}-actual.png")
        Image.fromarray(expected, "RGBA").save(ARTIFACTS / f"{name}-expected.png")
        if actual.shape == expected.shape:
            d = np.abs(actual.astype(np.int16) - expected.astype(np.int16))[..., :3].max(axis=2)
            Image.fromarray(np.clip(d * 4, 0, 255).astype(np.uint8), "L").save(ARTIFACTS / f"{name}-diff.png")
        pytest.fail(f"{name}: {bad:.2%} of pixels differ by more than {CHANNEL_TOL} (max {worst}); "
                    f"see {ARTIFACTS.relative_to(ROOT)}/{name}-*.png")


def test_speed_cases_are_distinct_valid_curves():
    from kfeditor.core.timing.speed import SpeedCurve

    from .golden_cases import SPEED_CURVES
    for name, pts in SPEED_CURVES.items():
        assert SpeedCurve.problems(pts) == [], name
    d = [tuple(SpeedCurve(p).distance_at([0.3])) for p in SPEED_CURVES.values()]
    assert len(set(np.round(d, 6).ravel())) == len(d)     # each moves the teapot somewhere else
