#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform mat4 M;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Casts between scalar, vector and matrix types; truncation and promotion.
vec4 main_(vec4 v, vec2 uv)
{
    int i = int(v.x);
    float f = float(i);
    vec3 t = v.xyz;  // truncation
    vec4 p = vec4(f);  // promotion
    mat3 R = mat3(M);  // upper-left 3x3
    bool b = bool(i);
    vec2 h = uv;
    return vec4(t * R + v.xyz, float(b)) + p + vec4(h, 0.0, 0.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xy);
    cg_FragColor = cg_result;
}
