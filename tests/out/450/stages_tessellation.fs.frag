#version 450 core

// Translated from Cg by cg2glsl: fragment program 'fs'

// A triangle-patch pipeline: vertex, tessellation control (gp5tcp), evaluation (gp5tep), fragment.

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 fs(vec3 normal)
{
    return vec4(normalize(normal) * 0.5 + 0.5, 1.0);
}

void main()
{
    vec4 cg_result = fs(cg_TexCoord0.xyz);
    cg_FragColor = cg_result;
}
