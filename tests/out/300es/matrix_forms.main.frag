#version 300 es
precision highp float;
precision highp int;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform mat4 M;
uniform mat3 N;
uniform mat2x4 A;
uniform mat4x2 B;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// mul in all forms, matrix indexing, determinant and transpose.
vec4 main_(vec4 v, vec3 n)
{
    vec4 a = v * M;  // M * v  (Cg: v as a column)
    vec4 b = M * v;  // v * M  (v as a row)
    mat4 mm = M * M;
    mat2 ab = B * A;  // 2x4 * 4x2 -> 2x2
    float d = dot(v, v);  // vector . vector
    vec3 s = n * N * 2.0;
    mat4 t = transpose(M);
    float det = determinant(N);
    vec4 row = M[1];
    float e = M[2][3];
    return a + b + mm[0] + t[3] + vec4(ab[0], ab[1]) + d + vec4(s, det) + row + e;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
