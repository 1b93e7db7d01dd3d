#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

// Fragment program with COLOR0, COLOR1 and DEPTH outputs, WPOS and FACE inputs.
struct FragOut
{
    vec4 color0;  // : COLOR0
    vec4 color1;  // : COLOR1
    float depth;  // : DEPTH
};

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR0
layout(location = 1) out vec4 cg_FragData1;  // COLOR1

FragOut main_(vec4 wpos, float face, vec2 uv)
{
    FragOut o;
    float side = face > 0.0 ? 1.0 : 0.5;
    o.color0 = vec4(uv, 0.0, 1.0) * side;
    o.color1 = vec4(fract(wpos.xy / 8.0), 0.0, 1.0);
    o.depth = wpos.z * 0.5;
    return o;
}

void main()
{
    FragOut cg_result = main_(gl_FragCoord, (gl_FrontFacing ? 1.0 : -1.0), cg_TexCoord0.xy);
    cg_FragColor = cg_result.color0;
    cg_FragData1 = cg_result.color1;
    gl_FragDepth = cg_result.depth;
}
