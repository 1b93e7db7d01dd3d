#version 320 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: vertex program 'vs'

// A vertex, a geometry and a fragment program in one file, as NVIDIA's gs_* examples hold them.

uniform mat4 modelViewProj;

layout(location = 0) in vec4 position;  // POSITION
layout(location = 2) in vec3 normal;  // NORMAL
layout(location = 8) in vec2 uv;  // TEXCOORD0
layout(location = 1) out vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_TexCoord0;  // TEXCOORD0

void vs(vec4 position, vec3 normal, vec2 uv, out vec4 oPosition, out vec3 oNormal, out vec2 oUV)
{
    oPosition = position * modelViewProj;
    oNormal = normal;
    oUV = uv;
}

void main()
{
    vec4 oPosition;
    vec3 oNormal;
    vec2 oUV;
    vs(position, normal, uv, oPosition, oNormal, oUV);
    gl_Position = oPosition;
    cg_TexCoord1 = vec4(oNormal, 1.0);
    cg_TexCoord0 = vec4(oUV, 0.0, 1.0);
}
