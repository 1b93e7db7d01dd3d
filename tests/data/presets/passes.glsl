// Reads earlier passes by alias (FIRST = pass 0) and relative (PassPrev1 = the pass before), and the original's size.
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform sampler2D FIRSTTexture;
uniform sampler2D PassPrev1Texture;
uniform vec2 OrigInputSize;
uniform vec2 FIRSTInputSize;
void main() {
#ifdef FIRST_ALIAS
    float r = texture(FIRSTTexture, tex.xy).r;
#else
    float r = 0.0;
#endif
    color = vec4(r, texture(PassPrev1Texture, tex.xy).g, OrigInputSize.y / 255.0, FIRSTInputSize.x / 255.0);
}
#endif
