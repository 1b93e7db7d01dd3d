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

// GLSL-style array constructors, which cgc accepts: `float[](...)`, `float2[3](...)`, and
// GLSL's `float[3] w` for `float w[3]`.
// Targets without them (GLSL 1.10, ES 1.00) fill the array element by element, as an
// initializer list is; one used as a value goes into a temporary first.
struct Tap
{
    vec2 offset;
    float weight;
};

uniform sampler2D image;

varying vec4 cg_TexCoord0;  // TEXCOORD0

float weights[3];

float total(float w[3])
{
    return w[0] + w[1] + w[2];
}

vec4 main_(vec2 uv)
{
    vec2 offsets[3];
    offsets[0] = vec2(0.0, 0.0);
    offsets[1] = vec2(0.01, 0.0);
    offsets[2] = vec2(0.0, 0.01);
    lowp float levels[4];
    levels[0] = 0.35;
    levels[1] = 0.518;
    levels[2] = 0.962;
    levels[3] = 1.55;
    int i = int(uv.x * 3.99);
    vec4 sum = vec4(0.0);
    float cg_array0[3];
    cg_array0[0] = 0.5;
    cg_array0[1] = 0.25;
    cg_array0[2] = 1.0;
    for (int k = 0; k < 3 && cg_array0[k] > 0.1; k++)  // constant: filled before the loop
    {
        sum += texture2D(image, uv + offsets[k]) * weights[k];
    }
    Tap t;
    t.offset = uv.yx;
    t.weight = 0.5;
    Tap taps[2];
    taps[0] = t;
    taps[1] = t;
    taps[1].weight = 0.25;
    float picked[3];
    picked[0] = uv.x;
    picked[1] = levels[i] * 0.25;
    picked[2] = 0.75;
    float cg_array1[3];
    cg_array1[0] = 0.1;
    cg_array1[1] = 0.6;
    cg_array1[2] = uv.y;
    float g = cg_array1[i > 2 ? 2 : i];
    float pair[2];
    pair[0] = uv.y;
    pair[1] = 0.5;
    float other[2];
    other[0] = pair[0];
    other[1] = pair[1];
    float cg_array2[3];
    cg_array2[0] = taps[0].weight;
    cg_array2[1] = taps[1].weight;
    cg_array2[2] = uv.x;
    return sum + vec4(g, picked[1], total(cg_array2) * 0.5, taps[1].offset.x + other[0]);
}

void main()
{
    weights[0] = 0.227;
    weights[1] = 0.194;
    weights[2] = 0.121;
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
