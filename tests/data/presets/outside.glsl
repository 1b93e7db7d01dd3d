// Samples its input shifted by half the image: the wrap mode decides what comes back.
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform sampler2D Texture;
uniform vec2 InputSize;
uniform vec2 TextureSize;
void main() { color = texture(Texture, tex.xy + vec2(0.5 * InputSize.x / TextureSize.x, 0.0)); }
#endif
