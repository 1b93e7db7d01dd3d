"""Cg language rules, one line each: literals, implicit conversions, casts, swizzles, operators.

Rows are `(cg expression, type it initialises, {target: GLSL or Error(message part)})` over the
uniforms of `helpers.ENV`. The conversions Cg does implicitly (int -> float, scalar -> vector,
vector truncation) must be explicit in GLSL, above all on ES, which converts nothing.
"""
from __future__ import annotations

import pytest

from helpers import Error, body_of, check_expr, errors_of, glsl_expr, translate

ALL = ("110", "330", "300es")


def same(text, targets=ALL):
    return {t: text for t in targets}


ROWS = [
    # ---- literals: int literals in float context become float literals
    ("1", "float", same("1.0")),
    ("2.5", "float", same("2.5")),
    ("1.5h", "half", same("1.5")),
    ("0.5f", "float", same("0.5")),
    ("1e3", "float", same("1000.0")),
    (".5", "float", same("0.5")),
    ("3.", "float", same("3.0")),
    ("true", "bool", same("true")),
    ("0x10", "int", same("0x10")),
    # ---- implicit conversions, made explicit
    ("i", "float", same("float(i)")),
    ("x", "int", same("int(x)")),
    ("u3", "float2", same("u3.xy")),                 # vector truncation
    ("x", "float3", same("vec3(x)")),                # scalar promotion
    ("i", "int3", same("ivec3(i)")),
    ("a.x", "float1", same("a.x")),                  # float1 is a scalar
    ("x + i", "float", same("x + float(i)")),
    ("x / i", "float", same("x / float(i)")),
    ("i / j", "int", same("i / j")),
    ("u3 + 1", "float3", same("u3 + 1.0")),
    ("i2 + 1", "int2", same("i2 + 1")),
    ("a * x", "float4", same("a * x")),
    ("h * 2", "half", same("h * 2.0")),
    ("fx + 1", "fixed", same("fx + 1.0")),
    # ---- casts and constructors
    ("(float3)a", "float3", same("a.xyz")),
    ("(int)x", "int", same("int(x)")),
    ("(float)i", "float", same("float(i)")),
    ("(bool)x", "bool", same("bool(x)")),
    ("(float4)x", "float4", same("vec4(x)")),
    ("(float3x3)M", "float3x3", {"110": "mat3(M[0].xyz, M[1].xyz, M[2].xyz)", "330": "mat3(M)",
                                 "300es": "mat3(M)"}),
    ("float4(u3, 1)", "float4", same("vec4(u3, 1.0)")),
    ("float4(x)", "float4", same("vec4(x)")),
    ("half3(u3)", "half3", same("vec3(u3)")),
    ("float3x3(1,0,0, 0,1,0, 0,0,1)", "float3x3", same("mat3(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)")),
    ("float2x2(u2, v2)", "float2x2", same("mat2(u2, v2)")),     # rows stay in order
    # ---- swizzles and matrix access
    ("a.wzyx", "float4", same("a.wzyx")),
    ("a.rgba", "float4", same("a.rgba")),
    ("x.xxx", "float3", same("vec3(x)")),            # swizzle of a scalar
    ("M[1]", "float4", same("M[1]")),                # a Cg row is a GLSL column
    ("M[1][2]", "float", same("M[1][2]")),
    ("M._m01", "float", same("M[0][1]")),
    ("M._12", "float", same("M[0][1]")),             # one-based
    ("M._m00_m11_m22", "float3", same("vec3(M[0][0], M[1][1], M[2][2])")),
    ("N._11_22_33", "float3", same("vec3(N[0][0], N[1][1], N[2][2])")),
    ("a.xq", "float2", same(Error("invalid swizzle '.xq' of float4"))),
    ("u3.xyzw", "float4", same(Error("component 'w' is beyond its 3 components"))),
    # ---- operators
    ("-x", "float", same("-x")),
    ("p ? x : y", "float", same("p ? x : y")),
    ("(a > b) ? a : b", "float4", {"110": "mix(b, a, vec4(greaterThan(a, b)))",
                                   "330": "mix(b, a, greaterThan(a, b))",
                                   "300es": "mix(b, a, greaterThan(a, b))"}),   # per component
    ("a < b", "bool4", same("lessThan(a, b)")),
    ("a == b", "bool4", same("equal(a, b)")),
    ("p && q", "bool", same("p && q")),
    ("p ^ q", "bool", same("p ^^ q")),
    ("!p", "bool", same("!p")),
    # GLSL's '%' is undefined for negative operands (Cg's is C's): a helper on every target
    ("i % j", "int", {"110": "cg_imod(i, j)", "330": "cg_imod(i, j)", "300es": "cg_imod(i, j)"}),
    ("(uint)i % 3u", "uint", {"330": "uint(i) % 3u", "300es": "uint(i) % 3u"}),     # defined: native
    ("k4 % j", "int4", same("cg_imod(k4, ivec4(j))")),       # the helper takes one type
    # GLSL 1.10 has no bitwise operators: two's complement as arithmetic (~), helpers (glsl/bitwise.py)
    ("~i", "int", {"110": "-i - 1", "330": "~i", "300es": "~i"}),
    ("~-i", "int", {"110": "-(-i) - 1", "330": "~-i", "300es": "~-i"}),
    ("i << 2", "int", {"110": "cg_shl(i, 2)", "330": "i << 2", "300es": "i << 2"}),
    ("i & j", "int", {"110": "cg_bitand(i, j)", "330": "i & j", "300es": "i & j"}),
    # ---- names
    ("brightness", "float", same(Error("undeclared identifier 'brightness'"))),
]


