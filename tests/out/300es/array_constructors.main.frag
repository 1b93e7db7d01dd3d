#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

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

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

const float weights[3] = float[3](0.227, 0.194, 0.121);

float total(float w[3])
{
    return w[0] + w[1] + w[2];
}

vec4 main_(vec2 uv)
{
    const vec2 offsets[3] = vec2[3](vec2(0.0, 0.0), vec2(0.01, 0.0), vec2(0.0, 0.01));
    lowp float levels[4] = float[4](0.35, 0.518, 0.962, 1.55);
    int i = int(uv.x * 3.99);
    vec4 sum = vec4(0.0);
    for (int k = 0; k < 3 && float[3](0.5, 0.25, 1.0)[k] > 0.1; k++)  // constant: filled before the loop
    {
        sum += texture(image, uv + offsets[k]) * weights[k];
    }
    Tap t;
    t.offset = uv.yx;
    t.weight = 0.5;
    Tap taps[2] = Tap[2](t, t);
    taps[1].weight = 0.25;
    float picked[3];
    picked = float[3](uv.x, levels[i] * 0.25, 0.75);
    float g = float[3](0.1, 0.6, uv.y)[i > 2 ? 2 : i];
    float pair[2] = float[2](uv.y, 0.5);
    float other[2];
    other = pair;
    return sum + vec4(g, picked[1], total(float[3](taps[0].weight, taps[1].weight, uv.x)) * 0.5, taps[1].offset.x + other[0]);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
