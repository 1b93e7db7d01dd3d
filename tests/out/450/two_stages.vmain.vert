#version 450 core

// Translated from Cg by cg2glsl: vertex program 'vmain'

// A vertex and a fragment program in one file; the varyings link by semantic.
struct V2F
{
    vec4 position;  // : POSITION
    vec2 uv;  // : TEXCOORD0
    vec3 normal;  // : TEXCOORD1
};

uniform mat4 modelViewProj;

layout(location = 0) in vec4 position;  // POSITION
layout(location = 2) in vec3 normal;  // NORMAL
layout(location = 8) in vec2 uv;  // TEXCOORD0
layout(location = 0) out vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) out vec4 cg_TexCoord1;  // TEXCOORD1

V2F vmain(vec4 position, vec3 normal, vec2 uv)
{
    V2F o;
    o.position = position * modelViewProj;
    o.uv = uv;
    o.normal = normal;
    return o;
}

void main()
{
    V2F cg_result = vmain(position, normal, uv);
    gl_Position = cg_result.position;
    cg_TexCoord0 = vec4(cg_result.uv, 0.0, 1.0);
    cg_TexCoord1 = vec4(cg_result.normal, 1.0);
}
