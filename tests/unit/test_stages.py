"""Geometry and tessellation programs: profile modifiers and options, vertex counting, stage choice."""
from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from cg2glsl.cli import main
from cg2glsl.compiler import Source

GS = """
TRIANGLE void gs(AttribArray<float4> p : POSITION, AttribArray<float4> c : COLOR, uniform int n)
{
  for (int i = 0; i < p.length; i++) {
    if (c[i].a > 0.5) { emitVertex(p[i], c[i]); emitVertex(p[i] * 2 : POSITION, c[i]); }
    else emitVertex(p[i], c[i]);
  }
  restartStrip();
  for (int k = 0; k < 2; k++)
    for (int j = 1; j <= 2; j++)
      emitVertex(p[0] : POSITION, c[0]);
}
"""


def translate(text, entry="gs", **kw):
    r = Source(text, "t.cg").translate(entry, **kw)
    assert r.ok, [d.message for d in r.diagnostics]
    return r


def test_max_vertices_counted_through_loops_and_branches():
    r = translate(GS, target="450")
    # 3 x max(2, 1) + 2 x 2 = 10
    assert "layout(triangle_strip, max_vertices = 10) out;" in r.glsl
    assert r.reflection["geometry"] == {"input": "triangles", "output": "triangle_strip", "max_vertices": 10,
                                        "vertices_in": 3}


def test_a_written_uniform_parameter_is_copied_before_the_entry_runs():
    # a geometry program's main() starts as every stage's does: the copy holds the uniform's value
    r = translate("TRIANGLE void gs(AttribArray<float4> p : POSITION, uniform float4 offset)\n"
                  "{ offset.x += 1; for (int i = 0; i < 3; i++) emitVertex(p[i] + offset : POSITION); }",
                  target="330", options=["Vertices=3"])
    body = r.glsl[r.glsl.index("void main()"):]
    assert "offset_copy = offset;" in body, r.glsl


def test_profile_options_override_the_modifiers():
    r = translate(GS, target="450", options=["LINE_OUT", "Vertices=32"])
    assert "layout(line_strip, max_vertices = 32) out;" in r.glsl


def test_stage_from_modifiers_and_overloaded_entries():
    text = ("gp5tcp PATCH_4 void main(in int id : CONTROLPOINT_ID, in AttribArray<float4> p : POSITION,\n"
            "    out float4 o : POSITION, out float e[4] : EDGETESS, out float i[2] : INNERTESS)\n"
            "{ o = p[id]; e[0] = e[1] = e[2] = e[3] = 2; i[0] = i[1] = 2; }\n"
            "gp5tep QUADS PATCH_4 void main(in float2 uv : UV, in AttribArray<float4> p : POSITION,\n"
            "    out float4 o : POSITION) { o = lerp(p[0], p[3], uv.x); }\n")
    src = Source(text, "t.cg")
    tc = src.translate("main", stage="tess_control", target="450")
    te = src.translate("main", stage="tess_eval", target="450")
    assert tc.ok and te.ok and tc.stage == "tess_control" and te.stage == "tess_eval"
    assert "layout(vertices = 4) out;" in tc.glsl and "gl_TessLevelOuter[3] = e[3];" in tc.glsl
    assert "layout(quads, equal_spacing, cw) in;" in te.glsl        # Cg's defaults: SPACE_EQUAL, ORDER_CW
    amb = src.translate("main", target="450")
    assert not amb.ok and "overloaded" in amb.diagnostics[0].message


def test_cli_max_vertices(tmp_path):
    f = tmp_path / "g.cg"
    f.write_text("POINT void gs(AttribArray<float4> p : POSITION, uniform int n)\n"
                 "{ for (int i = 0; i < n; i++) emitVertex(p[0] : POSITION); }\n")
    run = CliRunner().invoke
    r = run(main, ["translate", str(f), "--entry", "gs", "--target", "450", "--no-validate"])
    assert r.exit_code == 1 and "--max-vertices N" in r.output
    refl = tmp_path / "g.json"
    r = run(main, ["translate", str(f), "--entry", "gs", "--target", "450", "--max-vertices", "7",
                   "-o", str(tmp_path / "g.geom"), "--reflect", str(refl)])
    assert r.exit_code == 0, r.output
    assert "layout(points, max_vertices = 7) out;" in (tmp_path / "g.geom").read_text()
    assert json.loads(refl.read_text())["geometry"]["max_vertices"] == 7


@pytest.mark.parametrize("target,needs", [("300es", "ES 3.2"), ("100es", "ES 3.2")])
def test_geometry_refused_where_the_target_has_none(target, needs):
    r = Source(GS, "t.cg").translate("gs", target=target)
    assert not r.ok and [d.message for d in r.errors] == [f"geometry shaders need {needs} (target {target})"]
