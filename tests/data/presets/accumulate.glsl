// Adds 1/255 to what this pass wrote last frame (feedback_pass).
#if defined(VERTEX)
in vec4 VertexCoord;
in vec4 TexCoord;
out vec4 tex;
uniform mat4 MVPMatrix;
void main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }
#elif defined(FRAGMENT)
in vec4 tex;
out vec4 color;
uniform sampler2D FeedbackTexture;
void main() { color = texture(FeedbackTexture, tex.xy) + vec4(1.0 / 255.0, 2.0 / 255.0, 0.0, 1.0); }
#endif
