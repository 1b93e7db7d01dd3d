"""Corpus: every program of ../shared/corpora/libretro-dev, translated the way cgc is run.

Each .cg file, with no -I and no option, for `main_vertex` and `main_fragment`:
every one that cgc compiles (the oracle, run in the test; its verdicts are kept
in pytest's cache, keyed by the file and its includes) translates for 330,
300es, 110 and 100es and passes glslangValidator (one process per chunk); every
one that cgc rejects gets a clear error from cg2glsl (never an internal one).
Read in place, never copied into this repository; skipped where it is absent.
The counts print in the terminal summary ("libretro corpus: ...").
Each file whose two programs cgc compiles is also a pair: its 330 translations must link and
draw like cgc's pair (libretro_pairs.py; "libretro_pairs corpus: ...").
"""
from __future__ import annotations

import hashlib
import os
from collections import Counter
from pathlib import Path

import pytest

from cg2glsl.compare import cgc as cgcmod
from cg2glsl.compiler import Source, attach_validation
from cg2glsl.diagnostics import render
from cg2glsl.preprocess import read_text
from cg2glsl.tools import glslang

from conftest import needs_glslang
from libretro_pairs import check_pairs, pair_context

CORPUS = Path(os.environ.get("CG2GLSL_LIBRETRO", Path(__file__).resolve().parents[2].parent / "shared" / "corpora"
                             / "libretro-dev"))
CHUNKS = 16
TARGETS = ["330", "300es", "110", "100es"]
ENTRIES = (("main_vertex", "vertex"), ("main_fragment", "fragment"))
FILES = sorted(str(p) for p in CORPUS.rglob("*.cg")) if CORPUS.is_dir() else []

pytestmark = [pytest.mark.corpus,
              pytest.mark.skipif(not FILES, reason=f"libretro corpus not found at {CORPUS} (../shared is absent)"),
              pytest.mark.skipif(cgcmod.cgc_path() is None, reason="cgc (nvidia-cg-toolkit) is not installed: "
                                 "it decides which programs must translate")]


# What cg2glsl cannot do yet on programs cgc compiles: each is counted and printed, never
# silent; any other failure fails the test. (pattern of the first error, targets it hits)
KNOWN_GAPS: dict[str, tuple] = {}


def _gap(message: str, target: str) -> str | None:
    import re
    for name, (pattern, targets) in KNOWN_GAPS.items():
        if target in targets and re.search(pattern, message):
            return name
    return None


def _digest(path: str, src: Source) -> str:
    h = hashlib.sha256(os.path.relpath(path, CORPUS).encode())
    for p in [path] + sorted(set(src.pre.includes if src.pre else ())):
        try:
            h.update(Path(p).read_bytes())
        except OSError:
            h.update(b"missing")
    return h.hexdigest()[:24]


def cgc_verdict(cache, path: str, src: Source, entry: str, stage: str, digest: str = "") -> tuple[bool, str]:
    """(cgc compiles it, cgc's first message): cgc -profile glslv|glslf -entry E, no other option."""
    key = f"cg2glsl/libretro-cgc/{digest or _digest(path, src)}-{entry}"
    got = cache.get(key, None) if cache is not None else None
    if got is None:
        r = cgcmod.run_cgc(path, entry, stage, version="")
        got = [r.ok, (r.messages.splitlines() or [""])[0]]
        if cache is not None:
            cache.set(key, got)
    return bool(got[0]), got[1]


def _clear(diags) -> bool:
    errs = [d for d in diags if d.is_error]
    return bool(errs) and all(d.message and d.code != "internal" and "internal" not in d.message for d in errs)


@needs_glslang
@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_libretro_programs(chunk, request, record_property):
    cache = getattr(request.config, "cache", None)
    files = FILES[chunk::CHUNKS]
    programs = cgc_rejects = 0
    translated, failures = [], []
    gaps: Counter = Counter()
    pairs = []
    for path in files:
        src = Source(read_text(Path(path).read_bytes()), path)
        rel = os.path.relpath(path, CORPUS)
        digest = _digest(path, src)
        pair = {}
        for entry, stage in ENTRIES:
            programs += 1
            ok, why = cgc_verdict(cache, path, src, entry, stage, digest)
            results = src.translate_targets(entry, TARGETS)
            if not ok:
                cgc_rejects += 1
                if any(r.ok for r in results) or not all(_clear(r.diagnostics) for r in results):
                    failures.append(f"{rel}:{entry}: cgc rejects it ({why}) but cg2glsl does not say why clearly")
                continue
            pair[entry] = results[TARGETS.index("330")]
            for r in results:
                if not r.ok:
                    first = next((render(d, r.line_map) for d in r.diagnostics if d.is_error), "no GLSL")
                    first = next((line for line in first.splitlines() if "error:" in line), first.splitlines()[0])
                    gap = _gap(first, r.target)
                    if gap:
                        gaps[gap] += 1
                    else:
                        failures.append(f"{rel}:{entry} [{r.target}]: {first}")
                elif r.stage != stage:
                    failures.append(f"{rel}:{entry} [{r.target}]: inferred stage {r.stage}, not {stage}")
                else:
                    translated.append((rel, entry, r))
        if len(pair) == len(ENTRIES):
            pairs.append((rel, path, digest, *pair.values(), src))
    for (rel, entry, r), v in zip(translated, glslang.validate_many([(r.stage, r.glsl) for _, _, r in translated])):
        attach_validation(r, v)
        if not r.ok:
            message = next(d.message for d in r.diagnostics if d.is_error)
            gap = _gap(message, r.target)
            if gap:
                gaps[gap] += 1
            else:
                failures.append(f"{rel}:{entry} [{r.target}]: {message}")
    compiled = programs - cgc_rejects
    per_program = Counter((rel, entry) for rel, entry, r in translated if r.ok)
    passed = sum(1 for n in per_program.values() if n == len(TARGETS))
    record_property("libretro_counts", {"programs": programs, "cgc_compiles": compiled,
                                        "translated_all_4_targets": passed, "cgc_rejects": cgc_rejects,
                                        "known_gap_translations": sum(gaps.values()), "failures": len(failures)})
    for name, n in sorted(gaps.items()):
        print(f"  known gap: {n} (program, target) translations: {name}")
    print(f"libretro chunk {chunk}: {programs} programs; cgc compiles {compiled}, of which {passed} translate "
          f"for {', '.join(TARGETS)} and validate; cgc rejects {cgc_rejects}, each with a clear cg2glsl error")
    assert not failures, "\n".join(failures[:40])
    ctx = pair_context()                   # skips (after the checks above) without an OpenGL context
    counts, pair_failures = check_pairs(pairs, cache, _gap, ctx)
    record_property("libretro_pairs_counts", counts)
    print(f"libretro chunk {chunk} pairs: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    assert not pair_failures, "\n".join(pair_failures[:40])
