#version 110

// Translated from Cg by cg2glsl: fragment program 'main'

uniform float shininess;

varying vec4 cg_TexCoord0;  // TEXCOORD0

// Annotations on uniforms and functions are dropped, the values kept.
const vec4 diffuseColor = vec4(1.0, 0.5, 0.25, 1.0);

vec4 main_(vec3 n)
{
    return diffuseColor * pow(clamp(n.z, 0.0, 1.0), shininess);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz);
    gl_FragColor = cg_result;
}
