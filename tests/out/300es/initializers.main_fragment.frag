#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

// Translated from Cg by cg2glsl: fragment program 'main_fragment'

// Initializers as cgc takes them: an array of vectors or matrices by all its scalars,
// without inner braces; `(T)0` for a struct (nested ones too), a vector or a matrix.
struct Light
{
    vec3 dir;
    mat2 rot;
};

uniform sampler2D decal;

in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 0) out vec4 cg_FragColor;  // COLOR

const vec2 offsets[3] = vec2[3](vec2(0.0, 0.0), vec2(0.01, 0.0), vec2(0.0, 0.01));

vec4 main_fragment(vec2 uv)
{
    mat2 turns[2] = mat2[2](mat2(1.0, 0.0, 0.0, 1.0), mat2(0.0, -1.0, 1.0, 0.0));
    vec3 tints[2] = vec3[2](vec3(1.0, 0.5, 0.25), vec3(uv.x, 1.0, 0.0));
    Light l = Light(vec3(0.0), mat2(0.0));
    l.rot = turns[uv.x > 0.5 ? 1 : 0];
    l.dir.z = uv.y;
    vec4 acc = vec4(0.0);
    for (int i = 0; i < 3; i++)
    {
        acc += texture(decal, uv + offsets[i] * l.rot);
    }
    mat2 none = mat2(0.0);
    return acc / 3.0 * vec4(tints[1], 1.0) + vec4(l.dir + none[1].x, 0.0) + vec4(tints[0], 0.0) * 0.1;
}

void main()
{
    vec4 cg_result = main_fragment(cg_TexCoord0.xy);
    cg_FragColor = cg_result;
}
