#version 320 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: vertex program 'vs'

// A triangle-patch pipeline: vertex, tessellation control (gp5tcp), evaluation (gp5tep), fragment.

layout(location = 0) in vec3 position;  // POSITION
layout(location = 2) in vec3 normal;  // NORMAL
layout(location = 0) out vec4 cg_TexCoord0;  // TEXCOORD0

void vs(vec3 position, vec3 normal, out vec3 oPosition, out vec3 oNormal)
{
    oPosition = position;
    oNormal = normal;
}

void main()
{
    vec3 oPosition;
    vec3 oNormal;
    vs(position, normal, oPosition, oNormal);
    gl_Position = vec4(oPosition, 1.0);
    cg_TexCoord0 = vec4(oNormal, 1.0);
}
