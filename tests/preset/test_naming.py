"""RetroArch's naming profile on small programs: each Cg name RetroArch's drivers bind, and its GLSL name."""
from __future__ import annotations

from cg2glsl.compiler import Source
from cg2glsl.glsl.retroarch import RetroArchNaming

from conftest import needs_glslang

PASS = """
struct input { float2 video_size; float2 texture_size; float2 output_size; float frame_count; float frame_direction; };
struct frame { float2 video_size; float2 texture_size; sampler2D texture; float2 tex_coord; };

float2 ratio(input I) { return I.video_size / I.texture_size; }

void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0, float4 color : COLOR,
                 out float4 oPosition : POSITION, out float2 oTex : TEXCOORD0, out float2 oPrev : TEXCOORD1,
                 out float4 oColor : COLOR, uniform frame PREV2, uniform input IN, uniform float4x4 modelViewProj)
{
    oPosition = mul(modelViewProj, position);
    oTex = tex * ratio(IN);
    oPrev = PREV2.tex_coord;
    oColor = color * IN.frame_direction;
}

float4 main_fragment(float2 tex : TEXCOORD0, float2 prev : TEXCOORD1, uniform sampler2D decal,
                     uniform frame PASS3, uniform frame PASSPREV2, uniform frame FIRST, uniform sampler2D LUT) : COLOR
{
    return tex2D(decal, tex) + tex2D(PASS3.texture, prev * PASS3.video_size / PASS3.texture_size)
         + tex2D(PASSPREV2.texture, tex) + tex2D(FIRST.texture, tex) * FIRST.video_size.x + tex2D(LUT, tex);
}
"""


def stage(entry, kind, luts=()):
    r = Source(PASS, "pass.cg").translate(entry, stage=kind, target="retroarch", naming=RetroArchNaming(luts))
    assert r.ok, [d.message for d in r.diagnostics]
    return r.glsl


def test_vertex_names():
    g = stage("main_vertex", "vertex")
    for line in ("attribute vec4 VertexCoord;", "attribute vec2 TexCoord;", "attribute vec4 Color;",
                 "attribute vec2 Prev2TexCoord;", "uniform mat4 MVPMatrix;", "uniform vec2 InputSize;",
                 "uniform vec2 TextureSize;", "uniform int FrameDirection;",
                 "oPosition = MVPMatrix * position;",              # mul(modelViewProj, v), transposes undone
                 "oTex = tex * ratio(input_(InputSize, TextureSize, OutputSize, float(FrameCount), "
                 "float(FrameDirection)));",                       # IN passed whole: rebuilt from its names
                 "oPrev = Prev2TexCoord;", "oColor = color * float(FrameDirection);"):
        assert line in g, line
    assert "modelViewProj" not in g and "uniform input_ IN" not in g and "PREV2" not in g


def test_fragment_names():
    g = stage("main_fragment", "fragment", luts=("LUT",))
    for line in ("uniform sampler2D Texture;", "uniform sampler2D Pass3Texture;", "uniform vec2 Pass3InputSize;",
                 "uniform vec2 Pass3TextureSize;", "uniform sampler2D PassPrev2Texture;",
                 "uniform sampler2D FIRSTTexture;", "uniform vec2 FIRSTInputSize;", "uniform sampler2D LUT;",
                 "texture2D(Texture, tex)"):
        assert line in g, line
    assert "decal" not in g and "struct frame" not in g


def test_a_lut_is_never_the_pass_input():
    src = PASS.replace("uniform sampler2D decal,", "uniform sampler2D LUT2, uniform sampler2D decal,")
    src = src.replace("tex2D(decal, tex)", "tex2D(decal, tex) + tex2D(LUT2, tex)")
    r = Source(src, "pass.cg").translate("main_fragment", stage="fragment", target="retroarch",
                                         naming=RetroArchNaming(("LUT", "LUT2")))
    assert r.ok
    assert "uniform sampler2D LUT2;" in r.glsl and "texture2D(Texture, tex)" in r.glsl


@needs_glslang
def test_the_pass_file_compiles_everywhere(tmp_path):
    from cg2glsl.preset import translate_pass, validate_pass_files
    (tmp_path / "pass.cg").write_text(PASS)
    p = translate_pass(str(tmp_path / "pass.cg"), aliases=("FIRST",), luts=("LUT",))
    validate_pass_files([p])
    assert p.ok, [d.message for d in p.diagnostics]


