#version 330 core

// Translated from Cg by cg2glsl: fragment program 'main'

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_FrontColor;  // COLOR0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// GLSL spellings that cgc accepts in Cg, with cgc's meaning: vecN, ivecN, bvecN and matN are
// the Cg types of that shape (mat2(k) fills every element, as float2x2(k) does; matNxM is in
// tests/compare/test_glsl_spellings.py); fract, mod, mix, atan(y, x), inversesqrt and dFdx are
// frac, GLSL's mod, lerp, atan2, rsqrt and ddx; lessThan() & co compare per component.
vec4 main_(vec2 uv, vec4 col)
{
    vec2 p = uv * 4.0 - 2.0;
    vec3 c = vec3(fract(p * 1.5), mod(p.x * 3.0, -1.25));  // mod takes the sign of y
    ivec2 cell = ivec2(floor(p));
    bvec2 left = lessThan(p, vec2(0.0, 0.5));
    mat2 spin = mat2(0.8, -0.6, 0.6, 0.8);
    mat2 fill = mat2(vec2(0.25), vec2(0.25));  // every element 0.25
    mat3 turn = mat3(c, c.zxy, vec3(0.5, 0.25, 1.0));  // rows, as float3x3(...)
    vec3 w = turn * vec3(0.5, 0.25, 0.125) + turn[2];
    vec2 r = p * spin + p * fill;
    float a = atan(p.y, p.x) / 6.2832 + 0.5;
    float k = inversesqrt(dot(p, p) + 1.0);
    vec4 m = mix(col, vec4(c, 1.0), a);
    vec4 n = mix(m, vec4(w, k), vec4(0.25, 0.5, 0.75, 1.0));
    float edge = abs(dFdx(p.x)) + abs(dFdy(p.y));
    float sel = any(left) ? 0.25 : 0.0;
    return n * 0.5 + vec4(fract(r), float(cell.x + cell.y) * 0.1, sel + edge);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_FrontColor);
    cg_FragColor = cg_result;
}
