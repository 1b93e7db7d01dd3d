"""Long fuzz run: `python -m tests.fuzz.run --minutes 10` (what `make fuzz` calls).

Alternates generated programs (fragment and vertex) with mutated real
shaders (NVIDIA's examples, original_cg/ and libretro's shader library in
../shared/corpora/libretro-dev) until the time is up, in --jobs long-lived
worker processes (default: one per core) that run the compiler in-process.

Checked for every case:
  - the compiler (preprocess .. write, targets 110, 330 and 300es) returns within --budget seconds of
    CPU time, else a "hang": the worker's own CPU timer stops it, and where that cannot (a loop in C,
    such as a regular expression), the parent, which watches each worker's CPU time, kills the worker,
    counts the case as a hang and starts a new worker for the rest of the batch;
  - no exception escapes the compiler's diagnostic path (a "crash", with its traceback), and no worker
    dies (a crash too);
  - no "internal" diagnostic, no output line a GLSL loader acts on (#include, #version, #extension
    in a comment), and every target that translated passes glslangValidator: the GLSL of a batch of
    cases goes to one glslangValidator process (each shader again alone where the tool failed);
  - the outputs of the targets that translated (GLSL and reflection JSON) are written as
    `translate -o` writes them (cg2glsl.outputs: temporary file, fsync, rename) into the worker's
    output folder, which must then hold exactly those files: a temporary file left there is a leak;
  - generated programs are valid Cg: a rejection is a compiler or generator bug.
At the end every temporary file left in the run's private temporary folder (the workers' TMPDIR and
output folders; on /dev/shm where there is one) is counted: the count is exact however busy the machine
is. Files left by a worker that was killed are counted apart (the kill left them, not the compiler).

Speed: the summary gives the CPU time per case over every process of the run (this one, the workers,
their glslangValidator runs), the measured count for 10 minutes beside the count projected for idle
cores (cases per CPU-second x cores x 600 s), each against the goal of 50,000, and the CPU a case by
kind (generated, libretro, other real shaders) and phase. On a machine shared with other work a case
costs more CPU than on an idle one (measured: the same cases ~25% more at load 9.6 than at load 6 on 2
cores), so the projection is if anything low. The workers tell the parent which case they are on
through shared memory (no message a case); --profile DIR writes each worker's cProfile stats.

Every bad input is saved under build/fuzz/ as NAME.cg with NAME.txt (what happened and how to
replay it). Exit status 1 when anything bad was found. Deterministic for a given --seed: case i
uses seed (seed, i), whatever the number of workers.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing
import os
import random
import resource
import shutil
import signal
import sys
import tempfile
import time
import traceback
from collections import Counter
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path

from .gen import RandomChooser, program
from .mutate import LIBRETRO, mutate, seeds
from .oracle import Verdict, classify, to_validate, translate, validate_all

OUT = Path(__file__).resolve().parents[2] / "build" / "fuzz"
BATCH = 128             # cases per batch: their GLSL (some 230 shaders) goes to one glslangValidator process,
                        # whose start (~28 ms of CPU) is then ~0.2 ms a case
CACHE_CHARS = 40_000_000    # include-cache room in a worker (see _worker), in characters of header text
GOAL = 50_000           # cases in 10 minutes (#12)
GRACE = 0.2             # the parent kills a worker this share of --budget (at least 1 s) past it
_TICK = os.sysconf("SC_CLK_TCK")
_LIBRETRO = str(LIBRETRO) + os.sep


def save(folder: Path, kind: str, text: str, info: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    name = f"{kind}-{hashlib.sha1(text.encode('utf-8', 'surrogatepass')).hexdigest()[:10]}"
    (folder / f"{name}.cg").write_text(text, encoding="utf-8", errors="surrogatepass")
    (folder / f"{name}.txt").write_text(info, encoding="utf-8", errors="replace")
    return folder / f"{name}.cg"


def make_case(seed: int, i: int, corpus: list):
    """Case i -> (mode, text, entry, stage, path)."""
    rng = random.Random(f"{seed}:{i}")
    if i % 2 == 0:
        stage = "fragment" if i % 4 == 0 else "vertex"
        return "generated", program(RandomChooser(f"{seed}:{i}"), stage), "main", stage, f"gen{i}.cg"
    path, entry, stage, base = corpus[rng.randrange(len(corpus))]
    return "mutated", mutate(base, rng), entry, stage, path


# ---------------------------------------------------------------- worker side

def _write_outputs(results, out_dir: str) -> list[str]:
    """Write what translated as the CLI does; return the files the folder holds beyond those (leaks)."""
    from cg2glsl.outputs import write_all
    from cg2glsl.tools.glslang import STAGE_EXT
    files = {}
    for r in results:
        if r.ok:
            base = os.path.join(out_dir, f"case.{r.target}")
            files[f"{base}.{STAGE_EXT.get(r.stage, 'glsl')}"] = r.glsl
            files[f"{base}.json"] = json.dumps(r.reflection, indent=2) + "\n"
    if files:
        write_all(files)
    left = sorted(set(os.listdir(out_dir)) - {os.path.basename(f) for f in files})
    for f in files:
        os.unlink(f)
    return left


def _inject(kind: str):
    """Test hooks (--inject I:KIND): make the compiler misbehave on case I, to prove the harness sees it."""

    def spin(*_a, **_k):
        if kind == "loop":
            while True:
                pass
        if kind == "c":                                      # a loop in C: no Python signal handler runs
            sum(range(1 << 62))
        if kind == "raise":
            raise ValueError("injected")
        if kind == "exit":
            os._exit(7)
        raise SystemExit(f"unknown --inject kind {kind}")
    return spin


def _kind(mode: str, path: str) -> str:
    return mode if mode == "generated" else ("libretro" if path.startswith(_LIBRETRO) else "other real")


def _worker(conn, slot, args, corpus, tmp: str, out_dir: str):
    """Translate the batches the parent sends. `slot` (shared memory) holds the case being translated and
    the worker's CPU time when it began (-1: none), for the parent's hang watch: no message per case."""
    os.environ["TMPDIR"] = tempfile.tempdir = tmp
    signal.signal(signal.SIGINT, signal.SIG_IGN)           # the parent stops the workers on Ctrl-C
    # A worker translates libretro's shared headers thousands of times: the compiler's include cache
    # (replaying a header seen before in the same state; off by default, where each file is seen once)
    # is turned on, with room for all of them. With its default size a header that includes others (hundreds
    # of thousands of characters a state) pushes the rest out and libretro cases cost 22-36% more CPU; the
    # mutated file itself is always preprocessed afresh.
    from cg2glsl import include_cache
    include_cache.enable()
    include_cache.MAX_CHARS = max(include_cache.MAX_CHARS, CACHE_CHARS)
    include_cache.MAX_KEYS = max(include_cache.MAX_KEYS, 1024)
    from cg2glsl.compiler import Source
    real = Source.translate_targets
    prof = None
    if args.profile:
        import cProfile
        prof = cProfile.Profile()
        prof.enable()
    clock = time.process_time
    while True:
        batch = conn.recv()
        if batch is None:
            if prof is not None:
                prof.disable()
                prof.dump_stats(os.path.join(args.profile, f"worker-{os.getpid()}.prof"))
            return
        cases = []
        cpu = Counter()                     # CPU seconds of this batch by (kind, phase); cases by (kind, "cases")
        for i in batch:
            t = clock()
            slot[1] = t
            slot[0] = i
            mode, text, entry, stage, path = make_case(args.seed, i, corpus)
            kind = _kind(mode, path)
            t1 = clock()
            Source.translate_targets = _inject(args.inject[i]) if i in args.inject else real
            results, bad, seconds = translate(text, entry, stage, path=path, budget=args.budget)
            Source.translate_targets = real
            t2 = clock()
            leaks = []
            if results is not None:
                try:
                    leaks = _write_outputs(results, out_dir)
                except BaseException as e:  # noqa: BLE001 - writing what translated must not fail either
                    bad = Verdict("crash", seconds, ["writing the outputs: " + "".join(traceback.format_exception(e))])
            cpu[kind, "mutate/generate"] += t1 - t
            cpu[kind, "translate"] += t2 - t1
            cpu[kind, "cases"] += 1
            cpu[kind, "write outputs"] += clock() - t2
            cases.append((i, mode, text, entry, stage, path, results, bad, seconds, leaks))
        slot[0] = -1
        t, c0 = clock(), _children_cpu()
        items, owner = [], []
        for k, c in enumerate(cases):
            if c[6] is not None and c[7] is None and not args.no_validate:
                for r in to_validate(c[6]):
                    items.append((r.stage, r.glsl))
                    owner.append(k)
                    cpu[_kind(c[1], c[5]), "shaders"] += 1
        per_case: list[list] = [[] for _ in cases]
        for k, v in zip(owner, validate_all(items)):
            per_case[k].append(v)
        cpu["all", "glslangValidator"] += _children_cpu() - c0
        cpu["all", "validate (worker)"] += clock() - t
        t = clock()
        report = []
        for k, (i, mode, text, entry, stage, path, results, bad, seconds, leaks) in enumerate(cases):
            v = bad or classify(results, per_case[k], seconds, path)
            if leaks:
                v = Verdict("leak", v.seconds, [f"left in the output folder: {leaks[:5]}"] + v.messages)
            bad_case = v.bad or v.kind == "leak" or (mode == "generated" and v.kind == "rejected")
            report.append((i, mode, v.kind, v.seconds, v.messages[:5] if bad_case else [],
                           text if bad_case else "", entry, stage, path))
        cpu["all", "judge"] += clock() - t
        conn.send((report, cpu))


# ---------------------------------------------------------------- parent side

@dataclass
class _Worker:
    wid: int
    proc: object
    conn: object
    slot: object            # shared with the worker: (case being translated or -1, its CPU time then)
    tmp: str
    out: str
    batch: list | None = None

    @property
    def current(self) -> int | None:
        i = int(self.slot[0])
        return i if i >= 0 and self.batch else None


def _children_cpu() -> float:
    t = os.times()
    return t.children_user + t.children_system


def _cpu(pid: int) -> float:
    """CPU seconds a process has used (user + system), from /proc."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / _TICK
    except (OSError, IndexError, ValueError):
        return 0.0


