"""The pair half of the libretro corpus test (test_libretro.py calls it per chunk).

Every file whose `main_vertex` and `main_fragment` cgc both compiles is a pair: cg2glsl's 330
translations of the two (already made and validated by the program test) must link, and the
pair must draw like cgc's pair (cg2glsl/compare/pair.py: a RetroArch-like pass over a quad).
Where cgc's own pair is the one at fault, by one of pair.py's general rules (a vertex input
without a semantic that cgc makes a uniform, GLSL of cgc's the GL driver rejects, a saturate
through int), the pair is counted under that reason (docs/cgc-faults.md); a pair that cannot
be compared because cg2glsl does not translate a program yet is counted under the known gap.
Anything else fails. cgc's -po version=330 output is kept in pytest's cache like the verdicts.
"""
from __future__ import annotations

import base64
import re
import zlib
from collections import Counter

from cg2glsl.compare import cgc as cgcmod
from cg2glsl.compare import pair

# the tolerance lines of the summary: reasons with file names and numbers folded
_FOLD = (re.compile(r"\b[A-Za-z_]\w*\.(tex_coord|texture)\b"), re.compile(r"`[^']*'"),
         re.compile(r"\((?:\w+\.[\w.]+, )*\w+\.[\w.]+(?: \.\.\.)?\)"), re.compile(r"\binput (TEXCOORD|COLOR)\d\b"))


def cgc330(cache, key: str, path: str, entry: str, stage: str) -> cgcmod.CgcResult:
    """cgc -profile glslv|glslf -po version=330 -entry E: its GLSL kept (compressed) in the cache."""
    got = cache.get(key, None) if cache is not None else None
    if got is None:
        r = cgcmod.run_cgc(path, entry, stage)
        got = [r.ok, r.messages, base64.b64encode(zlib.compress(r.glsl.encode(), 6)).decode()]
        if cache is not None:
            cache.set(key, got)
    glsl = zlib.decompress(base64.b64decode(got[2])).decode()
    return cgcmod.CgcResult(bool(got[0]), glsl, got[1], cgcmod.parse_vars(glsl) if got[0] else [])


def fold(reason: str) -> str:
    """A reason with the names in it folded, for the summary's counts."""
    r = _FOLD[0].sub(r"X.\1", reason)
    r = _FOLD[2].sub("(...)", _FOLD[3].sub(r"input \1n", r))
    return _FOLD[1].sub("`NAME'", r)[:300]


def first_error(r) -> str:
    """The first error as the compiler prints it (`file:line:col: error: ...`), as the program test reads it."""
    from cg2glsl.diagnostics import render
    text = next((render(d, r.line_map) for d in r.diagnostics if d.is_error), "no GLSL")
    return next((line for line in text.splitlines() if "error:" in line), text.splitlines()[0])


def pair_context():
    """The comparison's OpenGL context; the pair checks are skipped with the reason without one."""
    import pytest
    from cg2glsl.render.harness import RenderUnavailable
    try:
        return pair.context_330()
    except RenderUnavailable as e:
        pytest.skip(f"libretro pairs: no OpenGL context: {e}")


def check_pairs(items, cache, gap_of, ctx=None):
    """items: [(rel, path, digest, vertex Result, fragment Result, Source)] whose two programs cgc
    compiles. Returns (counts, failures); the counts name each cgc fault and known gap met."""
    counts = Counter(pairs=0, link=0, agree=0, agree_after_carrying_varyings=0, cgc_at_fault=0,
                     known_translation_gap=0)
    faults, gaps, failures = Counter(), Counter(), []
    for rel, path, digest, rv, rf, src in items:
        params = pair.parameter_defaults(src)
        counts["pairs"] += 1
        bad = next((r for r in (rv, rf) if not r.ok), None)
        if bad is not None:
            message = first_error(bad)
            gap = gap_of(message, bad.target)
            if gap is None:
                failures.append(f"{rel}: pair: {bad.entry} does not translate: {message}")
            else:
                gaps[gap] += 1
                counts["known_translation_gap"] += 1
            continue
        cgc = tuple(cgc330(cache, f"cg2glsl/libretro-cgc330/{digest}-{e}", path, e, s)
                    for e, s in (("main_vertex", "vertex"), ("main_fragment", "fragment")))
        c = pair.compare_pair("", path, "main_vertex", "main_fragment", cgc=cgc, ours=(rv, rf, params), ctx=ctx)
        counts["link"] += bool(c.linked)
        if c.status == pair.AGREE:
            counts["agree"] += 1
            counts["agree_after_carrying_varyings"] += bool(c.notes)
        elif c.status == pair.CGC_FAULT:
            counts["cgc_at_fault"] += 1
            drawn = next((n for n in c.notes if n.startswith("drawn anyway")), "")
            # cg2glsl too makes a semantic-less vertex input of a struct a uniform: that fault alone
            # does not explain a different picture
            if "pairs differ" in drawn and all(w.startswith("cgc turns the vertex input") for w in c.reason.split("; ")):
                failures.append(f"{rel}: pair: cgc at fault ({c.reason}), but that does not explain: {drawn}")
            faults[fold(c.reason) + (" (drawn anyway: the pairs agree)" if "pairs agree" in drawn else
                                     " (drawn anyway: the pairs differ)" if drawn else "")] += 1
        else:
            failures.append(f"{rel}: pair main_vertex + main_fragment: {c.status}: {c.reason[:600]}")
    out = dict(counts)
    out.update({f"cgc at fault: {k}": n for k, n in faults.items()})
    out.update({f"known gap: {k}": n for k, n in gaps.items()})
    return out, failures
