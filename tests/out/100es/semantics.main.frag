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

uniform sampler2D base;
uniform sampler2D detail;
uniform vec4 scale;
uniform vec4 bias;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_FrontColor;  // COLOR0

// Semantics on uniforms and parameters: TEXUNITn, register(cN), bare CN.
vec4 main_(vec2 uv, vec4 tint)
{
    return texture2D(base, uv) * texture2D(detail, uv * 4.0) * scale + bias + tint;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_FrontColor);
    gl_FragColor = cg_result;
}
