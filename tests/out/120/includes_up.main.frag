#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

// (include) resolves beside the including file, then the -I folders, as cgc and C do: the
// header below includes "../common.cgh", one folder up from itself.

uniform sampler2D decal;

varying vec4 cg_TexCoord0;  // TEXCOORD0

float luminance(vec3 c)
{
    return dot(c, vec3(0.299, 0.587, 0.114));
}

vec4 main_(vec2 uv)
{
    vec4 c = texture2D(decal, uv);
    return vec4(vec3(luminance(c.rgb)), c.a);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
