#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

// Local samplers that name a uniform (crt-royale's `const sampler2D texture = ORIG.texture;`),
// one assigned after its declaration, an array of them, and one passed on to a sampler parameter
struct orig
{
    vec2 texture_size;
    sampler2D texture_;
};

uniform orig ORIG;
uniform sampler2D lut;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec3 sample_twice(sampler2D tex, vec2 uv, vec2 step_)
{
    // names the parameter: stays a parameter
    return (texture(tex, uv).rgb + texture(tex, uv + step_).rgb) * 0.5;
}

vec4 main_(vec2 uv)
{
    vec2 texel = 1.0 / ORIG.texture_size;
    vec3 a = sample_twice(ORIG.texture_, uv, texel);
    vec3 b = texture(lut, uv.yx).rgb;
    vec3 c = texture(ORIG.texture_, uv * 0.5).rgb;
    return vec4(a * 0.5 + b * 0.25 + c * 0.25, 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
