#version 110

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2DShadow shadowMap;
uniform sampler2D projected;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// Shadow lookups: one coordinate more than the texture has, and the projective form.
vec4 main_(vec4 shadowCoord, vec4 projCoord)
{
    vec4 lit1 = vec4(shadow2D(shadowMap, shadowCoord.xyz).x);  // compare with z
    vec4 lit2 = texture2DProj(projected, projCoord);  // projective lookup
    return lit1 * lit2;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    gl_FragColor = cg_result;
}
