#version 110

// Translated from Cg by cg2glsl: fragment program 'main'

// cgc removes a branch a static condition rules out before it resolves names there
struct params
{
    vec2 video_size;
    vec2 texture_size;
};

uniform sampler2D s0;
uniform params IN;

varying vec4 cg_TexCoord0;  // TEXCOORD0

const bool use_lut = true;
const float mode = 0.0;

vec4 main_(vec2 uv)
{
    const int taps = 2;
    float w[4];
    for (int i = 0; i < taps * 2; i++)
    {
        w[i] = 0.25;
    }
    vec3 c = vec3(0.0);
    for (int i = 0; i < taps * 2; i++)
    {
        c += w[i] * texture2D(s0, uv + vec2(i - taps, 0.0) / IN.texture_size).rgb;
    }
    if (use_lut)
    {
        c *= 0.9;
    }
    else
    {  // MASK_RESIZE is declared nowhere
    }
    float k = 1.0;
    return vec4(c * k, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
