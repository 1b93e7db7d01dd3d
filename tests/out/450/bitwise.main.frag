#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform int mask;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Integer bitwise operators and shifts (GLSL 1.30 and later).
vec4 main_(vec4 a)
{
    int i = int(a.x);
    int bits = (i & mask) | (i ^ 3) | ~i | i << 2 | i >> 1;
    bits &= 0xff;
    bits |= 1;
    bits ^= 2;
    bits <<= 1;
    bits >>= 1;
    ivec2 v = ivec2(bits, i) & ivec2(1, 2);
    return vec4(bits, v, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    cg_FragColor = cg_result;
}
