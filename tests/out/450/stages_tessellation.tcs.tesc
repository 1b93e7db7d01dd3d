#version 450 core

// Translated from Cg by cg2glsl: tess_control program 'tcs'

// A triangle-patch pipeline: vertex, tessellation control (gp5tcp), evaluation (gp5tep), fragment.

uniform float detail;

layout(vertices = 3) out;
layout(location = 0) in vec4 cg_TexCoord0In[];  // TEXCOORD0
layout(location = 0) out vec4 cg_TexCoord0[];  // TEXCOORD0

int cg_imod(int a, int b)
{
    // C's remainder (sign of a): GLSL's '%' is undefined for negative operands
    return a - b * (a / b);
}

void tcs(int id, vec3 position[3], vec3 normal[3], out vec3 oPosition, out vec3 oNormal, out float oEdge[3], out float oInner[2])
{
    oPosition = position[id];
    oNormal = normal[id];
    // per patch: every invocation writes the same levels
    for (int e = 0; e < 3; e++)
    {
        oEdge[e] = detail * distance(position[cg_imod(e + 1, 3)], position[cg_imod(e + 2, 3)]);
    }
    oInner[0] = max(oEdge[0], max(oEdge[1], oEdge[2]));
}

void main()
{
    vec3 position[3];
    for (int i = 0; i < 3; ++i)
        position[i] = gl_in[i].gl_Position.xyz;
    vec3 normal[3];
    for (int i = 0; i < 3; ++i)
        normal[i] = cg_TexCoord0In[i].xyz;
    vec3 oPosition;
    vec3 oNormal;
    float oEdge[3];
    float oInner[2];
    tcs(gl_InvocationID, position, normal, oPosition, oNormal, oEdge, oInner);
    gl_out[gl_InvocationID].gl_Position = vec4(oPosition, 1.0);
    cg_TexCoord0[gl_InvocationID] = vec4(oNormal, 1.0);
    gl_TessLevelOuter[0] = oEdge[0];
    gl_TessLevelOuter[1] = oEdge[1];
    gl_TessLevelOuter[2] = oEdge[2];
    gl_TessLevelInner[0] = oInner[0];
    gl_TessLevelInner[1] = oInner[1];
}
