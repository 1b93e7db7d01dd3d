"""Every RetroArch preset of the libretro corpus: cg2glsl's .glslp renders like cgc's passes.

For each preset of ../shared/corpora/libretro-dev (read in place) with at most 8 passes,
on both test images (tests/data: photo-like and pixel art), over 3 frames with the input
moving a pixel a frame: ``render-preset`` of the .glslp cg2glsl converts it into must
match ``render-preset --via cgc`` of the .cgp (>= 99.5 % of pixels within 2/255 in every
frame). Presets that cannot be compared -- more than 8 passes, a program cgc rejects,
GLSL of cgc's that cannot run -- and presets cg2glsl cannot convert yet are counted and
listed with their reason at the end of the run (conftest.py prints the summary).
A preset that renders both ways and differs fails, unless KNOWN_DIFFERENCES names it
with the reason (and then it must still differ).
"""
from __future__ import annotations

import collections
import json
import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CORPUS = Path(os.environ.get("CG2GLSL_LIBRETRO", ROOT.parent / "shared" / "corpora" / "libretro-dev"))
IMAGES = [ROOT / "tests" / "data" / "photo.png", ROOT / "tests" / "data" / "pixelart.png"]
RESULTS = ROOT / "build" / "presets" / "test-results"
MAX_PASSES = 8
VIEWPORT = (128, 96)
CHUNKS = 16
SHARED_BY = 8          # programs used by more presets do not tie them into one chunk

# preset (relative to the corpus) -> why cg2glsl's rendering differs from cgc's
KNOWN_DIFFERENCES: dict[str, str] = {}


def _presets():
    return sorted(str(p.relative_to(CORPUS)) for p in CORPUS.rglob("*.cgp")) if CORPUS.is_dir() else []


def _chunks(n: int) -> list[list[str]]:
    """Presets that share a pass program go to one chunk (cgc and cg2glsl then see each program once
    per worker); the groups are packed, largest first, into the chunk with the fewest presets."""
    from cg2glsl.multipass.chain import ChainError
    from cg2glsl.multipass.presetfile import load_chain
    rels = _presets()
    parent = list(range(len(rels)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i
    progs = []
    for rel in rels:
        try:
            progs.append({os.path.realpath(p.path) for p in load_chain(str(CORPUS / rel)).passes})
        except ChainError:
            progs.append(set())
    uses = collections.Counter(p for ps in progs for p in ps)
    owner: dict = {}
    for i, ps in enumerate(progs):
        for prog in ps:
            if uses[prog] > SHARED_BY:          # a stock pass of half the library would make one chunk
                continue
            j = owner.setdefault(prog, i)
            parent[find(i)] = find(j)
    groups: dict = {}
    for i, rel in enumerate(rels):
        groups.setdefault(find(i), []).append(rel)
    chunks: list[list[str]] = [[] for _ in range(n)]
    for g in sorted(groups.values(), key=len, reverse=True):
        min(chunks, key=len).extend(g)
    return chunks


_CHUNKS = None


pytestmark = [
    pytest.mark.render, pytest.mark.corpus,
    pytest.mark.skipif(not CORPUS.is_dir(), reason=f"libretro corpus not found at {CORPUS}"),
    pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed"),
]

_cache: dict = {}          # linked GL programs, per worker
_converted: dict = {}      # cg2glsl's translations of pass programs, per worker


def _classify(rel: str, ctx) -> dict:
    from cg2glsl.multipass.chain import ChainError
    from cg2glsl.multipass.compare import AGREE, CANNOT, compare_preset
    from cg2glsl.multipass.presetfile import load_chain
    path = str(CORPUS / rel)
    try:
        n = len(load_chain(path).passes)
    except ChainError as e:
        return {"preset": rel, "status": CANNOT, "reason": f"the preset does not parse: {e}"}
    if n > MAX_PASSES:
        return {"preset": rel, "status": "excluded", "passes": n,
                "reason": f"more than {MAX_PASSES} passes: not rendered (test_corpus_presets.py converts and "
                          "validates them)"}
    worst = None
    for img in IMAGES:
        c = compare_preset(path, str(img), viewport=VIEWPORT, ctx=ctx, program_cache=_cache, convert_cache=_converted)
        row = {"preset": rel, "status": c.status, "reason": f"{img.name}: {c.reason}", "passes": n}
        if c.status != AGREE:
            return row
        worst = row
    return worst


@pytest.mark.parametrize("chunk", range(CHUNKS))
def test_preset_renders_like_cgc(ctx, chunk):
    from cg2glsl.multipass.compare import AGREE, DISAGREE
    global _CHUNKS
    if _CHUNKS is None:
        _CHUNKS = _chunks(CHUNKS)
    mine = _CHUNKS[chunk]
    rows = [_classify(rel, ctx) for rel in mine]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"chunk-{chunk:02d}.json").write_text(json.dumps(rows, indent=1))
    unexpected = [r for r in rows if r["status"] == DISAGREE and r["preset"] not in KNOWN_DIFFERENCES]
    stale = [r for r in rows if r["preset"] in KNOWN_DIFFERENCES and r["status"] == AGREE]
    assert not unexpected, "cg2glsl's .glslp renders differently from cgc:\n" + "\n".join(
        f"  {r['preset']}: {r['reason']}" for r in unexpected)
    assert not stale, "now agree, drop from KNOWN_DIFFERENCES: " + ", ".join(r["preset"] for r in stale)
