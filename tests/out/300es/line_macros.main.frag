#version 300 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'main'

// __LINE__ is the line it is written on (inside a macro: the line of the use),
// __FILE__ the file's name as a string (here only where a string may go: an annotation).

uniform vec4 tint;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 main_(vec2 uv)
{
    float here = 8.0;
    float used = 9.0 * 0.01;
    return vec4(uv * here * 0.05, used, 1.0) * tint;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
