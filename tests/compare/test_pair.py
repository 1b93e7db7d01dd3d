"""`compare --vertex-entry`: a vertex + fragment pair, linked and drawn, against cgc's pair."""
import shutil

import pytest

pytestmark = [pytest.mark.render,
              pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")]

# RetroArch-style: sizes in a struct, a varying without a semantic (cgc's GLSL keeps it in a
# plain global that never crosses to the fragment stage; the comparison carries it by name)
PASS = """
struct input { float2 video_size; float2 texture_size; float2 output_size; float frame_count; };
struct out_vertex {
    float4 position : POSITION;
    float2 texCoord : TEXCOORD0;
    float2 one;
};
out_vertex main_vertex(float4 position : POSITION, float2 texCoord : TEXCOORD0,
                       uniform float4x4 modelViewProj, uniform input IN)
{
    out_vertex OUT;
    OUT.position = mul(modelViewProj, position);
    OUT.texCoord = texCoord;
    OUT.one = 1.0 / IN.texture_size;
    return OUT;
}
float4 main_fragment(in out_vertex VAR, uniform sampler2D decal : TEXUNIT0, uniform input IN) : COLOR
{
    float2 fp = frac(VAR.texCoord * IN.texture_size);
    float3 a = tex2D(decal, VAR.texCoord).rgb;
    float3 b = tex2D(decal, VAR.texCoord + float2(VAR.one.x, 0.0)).rgb;
    return float4(lerp(a, b, fp.x), 1.0);
}
"""

# a vertex input without a semantic: cgc makes it a uniform (one value for every vertex)
NO_SEMANTIC_INPUT = """
struct orig { float2 tex_coord; sampler2D texture; };
struct out_vertex { float4 position : POSITION; float2 t : TEXCOORD0; float2 o : TEXCOORD1; };
out_vertex main_vertex(float4 position : POSITION, float2 t : TEXCOORD0, orig ORIG,
                       uniform float4x4 modelViewProj)
{
    out_vertex OUT;
    OUT.position = mul(modelViewProj, position);
    OUT.t = t;
    OUT.o = ORIG.tex_coord;
    return OUT;
}
float4 main_fragment(in out_vertex VAR, uniform sampler2D decal : TEXUNIT0, orig ORIG) : COLOR
{
    return tex2D(decal, VAR.t) + tex2D(ORIG.texture, VAR.o);
}
"""


def _pair(tmp_path, text, mutate=None):
    from cg2glsl.compare.pair import compare_pair, translate_pair
    f = tmp_path / "pass.cg"
    f.write_text(text)
    ours = translate_pair(text, str(f), "main_vertex", "main_fragment")
    if mutate:
        mutate(ours[0], ours[1])
    return compare_pair(text, str(f), "main_vertex", "main_fragment", ours=ours)


def test_pair_agrees_after_carrying_cgcs_semantic_less_varying(tmp_path):
    c = _pair(tmp_path, PASS)
    assert c.status == "agree" and c.linked, c.reason
    assert any("carried across" in n for n in c.notes), c.notes
    assert c.metrics["COLOR0"]["within"] >= 0.99


def test_a_wrong_fragment_is_caught(tmp_path):
    def swap(rv, rf):
        rf.glsl = rf.glsl.replace("fp.x", "fp.y", 1)
        assert "fp.y" in rf.glsl
    c = _pair(tmp_path, PASS, swap)
    assert c.status == "disagree", c.reason
    assert c.heatmap is not None


def test_a_wrong_vertex_stage_is_caught(tmp_path):
    def shift(rv, rf):
        # the semantic-less varying written wrongly: the pair still links, the picture differs
        import re
        rv.glsl, n = re.subn(r"(OUT\.one = )", r"\g<1>4.0 * ", rv.glsl)
        assert n == 1
    c = _pair(tmp_path, PASS, shift)
    assert c.status == "disagree", c.reason


def test_a_pair_that_does_not_link_is_cg2glsls_failure(tmp_path):
    from cg2glsl.compare.pair import compare_pair, translate_pair
    f = tmp_path / "pass.cg"
    f.write_text(PASS)
    rv, rf, params = translate_pair(PASS, str(f), "main_vertex", "main_fragment")
    rf.glsl = rf.glsl.replace("in vec4 cg_TexCoord0;", "in vec3 cg_TexCoord0;", 1)
    c = compare_pair(PASS, str(f), "main_vertex", "main_fragment", ours=(rv, rf, params))
    assert c.status == "disagree" and c.linked is False, c.reason
    assert "does not link" in c.reason


def test_cgc_at_fault_where_it_makes_a_vertex_input_a_uniform(tmp_path):
    c = _pair(tmp_path, NO_SEMANTIC_INPUT)
    assert c.status == "cgc at fault" and c.linked, c.reason
    assert "ORIG.tex_coord (no semantic) into a uniform" in c.reason
    # cg2glsl makes it a uniform too (as cgc does): drawn anyway, the two agree
    assert any(n.startswith("drawn anyway, the pairs agree") for n in c.notes), c.notes


def test_command(tmp_path):
    from cg2glsl.compare.command import compare_command
    f = tmp_path / "pass.cg"
    f.write_text(PASS)
    hm = tmp_path / "h.png"
    code, text = compare_command(str(f), "main_fragment", vertex_entry="main_vertex", heatmap_path=str(hm))
    assert code == 0, text
    assert "links; agrees with cgc's pair" in text and "carried across" in text and hm.exists()
    code, text = compare_command(str(f), "main_fragment", stage="vertex", vertex_entry="main_vertex")
    assert code == 2 and "--vertex-entry" in text
    f.write_text(NO_SEMANTIC_INPUT)
    code, text = compare_command(str(f), "main_fragment", vertex_entry="main_vertex")
    assert code == 1 and "cgc's pair is at fault" in text
