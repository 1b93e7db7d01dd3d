/*
   Demo pass: a scanline-ish effect (public domain).
 */

// Translated from Cg by cg2glsl for RetroArch: demo.cg (main_vertex, main_fragment).
// RetroArch prepends #version, then #define VERTEX or FRAGMENT, and PARAMETER_UNIFORM.

#pragma parameter GAMMA "Gamma" 2.2 1.0 3.0 0.1
#pragma parameter MIX "Orig mix" 0.25 0.0 1.0 0.05

#if defined(VERTEX)

#if __VERSION__ >= 130
#define COMPAT_ATTRIBUTE in
#define COMPAT_VARYING out
#else
#define COMPAT_ATTRIBUTE attribute
#define COMPAT_VARYING varying
#endif

#ifdef GL_ES
#ifdef GL_FRAGMENT_PRECISION_HIGH
#define COMPAT_PRECISION highp
#else
#define COMPAT_PRECISION mediump
#endif
#else
#define COMPAT_PRECISION
#endif

#ifdef PARAMETER_UNIFORM
uniform COMPAT_PRECISION float GAMMA;
uniform COMPAT_PRECISION float MIX;
#else
#define GAMMA 2.2
#define MIX 0.25
#endif

uniform mat4 MVPMatrix;

COMPAT_ATTRIBUTE vec4 VertexCoord;  // POSITION
COMPAT_ATTRIBUTE vec2 TexCoord;  // TEXCOORD0
COMPAT_VARYING vec4 cg_TexCoord0;  // TEXCOORD0

void main_vertex(vec4 position, vec2 tex, out vec4 oPosition, out vec2 oTex)
{
    oPosition = MVPMatrix * position;
    oTex = tex;
}

void main()
{
    vec4 oPosition;
    vec2 oTex;
    main_vertex(VertexCoord, TexCoord, oPosition, oTex);
    gl_Position = oPosition;
    cg_TexCoord0 = vec4(oTex, 0.0, 1.0);
}

#elif defined(FRAGMENT)

#if __VERSION__ >= 130
#define COMPAT_VARYING in
#define COMPAT_TEXTURE texture
#else
#define COMPAT_VARYING varying
#define COMPAT_TEXTURE texture2D
#define FragColor gl_FragColor
#endif

#ifdef GL_ES
#ifdef GL_FRAGMENT_PRECISION_HIGH
#define COMPAT_PRECISION highp
#else
#define COMPAT_PRECISION mediump
#endif
precision COMPAT_PRECISION float;
#else
#define COMPAT_PRECISION
#endif

#if __VERSION__ >= 130
out vec4 FragColor;
#endif

#ifdef PARAMETER_UNIFORM
uniform COMPAT_PRECISION float GAMMA;
uniform COMPAT_PRECISION float MIX;
#else
#define GAMMA 2.2
#define MIX 0.25
#endif

uniform sampler2D MASK;
uniform int FrameCount;
uniform vec2 OutputSize;
uniform vec2 TextureSize;
uniform sampler2D Texture;
uniform sampler2D OrigTexture;
uniform vec2 OrigTextureSize;

COMPAT_VARYING vec4 cg_TexCoord0;  // TEXCOORD0

// brightness of a colour
float luma(vec3 c)
{
    return dot(c, vec3(0.299, 0.587, 0.114));
}

vec4 main_fragment(vec2 tex)
{
    vec3 c = COMPAT_TEXTURE(Texture, tex).rgb;
    vec3 o = COMPAT_TEXTURE(OrigTexture, tex * OrigTextureSize / OrigTextureSize).rgb;
    float line = fract(tex.y * TextureSize.y + float(FrameCount) * 0.5);  // moving lines
    c = mix(c, o, MIX) * (0.75 + 0.25 * line) * COMPAT_TEXTURE(MASK, tex * OutputSize / 4.0).rgb;
    return vec4(pow(c, vec3(1.0 / GAMMA)) * (luma(c) > 0.0 ? 1.0 : 0.0), 1.0);
}

void main()
{
    vec4 cg_result = main_fragment(cg_TexCoord0.xy);
    FragColor = cg_result;
}

#endif
