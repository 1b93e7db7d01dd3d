#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

// Non-square matrices (float4x3, float3x4, float2x4), which GLSL has from 1.20 / ES 3.00. On 1.10
// and ES 1.00 a value is a struct of its Cg rows (cg_float4x3 { vec3 row0..row3 }) and a uniform is
// laid out as cgc lays it out: one vector a row (`uniform vec3 tint[4]`, `uniform vec4 bones[6]`).
struct Pose
{
    mat3x4 xf;  // a member: the struct of rows
    float weight;
};

uniform mat3x4 bones[2];  // skinning: 3 rows of 4 per bone
uniform mat4x3 tint;
uniform mat3 basis;

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

const mat2x4 signs = mat2x4(1.0, 1.0, -1.0, -1.0, 1.0, -1.0, -1.0, 1.0);

mat4x3 scaled(mat4x3 a, float s)
{
    return a * s;
}

vec4 main_(vec4 k, vec3 n)
{
    int i = int(k.x * 1.99);  // 0 or 1
    mat4x3 taps;
    taps[0] = n;
    taps[1] = n.zxy;
    taps[2] = -n;
    taps[3] = vec3(0.25, 0.5, 0.75);
    taps[i] += k.xyz * 0.1;  // a computed row index
    vec3 blend = taps * k;  // the rows weighted by k
    vec4 dots = n * tint;  // each row of the uniform dotted with n
    mat4x3 mixed = scaled(taps, 0.5) + tint - taps / 4.0;
    float e = mixed[i][1] + taps[2][1] + tint[1][2] + bones[i][2][3];
    Pose p;
    p.xf = bones[i];
    p.weight = 0.5;
    vec3 skinned = k * p.xf * p.weight;
    mat3x4 cut = mat3x4(mat4(k, k.yzwx, k.zwxy, k.wxyz));
    mat3 gram = taps * transpose(taps);  // 3x4 times 4x3
    mat4x3 pick = k.y > 0.0 ? taps : -taps;
    vec2 sgn = k * signs;
    vec3 inv = n * inverse(basis);
    vec4 sum = vec4(blend + skinned + n * gram * 0.1 + inv * 0.1, e) + dots + (k * cut).xyzx + (pick * k).xyzz + sgn.xyxy;
    return sum * 0.05 + 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
