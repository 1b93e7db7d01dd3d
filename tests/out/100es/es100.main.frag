#version 100
#extension GL_EXT_shader_texture_lod : require
#extension GL_OES_standard_derivatives : enable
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

uniform sampler2D decal;

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_FrontColor;  // COLOR0

// OpenGL ES 2.0 / WebGL 1 (GLSL ES 1.00): attribute/varying, gl_FragColor, the
// GL_FRAGMENT_PRECISION_HIGH guard, and the extensions derivatives and LOD lookups need.
vec4 main_(vec2 uv, mediump vec4 tint)
{
    vec2 footprint = fwidth(uv);  // GL_OES_standard_derivatives
    float lod = log2(max(footprint.x, footprint.y) * 256.0);
    mediump vec4 c = texture2DLodEXT(decal, uv, lod);  // GL_EXT_shader_texture_lod
    return c * tint;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_FrontColor);
    gl_FragColor = cg_result;
}
