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

uniform sampler2D mask;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// clip() discards when any component is negative.
vec4 main_(vec2 uv, vec3 planes)
{
    vec4 c = texture2D(mask, uv);
    if (c.a - 0.5 < 0.0)
    {
        discard;
    }
    if (any(lessThan(planes, vec3(0.0))))
    {
        discard;
    }
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
