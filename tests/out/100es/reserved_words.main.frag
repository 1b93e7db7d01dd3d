#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
precision highp sampler2D;
#else
precision mediump float;
precision mediump int;
precision mediump sampler2D;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D output_;
uniform float filter_;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_FrontColor;  // COLOR0

// GLSL reserved words used as Cg identifiers are renamed.
float mix_(float a, float b)
{
    return a * 0.75 + b * 0.25;
}

vec4 sample_(vec2 uv)
{
    return texture2D(output_, uv);
}

vec4 texture_(vec4 c)
{
    return c * 0.5;
}

vec4 main_(vec2 input_, vec4 smooth_)
{
    vec4 result = sample_(input_) * filter_;
    float flat_ = mix_(result.x, smooth_.y);
    vec4 common_ = mix(result, smooth_, flat_);
    vec4 filter2 = texture_(common_);
    return filter2;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_FrontColor);
    gl_FragColor = cg_result;
}
