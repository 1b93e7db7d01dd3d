#version 450 core

// Translated from Cg by cg2glsl: vertex program 'main'

// Structs as uniforms, an array of structs, out parameters, a loop.
struct Light
{
    vec3 position;
    vec3 color;
};

uniform mat4 modelViewProj;
uniform Light lights[2];

layout(location = 0) in vec4 position;  // POSITION
layout(location = 2) in vec3 normal;  // NORMAL
layout(location = 24) out vec4 cg_FrontColor;  // COLOR

void lightContribution(Light light, vec3 P, vec3 N, out vec3 diffuse)
{
    vec3 L = normalize(light.position - P);
    diffuse = light.color * max(dot(N, L), 0.0);
}

void main_(vec4 position, vec3 normal, out vec4 oPosition, out vec4 color)
{
    oPosition = position * modelViewProj;
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 2; i++)
    {
        vec3 d;
        lightContribution(lights[i], position.xyz, normal, d);
        sum += d;
    }
    color.xyz = sum;
    color.w = 1.0;
}

void main()
{
    vec4 oPosition;
    vec4 color;
    main_(position, normal, oPosition, color);
    gl_Position = oPosition;
    cg_FrontColor = color;
}
