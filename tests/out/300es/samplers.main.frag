#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler3D;
precision highp samplerCube;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D ramp;
uniform sampler2D diffuse;
uniform sampler3D volume;
uniform samplerCube env;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Samplers 1D, 2D, 3D and CUBE, plain lookups; TEXUNIT bindings.
vec4 main_(vec3 uvw, vec3 dir)
{
    vec4 c = texture(diffuse, uvw.xy);
    c += texture(ramp, vec2(uvw.x, 0.5));
    c += texture(volume, uvw);
    c += texture(env, dir);
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
