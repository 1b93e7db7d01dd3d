"""The language as real shaders use it, compared with cgc by rendering both translations.

Each program exercises one construct the issue lists (structs in and out and
as uniforms, arrays of matrices, out/inout, loops with break/continue,
swizzle writes, overloads, static const tables, samplers passed to
functions, half/fixed arithmetic, matrix constructors, vector comparisons...).
cgc compiles it with -po version=330, cg2glsl with target 330; both run on the
same inputs (cg2glsl.compare) and must agree.
"""
from __future__ import annotations

import shutil

import pytest

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

FRAGMENT = {
    "struct_in_and_uniform": """
struct Material { float3 Kd; float shininess; };
struct V2F { float4 pos : POSITION; float3 n : TEXCOORD0; float3 l : TEXCOORD1; };
float4 main(V2F IN, uniform Material material) : COLOR
{
  float d = max(dot(normalize(IN.n), normalize(IN.l)), 0);
  return float4(material.Kd * pow(d, material.shininess * 0.1), 1);
}""",
    "struct_out": """
struct FOut { float4 color : COLOR0; };
FOut main(float2 uv : TEXCOORD0)
{
  FOut o;
  o.color = float4(uv, uv.x * uv.y, 1);
  return o;
}""",
    "out_and_inout": """
void shade(float3 n, inout float3 c, out float k) { k = saturate(n.z); c = c * k + 0.1; }
float4 main(float3 n : TEXCOORD0, float3 tint : TEXCOORD1) : COLOR
{
  float3 c = tint; float k;
  shade(normalize(n + 0.5), c, k);
  return float4(c, k);
}""",
    "loops_break_continue": """
float4 main(float2 uv : TEXCOORD0) : COLOR
{
  float acc = 0;
  for (int i = 0; i < 8; i++) {
    if (i == 2) continue;
    acc += uv.x * i;
    if (acc > 3) break;
  }
  int j = 0;
  while (j < 3) { acc += 0.05; j++; }
  do { acc *= 0.9; } while (acc > 2);
  return float4(frac(acc), uv.y, 0, 1);
}""",
    "swizzle_writes": """
float4 main(float4 a : TEXCOORD0) : COLOR
{
  float4 c = 0;
  c.xz = a.yx;
  c.w = a.z;
  c.gb += a.ww * 0.5;
  float3 s = a.xxx;
  c.rgb = c.bgr * s;
  return c;
}""",
    "overloads_and_nested_calls": """
float f(float x) { return x * 2; }
float2 f(float2 x) { return x.yx; }
float3 f(float3 x) { return x.zyx * 0.5; }
float4 main(float3 a : TEXCOORD0) : COLOR
{
  return float4(f(f(a.xy)), f(a.z), 1) + float4(f(a), 0);
}""",
    "static_const_table": """
static const float weights[5] = { 0.06, 0.24, 0.4, 0.24, 0.06 };
static const float3 lum = float3(0.299, 0.587, 0.114);
float4 main(float2 uv : TEXCOORD0, uniform sampler2D tex) : COLOR
{
  float4 c = 0;
  for (int i = 0; i < 5; i++) c += weights[i] * tex2D(tex, uv + float2(i - 2, 0) * 0.01);
  return float4(dot(c.rgb, lum).xxx, 1);
}""",
    "sampler_parameter": """
float4 blur(sampler2D s, float2 uv, float r) { return 0.5 * (tex2D(s, uv - r) + tex2D(s, uv + r)); }
float4 main(float2 uv : TEXCOORD0, uniform sampler2D decal) : COLOR
{
  return blur(decal, uv, 0.02);
}""",
    "half_and_fixed": """
float4 main(half2 uv : TEXCOORD0, fixed4 col : COLOR0) : COLOR
{
  half3 h = half3(uv, 0.5h) * 2 - 1;
  fixed3 f = col.rgb * 0.5x;
  return float4(normalize(h) * 0.5 + 0.5 + f * 0.1, 1);
}""",
    "matrix_constructors": """
float4 main(float3 a : TEXCOORD0, float3 b : TEXCOORD1) : COLOR
{
  float3x3 m = float3x3(a, b, cross(a, b));
  float2x2 r = float2x2(0.8, -0.6, 0.6, 0.8);
  float3 v = mul(m, float3(1, 2, 3)) + mul(float3(0.5, 0.25, 1), m);
  float2 w = mul(r, a.xy);
  return float4(v * 0.1 + float3(w, m[1][2]), m._m01 + m._22);
}""",
    "vector_comparisons": """
float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR
{
  bool4 lt = a < b;
  float4 sel = lt ? a : b;
  float any_ = any(a > 0.7) ? 1 : 0;
  float all_ = all(b >= 0) ? 1 : 0;
  return sel * 0.5 + float4(any_, all_, lt.x, !lt.y) * 0.25;
}""",
    "matrix_array_uniform": """
float4 main(float4 p : TEXCOORD0, float4 w : TEXCOORD1, uniform float4x4 palette[3]) : COLOR
{
  float4 q = mul(palette[0], p) * w.x + mul(palette[1], p) * w.y + mul(palette[2], p) * w.z;
  return frac(q * 0.1);
}""",
    "ternary_and_casts": """
float4 main(float4 a : TEXCOORD0) : COLOR
{
  int i = (int)(a.x * 10);
  float3 t = (float3)a;
  float k = a.y > 0.5 ? 1 : -1;
  // abs: cgc writes GLSL's '%', undefined for negative operands (tests/render/test_int_remainder.py)
  return float4(t * k, (float)(abs(i) % 3) / 3 + fmod(-a.z * 5, 2) * 0.1);
}""",
}

