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

// A global sampler set from a uniform in main and read by helpers (crt-lottes style)
struct prev
{
    vec2 texture_size;
    sampler2D texture_;
};

uniform sampler2D s0;
uniform prev PREV;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec2 size_global;

vec3 fetch(vec2 uv, vec2 off)
{
    return texture2D(PREV.texture_, uv + off / size_global).rgb;
}

vec3 blur(vec2 uv)
{
    return (fetch(uv, vec2(-1.0, 0.0)) + fetch(uv, vec2(0.0, 0.0)) + fetch(uv, vec2(1.0, 0.0))) / 3.0;
}

vec4 main_(vec2 uv)
{
    size_global = PREV.texture_size;
    return vec4(blur(uv), 1.0) * 0.5 + texture2D(s0, uv) * 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
