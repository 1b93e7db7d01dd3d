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

uniform sampler2D first;
uniform sampler2D second;
uniform float mixing;

varying vec4 cg_TexCoord0;  // TEXCOORD0

// A global sampler that names different samplers on different calls: cgc inlines each call;
// cg2glsl passes it to the helpers that read it (and to those between them and main)
vec4 fetch(vec2 uv, sampler2D src_global)
{
    return texture2D(src_global, uv);
}

vec4 blur(vec2 uv, float dx, sampler2D src_global)
{
    return (fetch(uv - vec2(dx, 0.0), src_global) + fetch(uv + vec2(dx, 0.0), src_global)) * 0.5;
}

vec4 main_(vec2 uv)
{
    vec4 a = blur(uv, 1.0 / 64.0, first);
    if (mixing > 0.5)
    {
        return a * 0.25 + fetch(uv.yx, second) * 0.75;  // an arm that returns ends nothing after it
    }
    return a * 0.5 + blur(uv.yx, 1.0 / 32.0, second) * 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
