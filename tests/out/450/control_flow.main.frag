#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform int steps;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// if/else, for, while, do-while, break, continue, return, discard.
float march(float start)
{
    float t = start;
    for (int i = 0; i < 16; i++)
    {
        if (i >= steps)
        {
            break;
        }
        if (t < 0.0)
        {
            t = -t;
            continue;
        }
        t *= 0.5;
    }
    int n = 0;
    while (t < 1.0)
    {
        t *= 2.0;
        n++;
    }
    do
    {
        t -= 0.25;
    }
    while (t > 0.0);
    return t + float(n);
}

vec4 main_(vec2 uv)
{
    if (uv.x < 0.0)
    {
        discard;
    }
    else if (uv.y < 0.0)
    {
        return vec4(1.0, 0.0, 0.0, 1.0);
    }
    float m = march(uv.x);
    return vec4(m, m, m, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
