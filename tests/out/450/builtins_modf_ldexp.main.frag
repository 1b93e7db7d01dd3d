#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// modf (an out parameter) and ldexp.
vec4 main_(vec4 a)
{
    float ip;
    float fp = modf(a.y, ip);
    vec2 ip2;
    vec2 fp2 = modf(a.zw, ip2);
    float back = (a.x * exp2(trunc(a.w)));
    return vec4(a.xyz + back, fp + ip) + vec4(fp2, ip2);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    cg_FragColor = cg_result;
}
