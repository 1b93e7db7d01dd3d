"""Which file a worker takes next: its own run of files first, then another's from the back.

A worker's include cache and declaration memo serve only the files that worker handles, so files
that include the same headers should go to one worker. `plan` groups the files by the biggest header
each reaches (a textual scan of #include lines gives the sizes of the file and of its headers:
blurs/ and crt/'s bloom passes share include/blur-functions.h across the folders between them), and
gives each group whole to the worker with the least to do so far, the costliest group first, then
the header-less files one by one (they cost the same in any worker: in each run they go last). A
group's cost is estimated as one process meets its files (COST: a header a worker has seen before
costs a fraction the second time). `take` hands out the next of a worker's own run, else the last
file of the longest run left, so no worker idles while files remain. Only the order changes: every
file is still translated exactly once, by one worker.

The runs live in a flat list `bounds` = [start0, end0, start1, end1, ...] over the positions of
the planned order: a plain list where one process hands out the files (check), a shared array
under a lock where the workers take them themselves (translate --jobs).
"""
from __future__ import annotations

import os
import re
import stat

# Microseconds a translation costs, measured over `make bench`'s 121 files (least squares of each file's
# time in one `--jobs 1` process, --entry auto, one target; session 7): per byte of the file itself,
# per byte of a header this worker has seen before (the include cache replays it, the declaration
# memo reuses its parse), per byte of a header it has not, and per file. Only their ratios matter.
COST_OWN, COST_SEEN, COST_NEW, COST_FILE = 2.2, 0.03, 0.92, 750.0
COST_OWN_PLAIN = 0.82       # a byte of a file that includes no header (it never goes through pcpp)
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
        self.resolved: dict[tuple, list[str]] = {}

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

    def direct(self, path: str, include_dirs) -> list[str]:
        """The files `path`'s #include lines name, resolved as the preprocessor does (quoted: the
        including file's folder, then -I; angled: -I only)."""
        key = (path, include_dirs)
        found = self.resolved.get(key)
        if found is None:
            found = []
            for quoted, angled in self.names(path):
                name = os.fsdecode(quoted or angled)
                for folder in ([os.path.dirname(path)] if quoted else []) + list(include_dirs):
                    cand = os.path.normpath(os.path.join(folder, name))
                    if self.size(cand) >= 0:
                        found.append(cand)
                        break
            self.resolved[key] = found
        return found

    def headers(self, path: str, include_dirs) -> dict[str, int]:
        """Every header `path` reaches through #include lines, with its size (conditions ignored)."""
        include_dirs = tuple(include_dirs)
        out: dict[str, int] = {}
        todo = [path]
        while todo:
            for cand in self.direct(todo.pop(), include_dirs):
                if cand not in out and cand != path:
                    out[cand] = self.sizes[cand]
                    todo.append(cand)
        return out


def plan(items, workers: int) -> tuple[list[int], list[int]]:
    """(order, bounds) for `items` = [(path, include_dirs)]: order[position] is an index into items and
    bounds are the workers' runs over positions (see the module docstring)."""
    scan = _Scanner()
    n = len(items)
    heads, own = [], []
    for path, include_dirs in items:
        readable = path != "-" and scan.size(path) >= 0
        heads.append(scan.headers(path, include_dirs) if readable else {})
        own.append(max(scan.size(path), 0) if readable else 0)

    def where(i):
        path = items[i][0]
        return ("", "") if path == "-" else os.path.split(os.path.abspath(path))
    # A group: the files whose biggest header is the same one (blurs/ and crt/'s bloom passes share
    # include/blur-functions.h, 110 KB, across the folders between them), in folder and name order.
    groups: dict = {}
    loose = []                                    # header-less: they cost the same in any worker
    for i in sorted(range(n), key=where):
        if heads[i]:
            big = max(heads[i].items(), key=lambda hs: (hs[1], hs[0]))[0]
            groups.setdefault(big, []).append(i)
        else:
            loose.append(i)

    def cost(files):
        """What `files` cost one process in that order: a header it has not met yet COST_NEW a byte, one
        an earlier file included COST_SEEN."""
        seen: set = set()
        total = 0.0
        for i in files:
            new = sum(size for h, size in heads[i].items() if h not in seen)
            seen.update(heads[i])
            total += COST_FILE + (COST_OWN if heads[i] else COST_OWN_PLAIN) * own[i] \
                + COST_SEEN * (sum(heads[i].values()) - new) + COST_NEW * new
        return total
    # each group whole to the worker with least to do so far, the costliest first (a group split over
    # workers would be parsed in each); then the header-less files, one by one, to even the runs out
    runs: list[list[int]] = [[] for _ in range(max(workers, 1))]
    load = [0.0] * len(runs)
    for files, c in sorted(((f, cost(f)) for f in groups.values()), key=lambda fc: -fc[1]):
        w = min(range(len(runs)), key=lambda k: (load[k], k))
        runs[w] += files
        load[w] += c
    for i in loose:
        w = min(range(len(runs)), key=lambda k: (load[k], k))
        runs[w].append(i)
        load[w] += cost([i])
    # a run's header-less files last: the ones another worker takes from the back
    order, bounds = [], []
    for run in runs:
        bounds += [len(order), len(order) + len(run)]
        order += run
    return order, bounds
