#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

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

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// The fragment program reads the same struct; its POSITION member is not read.
vec4 fmain(V2F i)
{
    float d = clamp(dot(normalize(i.normal), lightDir), 0.0, 1.0);
    return texture(albedo, i.uv) * d;
}

void main()
{
    V2F i;
    i.uv = cg_TexCoord0.xy;
    i.normal = cg_TexCoord1.xyz;
    vec4 cg_result = fmain(i);
    cg_FragColor = cg_result;
}
