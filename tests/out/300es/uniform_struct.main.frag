#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

// Uniform struct parameters, a struct with a sampler member, arrays of structs.
struct Surface
{
    sampler2D albedo;
    vec4 tint;
};

struct Light
{
    vec3 direction;
    vec3 color;
};

uniform Surface surface;
uniform Light lights[2];

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 main_(vec2 uv, vec3 n)
{
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 2; i++)
    {
        sum += lights[i].color * clamp(dot(n, lights[i].direction), 0.0, 1.0);
    }
    return texture(surface.albedo, uv) * surface.tint * vec4(sum, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
