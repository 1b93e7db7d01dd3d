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

// Translated from Cg by cg2glsl: fragment program 'main_fragment'

// Initializers as cgc takes them: an array of vectors or matrices by all its scalars,
// without inner braces; `(T)0` for a struct (nested ones too), a vector or a matrix.
struct Light
{
    vec3 dir;
    mat2 rot;
};

uniform sampler2D decal;

varying vec4 cg_TexCoord0;  // TEXCOORD0

vec2 offsets[3];

vec4 main_fragment(vec2 uv)
{
    mat2 turns[2];
    turns[0] = mat2(1.0, 0.0, 0.0, 1.0);
    turns[1] = mat2(0.0, -1.0, 1.0, 0.0);
    vec3 tints[2];
    tints[0] = vec3(1.0, 0.5, 0.25);
    tints[1] = vec3(uv.x, 1.0, 0.0);
    Light l = Light(vec3(0.0), mat2(0.0));
    l.rot = turns[uv.x > 0.5 ? 1 : 0];
    l.dir.z = uv.y;
    vec4 acc = vec4(0.0);
    for (int i = 0; i < 3; i++)
    {
        acc += texture2D(decal, uv + offsets[i] * l.rot);
    }
    mat2 none = mat2(0.0);
    return acc / 3.0 * vec4(tints[1], 1.0) + vec4(l.dir + none[1].x, 0.0) + vec4(tints[0], 0.0) * 0.1;
}

void main()
{
    offsets[0] = vec2(0.0, 0.0);
    offsets[1] = vec2(0.01, 0.0);
    offsets[2] = vec2(0.0, 0.01);
    vec4 cg_result = main_fragment(cg_TexCoord0.xy);
    gl_FragColor = cg_result;
}
