#version 110

// Translated from Cg by cg2glsl: fragment program 'main_fragment'

// libretro-style shader: `struct input` (a GLSL reserved word), `sampler2D texture` members,
// one vertex-output struct reused as the fragment input (its POSITION unread), #pragma parameter.

#pragma parameter SCANLINE_BASE "Scanline Base" 0.5 0.0 1.0 0.05

struct input_
{
    vec2 video_size;
    vec2 texture_size;
    vec2 output_size;
    float frame_count;
    sampler2D texture_;  // : TEXUNIT0
};

struct prev
{
    vec2 texture_size;
    sampler2D texture_;
};

struct out_vertex
{
    vec4 position;  // : POSITION
    vec2 tex;  // : TEXCOORD0
    vec2 omega;  // : TEXCOORD1
};

uniform input_ IN;
uniform prev PREV;
uniform sampler2D s0;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

vec4 main_fragment(out_vertex VOUT)
{
    vec2 sine_comp = vec2(0.05, 0.15);
    vec3 res = texture2D(s0, VOUT.tex).xyz;
    vec3 scanline = res * (0.5 + dot(sine_comp * sin(VOUT.tex * VOUT.omega), vec2(1.0, 1.0)));
    return vec4(clamp(scanline + texture2D(PREV.texture_, VOUT.tex).rgb * 0.1, 0.0, 1.0), 1.0);
}

void main()
{
    out_vertex VOUT;
    VOUT.tex = cg_TexCoord0.xy;
    VOUT.omega = cg_TexCoord1.xy;
    vec4 cg_result = main_fragment(VOUT);
    gl_FragColor = cg_result;
}
