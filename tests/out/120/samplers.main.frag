#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler1D ramp;
uniform sampler2D diffuse;
uniform sampler3D volume;
uniform samplerCube env;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// Samplers 1D, 2D, 3D and CUBE, plain lookups; TEXUNIT bindings.
vec4 main_(vec3 uvw, vec3 dir)
{
    vec4 c = texture2D(diffuse, uvw.xy);
    c += texture1D(ramp, uvw.x);
    c += texture3D(volume, uvw);
    c += textureCube(env, dir);
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
