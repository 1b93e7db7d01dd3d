#version 330 core

// Translated from Cg by cg2glsl: fragment program 'main'

in vec4 cg_FrontColor;  // COLOR
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Copyright (c) 2011 Francois - Latin-1 bytes, not UTF-8
// senal debil +/- 10 deg
vec4 main_(vec4 c)
{
    return c.bgra;  // << swap >>
}

void main()
{
    vec4 cg_result = main_(cg_FrontColor);
    cg_FragColor = cg_result;
}
