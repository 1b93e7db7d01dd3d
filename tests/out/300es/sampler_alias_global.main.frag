#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

// A global sampler set from a uniform in main and read by helpers (crt-lottes style)
struct prev
{
    vec2 texture_size;
    sampler2D texture_;
};

uniform sampler2D s0;
uniform prev PREV;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec2 size_global;

vec3 fetch(vec2 uv, vec2 off)
{
    return texture(PREV.texture_, uv + off / size_global).rgb;
}

vec3 blur(vec2 uv)
{
    return (fetch(uv, vec2(-1.0, 0.0)) + fetch(uv, vec2(0.0, 0.0)) + fetch(uv, vec2(1.0, 0.0))) / 3.0;
}

vec4 main_(vec2 uv)
{
    size_global = PREV.texture_size;
    return vec4(blur(uv), 1.0) * 0.5 + texture(s0, uv) * 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
