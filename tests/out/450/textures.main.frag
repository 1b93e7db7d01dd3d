#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler1D ramp;
uniform sampler2D image;
uniform sampler3D volume;
uniform samplerCube env;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Texture lookups: plain, projective, lod, bias, explicit derivatives.
vec4 main_(vec4 uv, vec3 dir)
{
    vec4 c = texture(image, uv.xy);
    c += textureProj(image, uv.xyw);  // divide by the last component
    c += textureLod(image, uv.xy, 2.0);  // level in w
    c += texture(image, uv.xy, -1.0);  // bias in w
    c += textureGrad(image, uv.xy, dFdx(uv.xy), dFdy(uv.xy));
    c += texture(ramp, uv.x) + textureProj(ramp, uv.xw) + textureLod(ramp, uv.x, 1.0);
    c += texture(volume, uv.xyz) + textureProj(volume, uv) + textureLod(volume, uv.xyz, 1.0);
    c += texture(volume, uv.xyz, 0.5);
    c += texture(env, dir) + textureLod(env, dir, 3.0) + texture(env, dir, 1.0);
    c += textureGrad(env, dir, dFdx(dir), dFdy(dir));
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
