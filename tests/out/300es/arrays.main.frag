#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D image;
uniform vec4 colors[4];

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Sized arrays, static const tables, array initializers.
const float weights[5] = float[5](0.227, 0.194, 0.121, 0.054, 0.016);
const vec2 offsets[3] = vec2[3](vec2(1.0, 0.0), vec2(0.0, 1.0), vec2(1.0, 1.0));

vec4 main_(vec2 uv)
{
    vec4 sum = texture(image, uv) * weights[0];
    for (int i = 1; i < 5; i++)
    {
        sum += texture(image, uv + offsets[i - 1 - (i > 3 ? 3 : 0)] * float(i)) * weights[i];
    }
    float local[3] = float[3](1.0, 2.0, 3.0);
    local[1] = local[0] + local[2];
    return sum + colors[1] * local[1];
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
