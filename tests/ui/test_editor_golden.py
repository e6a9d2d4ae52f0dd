"""One golden of the whole editor window: both windows, their toolbars, HUDs
and status lines, through ``immapp.testing`` (issue 4).

Same comparison as the renderer goldens (tests/render/test_goldens.py): a
pixel differs when a channel differs by more than ``CHANNEL_TOL``; the test
fails when more than ``MAX_BAD_FRACTION`` of the pixels differ.  On failure
actual / expected / diff go to test-artifacts/goldens/.  Regenerate on
purpose with ``xvfb-run -a tools/update_goldens.py editor_window`` and look
at the image before committing it.
"""
import numpy as np
import pytest
from PIL import Image

from tests.render.test_goldens import CHANNEL_TOL, MAX_BAD_FRACTION, compare
from tests.ui.editor_golden import GOLDEN, GOLDEN_2X, HIDPI_SIZE, OBJECTS_GOLDEN, ROOT, WINDOW_SIZE, capture_editor
from tests.ui.harness import needs_display

ARTIFACTS = ROOT / "test-artifacts" / "goldens"


def check(name, golden, actual):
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


@needs_display
def test_editor_window_golden(tmp_path):
    assert GOLDEN.exists(), f"missing {GOLDEN}; create it with tools/update_goldens.py editor_window"
    actual = capture_editor(str(tmp_path / "data"))
    assert actual.shape[:2] == (WINDOW_SIZE[1], WINDOW_SIZE[0])
    check("editor_window", GOLDEN, actual)


@needs_display
def test_editor_window_with_three_objects_golden(tmp_path):
    """Issue 21: "ball" dimmed, "bird" dimmed and locked, "shadow" hidden and
    active (its dashed outline), its span on the Speed Curve's global axis."""
    assert OBJECTS_GOLDEN.exists(), (f"missing {OBJECTS_GOLDEN}; create it with "
                                     "tools/update_goldens.py editor_window_objects")
    actual = capture_editor(str(tmp_path / "data"), objects=True)
    assert actual.shape[:2] == (WINDOW_SIZE[1], WINDOW_SIZE[0])
    check("editor_window_objects", OBJECTS_GOLDEN, actual)


@needs_display
def test_editor_window_golden_at_scale_2(tmp_path):
    """Issue 16 item 7: both windows at a content scale of 2 (capture_editor
    checks that both canvases took the factor)."""
    assert GOLDEN_2X.exists(), f"missing {GOLDEN_2X}; create it with tools/update_goldens.py editor_window_2x"
    actual = capture_editor(str(tmp_path / "data"), dpi=2.0, window_size=HIDPI_SIZE)
    assert actual.shape[:2] == (2 * HIDPI_SIZE[1], 2 * HIDPI_SIZE[0])
    check("editor_window_2x", GOLDEN_2X, actual)
