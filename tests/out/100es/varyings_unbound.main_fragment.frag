#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
precision highp sampler2D;
#else
precision mediump float;
precision mediump int;
precision mediump sampler2D;
#endif

// Translated from Cg by cg2glsl: fragment program 'main_fragment'

// Varyings without a binding semantic, as RetroArch's compat macros write them:
// `t1` and `scale` get the lowest free TEXCOORDs (member order), the same in
// both stages; the unused `in_vertex VIN` is left out; `prev PASSPREV1` holds a
// sampler, so it is a uniform without the keyword.
struct prev
{
    vec2 video_size;
    vec2 texture_size;
    sampler2D texture_;
};

struct out_vertex
{
    vec4 position;  // : POSITION
    vec2 texCoord;  // : TEXCOORD0
    vec2 t1;
    vec4 Color;  // : COLOR
    float scale;
};

uniform prev PASSPREV1;
uniform sampler2D decal;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1
varying vec4 cg_TexCoord2;  // TEXCOORD2

vec4 main_fragment(out_vertex VOUT)
{
    vec4 a = texture2D(decal, VOUT.texCoord);
    vec4 b = texture2D(PASSPREV1.texture_, VOUT.t1 * PASSPREV1.video_size);
    return mix(a, b, 0.5) * VOUT.scale;
}

void main()
{
    out_vertex VOUT;
    VOUT.texCoord = cg_TexCoord0.xy;
    VOUT.t1 = cg_TexCoord1.xy;
    VOUT.scale = cg_TexCoord2.x;
    vec4 cg_result = main_fragment(VOUT);
    gl_FragColor = cg_result;
}