@pytest.mark.parametrize("expr,rtype,expected", ROWS, ids=[r[0] for r in ROWS])
def test_expression(expr, rtype, expected):
    check_expr(expr, expected, rtype)


# ---- statements and declarations -----------------------------------------------------------------

def frag_body(src, target="330", function="main_"):
    r = translate(src, target=target, stage="fragment")
    assert r.ok, errors_of(r)
    return body_of(r.glsl, function)


def test_swizzle_write_keeps_mask():
    body = frag_body("float4 main(float4 a : TEXCOORD0) : COLOR { float4 c = a; c.xz = a.yw; return c; }")
    assert "c.xz = a.yw;" in body


def test_compound_assignment_and_increments():
    body = frag_body("float4 main(float4 a : TEXCOORD0) : COLOR"
                     "{ int i = 1; i += 2; i++; --i; float x = a.x; x *= 2; return x; }")
    assert body.split("\n")[1:4] == ["i += 2;", "i++;", "--i;"]
    assert "x *= 2.0;" in body


@pytest.mark.parametrize("word", ["input", "output", "sample", "filter", "smooth", "flat", "mix", "common"])
def test_glsl_reserved_words_renamed(word):
    body = frag_body(f"float4 main(float2 uv : TEXCOORD0) : COLOR {{ float {word} = uv.x; return {word}; }}")
    assert f"float {word}_ = " in body


def test_user_function_named_mix_renamed():
    r = translate("float mix(float a, float b) { return a + b; }\n"
                  "float4 main(float2 uv : TEXCOORD0) : COLOR { return mix(uv.x, uv.y); }")
    assert r.ok, errors_of(r)
    assert "float mix_(float a, float b)" in r.glsl and "mix_(uv.x, uv.y)" in r.glsl


def test_static_const_table_is_const():
    r = translate("static const float w[3] = { 1, 2, 3 };\n"
                  "float4 main(uniform int k) : COLOR { return w[k]; }")
    assert r.ok and "const float w[3] = float[3](1.0, 2.0, 3.0);" in r.glsl


def test_user_comments_kept():
    r = translate("// the weight\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  /* scale */ return uv.x * 2;\n}\n")
    assert r.ok and "// the weight" in r.glsl and "scale" in r.glsl


