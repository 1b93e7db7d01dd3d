#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
#else
precision mediump float;
precision mediump int;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

struct cg_float2x4  // Cg's float2x4: 2 rows of 4
{
    vec4 row0;
    vec4 row1;
};

struct cg_float3x4  // Cg's float3x4: 3 rows of 4
{
    vec4 row0;
    vec4 row1;
    vec4 row2;
};

struct cg_float4x3  // Cg's float4x3: 4 rows of 3
{
    vec3 row0;
    vec3 row1;
    vec3 row2;
    vec3 row3;
};

// Non-square matrices (float4x3, float3x4, float2x4), which GLSL has from 1.20 / ES 3.00. On 1.10
// and ES 1.00 a value is a struct of its Cg rows (cg_float4x3 { vec3 row0..row3 }) and a uniform is
// laid out as cgc lays it out: one vector a row (`uniform vec3 tint[4]`, `uniform vec4 bones[6]`).
struct Pose
{
    cg_float3x4 xf;  // a member: the struct of rows
    float weight;
};

uniform vec4 bones[6];  // skinning: 3 rows of 4 per bone
uniform vec3 tint[4];
uniform mat3 basis;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

const cg_float2x4 signs = cg_float2x4(vec4(1.0, 1.0, -1.0, -1.0), vec4(1.0, -1.0, -1.0, 1.0));

mat3 cg_inverse(mat3 m)
{
    // row i of the inverse: the cross product of the other two columns, over the determinant
    vec3 r0 = cross(m[1], m[2]);
    vec3 r1 = cross(m[2], m[0]);
    vec3 r2 = cross(m[0], m[1]);
    return mat3(r0.x, r1.x, r2.x, r0.y, r1.y, r2.y, r0.z, r1.z, r2.z) / dot(m[0], r0);
}

cg_float4x3 cg_add(cg_float4x3 a, cg_float4x3 b)
{
    // a + b, row by row
    return cg_float4x3(a.row0 + b.row0, a.row1 + b.row1, a.row2 + b.row2, a.row3 + b.row3);
}

cg_float3x4 cg_to_float3x4(mat4 m)
{
    // the upper-left 3x4, as Cg's cast
    return cg_float3x4(m[0], m[1], m[2]);
}

vec3 cg_row(cg_float4x3 m, int i)
{
    // m[i] with a computed i
    if (i == 0) return m.row0;
    if (i == 1) return m.row1;
    if (i == 2) return m.row2;
    return m.row3;
}

vec3 cg_set_row(inout cg_float4x3 m, int i, vec3 v)
{
    // m[i] = v with a computed i
    if (i == 0) m.row0 = v;
    else if (i == 1) m.row1 = v;
    else if (i == 2) m.row2 = v;
    else m.row3 = v;
    return v;
}

cg_float4x3 cg_div(cg_float4x3 a, float b)
{
    // a / b, row by row
    return cg_float4x3(a.row0 / b, a.row1 / b, a.row2 / b, a.row3 / b);
}

vec2 cg_mul(cg_float2x4 m, vec4 v)
{
    // mul(M, v): each row of M dotted with v
    return vec2(dot(m.row0, v), dot(m.row1, v));
}

mat3 cg_mul(cg_float3x4 a, cg_float4x3 b)
{
    // mul(A, B): row i of the product is row i of A weighting the rows of B
    return mat3(a.row0.x * b.row0 + a.row0.y * b.row1 + a.row0.z * b.row2 + a.row0.w * b.row3, a.row1.x * b.row0 + a.row1.y * b.row1 + a.row1.z * b.row2 + a.row1.w * b.row3, a.row2.x * b.row0 + a.row2.y * b.row1 + a.row2.z * b.row2 + a.row2.w * b.row3);
}

vec3 cg_mul(cg_float3x4 m, vec4 v)
{
    // mul(M, v): each row of M dotted with v
    return vec3(dot(m.row0, v), dot(m.row1, v), dot(m.row2, v));
}

vec3 cg_mul(vec4 v, cg_float4x3 m)
{
    // mul(v, M): the rows of M weighted by v
    return v.x * m.row0 + v.y * m.row1 + v.z * m.row2 + v.w * m.row3;
}

cg_float4x3 cg_neg(cg_float4x3 a)
{
    return cg_float4x3(-a.row0, -a.row1, -a.row2, -a.row3);
}

cg_float4x3 cg_sub(cg_float4x3 a, cg_float4x3 b)
{
    // a - b, row by row
    return cg_float4x3(a.row0 - b.row0, a.row1 - b.row1, a.row2 - b.row2, a.row3 - b.row3);
}

cg_float4x3 cg_times(cg_float4x3 a, float b)
{
    // a * b, row by row
    return cg_float4x3(a.row0 * b, a.row1 * b, a.row2 * b, a.row3 * b);
}

cg_float3x4 cg_transpose(cg_float4x3 m)
{
    return cg_float3x4(vec4(m.row0.x, m.row1.x, m.row2.x, m.row3.x), vec4(m.row0.y, m.row1.y, m.row2.y, m.row3.y), vec4(m.row0.z, m.row1.z, m.row2.z, m.row3.z));
}

cg_float4x3 scaled(cg_float4x3 a, float s)
{
    return cg_times(a, s);
}

vec4 main_(vec4 k, vec3 n)
{
    int i = int(k.x * 1.99);  // 0 or 1
    cg_float4x3 taps;
    taps.row0 = n;
    taps.row1 = n.zxy;
    taps.row2 = -n;
    taps.row3 = vec3(0.25, 0.5, 0.75);
    cg_set_row(taps, i, cg_row(taps, i) + k.xyz * 0.1);  // a computed row index
    vec3 blend = cg_mul(k, taps);  // the rows weighted by k
    vec4 dots = vec4(dot(tint[0], n), dot(tint[1], n), dot(tint[2], n), dot(tint[3], n));  // each row of the uniform dotted with n
    cg_float4x3 mixed = cg_sub(cg_add(scaled(taps, 0.5), cg_float4x3(tint[0], tint[1], tint[2], tint[3])), cg_div(taps, 4.0));
    float e = cg_row(mixed, i)[1] + taps.row2.y + tint[1][2] + bones[3 * i + 2][3];
    Pose p;
    p.xf = cg_float3x4(bones[3 * i], bones[3 * i + 1], bones[3 * i + 2]);
    p.weight = 0.5;
    vec3 skinned = cg_mul(p.xf, k) * p.weight;
    cg_float3x4 cut = cg_to_float3x4(mat4(k, k.yzwx, k.zwxy, k.wxyz));
    mat3 gram = cg_mul(cg_transpose(taps), taps);  // 3x4 times 4x3
    cg_float4x3 pick = k.y > 0.0 ? taps : cg_neg(taps);
    vec2 sgn = cg_mul(signs, k);
    vec3 inv = n * cg_inverse(basis);
    vec4 sum = vec4(blend + skinned + n * gram * 0.1 + inv * 0.1, e) + dots + cg_mul(cut, k).xyzx + cg_mul(k, pick).xyzz + sgn.xyxy;
    return sum * 0.05 + 0.5;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
