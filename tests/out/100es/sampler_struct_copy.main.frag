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

// A local copy of a uniform struct that holds a sampler: GLSL has no such local, and every
// use of the copy names the uniform (cgc reads `_ORIG1._texture` there too)
struct orig
{
    vec2 texture_size;
    sampler2D texture_;
};

uniform orig ORIG;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec3 lookup(orig o, vec2 uv)
{
    return texture2D(o.texture_, uv * o.texture_size / 64.0).rgb;
}

vec4 main_(vec2 uv)
{
    vec3 c = texture2D(ORIG.texture_, uv).rgb;
    return vec4(c * 0.5 + lookup(ORIG, uv.yx) * 0.5, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
