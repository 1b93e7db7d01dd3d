#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
#else
precision mediump float;
precision mediump int;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

uniform int mask;

varying vec4 cg_TexCoord0;  // TEXCOORD0

int cg_bitand(int a, int b)
{
    // two's complement bit by bit (GLSL 1.x has no bitwise operators): the sign bit apart,
    // the low 31 bits one at a time, lowest first
    bool sa = a < 0;
    bool sb = b < 0;
    if (sa) a = a + 2147483647 + 1;
    if (sb) b = b + 2147483647 + 1;
    int r = 0;
    int bit = 1;
    for (int i = 0; i < 31; i++) {
        int x = a - 2 * (a / 2);
        int y = b - 2 * (b / 2);
        r += bit * (x * y);
        a /= 2;
        b /= 2;
        if (a == 0 && b == 0) break;
        bit *= 2;
    }
    if (sa && sb) r = r - 2147483647 - 1;
    return r;
}

ivec2 cg_bitand(ivec2 a, ivec2 b)
{
    return ivec2(cg_bitand(a.x, b.x), cg_bitand(a.y, b.y));
}

int cg_bitor(int a, int b)
{
    // two's complement bit by bit (GLSL 1.x has no bitwise operators): the sign bit apart,
    // the low 31 bits one at a time, lowest first
    bool sa = a < 0;
    bool sb = b < 0;
    if (sa) a = a + 2147483647 + 1;
    if (sb) b = b + 2147483647 + 1;
    int r = 0;
    int bit = 1;
    for (int i = 0; i < 31; i++) {
        int x = a - 2 * (a / 2);
        int y = b - 2 * (b / 2);
        r += bit * (x + y - x * y);
        a /= 2;
        b /= 2;
        if (a == 0 && b == 0) break;
        bit *= 2;
    }
    if (sa || sb) r = r - 2147483647 - 1;
    return r;
}

int cg_bitxor(int a, int b)
{
    // two's complement bit by bit (GLSL 1.x has no bitwise operators): the sign bit apart,
    // the low 31 bits one at a time, lowest first
    bool sa = a < 0;
    bool sb = b < 0;
    if (sa) a = a + 2147483647 + 1;
    if (sb) b = b + 2147483647 + 1;
    int r = 0;
    int bit = 1;
    for (int i = 0; i < 31; i++) {
        int x = a - 2 * (a / 2);
        int y = b - 2 * (b / 2);
        r += bit * (x + y - 2 * x * y);
        a /= 2;
        b /= 2;
        if (a == 0 && b == 0) break;
        bit *= 2;
    }
    if (sa != sb) r = r - 2147483647 - 1;
    return r;
}

int cg_shl(int a, int n)
{
    // a * 2^n (GLSL 1.x has no '<<')
    for (int i = 0; i < 31; i++) {
        if (i >= n) break;
        a *= 2;
    }
    return a;
}

int cg_shr(int a, int n)
{
    // floor(a / 2^n): an arithmetic shift, ones shifted in below zero (GLSL 1.x has no '>>')
    for (int i = 0; i < 31; i++) {
        if (i >= n) break;
        int h = a / 2;
        a = h * 2 > a ? h - 1 : h;     // a / 2 truncates: one less below zero
    }
    return a;
}

// Integer bitwise operators and shifts (GLSL 1.30 and later).
vec4 main_(vec4 a)
{
    int i = int(a.x);
    int bits = cg_bitor(cg_bitor(cg_bitor(cg_bitor(cg_bitand(i, mask), cg_bitxor(i, 3)), -i - 1), cg_shl(i, 2)), cg_shr(i, 1));
    bits = cg_bitand(bits, 0xff);
    bits = cg_bitor(bits, 1);
    bits = cg_bitxor(bits, 2);
    bits = cg_shl(bits, 1);
    bits = cg_shr(bits, 1);
    ivec2 v = cg_bitand(ivec2(bits, i), ivec2(1, 2));
    return vec4(bits, v, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0);
    gl_FragColor = cg_result;
}
