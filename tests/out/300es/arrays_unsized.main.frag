#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D image;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Unsized arrays take their size from the initializer.
const vec2 offsets[3] = vec2[3](vec2(1.0, 0.0), vec2(0.0, 1.0), vec2(0.5, 0.5));

vec4 main_(vec2 uv)
{
    vec4 sum = vec4(0.0);
    for (int i = 0; i < 3; i++)
    {
        sum += texture(image, uv + offsets[i]);
    }
    float w[2] = float[2](0.5, 0.25);
    return sum * w[0] + w[1];
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
