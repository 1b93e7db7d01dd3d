#version 110

// Translated from Cg by cg2glsl: fragment program 'main'

// --uniform-defaults uniform: every uniform stays one; where GLSL has no uniform
// initializers (110, ES) the default is dropped with a warning and given in --reflect.

#pragma parameter STRENGTH "Strength" 0.5 0.0 1.0 0.05

uniform float k;
uniform float STRENGTH;
uniform mat3 tone;
uniform vec4 tint;
uniform float gain;
float gain_copy;  // the program's own copy: it writes 'gain'
uniform vec2 weights[2];

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec2 offsets[2];

vec4 main_(vec2 uv)
{
    gain_copy += k;
    vec2 w = weights[0] * offsets[0] + weights[1] * offsets[1];
    return vec4(vec3(uv * w, 1.0) * tone, 1.0) * tint * gain_copy * STRENGTH;
}

void main()
{
    gain_copy = gain;
    offsets[0] = vec2(1.0, 0.0);
    offsets[1] = vec2(0.0, 1.0);
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
