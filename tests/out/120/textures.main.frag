#version 120
#extension GL_ARB_shader_texture_lod : require

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler1D ramp;
uniform sampler2D image;
uniform sampler3D volume;
uniform samplerCube env;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// Texture lookups: plain, projective, lod, bias, explicit derivatives.
vec4 main_(vec4 uv, vec3 dir)
{
    vec4 c = texture2D(image, uv.xy);
    c += texture2DProj(image, uv.xyw);  // divide by the last component
    c += texture2DLod(image, uv.xy, 2.0);  // level in w
    c += texture2D(image, uv.xy, -1.0);  // bias in w
    c += texture2DGradARB(image, uv.xy, dFdx(uv.xy), dFdy(uv.xy));
    c += texture1D(ramp, uv.x) + texture1DProj(ramp, uv.xw) + texture1DLod(ramp, uv.x, 1.0);
    c += texture3D(volume, uv.xyz) + texture3DProj(volume, uv) + texture3DLod(volume, uv.xyz, 1.0);
    c += texture3D(volume, uv.xyz, 0.5);
    c += textureCube(env, dir) + textureCubeLod(env, dir, 3.0) + textureCube(env, dir, 1.0);
    c += textureCubeGradARB(env, dir, dFdx(dir), dFdy(dir));
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
