"""Corpus: every geometry and tessellation program of NVIDIA's OpenGL examples.

The manifest (nvidia_examples.toml) lists them: 15 geometry programs (gp4gp:
gs_simple, gs_shrinky, gs_interp_quad, gs_quadnormal, the md2 renderers and
their CgFX effects) and 18 tessellation programs (gp5tcp/gp5tep: tess_simple,
tess_bezier, pn_triangles, phong_tess, quad_tri_bezier, cgfx_tessellation,
terrain_tess). Each translates for every target that has its stage, and the
output passes glslangValidator; targets without the stage give exactly one
clear "unsupported" error naming the version it needs. Nothing is skipped
except GLSL 1.x geometry shaders, which glslangValidator cannot check
(GL_EXT_geometry_shader4 is unknown to it): those are translated and their
extension line and built-ins are checked here instead.
"""
from __future__ import annotations

import collections

import pytest

from cg2glsl.check.discover import entry_points
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink, render
from cg2glsl.syntax.parser import parse

from conftest import needs_glslang
from test_nvidia_examples import EXAMPLES, MANIFEST, pytestmark, translate_validated  # noqa: F401

STAGES = ("geometry", "tess_control", "tess_eval")
# the targets each stage must validate on, and those that must refuse it (with the version they lack)
VALIDATED = {"geometry": ["150", "330", "450", "320es"], "tess_control": ["400", "450", "320es"],
             "tess_eval": ["400", "450", "320es"]}
REFUSED = {"geometry": {"300es": "ES 3.2", "100es": "ES 3.2"},
           "tess_control": {"330": "GLSL 4.00", "110": "GLSL 4.00", "300es": "ES 3.2"},
           "tess_eval": {"330": "GLSL 4.00", "110": "GLSL 4.00", "300es": "ES 3.2"}}
EXT_GEOMETRY = ["110", "120"]      # GL_EXT_geometry_shader4, as cgc's glslg


def stage_programs():
    for p in MANIFEST["program"]:
        if p["stage"] in STAGES:
            yield pytest.param(p, id=f"{p['file']}:{p['entry']}:{p['stage']}")


@needs_glslang
@pytest.mark.parametrize("program", list(stage_programs()))
def test_stage_program_translates_and_validates(program):
    stage = program["stage"]
    refused = REFUSED[stage]
    ext = EXT_GEOMETRY if stage == "geometry" else []
    results = translate_validated(program, VALIDATED[stage] + list(refused) + ext)
    for r in results:
        text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
        if r.target in refused:
            errors = [d for d in r.diagnostics if d.is_error]
            assert not r.ok and len(errors) == 1 and errors[0].code == "unsupported", text
            assert f"need {refused[r.target]} (target {r.target})" in errors[0].message, text
            continue
        assert r.ok, f"GLSL {r.target}:\n{text}"
        assert r.stage == stage
        if r.target in ext:
            assert "#extension GL_EXT_geometry_shader4 : require" in r.glsl
            assert "EmitVertex();" in r.glsl and "gl_in[" not in r.glsl
            assert any("not validated" in d.message for d in r.diagnostics), text
        else:
            assert not any(d.is_error for d in r.diagnostics)


def test_stage_program_counts():
    """The manifest lists what the examples hold: 15 geometry, 9 + 9 tessellation programs."""
    counts = collections.Counter(p["stage"] for p in MANIFEST["program"] if p["stage"] in STAGES)
    assert counts == {"geometry": 15, "tess_control": 9, "tess_eval": 9}


def test_every_stage_entry_of_the_examples_is_listed():
    """Discovery (check, --entry auto) finds each geometry/tessellation entry of the examples, and each is
    in the manifest, so the test above covers them all."""
    listed = {(p["file"], p["entry"], p["stage"]) for p in MANIFEST["program"]}
    found = set()
    for sub in ("advanced", "tessellation"):
        for f in sorted((EXAMPLES / sub).rglob("*")):
            if f.suffix not in (".cg", ".cgfx"):
                continue
            src = Source(f.read_text(errors="replace"), str(f))
            module = parse(src.pre.text, Sink())
            if module is None:
                continue          # a file that does not parse holds no program of these stages (test_nvidia_examples)
            rel = str(f.relative_to(EXAMPLES))
            found |= {(rel, e, s) for e, s in entry_points(module) if s in STAGES}
    assert len(found) == 33
    assert found <= listed, sorted(found - listed)
