#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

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

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
in vec4 cg_TexCoord2;  // TEXCOORD2
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 main_fragment(out_vertex VOUT)
{
    vec4 a = texture(decal, VOUT.texCoord);
    vec4 b = texture(PASSPREV1.texture_, VOUT.t1 * PASSPREV1.video_size);
    return mix(a, b, 0.5) * VOUT.scale;
}

void main()
{
    out_vertex VOUT;
    VOUT.texCoord = cg_TexCoord0.xy;
    VOUT.t1 = cg_TexCoord1.xy;
    VOUT.scale = cg_TexCoord2.x;
    vec4 cg_result = main_fragment(VOUT);
    cg_FragColor = cg_result;
}
