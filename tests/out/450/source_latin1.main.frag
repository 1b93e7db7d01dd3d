#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

layout(location = 24) in vec4 cg_FrontColor;  // COLOR
layout(location = 0) out vec4 cg_FragColor;  // COLOR

// Copyright © 2011 François - Latin-1 bytes, not UTF-8
// señal débil ± 10°
vec4 main_(vec4 c)
{
    return c.bgra;  // « swap »
}

void main()
{
    vec4 cg_result = main_(cg_FrontColor);
    cg_FragColor = cg_result;
}