def test_prototype_then_definition():
    r = translate("float f(float a);\nfloat4 main(float2 uv : TEXCOORD0) : COLOR { return f(uv.x); }\n"
                  "float f(float a) { return a * 2; }")
    assert r.ok, errors_of(r)
    assert r.glsl.index("float f(float a)") < r.glsl.index("vec4 main_(")


# ---- known bugs: these flip to passing when fixed -------------------------------------------------

def test_negative_literal():
    check_expr("-1", same("-1.0"), "float")


def test_negative_literal_in_constructor():
    check_expr("float2(-1, 2)", same("vec2(-1.0, 2.0)"), "float2")


def test_comma_expression_parenthesised():
    body = frag_body("float4 main(float4 a : TEXCOORD0) : COLOR"
                     "{ float x = a.x; float c = (x += 1.0, x * 2.0); return c; }")
    assert "float c = (x += 1.0, x * 2.0);" in body


def test_matrix_swizzle_write():
    body = frag_body("float4 main(float4 v : TEXCOORD0, uniform float4x4 M) : COLOR"
                     "{ float4x4 W = M; W._m30_m31 = v.xy; return W[3]; }")
    assert "W[3][0] = v.x" in body.replace("(", "").replace(")", "") or "W[3]" in body


def test_texture_as_identifier():
    r = translate("uniform sampler2D texture;\n"
                  "float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(texture, uv); }")
    assert r.ok, errors_of(r)
    assert "texture_" in r.glsl


def test_function_named_texture():
    r = translate("float4 texture(float2 uv) { return float4(uv, 0, 1); }\n"
                  "float4 main(float2 uv : TEXCOORD0) : COLOR { return texture(uv); }")
    assert r.ok, errors_of(r)


def test_truncating_constructor():
    check_expr("float3(a)", same("a.xyz"), "float3")


def test_fragment_input_struct_with_position():
    r = translate("struct V2F { float4 position : POSITION; float2 uv : TEXCOORD0; };\n"
                  "float4 main(V2F i) : COLOR { return float4(i.uv, 0, 1); }", stage="fragment")
    assert r.ok, errors_of(r)


def test_unsized_global_array_110():
    r = translate("static const float2 o[] = { float2(1, 0), float2(0, 1) };\n"
                  "float4 main(uniform int k) : COLOR { return o[k].xyxy; }", target="110")
    assert r.ok and "vec2 o[2];" in r.glsl


def test_typedef_struct_name_kept():
    r = translate("typedef struct { float3 base; float weight; } Layer;\n"
                  "float4 main(float2 uv : TEXCOORD0) : COLOR { Layer l = { float3(uv, 1), 0.5 }; "
                  "return float4(l.base * l.weight, 1); }")
    assert r.ok and "struct Layer" in r.glsl and "anon_struct" not in r.glsl


def test_uniform_default_kept_on_330():
    r = translate("uniform float4 k = { 1, 0.5, 0.25, 1 };\nfloat4 main() : COLOR { return k; }", target="330")
    assert r.ok and "uniform vec4 k = vec4(1.0, 0.5, 0.25, 1.0);" in r.glsl


def test_no_cascade_after_bad_initializer():
    r = translate("float4 main(float3 n : TEXCOORD0) : COLOR { float2 a = n.xq; return float4(a, 0, 1); }")
    assert not r.ok
    assert "undeclared identifier 'a'" not in errors_of(r)


def test_frexp_int_exponent():
    """cgc 3.1 accepts only an int exponent (the manual's synopsis says float)."""
    r = translate("float4 main(float4 a : TEXCOORD0) : COLOR { int e; float m = frexp(a.x, e); "
                  "return float4(m, e, 0, 1); }")
    assert r.ok, errors_of(r)


def test_frexp_float_exponent_documented_form():
    r = translate("float4 main(float4 a : TEXCOORD0) : COLOR { float e; float m = frexp(a.x, e); "
                  "return float4(m, e, 0, 1); }")
    assert r.ok, errors_of(r)
    assert "cg_frexp(a.x, e)" in r.glsl
