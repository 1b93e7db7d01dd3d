#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main'

/*
 * Soft glow © 2014 René Müller — “free” to use.
 * Tab and süß: 1½ × gain ≤ 2°
 */

uniform sampler2D tex;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Zürich blend (α = 0.5)
vec4 main_(vec2 uv)
{
    vec4 c = texture(tex, uv);  // naïve sample → colour
    return c * 0.5;  // ½
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
