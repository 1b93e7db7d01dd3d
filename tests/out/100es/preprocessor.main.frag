#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
#else
precision mediump float;
precision mediump int;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

// #pragma, #define (object and function-like, # and ##), #if/#elif/#ifdef, (include).

uniform vec3 tint;

varying vec4 cg_FrontColor;  // COLOR0

float luminance(vec3 c)
{
    return dot(c, vec3(0.299, 0.587, 0.114));
}

vec4 main_(vec3 color)
{
    float myValue = luminance(color) * 1.5;
    float y = (myValue + 1.0) * (myValue + 1.0) * 4.0;
    color *= tint;
    return vec4(color, y);
}

void main()
{
    vec4 cg_result = main_(cg_FrontColor.xyz);
    gl_FragColor = cg_result;
}
