#version 300 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'main'

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Function overloading and prototypes.
float scale(float x)
{
    return x * 2.0;
}

vec3 scale(vec3 v)
{
    return v * 3.0;
}

int scale(int i)
{
    return i * 4;
}

float helper(float a, float b)
{
    return a + b;
}

vec4 main_(vec3 p)
{
    float a = scale(p.x);
    vec3 b = scale(p);
    int c = scale(2);
    return vec4(b, helper(a, float(c)));
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz);
    cg_FragColor = cg_result;
}
