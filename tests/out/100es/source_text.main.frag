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

/*
 * Soft glow (c) 2014 Rene Muller -- "free" to use.
 * Tab and suss: 1 1/2 x gain <= 2 deg
 */

uniform sampler2D tex;

varying vec4 cg_TexCoord0;  // TEXCOORD0

// Zurich blend (alpha = 0.5)
vec4 main_(vec2 uv)
{
    vec4 c = texture2D(tex, uv);  // naive sample -> colour
    return c * 0.5;  // 1/2
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
