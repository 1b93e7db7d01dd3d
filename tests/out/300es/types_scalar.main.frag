#version 300 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform mediump float hScale;
uniform lowp float fBias;
uniform int count;
uniform bool enabled;
uniform float one;
uniform mat2x3 m23;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Scalar, vector and matrix types: float, half, fixed, int, bool; float1 and RxC forms.
vec4 main_(vec2 uv)
{
    mediump vec3 h = vec3(uv, 0.5);
    lowp vec4 f = vec4(0.25, 0.5, 0.75, 1.0);
    ivec2 i2 = ivec2(count, 2);
    bool b = enabled && count > 1;
    float x = one + 1.0;
    vec2 r = vec3(h) * m23;  // float2x3 times float3 -> float2
    float k = b ? float(i2.x) : float(i2.y);
    return vec4(r * hScale + fBias + x, k, 1.0) * f;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
