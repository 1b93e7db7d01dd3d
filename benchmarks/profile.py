"""`python -m benchmarks.profile OUT.prof`: cProfile of one process translating every program of the corpora.

The profile behind docs/performance.md (a flame graph: `pip install flameprof; flameprof OUT.prof > x.svg`).
"""
from __future__ import annotations

import cProfile
import sys

from .corpus import libretro_programs, programs


def run(progs):
    from cg2glsl.compiler import Source
    source = None
    for path, entry, stage in progs:
        if source is None or source.path != path:
            with open(path, encoding="utf-8", errors="replace") as fh:
                source = Source(fh.read(), path)
        source.translate(entry, stage=stage or None, target="330")


def main(argv):
    progs = programs() + libretro_programs()
    from cg2glsl.syntax.parser import get_parser
    get_parser()
    prof = cProfile.Profile()
    prof.runcall(run, progs)
    prof.dump_stats(argv[0] if argv else "profile.prof")
    print(f"{len(progs)} programs profiled")


if __name__ == "__main__":
    main(sys.argv[1:])
