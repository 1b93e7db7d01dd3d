#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

void cg_sincos(float a, out float s, out float c)
{
    s = sin(a);
    c = cos(a);
}

void cg_sincos(vec3 a, out vec3 s, out vec3 c)
{
    s = sin(a);
    c = cos(a);
}

// Trigonometric built-ins.
vec4 main_(vec4 a, vec4 b)
{
    vec4 r = sin(a) + cos(a) + tan(a);
    r += asin(clamp(a, 0.0, 1.0)) + acos(clamp(b, 0.0, 1.0)) + atan(a) + atan(a, b);
    r += sinh(a) + cosh(a) + tanh(b);
    float s;
    float c;
    cg_sincos(a.x, s, c);
    vec3 s3;
    vec3 c3;
    cg_sincos(b.xyz, s3, c3);
    r += degrees(a) + radians(b);
    return r + vec4(s3 * s, c) + c3.x;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    cg_FragColor = cg_result;
}
