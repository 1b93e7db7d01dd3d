// Writes values over 1: a float framebuffer keeps them, RGBA8 clamps.
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
void main() { color = vec4(2.0, 0.5, 0.25, 1.0); }
#endif
