"""Which file a worker takes next: its own run of files first, then another's from the back.

A worker's include cache and declaration memo serve only the files that worker handles, so files
that include the same headers should go to one worker. `plan` orders the files by folder and name
(neighbours share headers, and macro settings the include cache keys a header by) and cuts that
list into one contiguous run a worker, from an estimate of each file's cost: a textual scan of
its #include lines gives the sizes of the file and of the headers it reaches (COST: a header a
run has seen before costs a fraction the second time). A cut falls where the longest run is
shortest, counting what a cut between two files that share headers costs (the second run parses
them again) and counting header-less files as free to move: in each run they go last, since they
cost the same in any worker. `take` hands out the next of a worker's own run, else the last file
of the longest run left, so no worker idles while files remain. Only the order changes: every
file is still translated exactly once, by one worker.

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
    byname = sorted(range(n), key=lambda i: ("", "") if items[i][0] == "-" else
                    os.path.split(os.path.abspath(items[i][0])))
    own, heads = [], []
    for i in byname:
        path, include_dirs = items[i]
        readable = path != "-" and scan.size(path) >= 0
        own.append(max(scan.size(path), 0) if readable else 0)
        heads.append(scan.headers(path, include_dirs) if readable else {})
    # Each file's cost in that order in one process (a header an earlier file included costs COST_SEEN),
    # summed separately for files with headers (they stay in their run) and without (free to move).
    fixed, free = [0.0], [0.0]
    seen: set = set()
    for k in range(n):
        total = sum(heads[k].values())
        new = sum(size for p, size in heads[k].items() if p not in seen)
        seen.update(heads[k])
        cost = COST_FILE + COST_OWN * own[k] + COST_SEEN * (total - new) + COST_NEW * new
        fixed.append(fixed[-1] + (cost if heads[k] else 0.0))
        free.append(free[-1] + (0.0 if heads[k] else cost))
    # Cutting between k-1 and k makes the next run see their shared headers afresh: counted twice over,
    # since the estimates are rough and only a cut can cost that (the include cache keys a header by the
    # macros before it, so a second run meets each variant again; imbalance the workers still even out).
    cut_cost = [0.0] + [2 * COST_NEW * sum(size for h, size in heads[k].items() if h in heads[k - 1])
                        for k in range(1, n)] + [0.0]
    cuts = [0]
    for w in range(workers - 1, 0, -1):            # w workers left after this run
        a = cuts[-1]

        def makespan(k):
            """The longest any worker of [a, n) would take cut at k, header-less files shared out at the end."""
            rest = fixed[n] - fixed[k] + cut_cost[k]
            return max(fixed[k] - fixed[a], rest / w, (rest + fixed[k] - fixed[a] + free[n] - free[a]) / (w + 1))
        share = (fixed[n] - fixed[a] + free[n] - free[a]) / (w + 1)
        cuts.append(min(range(a, n + 1), key=lambda k: (
            makespan(k), cut_cost[k], abs(fixed[k] - fixed[a] + free[k] - free[a] - share), k)))
    cuts.append(n)
    order, bounds = [], []
    for w in range(workers):
        # Files with headers first, in name order (neighbours share macro settings too, and the include
        # cache serves a header by the macros it depends on); header-less files last: they cost the same
        # in any worker, the ones another worker takes from the back.
        run = sorted(range(cuts[w], cuts[w + 1]), key=lambda k: (not heads[k], k))
        bounds += [len(order), len(order) + len(run)]
        order += [byname[k] for k in run]
    return order, bounds
