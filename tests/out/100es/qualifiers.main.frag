#version 100
#extension GL_EXT_frag_depth : require
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
#else
precision mediump float;
precision mediump int;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

uniform vec3 tint;

varying vec4 cg_FrontColor;  // COLOR0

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
    gl_FragColor = result;
    gl_FragDepthEXT = cg_result;
}
