#version 110

// Translated from Cg by cg2glsl: fragment program 'fs'

// A vertex, a geometry and a fragment program in one file, as NVIDIA's gs_* examples hold them.

varying vec4 cg_TexCoord1;  // TEXCOORD1
varying vec4 cg_TexCoord2;  // TEXCOORD2

vec4 fs(vec3 normal, vec2 uv, float edge)
{
    return vec4(normalize(normal) * 0.5 + 0.5, edge / 3.0);
}

void main()
{
    vec4 cg_result = fs(cg_TexCoord1.xyz, vec2(0.0), cg_TexCoord2.x);
    gl_FragColor = cg_result;
}
