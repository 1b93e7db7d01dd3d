#version 100
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp int;
precision highp sampler2D;
#else
precision mediump float;
precision mediump int;
precision mediump sampler2D;
#endif

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D tex;
uniform int k;
uniform vec4 weights[6];  // a host sets it as 6 vectors, row after row

varying vec4 cg_TexCoord0;  // TEXCOORD0

// Arrays of arrays (a 4x4 grid of taps, as lanczos-style filters use): GLSL has them from 4.30 /
// ES 3.10; below that they are one flat array, `crd[i][j]` is `crd[4 * i + j]`, as cgc does it.
vec2 corner(vec2 grid[4], int i)
{
    return grid[2 * i + 1];
}

vec4 main_(vec2 uv)
{
    vec2 crd[16];
    for (int i = 0; i < 4; i++)
    {
        for (int j = 0; j < 4; j++)
        {
            crd[4 * i + j] = uv + vec2(i, j) * 0.01;
        }
    }
    crd[4 * k + (k + 1)].y = 0.5;
    vec2 q[4];
    q[0] = uv;
    q[1] = uv.yx;
    q[2] = -uv;
    q[3] = uv * 2.0;
    return texture2D(tex, crd[6]) + texture2D(tex, crd[12]) + vec4(corner(q, k), 0.0, 0.0) + weights[3 * k + 2];
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
