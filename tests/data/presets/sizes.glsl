// InputSize, TextureSize and OutputSize as colours (/ 1024).
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform vec2 InputSize;
uniform vec2 TextureSize;
uniform vec2 OutputSize;
void main() { color = vec4(InputSize.x, TextureSize.x, OutputSize.x, OutputSize.y) / 1024.0; }
#endif
