#version 100
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: vertex program 'main_vertex'

// Varyings without a binding semantic, as RetroArch's compat macros write them:
// `t1` and `scale` get the lowest free TEXCOORDs (member order), the same in
// both stages; the unused `in_vertex VIN` is left out; `prev PASSPREV1` holds a
// sampler, so it is a uniform without the keyword.
struct in_vertex
{
    bool dummy;
};

struct out_vertex
{
    vec4 position;  // : POSITION
    vec2 texCoord;  // : TEXCOORD0
    vec2 t1;
    vec4 Color;  // : COLOR
    float scale;
};

uniform mat4 modelViewProj;

attribute vec4 position;  // POSITION
attribute vec2 texCoord;  // TEXCOORD0
attribute vec4 color;  // COLOR
varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1
varying vec4 cg_FrontColor;  // COLOR
varying vec4 cg_TexCoord2;  // TEXCOORD2

out_vertex main_vertex(in_vertex VIN, vec4 position, vec2 texCoord, vec4 color)
{
    out_vertex OUT;
    OUT.position = position * modelViewProj;
    OUT.texCoord = texCoord;
    OUT.t1 = texCoord * 0.5;
    OUT.Color = color;
    OUT.scale = 2.0;
    return OUT;
}

void main()
{
    in_vertex VIN;
    out_vertex cg_result = main_vertex(VIN, position, texCoord, color);
    gl_Position = cg_result.position;
    cg_TexCoord0 = vec4(cg_result.texCoord, 0.0, 1.0);
    cg_TexCoord1 = vec4(cg_result.t1, 0.0, 1.0);
    cg_FrontColor = cg_result.Color;
    cg_TexCoord2 = vec4(cg_result.scale, 0.0, 0.0, 1.0);
}
