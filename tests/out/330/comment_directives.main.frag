#version 330 core

// Translated from Cg by cg2glsl: fragment program 'main'

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// A loader that scans for directives must find none in these comments:
//(include) "../compat_includes.inc"
// (version) 130
/* Ported from GLSL:
(version) 120
(extension) GL_EXT_gpu_shader4 : enable
   (include) "common.h"
 */
vec4 main_(vec2 uv)
{
    return vec4(uv, 0.0, 1.0);  // (include) "inline.h"
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
