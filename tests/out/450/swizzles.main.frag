#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Swizzles: xyzw and rgba, writes, swizzles on scalars.
vec4 main_(vec4 a, vec4 b)
{
    vec4 c = a.wzyx;
    c.xz = b.yw;  // write two components
    c.rgb = c.bgr * 0.5;  // colour names
    float s = a.x;
    vec3 splat = vec3(s);  // swizzle on a scalar
    vec2 t = vec2(2.0);  // on a literal
    c.w = b.a;
    return vec4(c.rg + t, splat.yz) + c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    cg_FragColor = cg_result;
}