def _files_under(folder: str) -> list[str]:
    return [os.path.join(d, f) for d, dirs, files in os.walk(folder) for f in dirs + files]


def _private_tmp() -> str:
    shm = "/dev/shm"
    base = shm if os.path.isdir(shm) and os.access(shm, os.W_OK) else None   # fsync costs nothing there
    return tempfile.mkdtemp(prefix="cg2glsl-fuzz-", dir=base)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.fuzz.run", description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=float, default=10.0, help="CPU seconds per case before it counts as a hang")
    ap.add_argument("--no-validate", action="store_true")
    ap.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1, help="worker processes")
    ap.add_argument("--save-dir", type=Path, default=OUT, help="where bad inputs are saved")
    ap.add_argument("--batch", type=int, default=BATCH, help="cases per batch (one glslangValidator run)")
    ap.add_argument("--profile", metavar="DIR", help="each worker writes its cProfile stats to DIR/worker-PID.prof")
    ap.add_argument("--inject", action="append", default=[], metavar="I:KIND",
                    help="test hook: case I misbehaves (KIND loop, c, raise or exit)")
    args = ap.parse_args(argv)
    args.inject = {int(i): k for i, k in (s.split(":", 1) for s in args.inject)}
    if args.profile:
        os.makedirs(args.profile, exist_ok=True)
        args.profile = os.path.abspath(args.profile)
    if not args.no_validate:
        from cg2glsl.tools.glslang import find_validator
        if find_validator() is None:
            print("fuzz: glslangValidator not found (apt-get install glslang-tools), or pass --no-validate",
                  file=sys.stderr)
            return 3

    corpus = seeds()
    private = _private_tmp()
    from cg2glsl.syntax.parser import get_parser
    get_parser()                                   # loaded once, shared by the forked workers
    ctx = multiprocessing.get_context("fork")
    counts: Counter = Counter()
    phases: Counter = Counter()            # the workers' CPU seconds by phase (of the batches they finished)
    per_mode: dict[str, Counter] = {"generated": Counter(), "mutated": Counter()}
    saved: list[Path] = []
    killed_left = 0
    retry: list[int] = []
    next_i = 0
    t0 = time.monotonic()
    t_end = t0 + args.minutes * 60
    last_report = last_load = t0
    loads = [os.getloadavg()[0]]

    def spawn(wid: int) -> _Worker:
        tmp, out = os.path.join(private, f"w{wid}", "tmp"), os.path.join(private, f"w{wid}", "out")
        os.makedirs(tmp, exist_ok=True)
        os.makedirs(out, exist_ok=True)
        parent, child = ctx.Pipe()
        slot = ctx.RawArray("d", [-1.0, 0.0])
        proc = ctx.Process(target=_worker, args=(child, slot, args, corpus, tmp, out), daemon=True)
        proc.start()
        child.close()
        return _Worker(wid, proc, parent, slot, tmp, out)

    def give(w: _Worker):
        nonlocal next_i
        w.batch = None
        w.slot[0] = -1
        if retry:
            w.batch = retry[:args.batch]
            del retry[:args.batch]
        elif time.monotonic() < t_end:
            w.batch = list(range(next_i, next_i + args.batch))
            next_i += args.batch
        if w.batch:
            w.conn.send(w.batch)

    def record(i, mode, kind, seconds, messages, text, entry, stage, path):
        counts["cases"] += 1
        counts[kind] += 1
        per_mode[mode][kind] += 1
        if text:
            info = (f"verdict: {kind} ({mode}, case {i}, seed {args.seed}, {seconds:.2f} s)\n"
                    f"entry: {entry}  stage: {stage}  original: {path}\n"
                    f"replay: python -m tests.fuzz.run --seed {args.seed} (case {i})\n\n"
                    + "\n\n".join(messages) + "\n")
            saved.append(save(args.save_dir, kind if kind in ("internal", "crash", "hang", "leak")
                              else "rejected-generated", text, info))

    def replace(w: _Worker, kind: str, why: str) -> _Worker:
        """The worker hung or died on its current case: count that case, clean up, start another."""
        nonlocal killed_left
        if w.proc.is_alive():
            os.kill(w.proc.pid, signal.SIGKILL)
        w.proc.join()
        w.conn.close()
        i = w.current
        if i is not None:
            mode, text, entry, stage, path = make_case(args.seed, i, corpus)
            record(i, mode, kind, 0.0, [why.format(exit=w.proc.exitcode)], text, entry, stage, path)
        retry.extend(j for j in (w.batch or []) if j != i)     # the rest of its batch again, elsewhere
        for d in (w.tmp, w.out):
            killed_left += len(_files_under(d))
            shutil.rmtree(d, ignore_errors=True)
        new = spawn(w.wid)
        give(new)
        return new

    workers = [spawn(k) for k in range(max(1, args.jobs))]
    try:
        for w in workers:
            give(w)
        while any(w.batch for w in workers):
            busy = {w.conn: w for w in workers if w.batch}
            for conn in wait(list(busy), timeout=0.2):
                w = busy[conn]
                try:
                    report, cpu = conn.recv()
                except (EOFError, OSError):
                    workers[workers.index(w)] = replace(
                        w, "crash", "the worker process died (exit status {exit}) on this case")
                    continue
                for row in report:
                    record(*row)
                phases.update(cpu)
                give(w)
            limit = args.budget + max(1.0, GRACE * args.budget)
            for k, w in enumerate(workers):
                if w.current is not None and _cpu(w.proc.pid) - w.slot[1] > limit:
                    workers[k] = replace(w, "hang", f"no result within {limit:g} s of CPU time (the worker's "
                                                    "timer could not stop it): the worker was killed")
            if time.monotonic() - last_load > 10:
                last_load = time.monotonic()
                loads.append(os.getloadavg()[0])
            if time.monotonic() - last_report > 60:
                last_report = time.monotonic()
                print(f"[{(last_report - t0) / 60:4.1f} min] {counts['cases']} cases, {counts['crash']} crashes, "
                      f"{counts['internal']} internal errors, {counts['hang']} hangs", flush=True)
        for w in workers:
            w.conn.send(None)
        for w in workers:
            w.proc.join(30)
    finally:
        for w in workers:
            if w.proc.is_alive():
                os.kill(w.proc.pid, signal.SIGKILL)
                w.proc.join()
        leaked = [f for w in workers for d in (w.tmp, w.out) for f in _files_under(d)]
        shutil.rmtree(private, ignore_errors=True)
    dur = time.monotonic() - t0
    rate = counts["cases"] / max(dur, 1e-9)
    by_kind = Counter({k: int(n) for (k, what), n in phases.items() if what == "cases"})
    print(f"fuzz: {dur / 60:.1f} min, {counts['cases']} cases ({rate:.1f}/s, {len(workers)} "
          f"worker{'s' * (len(workers) != 1)}; " + ", ".join(f"{k} {n}" for k, n in by_kind.most_common())
          + f"; {len(corpus)} real shaders to mutate)")
    # CPU of everything the run did (this process, the workers, their glslangValidator runs), so the
    # figure for an idle machine does not depend on what else was running
    t = os.times()
    own, children = t.user + t.system, t.children_user + t.children_system
    n = max(counts["cases"], 1)
    per_case = (own + children) / n
    cores = min(len(workers), os.cpu_count() or 1)
    load = sum(loads) / len(loads)
    print(f"  CPU {per_case * 1000:.1f} ms a case over all processes (this one {own / n * 1000:.1f}, workers "
          f"{(children - phases['all', 'glslangValidator']) / n * 1000:.1f}, glslangValidator "
          f"{phases['all', 'glslangValidator'] / n * 1000:.1f}); load average {load:.1f} on {os.cpu_count()} "
          f"cores; workers' peak memory {resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss // 1024} MB")
    # the goal (#12): 50,000 cases in 10 minutes. The measured count depends on what else ran; the
    # projection is what the same CPU a case gives on idle cores (a loaded machine also costs more CPU
    # a case, so it is if anything low)
    # a run ends when its last batches do, a little after --minutes: the rate is over the whole run
    measured = rate * 600
    projected = 600 * cores / max(per_case, 1e-9)

    def verdict(x):
        return "meets the goal" if x >= GOAL else "short of the goal"
    print(f"  10 minutes, goal {GOAL:,} cases: measured {measured:,.0f} ({counts['cases']} cases in {dur:.0f} s, "
          f"x 600 s) at load {load:.1f}: {verdict(measured)}; projected for {cores} idle core{'s' * (cores != 1)} "
          f"({cores} x 600 s / {per_case * 1000:.1f} ms) {projected:,.0f}: {verdict(projected)}")
    if phases:
        shaders = sum(v for (k, what), v in phases.items() if what == "shaders")
        per_shader = (phases["all", "glslangValidator"] + phases["all", "validate (worker)"]) / max(shaders, 1)
        judge = phases["all", "judge"] / max(sum(by_kind.values()), 1)
        print(f"  CPU by kind, ms a case (validation {per_shader * 1000:.2f} ms a shader, judging "
              f"{judge * 1000:.2f} a case, this process {own / n * 1000:.2f} a case):")
        for k, m in by_kind.most_common():
            ph = {what: 1000 * v / m for (kk, what), v in phases.items() if kk == k}
            val = ph.get("shaders", 0) / 1000 * per_shader * 1000
            total = sum(v for w, v in ph.items() if w not in ("cases", "shaders")) + val + 1000 * (judge + own / n)
            print(f"    {k:10s} {total:5.1f} ({m} cases): mutate/generate {ph.get('mutate/generate', 0):.1f}, "
                  f"translate (3 targets) {ph.get('translate', 0):.1f}, write outputs {ph.get('write outputs', 0):.1f}, "
                  f"validate {val:.1f} ({ph.get('shaders', 0) / 1000:.2f} shaders)")
    for mode, c in per_mode.items():
        print(f"  {mode:9s}: " + ", ".join(f"{k} {n}" for k, n in sorted(c.items())))
    print(f"  crashes {counts['crash']}, internal errors {counts['internal']}, hangs {counts['hang']}, "
          f"generated programs rejected {per_mode['generated']['rejected']}, "
          f"temp files left {len(leaked) + counts['leak']}"
          + (f" (and {killed_left} by killed workers)" if killed_left else ""))
    if saved:
        print(f"  {len(saved)} inputs saved under {args.save_dir}/")
    bad = (counts["crash"] + counts["internal"] + counts["hang"] + counts["leak"] + per_mode["generated"]["rejected"]
           + len(leaked))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
