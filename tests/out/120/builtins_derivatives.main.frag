#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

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
    gl_FragColor = cg_result;
}
