"""Which file a worker takes next: the next of its own run of neighbouring files, then another's from the back.

Files next to each other in a sorted list (one folder) include the same headers, and a worker's
include cache and declaration memo serve only the files that worker handles. Handing files out in
list order to whichever worker is idle makes every worker see every header; giving each worker a
contiguous run keeps the headers with one worker, and a worker whose run is done takes the last
file of the longest run left, so no worker idles while files remain (a file's cost varies 100-fold).

The runs live in a flat list `bounds` = [start0, end0, start1, end1, ...]: a plain list where one
process hands out the files (check), a shared array under a lock where the workers take them
themselves (translate --jobs).
"""
from __future__ import annotations


def split(items: int, workers: int) -> list[int]:
    """`items` indices cut into `workers` contiguous runs of near-equal length, as bounds."""
    bounds = []
    for w in range(workers):
        bounds += [items * w // workers, items * (w + 1) // workers]
    return bounds


def take(bounds, worker: int) -> int | None:
    """The next index for `worker` (its run's first, else the last of the longest run), or None when none is left."""
    runs = len(bounds) // 2
    w = worker % runs
    start, end = bounds[2 * w], bounds[2 * w + 1]
    if start < end:
        bounds[2 * w] = start + 1
        return start
    longest = max(range(runs), key=lambda k: bounds[2 * k + 1] - bounds[2 * k])
    start, end = bounds[2 * longest], bounds[2 * longest + 1]
    if start >= end:
        return None
    bounds[2 * longest + 1] = end - 1
    return end - 1
