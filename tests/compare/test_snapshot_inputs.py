"""Every snapshot input (tests/in) renders the same through cgc's GLSL and ours.

The snapshots pin what the GLSL looks like; this pins what it does. A program
that cannot be compared must be listed here with its reason.
"""
from __future__ import annotations

import os
import shutil
import tomllib
from pathlib import Path

import pytest

IN = Path(__file__).resolve().parents[1] / "in"

CANNOT_COMPARE = {
    # cgc makes tex2Dproj(sampler2D, float4) a shadow lookup; we make it projective (README)
    ("textures_shadow", "main"): "sampler2DShadow",
    # cgc's own GLSL declares `struct input`, a GLSL reserved word, and fails to compile
    ("libretro_scanlines", "main_fragment"): "reserved word",
    # a sampler inside a struct that the vertex program never reads: cgc leaves it out
    ("libretro_scanlines", "main_vertex"): "IN.texture",
    # cgc's geometry GLSL (glslg) needs GL_EXT_geometry_shader4; tests/render/test_stage_pipelines.py
    # proves these against NumPy instead
    ("stages_geometry", "gs"): "GL_EXT_geometry_shader4",
    ("stages_geometry_lines", "gs"): "GL_EXT_geometry_shader4",
    # semantic-less varyings: cgc's GLSL keeps them in globals that carry nothing (we bind TEXCOORDs)
    ("varyings_unbound", "main_vertex"): "outputs differ",
    # a sampler struct without `uniform`: cgc's GLSL names `_PASSPREV1` without declaring it
    ("varyings_unbound", "main_fragment"): "does not build",
    # `T x = 0;`, which cgc refuses; tests/compare/test_front_end.py draws it against cgc's `(T)0`
    ("zero_fill", "main"): "invalid initialization",
    # a local struct with a sampler: cgc's GLSL keeps it so, which GLSL rejects; drawn against cgc's
    # GLSL of the program written out by hand in tests/unit/test_sampler_aliases.py
    ("sampler_struct_split", "main"): "does not build",
}


def cases():
    for cg in sorted(IN.glob("*.cg")):
        toml = cg.with_suffix(".toml")
        cfg = tomllib.loads(toml.read_text()) if toml.exists() else {}
        if "330" not in cfg.get("targets", ["330"]):
            continue
        for entry, stage in cfg.get("entries", [["main", None]]):
            # `compare = ["110"]`: also rendered on those targets (a lowering of 1.10 / 1.20, where
            # what the GLSL does differs from 330's); cgc's side is its GLSL 3.30 either way
            for target in ["330"] + cfg.get("compare", []):
                suffix = "" if target == "330" else f"@{target}"
                yield pytest.param(cg, entry, stage, cfg.get("defines", {}), target, id=f"{cg.stem}:{entry}{suffix}")


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
@pytest.mark.render
@pytest.mark.parametrize("cg,entry,stage,defines,target", list(cases()))
def test_snapshot_input_agrees_with_cgc(cg, entry, stage, defines, target):
    from cg2glsl.compare.diff import compare_source
    from cg2glsl.preprocess import read_text
    c = compare_source(read_text(cg.read_bytes()), str(cg), entry, stage, target=target, defines=defines,
                       include_dirs=[str(IN)])
    expected = CANNOT_COMPARE.get((cg.stem, entry))
    if expected is not None:
        assert not c.agrees and expected in c.reason, c.reason
        return
    assert c.agrees, f"{c.status}: {c.reason}"
