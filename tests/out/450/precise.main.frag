#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

// The Cg 3.x `precise` qualifier (also spelled `[precise]`): GLSL `precise` on 4.50, dropped where
// the target has no such qualifier (before GLSL 4.00, OpenGL ES 3.00).

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 main_(vec4 a, vec4 b)
{
    precise vec3 w = a.xyz * b.w + b.xyz * a.w;
    precise float len = dot(w, w);
    return vec4(w / len, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    cg_FragColor = cg_result;
}
