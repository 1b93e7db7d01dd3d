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

// Translated from Cg by cg2glsl: fragment program 'fmain'

// A vertex and a fragment program in one file; the varyings link by semantic.
struct V2F
{
    vec4 position;  // : POSITION
    vec2 uv;  // : TEXCOORD0
    vec3 normal;  // : TEXCOORD1
};

uniform sampler2D albedo;
uniform vec3 lightDir;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// The fragment program reads the same struct; its POSITION member is not read.
vec4 fmain(V2F i)
{
    float d = clamp(dot(normalize(i.normal), lightDir), 0.0, 1.0);
    return texture2D(albedo, i.uv) * d;
}

void main()
{
    V2F i;
    i.uv = cg_TexCoord0.xy;
    i.normal = cg_TexCoord1.xyz;
    vec4 cg_result = fmain(i);
    gl_FragColor = cg_result;
}
