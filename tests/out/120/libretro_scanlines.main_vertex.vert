#version 120

// Translated from Cg by cg2glsl: vertex program 'main_vertex'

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

struct out_vertex
{
    vec4 position;  // : POSITION
    vec2 tex;  // : TEXCOORD0
    vec2 omega;  // : TEXCOORD1
};

uniform mat4 modelViewProj;
uniform input_ IN;

attribute vec4 position;  // POSITION
attribute vec2 tex;  // TEXCOORD0
varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

out_vertex main_vertex(vec4 position, vec2 tex)
{
    out_vertex OUT;
    OUT.position = position * modelViewProj;
    OUT.tex = tex;
    OUT.omega = vec2(3.1415 * IN.output_size.x * IN.texture_size.x / IN.video_size.x, 2.0 * 3.1415 * IN.texture_size.y);
    return OUT;
}

void main()
{
    out_vertex cg_result = main_vertex(position, tex);
    gl_Position = cg_result.position;
    cg_TexCoord0 = vec4(cg_result.tex, 0.0, 1.0);
    cg_TexCoord1 = vec4(cg_result.omega, 0.0, 1.0);
}
