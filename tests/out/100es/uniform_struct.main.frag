#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
precision highp sampler2D;
#else
precision mediump float;
precision mediump int;
precision mediump sampler2D;
#endif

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

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

vec4 main_(vec2 uv, vec3 n)
{
    vec3 sum = vec3(0.0);
    for (int i = 0; i < 2; i++)
    {
        sum += lights[i].color * clamp(dot(n, lights[i].direction), 0.0, 1.0);
    }
    return texture2D(surface.albedo, uv) * surface.tint * vec4(sum, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