# a frame struct handed whole to helpers: GLSL builds no local struct holding a sampler, so the helpers take
# the members they read as parameters; a member RetroArch has no name for becomes a uniform of its own
WHOLE = """
struct input { float2 video_size; float2 texture_size; float2 output_size; float frame_count;
               float frame_rotation; sampler2D texture; float4 vertex_coord; };
float4 blur(input I, float2 uv) { return tex2D(I.texture, uv + 1.0 / I.texture_size); }
float4 twice(input I, float2 uv) { float2 I_texture = uv; return blur(I, I_texture) + blur(I, uv * 0.5); }
float rot(input I) { return I.frame_rotation; }

void main_vertex(float2 tex : TEXCOORD0, out float4 oPosition : POSITION, out float2 oTex : TEXCOORD0,
                 uniform input IN, uniform float4x4 modelViewProj)
{
    oPosition = mul(modelViewProj, IN.vertex_coord);
    oTex = tex;
}

float4 main_fragment(float2 uv : TEXCOORD0, uniform input IN, uniform input ORIG) : COLOR
{
    return twice(IN, uv) + blur(ORIG, uv) * IN.frame_count + rot(IN);
}
"""


def test_a_struct_with_a_sampler_handed_whole_is_split_into_parameters():
    r = Source(WHOLE, "whole.cg").translate("main_fragment", stage="fragment", target="retroarch",
                                           naming=RetroArchNaming())
    assert r.ok, [d.message for d in r.diagnostics]
    g = r.glsl
    for line in ("vec4 blur(vec2 I_texture_size, sampler2D I_texture, vec2 uv)",
                 "vec4 twice(vec2 I_texture_size, sampler2D I_texture_1, vec2 uv)",     # a local took the name
                 "return blur(I_texture_size, I_texture_1, I_texture) + blur(I_texture_size, I_texture_1, uv * 0.5);",
                 "float rot(float I_frame_rotation)",
                 "return twice(TextureSize, Texture, uv) + blur(OrigTextureSize, OrigTexture, uv) * float(FrameCount)"
                 " + rot(IN_frame_rotation);",
                 "uniform float IN_frame_rotation;"):
        assert line in g, line
    assert "struct input" not in g and "uniform input_" not in g
    assert any("IN.frame_rotation" in d.message and "IN_frame_rotation" in d.message for d in r.diagnostics)


def test_in_vertex_coord_is_the_vertex_attribute():
    r = Source(WHOLE, "whole.cg").translate("main_vertex", stage="vertex", target="retroarch",
                                           naming=RetroArchNaming())
    assert r.ok, [d.message for d in r.diagnostics]
    assert "attribute vec4 VertexCoord;" in r.glsl and "oPosition = MVPMatrix * VertexCoord;" in r.glsl
    assert "IN_vertex_coord" not in r.glsl


@needs_glslang
def test_the_split_pass_compiles_everywhere(tmp_path):
    from cg2glsl.preset import translate_pass, validate_pass_files
    (tmp_path / "whole.cg").write_text(WHOLE)
    p = translate_pass(str(tmp_path / "whole.cg"))
    validate_pass_files([p])
    assert p.ok, [d.message for d in p.diagnostics]


SHARED = """
struct input { float2 video_size; float2 texture_size; float frame_count; };
void main_vertex(float4 p : POSITION, float2 t : TEXCOORD0, uniform input IN, uniform float4x4 modelViewProj,
                 out float4 oP : POSITION, out float2 oT : TEXCOORD0)
{ oP = mul(modelViewProj, p); oT = t * IN.video_size / IN.texture_size + IN.frame_count; }
float4 main_fragment(float2 t : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0, uniform input IN) : COLOR
{ return tex2D(s0, t * IN.video_size) * fmod(IN.frame_count, 2.0); }
"""


@needs_glslang
def test_uniforms_of_both_stages_share_one_precision(tmp_path):
    """ES links require a uniform's precision to match in both stages (vertex defaults to highp, fragment to
    what the pass sets): the shared ones take COMPAT_PRECISION in both, the vertex-only MVPMatrix keeps highp."""
    from cg2glsl.preset import translate_pass, validate_pass_files
    from cg2glsl.preset.convert import compile_units
    from cg2glsl.tools import glslang
    (tmp_path / "shared.cg").write_text(SHARED)
    p = translate_pass(str(tmp_path / "shared.cg"))
    vs, fs = p.text.split("#elif defined(FRAGMENT)")
    for stage in (vs, fs):
        assert "uniform COMPAT_PRECISION vec2 InputSize;" in stage and "uniform COMPAT_PRECISION int FrameCount;" in stage
    assert "uniform mat4 MVPMatrix;" in vs and "uniform vec2 TextureSize;" in vs        # vertex only: as declared
    validate_pass_files([p])
    assert p.ok, [d.message for d in p.diagnostics]
    # without the qualifiers the ES 1.00 program does not link: what the check above guards against
    bare = {st: t.replace("uniform COMPAT_PRECISION ", "uniform ") for st, t, _o, h in compile_units(p)
            if h == "#version 100"}
    assert not glslang.link(bare["vertex"], bare["fragment"]).ok
