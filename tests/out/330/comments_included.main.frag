#version 330 core

// Translated from Cg by cg2glsl: fragment program 'main'

// Comments in the output: only those of code that is written, and this header block.

in vec4 cg_FrontColor;  // COLOR0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Scales a color by GAIN (called: this comment is kept).
vec3 apply_gain(vec3 c)
{
    // inside the emitted helper
    return c * 2.0;  // trailing comment kept
}

// The entry point.
vec4 main_(vec4 color)
{
    // a statement comment
    vec3 c = apply_gain(color.rgb);
    return vec4(c, color.a);
}

void main()
{
    vec4 cg_result = main_(cg_FrontColor);
    cg_FragColor = cg_result;
}
