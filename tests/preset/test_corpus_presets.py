"""Corpus: every RetroArch preset of ../shared/corpora/libretro-dev, converted.

Read in place (never copied into this repository); skipped where absent.
Presets are split into chunks so xdist spreads them (presets sharing a pass
program in one chunk); within a chunk each distinct pass program is translated once and all stages x headers go through
one glslangValidator process. Checked for every preset:
  - it parses;
  - every pass program that translates compiles, each stage, under each
    `#version` header RetroArch may prepend (a failure is a cg2glsl bug);
  - a preset whose passes all translate converts, and its .glslp parses back
    to the same settings;
  - a pass that does not translate is classified with cgc (the oracle):
    cgc compiles it (a gap in cg2glsl, counted and listed) or not (broken
    upstream).
The counts print with `-rP` (and go to build/presets/convert-chunk-N.txt).
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from cg2glsl.compare import cgc as cgcmod
from cg2glsl.preset import convert, parse_cgp, translate_pass, validate_pass_files
from cg2glsl.preset.convert import pass_key

from conftest import needs_glslang

CORPUS = Path(os.environ.get("CG2GLSL_LIBRETRO", Path(__file__).resolve().parents[2].parent / "shared" / "corpora"
                             / "libretro-dev"))
if not CORPUS.is_dir():
    CORPUS = Path("/work/shared/corpora/libretro-dev")
CHUNKS = 8
LONG = 8            # test_render_corpus.py renders presets of up to 8 passes; the longer ones are counted here
PRESETS = sorted(str(p) for p in CORPUS.rglob("*.cgp")) if CORPUS.is_dir() else []


def luts(pre):
    return tuple(sorted(t.name for t in pre.textures))


def _chunks(paths: list[str], n: int) -> list[list[str]]:
    """Presets that share a pass program go to one chunk, so each program is translated once: the
    groups (connected by shared passes) are packed, largest first, into the chunk with least work."""
    keys = []
    for path in paths:
        try:
            pre = parse_cgp(path, check_files=False)
            keys.append({pass_key(p.path, "retroarch", pre.aliases, luts(pre)) for p in pre.passes})
        except Exception:                      # reported by the test itself
            keys.append(set())
    parent = list(range(len(paths)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    owner = {}
    for i, ks in enumerate(keys):
        for k in ks:
            if k in owner:
                parent[find(i)] = find(owner[k])
            else:
                owner[k] = i
    groups: dict[int, list[int]] = {}
    for i in range(len(paths)):
        groups.setdefault(find(i), []).append(i)
    work = lambda g: len(set().union(*[keys[i] for i in g])) or 1
    bins = [[] for _ in range(n)]
    load = [0] * n
    for g in sorted(groups.values(), key=lambda g: (-work(g), g[0])):
        k = load.index(min(load))
        bins[k] += g
        load[k] += work(g)
    return [[paths[i] for i in sorted(b)] for b in bins]


CHUNKED = _chunks(PRESETS, CHUNKS) if PRESETS else [[] for _ in range(CHUNKS)]

pytestmark = [pytest.mark.corpus,
              pytest.mark.skipif(not PRESETS, reason=f"libretro corpus not found at {CORPUS}")]


def cgc_compiles(path: str, aliases=()) -> bool:
    """cgc as RetroArch runs it: -DPARAMETER_UNIFORM and -D<alias>_ALIAS for the preset's aliases."""
    if cgcmod.cgc_path() is None:
        return False
    defines = ["PARAMETER_UNIFORM"] + [f"{a}_ALIAS" for a in aliases]
    return all(cgcmod.run_cgc(path, entry, stage, defines=defines, version="").ok
               for entry, stage in (("main_vertex", "vertex"), ("main_fragment", "fragment")))


@needs_glslang
@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_presets_convert(chunk, tmp_path, record_property):
    presets = CHUNKED[chunk]
    parsed = [parse_cgp(p, root=str(CORPUS)) for p in presets]     # every preset parses
    cache = {}
    for pre in parsed:
        for p in pre.passes:
            key = pass_key(p.path, "retroarch", pre.aliases, luts(pre))
            if key not in cache:
                cache[key] = translate_pass(p.path, aliases=pre.aliases, luts=luts(pre))
    translated = [pf for pf in cache.values() if pf.ok]
    validate_pass_files(translated)
    rejected = [(pf.source, d.message) for pf in translated for d in pf.diagnostics if d.code == "internal"]
    assert not rejected, rejected
    internal = [(pf.source, d.message) for pf in cache.values() for d in pf.diagnostics
                if d.is_error and "internal compiler error" in d.message]
    assert not internal, internal

    converted, gaps, upstream = 0, [], 0
    long_ones = long_converted = 0                # more than 8 passes: converted here, not rendered elsewhere
    cgc_ok: dict[tuple, bool] = {}
    for pre in parsed:
        passes = [cache[pass_key(p.path, "retroarch", pre.aliases, luts(pre))] for p in pre.passes]
        long_ones += len(passes) > LONG
        if all(pf.ok for pf in passes):
            long_converted += len(passes) > LONG
            out = tmp_path / str(len(os.listdir(tmp_path)))
            conv = convert(pre, str(out), base=str(CORPUS), cache=cache)
            assert conv.ok, (pre.path, [d.message for d in conv.diagnostics])
            back = parse_cgp(conv.glslp).settings()
            want = pre.settings()
            for p in want["passes"]:
                p["shader"] = os.path.splitext(p["shader"])[0] + ".glsl"
            assert back == want, pre.path
            converted += 1
            continue
        failing = [pf for pf in passes if not pf.ok]
        for pf in failing:
            if (pf.source, pf.aliases) not in cgc_ok:
                cgc_ok[(pf.source, pf.aliases)] = cgc_compiles(pf.source, pf.aliases)
        if all(cgc_ok[(pf.source, pf.aliases)] for pf in failing):
            first = next(d.message for d in failing[0].diagnostics if d.is_error)
            gaps.append(f"{os.path.relpath(pre.path, CORPUS)}: {os.path.relpath(failing[0].source, CORPUS)}: {first}")
        else:
            upstream += 1
    lines = [f"chunk {chunk}: {converted} of {len(presets)} presets converted; "
             f"{len(translated)} of {len(cache)} pass programs translated, every stage valid under 4 headers; "
             f"{len(gaps)} presets cgc compiles but cg2glsl does not yet; {upstream} broken upstream (cgc fails too); "
             f"{long_converted} of {long_ones} presets of more than {LONG} passes converted"]
    record_property("preset_convert_counts", {"presets": len(presets), "converted": converted, "gaps": len(gaps),
                                              "broken upstream": upstream, f"over {LONG} passes": long_ones,
                                              f"over {LONG} passes converted": long_converted})
    lines += [f"  gap: {g}" for g in gaps]
    report = Path("build/presets")
    report.mkdir(parents=True, exist_ok=True)
    (report / f"convert-chunk-{chunk}.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
