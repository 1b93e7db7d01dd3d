"""The comparison machinery itself: //var parsing, cannot-compare paths, a wrong translation is caught."""
import shutil

import pytest

from cg2glsl.compare import cgc as cgcmod
from cg2glsl.compare.cgc import parse_var_line, parse_vars

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

SAMPLE = """// glslv output by Cg compiler
//var float4x4 modelViewProj :  : _modelViewProj1[0], 4 : 4 : 1
//var float3 lights[0].position :  : _lights1[0]._position2 : 7 : 1
//var float arr[1] :  : _arr1[1] : 7 : 0
//var sampler2D decal :  : _decal1 : 3 : 1
//var float4 position : $vin.POSITION : POSITION : 0 : 1
//var float4 color : $vout.COLOR : COLOR : 2 : 1
//var float4 C2E2f_passthru.color : $vout.COLOR : COLOR : -1 : 1

#version 330
//var float4 notparsed :  : _x : 0 : 1
"""


def test_var_parser():
    vs = parse_vars(SAMPLE)
    assert len(vs) == 7
    m = vs[0]
    assert (m.cgtype, m.name, m.glsl, m.count, m.direction) == ("float4x4", "modelViewProj", "_modelViewProj1[0]", 4, "uniform")
    assert vs[1].name == "lights[0].position" and vs[1].glsl == "_lights1[0]._position2"
    assert vs[2].referenced is False
    assert vs[4].direction == "in" and vs[4].semantic == "POSITION" and vs[4].glsl == "POSITION"
    assert vs[5].direction == "out" and vs[5].semantic == "COLOR"
    assert vs[6].name == "C2E2f_passthru.color" and vs[6].index == -1
    assert parse_var_line("// not a var") is None


def test_cgc_missing(monkeypatch, tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "a.cg"
    f.write_text("float4 main() : COLOR { return 1; }\n")
    monkeypatch.setattr(cgcmod.shutil, "which", lambda name: None)
    import cg2glsl.compare.command as cmd
    monkeypatch.setattr(cmd, "cgc_path", lambda: None)
    code, text = compare_command(str(f), "main")
    assert code == 3 and "cgc" in text and "not installed" in text


FRAG = """
float4 main(float4 t : TEXCOORD0, uniform float4x4 M, uniform float4 k) : COLOR
{
    return frac(fmod(mul(M, t) * 3.0, k) * 0.5 + 0.5);
}
"""
VERT = """
void main(float4 p : POSITION, float3 n : NORMAL, uniform float4x3 M, uniform float4x4 mvp,
          out float4 o : POSITION, out float3 on : TEXCOORD1)
{
    o = mul(mvp, p);
    on = mul(M, n).xyz;
}
"""


def _compare(text, entry, stage, mutate=None):
    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.compare.diff import compare_interfaces, translate_ours
    from cg2glsl.compare.iface import from_cgc, from_reflection
    cg = run_cgc_text(text, entry, stage)
    assert cg.ok, cg.messages
    ours = translate_ours(text, "<t>", entry, stage, "330", {}, ())
    assert ours.ok
    glsl = mutate(ours.glsl) if mutate else ours.glsl
    return compare_interfaces(from_cgc(cg, stage), from_reflection(glsl, ours.reflection), stage)


@needs_cgc
def test_fragment_agrees_and_wrong_mul_is_caught():
    assert _compare(FRAG, "main", "fragment").status == "agree"
    # swapped mul operands: v * M -> M * v
    bad = _compare(FRAG, "main", "fragment", lambda g: g.replace("t * M", "M * t"))
    assert bad.status == "disagree", bad.reason
    assert bad.heatmap is not None


@needs_cgc
def test_fmod_replaced_by_mod_is_caught():
    bad = _compare(FRAG, "main", "fragment", lambda g: g.replace("return sign(x) * fract(abs(x / y)) * abs(y);", "return mod(x, y);"))
    assert bad.status == "disagree", bad.reason


@needs_cgc
def test_vertex_agrees_and_wrong_matrix_is_caught():
    assert _compare(VERT, "main", "vertex").status == "agree"
    bad = _compare(VERT, "main", "vertex", lambda g: g.replace("p * mvp", "mvp * p"))
    assert bad.status == "disagree" and "POSITION" in bad.reason


@needs_cgc
def test_cannot_compare_shadow_projective(tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "p.cg"
    f.write_text("float4 main(float4 t : TEXCOORD0, uniform sampler2D s) : COLOR { return tex2Dproj(s, t); }\n")
    code, text = compare_command(str(f), "main")
    assert code == 1 and "cannot compare" in text and "shadow" in text


@needs_cgc
def test_cannot_compare_when_cgc_rejects(tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "r.cg"
    f.write_text("float4 main(float4 t : TEXCOORD0) : COLOR { float e; return frexp(t.x, e); }\n")
    code, text = compare_command(str(f), "main", stage="fragment")
    assert code == 1 and "cannot compare" in text and "cgc rejects" in text


@needs_cgc
def test_command_agrees_with_heatmap(tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "f.cg"
    f.write_text(FRAG)
    hm = tmp_path / "h.png"
    code, text = compare_command(str(f), "main", heatmap_path=str(hm))
    assert code == 0, text
    assert "agrees" in text and hm.exists()


def test_bad_target(tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "f.cg"
    f.write_text(FRAG)
    if shutil.which("cgc") is None:
        pytest.skip("cgc is not installed")
    code, text = compare_command(str(f), "main", target="140")
    assert code == 2 and "--target" in text


@pytest.mark.parametrize("target", ["110", "150", "320es", "100es"])
def test_every_target_the_context_runs(tmp_path, target):
    # cgc's -po version=330 GLSL against ours for the target, drawn in the same core context
    from cg2glsl.compare.command import compare_command
    from cg2glsl.render import harness
    if shutil.which("cgc") is None:
        pytest.skip("cgc is not installed")
    if target not in harness.supported_targets(harness.get_context(330)):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    f = tmp_path / "f.cg"
    f.write_text(FRAG)
    code, text = compare_command(str(f), "main", target=target)
    assert code == 0 and f"target {target}): agrees with cgc" in text, text
