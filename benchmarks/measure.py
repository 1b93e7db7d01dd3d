"""Timing a command as a user would see it: wall time, CPU time and the child's peak RSS, median of N runs."""
from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time

PY = sys.executable
CG2GLSL = [PY, "-m", "cg2glsl"]
REPEAT = int(os.environ.get("CG2GLSL_BENCH_REPEAT", "7"))

# As installed programs run: bytecode cached (some sandboxes set PYTHONDONTWRITEBYTECODE,
# which would make every "cold" start recompile cg2glsl's sources).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


class Run:
    """Median wall seconds, median CPU seconds (user + system, the command's whole process tree:
    worker processes, glslangValidator) and peak RSS (MiB) of `repeat` runs, and whether every run
    exited 0; `load` is the 1-minute load average after the last run."""

    def __init__(self, times, rss, ok, output="", cpu=()):
        self.times = times
        self.seconds = statistics.median(times)
        self.cpu_ms = statistics.median(cpu) * 1000 if cpu else float("nan")
        self.rss_mib = max(rss) / 1024
        self.ok = ok
        self.output = output
        self.load = os.getloadavg()[0]

    @property
    def ms(self) -> float:
        return self.seconds * 1000

    @property
    def cpu(self) -> float:
        return self.cpu_ms / 1000


TIME = "/usr/bin/time"     # GNU time: the child's own peak RSS (a child forked from this big
#                            process would report this process's RSS as its own peak)


def run(cmd, *, stdin: str | None = None, repeat: int = REPEAT, warm: int = 1, env=None, cwd=None) -> Run:
    """Run `cmd` `warm` times untimed (bytecode and page cache), then `repeat` times timed."""
    import tempfile
    env = env or ENV
    times, rss, cpu, ok, out = [], [], [], True, ""
    fd, rss_file = tempfile.mkstemp(prefix="cg2glsl-bench-rss-")
    os.close(fd)
    wrap = [TIME, "-f", "%M", "-o", rss_file] if os.access(TIME, os.X_OK) else []
    try:
        for i in range(warm + repeat):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            p = subprocess.Popen(wrap + list(cmd), stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, cwd=cwd, text=True)
            out, _ = p.communicate(stdin)
            dt = time.perf_counter() - t
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            if i >= warm:
                times.append(dt)
                cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
                ok = ok and p.returncode == 0
                try:
                    rss.append(int(open(rss_file).read().split()[-1]))
                except (OSError, ValueError, IndexError):
                    rss.append(0)
    finally:
        os.unlink(rss_file)
    return Run(times, rss, ok, out, cpu)


def run_interleaved(cmds: dict, *, repeat: int = REPEAT, warm: int = 1) -> dict:
    """run() for each of `cmds` (name -> command), taking turns: one run of each per round, so a load
    that changes while they are measured hits all of them alike and their ratios hold on a busy machine."""
    rounds = {k: [] for k in cmds}
    for i in range(warm + repeat):
        for k, cmd in cmds.items():
            r = run(cmd, repeat=1, warm=0)
            if i >= warm:
                rounds[k].append(r)
    return {k: Run([r.seconds for r in rs], [r.rss_mib * 1024 for r in rs], all(r.ok for r in rs), rs[-1].output,
                   [r.cpu_ms / 1000 for r in rs]) for k, rs in rounds.items()}


def goal(value: float, limit: float, unit: str, *, fmt: str = "{:.0f}", higher_is_better=False) -> str:
    """'<= 60 ms' or 'MISSED (<= 60 ms)'."""
    met = value >= limit if higher_is_better else value <= limit
    text = f"{'>=' if higher_is_better else '<='} {fmt.format(limit)}{unit}"
    return text if met else f"MISSED ({text})"


def table(title, header, rows):
    print(f"\n== {title}")
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    print(fmt.format(*header).rstrip())
    print(fmt.format(*("-" * w for w in widths)))
    for r in rows:
        print(fmt.format(*r).rstrip())
    sys.stdout.flush()


def quiet(cores: int | None = None) -> bool:
    """Whether wall-clock scaling can be judged now: the 1-minute load average leaves the cores free."""
    return os.getloadavg()[0] < 0.5 * (cores or os.cpu_count() or 1)


def load_note() -> str:
    return f"load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"
