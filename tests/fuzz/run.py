"""Long fuzz run: `python -m tests.fuzz.run --minutes 10` (what `make fuzz` calls).

Alternates generated programs (fragment and vertex) with mutated real
shaders until the time is up, then prints the counts of cases, crashes,
internal errors and hangs. Every bad input is saved under build/fuzz/ as
NAME.cg with NAME.txt (what happened and how to replay it); generated
programs the compiler rejects are saved too (they are valid Cg, so a
rejection is a compiler or generator bug). Exit status 1 when anything bad
was found. Deterministic for a given --seed: case i uses seed (seed, i).
"""
from __future__ import annotations

import argparse
import glob
import hashlib
import os
import random
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from .gen import RandomChooser, program
from .mutate import mutate, seeds
from .oracle import run_case

OUT = Path(__file__).resolve().parents[2] / "build" / "fuzz"


def save(kind: str, text: str, info: str) -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    name = f"{kind}-{hashlib.sha1(text.encode('utf-8', 'surrogatepass')).hexdigest()[:10]}"
    (OUT / f"{name}.cg").write_text(text, encoding="utf-8", errors="surrogatepass")
    (OUT / f"{name}.txt").write_text(info, encoding="utf-8", errors="replace")
    return OUT / f"{name}.cg"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.fuzz.run", description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=float, default=10.0, help="seconds per case before it counts as a hang")
    ap.add_argument("--no-validate", action="store_true")
    args = ap.parse_args(argv)

    corpus = seeds()
    tmp_before = set(glob.glob(os.path.join(tempfile.gettempdir(), "cg2glsl-*")))
    counts: Counter = Counter()
    per_mode: dict[str, Counter] = {"generated": Counter(), "mutated": Counter()}
    saved: list[Path] = []
    t_end = time.monotonic() + args.minutes * 60
    t0 = time.monotonic()
    i = 0
    last_report = t0
    while time.monotonic() < t_end:
        rng = random.Random(f"{args.seed}:{i}")
        mode = "generated" if i % 2 == 0 else "mutated"
        if mode == "generated":
            stage = "fragment" if i % 4 == 0 else "vertex"
            text, entry, path = program(RandomChooser(f"{args.seed}:{i}"), stage), "main", f"gen{i}.cg"
        else:
            path, entry, stage, base = corpus[rng.randrange(len(corpus))]
            text = mutate(base, rng)
        v = run_case(text, entry, stage, path=path, budget=args.budget, validate=not args.no_validate)
        counts["cases"] += 1
        counts[v.kind] += 1
        per_mode[mode][v.kind] += 1
        finding = v.bad or (mode == "generated" and v.kind == "rejected")
        if finding:
            info = (f"verdict: {v.kind} ({mode}, case {i}, seed {args.seed}, {v.seconds:.2f} s)\n"
                    f"entry: {entry}  stage: {stage}  original: {path}\n\n" + "\n\n".join(v.messages[:5]) + "\n")
            saved.append(save(v.kind if v.bad else "rejected-generated", text, info))
        i += 1
        if time.monotonic() - last_report > 60:
            last_report = time.monotonic()
            print(f"[{(last_report - t0) / 60:4.1f} min] {counts['cases']} cases, {counts['crash']} crashes, "
                  f"{counts['internal']} internal errors, {counts['hang']} hangs", flush=True)
    leaked = set(glob.glob(os.path.join(tempfile.gettempdir(), "cg2glsl-*"))) - tmp_before
    dur = time.monotonic() - t0
    print(f"fuzz: {dur / 60:.1f} min, {counts['cases']} cases "
          f"({sum(per_mode['generated'].values())} generated, {sum(per_mode['mutated'].values())} mutated)")
    for mode, c in per_mode.items():
        print(f"  {mode:9s}: " + ", ".join(f"{k} {n}" for k, n in sorted(c.items())))
    print(f"  crashes {counts['crash']}, internal errors {counts['internal']}, hangs {counts['hang']}, "
          f"generated programs rejected {per_mode['generated']['rejected']}, temp dirs left {len(leaked)}")
    if saved:
        print(f"  {len(saved)} inputs saved under {OUT}/")
    bad = counts["crash"] + counts["internal"] + counts["hang"] + per_mode["generated"]["rejected"] + len(leaked)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
