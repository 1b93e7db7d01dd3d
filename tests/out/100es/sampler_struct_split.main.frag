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

// A local copy of a uniform struct holding samplers, whose other members are then written:
// its samplers name the uniform's, the rest lives in a struct without them (orig_data)
struct lut
{
    sampler2D texture_;
    float gain;
};

struct lut_data
{
    float gain;
};

struct orig
{
    vec2 texture_size;
    sampler2D texture_;
    lut look;
};

struct orig_data
{
    vec2 texture_size;
    lut_data look;
};

uniform orig ORIG;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec4 main_(vec2 uv)
{
    orig_data copy = orig_data(ORIG.texture_size, lut_data(ORIG.look.gain));
    copy.texture_size *= 2.0;
    copy.look.gain += 0.5;
    orig_data other;
    other = copy;
    other.texture_size.x = 64.0;
    copy = orig_data(ORIG.texture_size, lut_data(ORIG.look.gain));  // the uniform's values again
    vec4 a = texture2D(ORIG.texture_, uv * other.texture_size / 64.0) * other.look.gain;
    vec4 b = texture2D(ORIG.look.texture_, uv * copy.texture_size / 64.0);
    return a * 0.5 + b * 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
