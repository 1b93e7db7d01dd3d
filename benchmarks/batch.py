"""One cg2glsl process translating many programs: `python -m benchmarks.batch [--validate] [--target T]`.

Reads (path, entry, stage) lines from stdin (tab-separated; stage may be empty; a file's lines one after
another) so the benchmark measures exactly one process start plus the translations.
"""
from __future__ import annotations

import sys


def main(argv):
    validate = "--validate" in argv
    target = argv[argv.index("--target") + 1] if "--target" in argv else "330"
    from cg2glsl.compiler import Source, attach_validation, for_files
    jobs = [line.rstrip("\n").split("\t") for line in sys.stdin if line.strip()]
    for_files(len({path for path, _e, _s in jobs}))     # as check and translate of many files do
    results = []
    sources = {}
    for i, (path, entry, stage) in enumerate(jobs):
        if path not in sources:       # one Source a file: preprocessed once for all its entries
            with open(path, encoding="utf-8", errors="replace") as fh:
                sources = {path: Source(fh.read(), path)}
        # the file's last entry checks the parsed tree itself, no working copy (last=True), as
        # `translate FILE...` and `check` translate a file's last entry point
        last = i + 1 == len(jobs) or jobs[i + 1][0] != path
        results.append(sources[path].translate(entry, stage=stage or None, target=target, last=last))
    if validate:
        from cg2glsl.tools import glslang
        ok = [r for r in results if r.ok]
        for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
            attach_validation(r, v)
    bad = sum(not r.ok for r in results)
    print(f"{len(results) - bad} ok, {bad} failed")
    return 0


if __name__ == "__main__":
    # the process ends as `cg2glsl translate FILE...` ends (exits.end_process): without the
    # interpreter's teardown, which would free the caches and trees object by object (~0.1 s here)
    from cg2glsl.exits import end_process
    end_process(main(sys.argv[1:]))
