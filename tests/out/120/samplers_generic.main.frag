#version 120

// Translated from Cg by cg2glsl: fragment program 'main'

uniform sampler2D detail;
uniform sampler2D image;  // tex2D below: a sampler2D
uniform samplerCube sky;  // texCUBE in reflect(): a samplerCUBE

varying vec4 cg_TexCoord0;  // TEXCOORD0
varying vec4 cg_TexCoord1;  // TEXCOORD1

// The generic `sampler` takes its kind from the lookups it reaches, through function
// parameters too, as cgc resolves it; h/f/x-prefixed lookups (`h3tex2D`) give that
// many components of the result, in that base.
vec4 reflect_sky(samplerCube env, vec3 dir)
{
    return textureCube(env, dir);
}

vec4 main_(vec2 uv, vec3 n)
{
    vec3 base = texture2D(image, uv).xyz;
    float k = texture2D(detail, uv * 4.0).x;
    vec2 glow = texture2D(image, uv.yx).xy;
    return vec4(base * k, 1.0) * 0.5 + reflect_sky(sky, normalize(n)) * 0.25 + glow.xyxy * 0.25;
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0.xy, cg_TexCoord1.xyz);
    gl_FragColor = cg_result;
}
