#version 450 core

// Translated from Cg by cg2glsl: vertex program 'main'

// Cg 3.x named uniform buffers: a std140 block on GLSL 3.30, 4.50 (with its BUFFER[n] binding)
// and ES 3.00; a uniform struct of the same members on the 1.x targets.

struct Light
{
    vec4 position;
    vec3 color;
    float range;
};

layout(std140) uniform TransformBuffer
{
    mat4 modelview_projection;
    mat3 normal_matrix;
} transform;

layout(std140, binding = 3) uniform LightBuffer
{
    Light lights[2];
    vec3 ambient;
} lighting;

layout(location = 0) in vec4 position;  // POSITION
layout(location = 2) in vec3 normal;  // NORMAL
layout(location = 24) out vec4 cg_FrontColor;  // COLOR

void main_(vec4 position, vec3 normal, out vec4 oPosition, out vec4 oColor)
{
    oPosition = position * transform.modelview_projection;
    vec3 n = normalize(normal * transform.normal_matrix);
    vec3 c = lighting.ambient;
    for (int i = 0; i < 2; i++)
    {
        c += lighting.lights[i].color * max(dot(n, normalize(lighting.lights[i].position.xyz)), 0.0);
    }
    oColor = vec4(c, 1.0);
}

void main()
{
    vec4 oPosition;
    vec4 oColor;
    main_(position, normal, oPosition, oColor);
    gl_Position = oPosition;
    cg_FrontColor = oColor;
}
