#version 450 core

// Translated from Cg by cg2glsl: tess_eval program 'tes'

// A triangle-patch pipeline: vertex, tessellation control (gp5tcp), evaluation (gp5tep), fragment.

uniform mat4 modelViewProj;
uniform float bulge;

layout(triangles, fractional_odd_spacing, ccw) in;
layout(location = 0) in vec4 cg_TexCoord0In[];  // TEXCOORD0
layout(location = 0) out vec4 cg_TexCoord0;  // TEXCOORD0

void tes(vec3 uvw, vec3 position[3], vec3 normal[3], out vec4 oPosition, out vec3 oNormal)
{
    precise vec3 p = uvw.x * position[0] + uvw.y * position[1] + uvw.z * position[2];
    vec3 n = normalize(uvw.x * normal[0] + uvw.y * normal[1] + uvw.z * normal[2]);
    precise vec3 q = p + bulge * uvw.x * uvw.y * uvw.z * n;
    oPosition = vec4(q, 1.0) * modelViewProj;
    oNormal = n;
}

void main()
{
    vec3 position[3];
    for (int i = 0; i < 3; ++i)
        position[i] = gl_in[i].gl_Position.xyz;
    vec3 normal[3];
    for (int i = 0; i < 3; ++i)
        normal[i] = cg_TexCoord0In[i].xyz;
    vec4 oPosition;
    vec3 oNormal;
    tes(gl_TessCoord, position, normal, oPosition, oNormal);
    gl_Position = oPosition;
    cg_TexCoord0 = vec4(oNormal, 1.0);
}
