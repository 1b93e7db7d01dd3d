#version 300 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform int k;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Integer overloads of abs, min, max, clamp, sign (gp4 profiles and later).
vec4 main_(vec4 a)
{
    int i = abs(k) + min(2, k) + max(k, 1) + clamp(k, 0, 4);
    ivec2 v = abs(ivec2(k, -k)) + min(ivec2(k, 1), ivec2(3, 3)) + sign(ivec2(k, 2));
    return a * float(i) + vec4(v, 0.0, 0.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    cg_FragColor = cg_result;
}
