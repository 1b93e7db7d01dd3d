#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform vec3 tint;

layout(location = 24) in vec4 cg_FrontColor;  // COLOR0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Qualifiers: const, static, uniform, in, out, inout.
float gain = 2.0;
const float kHalf = 0.5;

void accumulate(vec3 value, inout vec3 total, out float count)
{
    total += value * gain;
    count = 1.0;
}

float main_(vec3 color, out vec4 result)
{
    const vec3 zero = vec3(0.0, 0.0, 0.0);
    vec3 total = zero;
    float n;
    accumulate(color * tint, total, n);
    result = vec4(total * kHalf, n);
    return kHalf;
}

void main()
{
    vec4 result;
    float cg_result = main_(cg_FrontColor.xyz, result);
    cg_FragColor = result;
    gl_FragDepth = cg_result;
}
