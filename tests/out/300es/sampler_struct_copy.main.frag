#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

// A local copy of a uniform struct that holds a sampler: GLSL has no such local, and every
// use of the copy names the uniform (cgc reads `_ORIG1._texture` there too)
struct orig
{
    vec2 texture_size;
    sampler2D texture_;
};

uniform orig ORIG;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec3 lookup(orig o, vec2 uv)
{
    return texture(o.texture_, uv * o.texture_size / 64.0).rgb;
}

vec4 main_(vec2 uv)
{
    vec3 c = texture(ORIG.texture_, uv).rgb;
    return vec4(c * 0.5 + lookup(ORIG, uv.yx) * 0.5, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
