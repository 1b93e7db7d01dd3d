#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler2DShadow;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2DShadow shadowMap;
uniform sampler2D projected;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Shadow lookups: one coordinate more than the texture has, and the projective form.
vec4 main_(vec4 shadowCoord, vec4 projCoord)
{
    vec4 lit1 = vec4(texture(shadowMap, shadowCoord.xyz));  // compare with z
    vec4 lit2 = textureProj(projected, projCoord);  // projective lookup
    return lit1 * lit2;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    cg_FragColor = cg_result;
}
