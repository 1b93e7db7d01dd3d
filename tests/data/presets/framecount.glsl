// FrameCount and FrameDirection as colours (k / 255).
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform int FrameCount;
uniform int FrameDirection;
void main() { color = vec4(float(FrameCount) / 255.0, float(FrameDirection) / 255.0, 0.0, 1.0); }
#endif
