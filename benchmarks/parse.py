"""`python -m benchmarks.parse [ROUNDS]`: CPU of `syntax.parser.parse` alone, on preprocessed texts.

Three workloads (docs/performance.md, "Parsing, session 5"): NVIDIA's example texts (each once; ms a
text), `blurs/blur5x5.cg` of the libretro corpus (~29,000 tokens; ms) and the generated 1 MiB program
(`benchmarks.generate.sized(1024)`; s). Each figure is the median of ROUNDS parses (the 1 MiB one of
half as many), `time.process_time`. Preprocessing runs once, before any timing. To compare two
versions, run this from each checkout in turn, A B A B ..., and take the medians of the runs.
"""
from __future__ import annotations

import sys
import time

from .corpus import LIBRETRO, programs


def _median_cpu(work, rounds: int) -> float:
    times = []
    for _ in range(max(1, rounds)):
        t = time.process_time()
        work()
        times.append(time.process_time() - t)
    times.sort()
    return times[len(times) // 2]


def main(argv: list[str]) -> int:
    from cg2glsl.compiler import Source
    from cg2glsl.diagnostics import Sink
    from cg2glsl.syntax.parser import get_parser, parse
    from .generate import sized
    rounds = int(argv[0]) if argv else 5
    get_parser()
    texts, seen = [], set()
    for path, _entry, _stage in programs():
        if path not in seen:
            seen.add(path)
            src = Source(open(path, encoding="utf-8", errors="replace").read(), path)
            if src.pre is not None and src.pre.ok:
                texts.append(src.pre.text)
    line = [f"NVIDIA {_median_cpu(lambda: [parse(t, Sink()) for t in texts], rounds) / len(texts) * 1e3:.3f} ms"
            f" a text (n={len(texts)})"]
    blur = LIBRETRO / "blurs" / "blur5x5.cg"
    if blur.exists():
        text = Source(blur.read_text(encoding="utf-8"), str(blur)).pre.text
        line.append(f"blur5x5 {_median_cpu(lambda: parse(text, Sink()), rounds) * 1e3:.1f} ms")
    big = Source(sized(1024), "big.cg").pre.text
    line.append(f"1 MiB {_median_cpu(lambda: parse(big, Sink()), rounds // 2):.3f} s")
    print("  ".join(line))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
