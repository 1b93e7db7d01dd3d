#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

bvec2 cg_isfinite(vec2 x)
{
    return bvec2(vec2(equal(x, x)) * max(vec2(equal(x, vec2(0.0))), vec2(notEqual(x * 2.0, x))));
}

// any, all, isnan, isinf, isfinite.
vec4 main_(vec4 a, float x)
{
    bvec4 gt = greaterThan(a, vec4(0.5));
    float r = 0.0;
    if (any(gt))
    {
        r += 1.0;
    }
    if (all(bvec4(a)))  // all components non-zero
    {
        r += 2.0;
    }
    if (any(isnan(a)))
    {
        r += 4.0;
    }
    if (isinf(x))
    {
        r += 8.0;
    }
    if (all(cg_isfinite(a.xy)))
    {
        r += 16.0;
    }
    if (x != 0.0)  // scalar: x != 0
    {
        r += 32.0;
    }
    return vec4(r, 0.0, 0.0, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.x);
    cg_FragColor = cg_result;
}
