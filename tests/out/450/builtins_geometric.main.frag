#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 2) in vec4 cg_TexCoord2;  // TEXCOORD2
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 cg_lit(float NdotL, float NdotH, float m)
{
    // as cgc computes it: no specular unless the light faces the surface
    float specular = NdotL > 0.0 ? pow(max(NdotH, 0.0), m) : 0.0;
    return vec4(1.0, max(NdotL, 0.0), specular, 1.0);
}

// Geometric built-ins and lit().
vec4 main_(vec3 n, vec3 l, vec3 v)
{
    vec3 N = normalize(n);
    vec3 c = cross(N, l);
    float d = dot(N, l) + length(c) + distance(l, v);
    vec3 r = reflect(-l, N) + refract(-v, N, 0.66) + faceforward(N, v, n);
    vec3 H = normalize(l + v);
    vec4 coeffs = cg_lit(dot(N, l), dot(N, H), 32.0);
    return coeffs + vec4(r * H, d);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xyz, cg_TexCoord1.xyz, cg_TexCoord2.xyz);
    cg_FragColor = cg_result;
}
