#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

varying vec4 cg_TexCoord0;  // TEXCOORD0

float cg_modf(float x, out float ip)
{
    ip = sign(x) * floor(abs(x));
    return x - ip;
}

vec2 cg_modf(vec2 x, out vec2 ip)
{
    ip = sign(x) * floor(abs(x));
    return x - ip;
}

float cg_trunc(float x)
{
    return sign(x) * floor(abs(x));
}

// modf (an out parameter) and ldexp.
vec4 main_(vec4 a)
{
    float ip;
    float fp = cg_modf(a.y, ip);
    vec2 ip2;
    vec2 fp2 = cg_modf(a.zw, ip2);
    float back = (a.x * exp2(cg_trunc(a.w)));
    return vec4(a.xyz + back, fp + ip) + vec4(fp2, ip2);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    gl_FragColor = cg_result;
}
