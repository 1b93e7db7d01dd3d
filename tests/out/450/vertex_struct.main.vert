#version 450 core

// Translated from Cg by cg2glsl: vertex program 'main'

// A vertex program returning a struct: POSITION goes to gl_Position.
struct VertexIn
{
    vec4 position;  // : POSITION
    vec3 normal;  // : NORMAL
    vec2 uv;  // : TEXCOORD0
};

struct VertexOut
{
    vec4 position;  // : POSITION
    vec2 uv;  // : TEXCOORD0
    vec4 color;  // : COLOR0
    float fog;  // : FOG
    float size;  // : PSIZE
};

uniform mat4 modelViewProj;
uniform vec3 lightDir;

layout(location = 0) in vec4 IN_position;  // POSITION
layout(location = 2) in vec3 IN_normal;  // NORMAL
layout(location = 8) in vec2 IN_uv;  // TEXCOORD0
layout(location = 0) out vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 24) out vec4 cg_FrontColor;  // COLOR0
layout(location = 28) out float cg_FogFragCoord;  // FOG

VertexOut main_(VertexIn IN)
{
    VertexOut OUT;
    OUT.position = IN.position * modelViewProj;
    OUT.uv = IN.uv;
    float d = max(dot(IN.normal, lightDir), 0.0);
    OUT.color = vec4(d, d, d, 1.0);
    OUT.fog = OUT.position.z;
    OUT.size = 2.0;
    return OUT;
}

void main()
{
    VertexIn IN;
    IN.position = IN_position;
    IN.normal = IN_normal;
    IN.uv = IN_uv;
    VertexOut cg_result = main_(IN);
    gl_Position = cg_result.position;
    cg_TexCoord0 = vec4(cg_result.uv, 0.0, 1.0);
    cg_FrontColor = cg_result.color;
    cg_FogFragCoord = cg_result.fog;
    gl_PointSize = cg_result.size;
}
