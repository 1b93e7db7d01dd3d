#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler3D;
precision highp samplerCube;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D ramp;
uniform sampler2D image;
uniform sampler3D volume;
uniform samplerCube env;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 cg_tex1Dlod(sampler2D s, vec4 c)
{
    return textureLod(s, vec2(c.x, 0.5), c.w);
}

vec4 cg_tex1Dproj(sampler2D s, vec2 c)
{
    return texture(s, vec2(c.x / c.y, 0.5));
}

// Texture lookups: plain, projective, lod, bias, explicit derivatives.
vec4 main_(vec4 uv, vec3 dir)
{
    vec4 c = texture(image, uv.xy);
    c += textureProj(image, uv.xyw);  // divide by the last component
    c += textureLod(image, uv.xy, 2.0);  // level in w
    c += texture(image, uv.xy, -1.0);  // bias in w
    c += textureGrad(image, uv.xy, dFdx(uv.xy), dFdy(uv.xy));
    c += texture(ramp, vec2(uv.x, 0.5)) + cg_tex1Dproj(ramp, uv.xw) + cg_tex1Dlod(ramp, vec4(uv.x, 0.0, 0.0, 1.0));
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
