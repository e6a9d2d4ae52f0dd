"""Evaluate large query arrays in cache-sized chunks, on all cores.

numpy releases the GIL inside its array loops, so two threads working on
different chunks of one query array run in parallel; each chunk (64k
values, 512 KiB per array) stays in the CPU cache between the dozens of
passes an evaluation makes.  (32k chunks spent more time handing the GIL
over; 128k ones fell out of the cache.)  Small arrays are done in the
calling thread.
"""
from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

CHUNK = 1 << 16
_PARALLEL_MIN = 8 * CHUNK        # below this, threads cost more than they give
_WORKERS = max(1, min(4, os.cpu_count() or 1))
_pool: ThreadPoolExecutor | None = None


def for_each_chunk(n: int, work: Callable[[int, int], object]) -> None:
    """Call ``work(lo, hi)`` for consecutive chunks covering ``range(n)``;
    chunks may run concurrently, so ``work`` must only write its own slice."""
    global _pool
    bounds = [(lo, min(lo + CHUNK, n)) for lo in range(0, n, CHUNK)]
    if n < _PARALLEL_MIN or _WORKERS == 1:
        for lo, hi in bounds:
            work(lo, hi)
        return
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=_WORKERS, thread_name_prefix="kfeditor-eval")
    # One contiguous run of chunks per worker: fewer hand-offs.
    per = (len(bounds) + _WORKERS - 1) // _WORKERS

    def run(part):
        for lo, hi in part:
            work(lo, hi)
    futures = [_pool.submit(run, bounds[i:i + per]) for i in range(0, len(bounds), per)]
    for f in futures:
        f.result()
