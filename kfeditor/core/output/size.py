"""The one ``--size WxH`` parser (``render --size`` and ``export --size``)
and its limits."""
from __future__ import annotations

import re

from kfeditor.core.errors import UsageError

MAX_SIDE = 8192
"""Largest width or height ``--size`` accepts."""
MAX_PIXELS = 16_777_216
"""Largest ``width * height`` ``--size`` accepts (16 Mpx: 4096x4096, 8192x2048)."""
SIZE_LIMIT_TEXT = f"1 to {MAX_SIDE} px per side and at most {MAX_PIXELS:,} pixels in all"


def _shown(text: str, limit: int = 24) -> str:
    return repr(text if len(text) <= limit else text[:limit] + "...")


def parse_size(text: str | None, default: tuple[int, int] = (800, 600)) -> tuple[int, int]:
    """``"WxH"`` -> ``(W, H)`` for ``render --size`` and ``export --size``:
    each side in [1, ``MAX_SIDE``], at most ``MAX_PIXELS`` in all.  ``None``
    gives ``default``.  Anything else raises ``UsageError`` with a one-line
    message (a 5,000-digit number included: it is never converted)."""
    if text is None:
        return default
    text = str(text)
    m = re.fullmatch(r"\s*([0-9]+)\s*[xX]\s*([0-9]+)\s*", text, re.ASCII)
    if not m:
        if any(c.isdigit() and not c.isascii() for c in text):
            raise UsageError(f"--size {_shown(text)}: expected WxH in ASCII digits (0-9), such as 800x600")
        raise UsageError(f"--size {_shown(text)}: expected WxH such as 800x600")
    digits = [g.lstrip("0") or "0" for g in m.groups()]
    if any(len(d) > 6 for d in digits):
        raise UsageError(f"--size {_shown(text)}: too large (at most {MAX_SIDE} per side and "
                         f"{MAX_PIXELS:,} pixels in all)")
    w, h = int(digits[0]), int(digits[1])
    if w < 1 or h < 1:
        raise UsageError(f"--size {w}x{h}: width and height must be at least 1")
    if w > MAX_SIDE or h > MAX_SIDE or w * h > MAX_PIXELS:
        raise UsageError(f"--size {w}x{h}: too large (at most {MAX_SIDE} per side and "
                         f"{MAX_PIXELS:,} pixels in all)")
    return w, h

