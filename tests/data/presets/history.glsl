// The previous frame (PrevTexture) left, six frames ago (Prev6Texture) right.
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform sampler2D PrevTexture;
uniform sampler2D Prev6Texture;
void main() { color = tex.x < 0.5 ? texture(PrevTexture, tex.xy) : texture(Prev6Texture, tex.xy); }
#endif
