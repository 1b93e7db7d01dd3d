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

// RetroArch's tunable parameters: each `#pragma parameter` line is kept in the GLSL (RetroArch's
// menu reads it there too) and listed in --reflect under "parameters".

#pragma parameter SCANLINE_WEIGHT "Scanline weight" 0.35 0.0 1.0 0.05
#pragma parameter MASK_TYPE "Mask type (0 = none)" 1.0 0.0 2.0 1.0
#pragma parameter GAMMA "Gamma" 2.2 1.0 3.0

uniform sampler2D decal;
uniform float SCANLINE_WEIGHT;
uniform float MASK_TYPE;
uniform float GAMMA;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec4 main_(vec2 uv)
{
    vec3 c = pow(texture2D(decal, uv).rgb, vec3(GAMMA));
    float scan = 1.0 - SCANLINE_WEIGHT * step(0.5, fract(uv.y * 240.0));
    return vec4(c * scan * (MASK_TYPE > 0.5 ? 0.9 : 1.0), 1.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
