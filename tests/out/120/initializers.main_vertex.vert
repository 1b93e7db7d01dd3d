#version 120

// Translated from Cg by cg2glsl: vertex program 'main_vertex'

// Initializers as cgc takes them: an array of vectors or matrices by all its scalars,
// without inner braces; `(T)0` for a struct (nested ones too), a vector or a matrix.
struct out_vertex
{
    vec4 position;  // : POSITION
    vec2 texCoord;  // : TEXCOORD0
    vec4 color;  // : COLOR0
};

uniform mat4 modelViewProj;

attribute vec4 position;  // POSITION
attribute vec2 texCoord;  // TEXCOORD0
varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_FrontColor;  // COLOR0

out_vertex main_vertex(vec4 position, vec2 texCoord)
{
    out_vertex OUT = out_vertex(vec4(0.0), vec2(0.0), vec4(0.0));
    OUT.position = position * modelViewProj;
    OUT.texCoord = texCoord;
    return OUT;
}

void main()
{
    out_vertex cg_result = main_vertex(position, texCoord);
    gl_Position = cg_result.position;
    cg_TexCoord0 = vec4(cg_result.texCoord, 0.0, 1.0);
    cg_FrontColor = cg_result.color;
}
