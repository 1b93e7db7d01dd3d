#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D base;
uniform sampler2D detail;
uniform vec4 scale;
uniform vec4 bias;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_FrontColor;  // COLOR0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Semantics on uniforms and parameters: TEXUNITn, register(cN), bare CN.
vec4 main_(vec2 uv, vec4 tint)
{
    return texture(base, uv) * texture(detail, uv * 4.0) * scale + bias + tint;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_FrontColor);
    cg_FragColor = cg_result;
}
