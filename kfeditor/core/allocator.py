"""Keep large freed blocks in the process heap (glibc only).

The editor makes numpy temporaries of a few hundred kilobytes to a few
megabytes many times a frame (a drag of many keyframes re-tessellates a
hundred thousand points).  glibc serves blocks above its mmap threshold
(128 KiB at first, raised as such blocks are freed, but never above 32 MiB)
with a fresh ``mmap`` and returns them to the system on ``free``, so each
such temporary costs page faults on first touch, and freed space at the top
of the heap is trimmed back as well.  Measured on this project's machine
(Debian, glibc, numpy 2.4): ``x * x + y * y`` on two 68,000-element arrays
took 365 us with the defaults and 85 to 115 us with the settings below;
the scattered 1,000-keyframe drag frame went from 196 ms to 168 ms.

:func:`keep_large_blocks` raises both thresholds once per process.  The
price is memory: up to the program's peak stays mapped (reused by the next
temporaries) instead of going back to the system.  Elsewhere than glibc
it does nothing.
"""
from __future__ import annotations

import ctypes
import sys

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 32 * 1024 * 1024     # glibc's upper limit on 64-bit systems
TRIM_THRESHOLD = 256 * 1024 * 1024

_done: bool | None = None


def keep_large_blocks() -> bool:
    """Raise glibc's mmap and trim thresholds (see the module docstring);
    True when they are set (now or by an earlier call), False where there
    is no glibc ``mallopt`` or it refused."""
    global _done
    if _done is not None:
        return _done
    _done = False
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL("libc.so.6").mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _done = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _done
