#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D mask;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// clip() discards when any component is negative.
vec4 main_(vec2 uv, vec3 planes)
{
    vec4 c = texture(mask, uv);
    if (c.a - 0.5 < 0.0)
    {
        discard;
    }
    if (any(lessThan(planes, vec3(0.0))))
    {
        discard;
    }
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.xyz);
    cg_FragColor = cg_result;
}
