#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Derivatives (fragment only).
vec4 main_(vec2 uv, float h)
{
    vec2 dx = dFdx(uv);
    vec2 dy = dFdy(uv);
    float w = fwidth(h);
    return vec4(dx, dy) * w;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.x);
    cg_FragColor = cg_result;
}
