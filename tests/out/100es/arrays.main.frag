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

uniform sampler2D image;
uniform vec4 colors[4];

varying vec4 cg_TexCoord0;  // TEXCOORD0

// Sized arrays, static const tables, array initializers.
float weights[5];
vec2 offsets[3];

vec4 main_(vec2 uv)
{
    vec4 sum = texture2D(image, uv) * weights[0];
    for (int i = 1; i < 5; i++)
    {
        sum += texture2D(image, uv + offsets[i - 1 - (i > 3 ? 3 : 0)] * float(i)) * weights[i];
    }
    float local[3];
    local[0] = 1.0;
    local[1] = 2.0;
    local[2] = 3.0;
    local[1] = local[0] + local[2];
    return sum + colors[1] * local[1];
}

void main()
{
    weights[0] = 0.227;
    weights[1] = 0.194;
    weights[2] = 0.121;
    weights[3] = 0.054;
    weights[4] = 0.016;
    offsets[0] = vec2(1.0, 0.0);
    offsets[1] = vec2(0.0, 1.0);
    offsets[2] = vec2(1.0, 1.0);
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
