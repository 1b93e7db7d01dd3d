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

// `T x = 0;` fills a struct (or an array) with zeros, as `(T)0` does: cgc refuses this
// spelling ("invalid initialization"), cg2glsl takes it with that meaning
// (tests/compare/test_front_end.py draws it against cgc's `(T)0`).
struct Taps
{
    vec4 sum;
    float weights[3];
    int count;
};

uniform sampler2D image;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec4 main_(vec2 uv)
{
    Taps t;
    t.sum = vec4(0.0);
    t.weights[0] = 0.0;
    t.weights[1] = 0.0;
    t.weights[2] = 0.0;
    t.count = 0;
    vec2 steps[2];
    steps[0] = vec2(0.0);
    steps[1] = vec2(0.0);
    steps[1] = vec2(0.01, 0.0);
    for (int i = 0; i < 2; i++)
    {
        t.sum += texture2D(image, uv + steps[i]);
        t.weights[i] = 0.5;
        t.count++;
    }
    return t.sum * t.weights[0] + t.weights[2] + float(t.count) * 0.01;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
