#version 320 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'fs'

// A vertex, a geometry and a fragment program in one file, as NVIDIA's gs_* examples hold them.

layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 2) in vec4 cg_TexCoord2;  // TEXCOORD2
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 fs(vec3 normal, vec2 uv, float edge)
{
    return vec4(normalize(normal) * 0.5 + 0.5, edge / 3.0);
}

void main()
{
    vec4 cg_result = fs(cg_TexCoord1.xyz, vec2(0.0), cg_TexCoord2.x);
    cg_FragColor = cg_result;
}
