#version 120
#extension GL_EXT_geometry_shader4 : require

// Translated from Cg by cg2glsl: geometry program 'gs'

// A vertex, a geometry and a fragment program in one file, as NVIDIA's gs_* examples hold them.

uniform float inset;

// GEOMETRY_INPUT_TYPE_EXT triangles, GEOMETRY_OUTPUT_TYPE_EXT triangle_strip, GEOMETRY_VERTICES_OUT_EXT 9
varying in vec4 cg_TexCoord1In[];  // TEXCOORD1
varying in vec4 cg_TexCoord0In[];  // TEXCOORD0
varying out vec4 cg_TexCoord1;  // TEXCOORD1
varying out vec4 cg_TexCoord0;  // TEXCOORD0
varying out vec4 cg_TexCoord2;  // TEXCOORD2

int cg_imod(int a, int b)
{
    // C's remainder (sign of a): GLSL's '%' is undefined for negative operands
    return a - b * (a / b);
}

// the centre of the primitive: AttribArray<T> parameters take the entry's primitive size
vec4 centre(vec4 p[3])
{
    vec4 sum = vec4(0.0);
    for (int i = 0; i < 3; i++)
    {
        sum += p[i];
    }
    return sum / 3.0;
}

// Each triangle becomes three: one per edge, towards the centre
void gs(vec4 position[3], vec3 normal[3], vec2 uv[3])
{
    vec4 c = centre(position);
    float edge;  // a local with a semantic: what emitVertex(edge) writes
    for (int i = 0; i < 3; i++)
    {
        int j = cg_imod(i + 1, 3);
        edge = float(i);
        gl_Position = position[i];
        cg_TexCoord1 = vec4(normal[i], 1.0);
        cg_TexCoord0 = vec4(uv[i], 0.0, 1.0);
        cg_TexCoord2 = vec4(edge, 0.0, 0.0, 1.0);
        EmitVertex();
        gl_Position = position[j];
        cg_TexCoord1 = vec4(normal[j], 1.0);
        cg_TexCoord0 = vec4(uv[j], 0.0, 1.0);
        cg_TexCoord2 = vec4(edge, 0.0, 0.0, 1.0);
        EmitVertex();
        gl_Position = mix(c, position[i], inset);
        cg_TexCoord1 = vec4(normalize(normal[i] + normal[j]), 1.0);
        cg_TexCoord0 = vec4(uv[i] * 0.5 + uv[j] * 0.5, 0.0, 1.0);
        cg_TexCoord2 = vec4(edge, 0.0, 0.0, 1.0);
        EmitVertex();
        EndPrimitive();
    }
}

void main()
{
    vec4 position[3];
    for (int i = 0; i < 3; ++i)
        position[i] = gl_PositionIn[i];
    vec3 normal[3];
    for (int i = 0; i < 3; ++i)
        normal[i] = cg_TexCoord1In[i].xyz;
    vec2 uv[3];
    for (int i = 0; i < 3; ++i)
        uv[i] = cg_TexCoord0In[i].xy;
    gs(position, normal, uv);
}
