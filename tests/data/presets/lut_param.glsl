#pragma parameter GAIN "Gain" 0.5 0.0 1.0 0.05
#pragma parameter OFFSET "Offset" 0.0 0.0 1.0 0.05
// The look-up texture (at LUTTexCoord) times GAIN plus OFFSET (parameters behind PARAMETER_UNIFORM as RetroArch has them).
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
in vec2 LUTTexCoord;
out vec4 tex;
out vec2 lut;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; lut = LUTTexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
in vec2 lut;
out vec4 color;
uniform sampler2D Stripes;
#ifdef PARAMETER_UNIFORM
uniform float GAIN;
uniform float OFFSET;
#else
#define GAIN 0.5
#define OFFSET 0.0
#endif
void main() { color = vec4(texture(Stripes, lut).rgb * GAIN + OFFSET, 1.0); }
#endif
