#version 450 core

// Translated from Cg by cg2glsl: geometry program 'gs'

// Lines with adjacency in, line strips out; the vertex count is unbounded (a loop over a uniform),
// so the snapshot's profile options give it (`--max-vertices 8`, cgc's -po Vertices=8).

uniform int segments;

layout(lines_adjacency) in;
layout(line_strip, max_vertices = 8) out;
layout(location = 24) in vec4 cg_FrontColorIn[];  // COLOR0
layout(location = 24) out vec4 cg_FrontColor;  // COLOR0

void gs(vec4 position[4], vec4 color[4])
{
    for (int k = 0; k <= segments; k++)
    {
        float t = float(k) / float(segments);
        // Catmull-Rom between position[1] and position[2]
        vec4 p = 0.5 * (2.0 * position[1] + (-position[0] + position[2]) * t + (2.0 * position[0] - 5.0 * position[1] + 4.0 * position[2] - position[3]) * t * t + (-position[0] + 3.0 * position[1] - 3.0 * position[2] + position[3]) * t * t * t);
        gl_Position = p;
        cg_FrontColor = mix(color[1], color[2], t);
        EmitVertex();
    }
}

void main()
{
    vec4 position[4];
    for (int i = 0; i < 4; ++i)
        position[i] = gl_in[i].gl_Position;
    vec4 color[4];
    for (int i = 0; i < 4; ++i)
        color[i] = cg_FrontColorIn[i];
    gs(position, color);
}
