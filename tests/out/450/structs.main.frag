#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

// struct, typedef, nested structs, struct initializer lists.
struct Material
{
    vec3 Ka;
    vec3 Kd;
    float shininess;
};

struct Layer
{
    vec3 base;
    float weight;
};

uniform Material material;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec3 shade(Material m, float ndotl)
{
    return m.Ka + m.Kd * max(ndotl, 0.0);
}

vec4 main_(vec3 n)
{
    Layer l = Layer(vec3(1.0, 0.5, 0.25), 0.5);
    Material local = material;
    local.shininess *= 2.0;
    vec3 c = shade(local, n.z) * l.weight + l.base;
    return vec4(c, local.shininess);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz);
    cg_FragColor = cg_result;
}
