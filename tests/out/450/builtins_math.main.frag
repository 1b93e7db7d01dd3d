#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 2) in vec4 cg_TexCoord2;  // TEXCOORD2
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 cg_fmod(vec4 x, vec4 y)
{
    // Cg's fmod keeps the sign of x; GLSL's mod() takes the sign of y
    return sign(x) * fract(abs(x / y)) * abs(y);
}

// Math built-ins.
vec4 main_(vec4 a, vec4 b, float t)
{
    vec4 r = abs(a) + sign(b) + floor(a) + ceil(b) + fract(a);
    r += floor(a + 0.5) + trunc(b) + cg_fmod(a, b) + cg_fmod(a, vec4(2.0));
    r += pow(abs(a), b) + exp(a) + exp2(b) + log(abs(a)) + log2(abs(b)) + (log2(abs(a)) * 0.30102999566398120);
    r += sqrt(abs(a)) + inversesqrt(abs(b) + 1.0);
    r += min(a, b) + max(a, 0.5) + clamp(a, 0.0, 1.0) + max(b, min(vec4(2.0), a)) + clamp(b, 0.0, 1.0);
    r += mix(a, b, t) + mix(a, b, b) + step(0.5, a) + step(a, b) + smoothstep(0.0, 1.0, a);
    return r;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1, cg_TexCoord2.x);
    cg_FragColor = cg_result;
}
