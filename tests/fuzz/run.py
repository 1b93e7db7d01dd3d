"""Long fuzz run: `python -m tests.fuzz.run --minutes 10` (what `make fuzz` calls).

Alternates generated programs (fragment and vertex) with mutated real
shaders (NVIDIA's examples, original_cg/ and libretro's shader library in
../shared/corpora/libretro-dev) until the time is up, in --jobs worker
processes, then prints the counts of cases, crashes, internal errors, hangs
and temporary files left behind (the run uses a private temporary folder, so
the count is exact however busy the machine is). Every bad input is saved
under build/fuzz/ as NAME.cg with NAME.txt (what happened and how to replay
it); generated programs the compiler rejects are saved too (they are valid
Cg, so a rejection is a compiler or generator bug). Exit status 1 when
anything bad was found. Deterministic for a given --seed: case i uses seed
(seed, i), whatever the number of workers.
"""
from __future__ import annotations

import argparse
import hashlib
import multiprocessing
import os
import random
import shutil
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from .gen import RandomChooser, program
from .mutate import mutate, seeds
from .oracle import run_case

OUT = Path(__file__).resolve().parents[2] / "build" / "fuzz"
_CORPUS: list = []
_ARGS = None


def save(kind: str, text: str, info: str) -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    name = f"{kind}-{hashlib.sha1(text.encode('utf-8', 'surrogatepass')).hexdigest()[:10]}"
    (OUT / f"{name}.cg").write_text(text, encoding="utf-8", errors="surrogatepass")
    (OUT / f"{name}.txt").write_text(info, encoding="utf-8", errors="replace")
    return OUT / f"{name}.cg"


def case(i: int):
    """Case i -> (mode, verdict kind, seconds, messages, text, entry, stage, path); plain data for a pool."""
    rng = random.Random(f"{_ARGS.seed}:{i}")
    mode = "generated" if i % 2 == 0 else "mutated"
    if mode == "generated":
        stage = "fragment" if i % 4 == 0 else "vertex"
        text, entry, path = program(RandomChooser(f"{_ARGS.seed}:{i}"), stage), "main", f"gen{i}.cg"
    else:
        path, entry, stage, base = _CORPUS[rng.randrange(len(_CORPUS))]
        text = mutate(base, rng)
    v = run_case(text, entry, stage, path=path, budget=_ARGS.budget, validate=not _ARGS.no_validate)
    bad = v.bad or (mode == "generated" and v.kind == "rejected")
    return i, mode, v.kind, v.seconds, v.messages[:5] if bad else [], text if bad else "", entry, stage, path


def _run(jobs: int, t_end: float):
    """Results of cases 0, 1, 2, ... until t_end, `jobs` at a time; the cases in flight at the end finish
    (killing a worker mid-case would leave its temporary files and count as a leak)."""
    if jobs <= 1:
        i = 0
        while time.monotonic() < t_end:
            yield case(i)
            i += 1
        return
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        pending, i = [], 0
        while pending or time.monotonic() < t_end:
            while time.monotonic() < t_end and len(pending) < 2 * jobs:
                pending.append(pool.apply_async(case, (i,)))
                i += 1
            head = pending.pop(0)
            yield head.get()


def main(argv=None) -> int:
    global _ARGS, _CORPUS
    ap = argparse.ArgumentParser(prog="python -m tests.fuzz.run", description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=float, default=10.0, help="CPU seconds per case before it counts as a hang")
    ap.add_argument("--no-validate", action="store_true")
    ap.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1, help="worker processes")
    _ARGS = args = ap.parse_args(argv)

    _CORPUS = seeds()
    private_tmp = tempfile.mkdtemp(prefix="cg2glsl-fuzz-")
    os.environ["TMPDIR"] = tempfile.tempdir = private_tmp     # workers inherit it: leaks are ours alone
    counts: Counter = Counter()
    per_mode: dict[str, Counter] = {"generated": Counter(), "mutated": Counter()}
    saved: list[Path] = []
    t0 = time.monotonic()
    t_end = t0 + args.minutes * 60
    last_report = t0
    from cg2glsl.syntax.parser import get_parser
    get_parser()                                   # loaded once, shared by the forked workers
    for i, mode, kind, seconds, messages, text, entry, stage, path in _run(args.jobs, t_end):
        counts["cases"] += 1
        counts[kind] += 1
        per_mode[mode][kind] += 1
        if text:
            info = (f"verdict: {kind} ({mode}, case {i}, seed {args.seed}, {seconds:.2f} s)\n"
                    f"entry: {entry}  stage: {stage}  original: {path}\n\n" + "\n\n".join(messages) + "\n")
            saved.append(save(kind if kind in ("internal", "crash", "hang") else "rejected-generated",
                              text, info))
        if time.monotonic() - last_report > 60:
            last_report = time.monotonic()
            print(f"[{(last_report - t0) / 60:4.1f} min] {counts['cases']} cases, {counts['crash']} crashes, "
                  f"{counts['internal']} internal errors, {counts['hang']} hangs", flush=True)
    leaked = [os.path.join(d, f) for d, dirs, files in os.walk(private_tmp) for f in dirs + files]
    shutil.rmtree(private_tmp, ignore_errors=True)
    dur = time.monotonic() - t0
    print(f"fuzz: {dur / 60:.1f} min, {counts['cases']} cases ({counts['cases'] / max(dur, 1e-9):.1f}/s, "
          f"{args.jobs} worker{'s' * (args.jobs != 1)}; {sum(per_mode['generated'].values())} generated, "
          f"{sum(per_mode['mutated'].values())} mutated, {len(_CORPUS)} real shaders to mutate)")
    for mode, c in per_mode.items():
        print(f"  {mode:9s}: " + ", ".join(f"{k} {n}" for k, n in sorted(c.items())))
    print(f"  crashes {counts['crash']}, internal errors {counts['internal']}, hangs {counts['hang']}, "
          f"generated programs rejected {per_mode['generated']['rejected']}, temp files left {len(leaked)}")
    if saved:
        print(f"  {len(saved)} inputs saved under {OUT}/")
    bad = counts["crash"] + counts["internal"] + counts["hang"] + per_mode["generated"]["rejected"] + len(leaked)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