VERTEX = {
    "skinning_palette": """
void main(float4 position : POSITION, float4 weights : BLENDWEIGHT, float3 normal : NORMAL,
          out float4 oPosition : POSITION, out float3 oNormal : TEXCOORD0,
          uniform float4x4 modelViewProj, uniform float3x4 bones[2])
{
  float3 p = mul(bones[0], position) * weights.x + mul(bones[1], position) * weights.y;
  oPosition = mul(modelViewProj, float4(p, 1));
  oNormal = mul((float3x3)modelViewProj, normal);
}""",
    "struct_output": """
struct V2F { float4 pos : POSITION; float2 uv : TEXCOORD0; float4 col : COLOR0; };
V2F main(float4 position : POSITION, float2 uv : TEXCOORD0, uniform float4x4 mvp, uniform float time)
{
  V2F o;
  o.pos = mul(mvp, position);
  o.uv = uv * 2 + time;
  float s, c;
  sincos(time + position.x, s, c);
  o.col = float4(s, c, saturate(position.y), 1);
  return o;
}""",
}


def _compare(name, text):
    from cg2glsl.compare.diff import compare_source
    return compare_source(text, f"<language>/{name}.cg", "main")


@needs_cgc
@pytest.mark.render
@pytest.mark.parametrize("name", sorted(FRAGMENT) + sorted(VERTEX))
def test_agrees_with_cgc(name):
    text = FRAGMENT.get(name) or VERTEX[name]
    c = _compare(name, text)
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"
    assert c.stage == ("vertex" if name in VERTEX else "fragment")


BOOL_BITWISE = """
float4 main(float4 k : TEXCOORD0, float4 j : TEXCOORD1) : COLOR
{
  bool a = k.x > 0.5;
  bool2 v = k.xy > 0.5;
  a |= k.y > 0.5;
  a ^= j.z > 0.5;
  v &= k.zw > 0.5;
  v |= j.xy > 0.7;
  v ^= k.xw > j.yx;
  bool3 w = (k.yzw > 0.5) ^ (j.xyz < 0.5);
  bool3 z = w & v.xyx | !w;
  return float4(a, v.x, v.y != z.x, z.y ^ z.z);
}"""


@needs_cgc
@pytest.mark.render
@pytest.mark.parametrize("target", ["110", "330", "300es", "100es"])
def test_bool_vector_bitwise_is_logical_as_in_cgc(target):
    # cgc takes & | ^ (and &= |= ^=) on bools and bool vectors, component by component, through ivecN
    # on every GLSL profile: no integer operators needed, so no "needs GLSL 1.30" on 1.x
    from cg2glsl.compare.diff import compare_source
    c = compare_source(BOOL_BITWISE, "<language>/bool_bitwise.cg", "main", "fragment", target=target)
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"
    assert "notEqual(" in c.ours_glsl and "cg_or(" in c.ours_glsl
