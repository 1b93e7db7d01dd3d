#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

float cg_frexpi(float x, out int e)
{
    // cgc's frexp: e = floor(log2(|x|)) + 1 (0 for x == 0), mantissa x / 2^e
    float ef = float(x != 0.0) * (floor(log2(max(abs(x), float(1.0e-37)))) + 1.0);
    e = int(ef);
    return x / exp2(ef);
}

vec3 cg_frexpi(vec3 x, out ivec3 e)
{
    // cgc's frexp: e = floor(log2(|x|)) + 1 (0 for x == 0), mantissa x / 2^e
    vec3 ef = vec3(notEqual(x, vec3(0.0))) * (floor(log2(max(abs(x), vec3(1.0e-37)))) + 1.0);
    e = ivec3(ef);
    return x / exp2(ef);
}

// frexp with cgc's int exponent, and ldexp back.
vec4 main_(vec4 a)
{
    int e;
    float m = cg_frexpi(a.x, e);
    ivec3 e3;
    vec3 m3 = cg_frexpi(a.xyz, e3);
    return vec4(m3 * vec3(e3), (m * exp2(float(e))));
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    cg_FragColor = cg_result;
}
