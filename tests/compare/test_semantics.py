"""Leniencies of the interface, drawn against cgc where cgc's own GLSL of the same source cannot be.

cgc's GLSL turns varyings without a binding semantic into globals that carry nothing between
stages, and names a sampler struct parameter without `uniform` (`prev PASSPREV1`) without
declaring it (tests/compare/test_snapshot_inputs.py lists both as not comparable). cg2glsl binds
the varyings to the free TEXCOORDn it reports, and makes the struct a uniform: so its GLSL of the
source as written must do what cgc's GLSL does of the source with those semantics, and that
`uniform`, written out.
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from cg2glsl.compiler import Source

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
pytestmark = [needs_cgc, pytest.mark.render]

UNBOUND = Path(__file__).resolve().parents[1] / "in" / "varyings_unbound.cg"


def _spelled_out(text: str, reflection: dict) -> str:
    """The source with each varying's semantic as cg2glsl bound it, written on its member."""
    for io in reflection["inputs"] + reflection["outputs"]:
        member = io["name"].split(".")[-1]
        text = re.sub(rf"(\b\w+\s+{member})\s*;", rf"\1 : {io['semantic']};", text, count=1)
    return text


def _agree(ours: str, theirs_text: str, entry: str, stage: str):
    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.compare.diff import compare_source
    theirs = run_cgc_text(theirs_text, entry, stage)
    assert theirs.ok, theirs.messages
    c = compare_source(ours, f"<semantics>/{entry}.cg", entry, stage, cgc=theirs)
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"


@pytest.mark.parametrize("entry,stage", [("main_vertex", "vertex"), ("main_fragment", "fragment")])
def test_unbound_varyings_mean_the_texcoords_they_get(entry, stage):
    text = UNBOUND.read_text()
    r = Source(text, str(UNBOUND)).translate(entry, stage=stage, target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    bound = _spelled_out(text, r.reflection)
    assert bound != text and "t1 : TEXCOORD1" in bound      # what cg2glsl reported, written in
    # the sampler struct parameter, as the uniform it is (cgc refuses TEXUNIT on a struct of sizes)
    bound = bound.replace("prev PASSPREV1 : TEXUNIT1", "uniform prev PASSPREV1")
    _agree(text, bound, entry, stage)


SAMPLER_STRUCT = """struct orig { float2 video_size; float2 texture_size; sampler2D texture; };
float4 main(float2 uv : TEXCOORD0, UNIFORMorig ORIG, uniform sampler2D decal : TEXUNIT0) : COLOR
{
  float2 scale = ORIG.texture_size / ORIG.video_size;
  return lerp(tex2D(decal, uv), tex2D(ORIG.texture, uv * scale), 0.5);
}
"""


def test_sampler_struct_parameter_is_a_uniform():
    _agree(SAMPLER_STRUCT.replace("UNIFORM", ""), SAMPLER_STRUCT.replace("UNIFORM", "uniform "), "main", "fragment")
