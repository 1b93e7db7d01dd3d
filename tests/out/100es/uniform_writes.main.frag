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

uniform vec4 tint;
vec4 tint_copy;  // the program's own copy: it writes 'tint'
uniform sampler2D decal;
uniform float gain;
float gain_copy;  // the program's own copy: it writes 'gain'

varying vec4 cg_TexCoord0;  // TEXCOORD0

// Cg lets a program write its uniforms (it works on its own copy): the
// uniform keeps its name for the host, the code works on a copy.
float twice;

vec4 main_(vec2 uv)
{
    gain_copy = gain_copy + 0.5;
    tint_copy.a = 1.0;
    return texture2D(decal, uv) * tint_copy * gain_copy + twice;
}

void main()
{
    tint_copy = tint;
    gain_copy = gain;
    twice = gain_copy * 2.0;
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
