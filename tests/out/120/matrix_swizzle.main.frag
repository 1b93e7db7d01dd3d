#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

uniform mat4 M;
uniform mat3 N;

// Matrix swizzles: zero-based ._mRC and one-based ._RC forms.
vec4 main_(vec4 v)
{
    vec2 diag = vec2(M[0][0], M[1][1]);
    vec3 d3 = vec3(N[0][0], N[1][1], N[2][2]);
    float one = M[2][3];
    mat4 W = M;
    return vec4(diag, d3.z + one, W[3][3] + W[3][0]);
}

void main()
{
    vec4 cg_result = main_(vec4(0.0));
    gl_FragColor = cg_result;
}
