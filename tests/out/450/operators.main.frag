#version 450 core

// Translated from Cg by cg2glsl: fragment program 'main'

// C operators: arithmetic, comparison, logical, ?:, compound assignment, ++ and --.

layout(location = 0) in vec4 cg_TexCoord0;  // TEXCOORD0
layout(location = 1) in vec4 cg_TexCoord1;  // TEXCOORD1
layout(location = 0) out vec4 cg_FragColor;  // COLOR

vec4 main_(vec4 a, vec4 b)
{
    float x = a.x + a.y - a.z * a.w / b.x;
    float y = -x;
    bool lt = a.x < b.x;
    bool le = a.x <= b.x;
    bool gt = a.x > b.x;
    bool ge = a.x >= b.x;
    bool eq = a.y == b.y;
    bool ne = a.y != b.y;
    bool l = (lt && !gt) || eq ^^ ne;
    int i = 7;
    i += 2;
    i -= 1;
    i *= 3;
    i /= 2;
    i++;
    ++i;
    i--;
    --i;
    float s = l ? x : y;  // scalar condition
    vec4 v = mix(b, a, greaterThan(a, b));  // vector condition, per component
    float c = x * 2.0;
    x *= 2.0;
    x /= 4.0;
    x -= 0.5;
    return v + vec4(s, c, float(i), x) + (le || ge ? 1.0 : 0.0);
}

void main()
{
    vec4 cg_result = main_(cg_TexCoord0, cg_TexCoord1);
    cg_FragColor = cg_result;
}
