"""`python -m benchmarks.one FILE [REPEAT]`: one translation in this process, timed; prints JSON.

{"ok", "seconds" (median wall of REPEAT, after imports), "cpu" (median CPU seconds), "rss_base_mib"
(after imports, before the translation), "rss_peak_mib", "message" (the first diagnostic)}.
"""
from __future__ import annotations

import json
import resource
import statistics
import sys
import time


def main(argv):
    path = argv[0]
    repeat = int(argv[1]) if len(argv) > 1 else 1
    from cg2glsl.compiler import Source
    from cg2glsl.syntax.parser import get_parser
    get_parser()
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    text = open(path, encoding="utf-8").read()
    times, cpu = [], []
    for _ in range(repeat):
        r = None                  # the last result is freed before the next translation
        t, c = time.perf_counter(), time.process_time()
        r = Source(text, path).translate("main", target="330", last=True)     # as `translate FILE` does
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    msg = next((d.message for d in r.diagnostics if d.is_error), "")
    print(json.dumps({"ok": r.ok, "seconds": statistics.median(times),
                      "cpu": statistics.median(cpu), "rss_base_mib": base,
                      "rss_peak_mib": peak, "message": msg}))


if __name__ == "__main__":
    main(sys.argv[1:])
