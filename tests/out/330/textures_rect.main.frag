#version 330 core

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2DRect frame;

in vec4 cg_TexCoord0;  // TEXCOORD0
in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// samplerRECT lookups: plain, projective, explicit derivatives (no ES form).
vec4 main_(vec2 pix, vec4 p)
{
    vec4 c = texture(frame, pix);
    c += textureProj(frame, p.xyw);
    c += textureGrad(frame, pix, dFdx(pix), dFdy(pix));
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1);
    cg_FragColor = cg_result;
}
