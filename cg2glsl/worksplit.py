"""Which file a worker takes next: its own run of files first, then another's from the back.

A worker's include cache and declaration memo serve only the files that worker handles, so files
that include the same headers should go to one worker, and the costly ones should start first so
that what is left at the end, when workers take from each other, is cheap. `plan` estimates each
file's cost from a textual scan of its #include lines (sizes of the file and of the headers it
reaches; a header a worker has already seen costs a fraction the second time: COST) and deals
the files, dearest first: each to the worker that has seen most of its headers while that worker
stays within its share of the work (the total were every header parsed once, over the workers),
else to the worker that would finish it soonest; each worker's run is its files in that order. `take` hands out the next of a
worker's own run, else the last (cheapest) file of the longest run left, so no worker idles while
files remain. Only the order changes: every file is still translated exactly once, by one worker.

The runs live in a flat list `bounds` = [start0, end0, start1, end1, ...] over the positions of
the planned order: a plain list where one process hands out the files (check), a shared array
under a lock where the workers take them themselves (translate --jobs).
"""
from __future__ import annotations

import os
import re
import stat

# Microseconds a translation costs, measured over NVIDIA's examples and libretro-dev (least squares,
# --entry auto, one target): per byte of the file itself, per byte of a header this worker has
# seen before (the include cache replays it, the declaration memo reuses its parse), per byte of a
# header it has not, and per file. Only their ratios matter.
COST_OWN, COST_SEEN, COST_NEW, COST_FILE = 1.3, 0.27, 1.3, 370.0
SCAN_LIMIT = 4 << 20          # a file bigger than this is not scanned for #include lines
_INCLUDE = re.compile(rb'#[ \t]*include[ \t]*(?:"([^"\n]+)"|<([^>\n]+)>)')   # unanchored: 15x faster


def split(items: int, workers: int) -> list[int]:
    """`items` indices cut into `workers` contiguous runs of near-equal length, as bounds."""
    bounds = []
    for w in range(workers):
        bounds += [items * w // workers, items * (w + 1) // workers]
    return bounds


def take(bounds, worker: int) -> int | None:
    """The next position for `worker` (its run's first, else the last of the longest run), or None when none is left."""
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


class _Scanner:
    """Sizes and #include targets of regular files (never stdin, a FIFO or a device: reading one
    could block), each file read at most once."""

    def __init__(self):
        self.sizes: dict[str, int] = {}
        self.includes: dict[str, list[tuple[bytes | None, bytes | None]]] = {}

    def size(self, path: str) -> int:
        """The size of a regular file, else -1."""
        if path not in self.sizes:
            try:
                st = os.stat(path)
                self.sizes[path] = st.st_size if stat.S_ISREG(st.st_mode) else -1
            except (OSError, ValueError):
                self.sizes[path] = -1
        return self.sizes[path]

    def names(self, path: str):
        """The (quoted, angled) names of the #include lines of `path`."""
        found = self.includes.get(path)
        if found is None:
            found = []
            if 0 < self.size(path) <= SCAN_LIMIT:
                try:
                    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))   # os.read: 7x open()'s
                    try:
                        data = os.read(fd, self.sizes[path] + 1)
                    finally:
                        os.close(fd)
                except OSError:
                    data = b""
                for m in _INCLUDE.finditer(data) if b"include" in data else ():
                    line = data.rfind(b"\n", 0, m.start()) + 1
                    if not data[line:m.start()].strip(b" \t"):       # only blanks before the '#'
                        found.append(m.groups())
            self.includes[path] = found
        return found

    def headers(self, path: str, include_dirs) -> dict[str, int]:
        """Every header `path` reaches through #include lines the preprocessor would resolve the same way
        (quoted: the including file's folder, then -I; angled: -I only), with its size; conditions ignored."""
        out: dict[str, int] = {}
        todo = [path]
        while todo:
            here = todo.pop()
            for quoted, angled in self.names(here):
                name = os.fsdecode(quoted or angled)
                for folder in ([os.path.dirname(here)] if quoted else []) + list(include_dirs):
                    cand = os.path.normpath(os.path.join(folder, name))
                    size = self.size(cand)
                    if size >= 0:
                        if cand not in out and cand != path:
                            out[cand] = size
                            todo.append(cand)
                        break
        return out


def plan(items, workers: int) -> tuple[list[int], list[int]]:
    """(order, bounds) for `items` = [(path, include_dirs)]: order[position] is an index into items and
    bounds are the workers' runs over positions (see the module docstring)."""
    scan = _Scanner()
    own, heads = [], []
    for path, include_dirs in items:
        readable = path != "-" and scan.size(path) >= 0
        own.append(max(scan.size(path), 0) if readable else 0)
        heads.append(scan.headers(path, include_dirs) if readable else {})
    n = len(items)
    cold = [COST_FILE + COST_OWN * own[i] + COST_NEW * sum(heads[i].values()) for i in range(n)]
    # The work were every header parsed once, shared out evenly: what each worker should end near.
    sizes: dict[str, int] = {}
    for h in heads:
        sizes.update(h)
    target = (sum(COST_FILE + COST_OWN * own[i] + COST_SEEN * sum(heads[i].values()) for i in range(n))
              + (COST_NEW - COST_SEEN) * sum(sizes.values())) / workers
    loads = [0.0] * workers
    seen: list[set] = [set() for _ in range(workers)]
    runs: list[list[int]] = [[] for _ in range(workers)]
    for i in sorted(range(n), key=lambda i: -cold[i]):       # dearest first (stable: ties keep input order)
        h = heads[i]
        shared = [sum(s for p, s in h.items() if p in seen[w]) for w in range(workers)]
        costs = [cold[i] - (COST_NEW - COST_SEEN) * shared[w] for w in range(workers)]
        # the worker that has seen the most of its headers, while that keeps it near its share;
        # else the one that would finish it first
        w = max(range(workers), key=lambda k: (shared[k], -loads[k]))
        if not shared[w] or loads[w] + costs[w] > target:
            w = min(range(workers), key=lambda k: (loads[k] + costs[k], k))
        loads[w] += costs[w]
        seen[w].update(h)
        runs[w].append(i)
    order, bounds = [], []
    for run in runs:
        bounds += [len(order), len(order) + len(run)]
        order += run
    return order, bounds
