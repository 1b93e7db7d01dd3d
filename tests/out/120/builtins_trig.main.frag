#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

vec4 cg_cosh(vec4 x)
{
    return (exp(x) + exp(-x)) * 0.5;
}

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

vec4 cg_sinh(vec4 x)
{
    return (exp(x) - exp(-x)) * 0.5;
}

vec4 cg_tanh(vec4 x)
{
    vec4 e = exp(2.0 * x);
    return (e - 1.0) / (e + 1.0);
}

// Trigonometric built-ins.
vec4 main_(vec4 a, vec4 b)
{
    vec4 r = sin(a) + cos(a) + tan(a);
    r += asin(clamp(a, 0.0, 1.0)) + acos(clamp(b, 0.0, 1.0)) + atan(a) + atan(a, b);
    r += cg_sinh(a) + cg_cosh(a) + cg_tanh(b);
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
    gl_FragColor = cg_result;
}
