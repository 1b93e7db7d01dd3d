#version 110
#extension GL_ARB_shader_texture_lod : require
#extension GL_ARB_texture_rectangle : require

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2DRect frame;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// samplerRECT lookups: plain, projective, explicit derivatives (no ES form).
vec4 main_(vec2 pix, vec4 p)
{
    vec4 c = texture2DRect(frame, pix);
    c += texture2DRectProj(frame, p.xyw);
    c += texture2DRectGradARB(frame, pix, dFdx(pix), dFdy(pix));
    return c;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1);
    gl_FragColor = cg_result;
}
