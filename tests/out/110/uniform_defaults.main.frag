#version 110

// Translated from Cg by cg2glsl: fragment program 'main'

// A global with an initializer is a uniform with a default (Cg). Where GLSL has no
// uniform initializers (110, ES), --uniform-defaults const (the default) makes it a
// constant, or a global the program may write; entry parameters and #pragma parameters
// stay uniforms, since a host sets those.

#pragma parameter STRENGTH "Strength" 0.5 0.0 1.0 0.05

uniform float k;
uniform float STRENGTH;

varying vec4 cg_TexCoord0;  // TEXCOORD0

const mat3 tone = mat3(0.9, 0.1, 0.0, 0.0, 1.0, 0.0, 0.1, 0.0, 0.9);
const vec4 tint = vec4(1.0, 0.5, 0.25, 1.0);
float gain = 2.0;
vec2 offsets[2];
vec2 weights[2];

vec4 main_(vec2 uv)
{
    gain += k;
    vec2 w = weights[0] * offsets[0] + weights[1] * offsets[1];
    return vec4(vec3(uv * w, 1.0) * tone, 1.0) * tint * gain * STRENGTH;
}

void main()
{
    offsets[0] = vec2(1.0, 0.0);
    offsets[1] = vec2(0.0, 1.0);
    weights[0] = vec2(0.25, 0.75);
    weights[1] = vec2(0.5, 0.5);
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
