"""The Cg standard library, one line per built-in form: Cg expression -> GLSL per target.

Each row is `(cg expression, result type, {target: GLSL text or Error(message part)})`; the
uniforms the expressions use are `helpers.ENV` (x y z t: float, u2/v2: float2, u3/v3/n3: float3,
a b c: float4, i j: int, i2: int2, p3: bool3, M: float4x4, N: float3x3, A: float2x3, B: float3x2,
s1 s2 s3 sc sr: samplers).
"""
from __future__ import annotations

import pytest

from helpers import Error, check_expr, glsl_expr

LEGACY = ("110", "120")
MODERN = ("330", "300es")
ALL = LEGACY + MODERN


def same(text, targets=ALL):
    return {t: text for t in targets}


def split(legacy, modern):
    return {**same(legacy, LEGACY), **same(modern, MODERN)}


ROWS = [
    # ---- same name in GLSL
    ("abs(a)", "float4", same("abs(a)")),
    ("sign(a)", "float4", same("sign(a)")),
    ("floor(a)", "float4", same("floor(a)")),
    ("ceil(x)", "float", same("ceil(x)")),
    ("pow(a, b)", "float4", same("pow(a, b)")),
    ("exp(x)", "float", same("exp(x)")),
    ("exp2(a)", "float4", same("exp2(a)")),
    ("log(x)", "float", same("log(x)")),
    ("log2(x)", "float", same("log2(x)")),
    ("sqrt(a)", "float4", same("sqrt(a)")),
    ("min(a, b)", "float4", same("min(a, b)")),
    ("max(x, y)", "float", same("max(x, y)")),
    ("max(a, 0.5)", "float4", same("max(a, 0.5)")),            # Cg's (float4, float) overload
    ("clamp(a, 0, 1)", "float4", same("clamp(a, 0.0, 1.0)")),  # int literals become float
    ("clamp(x, y, z)", "float", same("max(y, min(z, x))")),   # Cg's clamp: bounds in any order
    ("clamp(x, 0.25, 0.5)", "float", same("clamp(x, 0.25, 0.5)")),
    ("step(0.5, a)", "float4", same("step(0.5, a)")),
    ("smoothstep(0, 1, x)", "float", same("smoothstep(0.0, 1.0, x)")),
    ("sin(x)", "float", same("sin(x)")),
    ("asin(x)", "float", same("asin(x)")),
    ("atan(a)", "float4", same("atan(a)")),
    ("degrees(x)", "float", same("degrees(x)")),
    ("radians(a)", "float4", same("radians(a)")),
    ("dot(u3, v3)", "float", same("dot(u3, v3)")),
    ("cross(u3, v3)", "float3", same("cross(u3, v3)")),
    ("length(a)", "float", same("length(a)")),
    ("distance(u3, v3)", "float", same("distance(u3, v3)")),
    ("normalize(u3)", "float3", same("normalize(u3)")),
    ("reflect(u3, n3)", "float3", same("reflect(u3, n3)")),
    ("refract(u3, n3, 0.5)", "float3", same("refract(u3, n3, 0.5)")),
    ("faceforward(n3, u3, v3)", "float3", same("faceforward(n3, u3, v3)")),
    ("fwidth(u2)", "float2", same("fwidth(u2)")),
    ("any(p3)", "bool", same("any(p3)")),
    # ---- renamed
    ("frac(a)", "float4", same("fract(a)")),
    ("lerp(a, b, t)", "float4", same("mix(a, b, t)")),
    ("lerp(a, b, b)", "float4", same("mix(a, b, b)")),
    ("rsqrt(x)", "float", same("inversesqrt(x)")),
    ("atan2(y, x)", "float", same("atan(y, x)")),
    ("saturate(a)", "float4", same("clamp(a, 0.0, 1.0)")),
    ("saturate(x)", "float", same("clamp(x, 0.0, 1.0)")),
    ("ddx(a)", "float4", same("dFdx(a)")),
    ("ddy(x)", "float", same("dFdy(x)")),
    # ---- Cg meaning differs: expansions and helpers
    ("fmod(x, y)", "float", same("cg_fmod(x, y)")),             # sign of x, not GLSL's mod()
    ("log10(a)", "float4", same("(log2(a) * 0.30102999566398120)")),
    ("ldexp(x, y)", "float", split("(x * exp2(cg_trunc(y)))", "(x * exp2(trunc(y)))")),   # cgc: int exponent
    ("ldexp(x, i)", "float", same("(x * exp2(float(i)))")),
    ("round(a)", "float4", same("floor(a + 0.5)")),             # as cgc's GLSL profiles: halves round up
    ("trunc(a)", "float4", split("cg_trunc(a)", "trunc(a)")),
    ("sinh(x)", "float", split("cg_sinh(x)", "sinh(x)")),
    ("tanh(a)", "float4", split("cg_tanh(a)", "tanh(a)")),
    ("isnan(a)", "bool4", split("cg_isnan(a)", "isnan(a)")),
    ("isinf(x)", "bool", split("cg_isinf(x)", "isinf(x)")),
    ("isfinite(x)", "bool", same("cg_isfinite(x)")),
    ("all(a)", "bool", same("all(bvec4(a))")),                  # numeric: non-zero components
    ("any(x)", "bool", same("x != 0.0")),
    ("lit(x, y, z)", "float4", same("cg_lit(x, y, z)")),
    # ---- integer overloads (GLSL 1.10/1.20 have float ones only)
    ("abs(i)", "int", split("int(abs(float(i)))", "abs(i)")),
    ("min(i, j)", "int", split("int(min(float(i), float(j)))", "min(i, j)")),
    ("max(i2, i2)", "int2", split("ivec2(max(vec2(i2), vec2(i2)))", "max(i2, i2)")),
    # ---- matrices: GLSL columns hold Cg rows, so every product reverses
    ("mul(M, a)", "float4", same("a * M")),
    ("mul(a, M)", "float4", same("M * a")),
    ("mul(M, M)", "float4x4", same("M * M")),
    ("mul(a, b)", "float", same("dot(a, b)")),
    # 1.10: a non-square uniform is cgc's rows of vectors, multiplied by dot products or a weighted sum
    ("mul(A, u3)", "float2", {"110": "vec2(dot(A[0], u3), dot(A[1], u3))", "120": "u3 * A",
                              "330": "u3 * A", "300es": "u3 * A"}),
    ("mul(u2, A)", "float3", {"110": "u2.x * A[0] + u2.y * A[1]", "120": "A * u2", "330": "A * u2",
                              "300es": "A * u2"}),
    ("mul(A, B)", "float2x2", {"110": "cg_mul(cg_float2x3(A[0], A[1]), cg_float3x2(B[0], B[1], B[2]))",
                               "120": "B * A", "330": "B * A", "300es": "B * A"}),
    ("M * M", "float4x4", same("matrixCompMult(M, M)")),        # Cg's * is component-wise
    ("M * 2", "float4x4", same("M * 2.0")),
    ("determinant(N)", "float", split("cg_determinant(N)", "determinant(N)")),
    ("transpose(M)", "float4x4", {"110": "cg_transpose(M)", "120": "transpose(M)", "330": "transpose(M)",
                                  "300es": "transpose(M)"}),
    ("transpose(A)", "float3x2", {"330": "transpose(A)", "300es": "transpose(A)"}),
    # ---- textures
    ("tex1D(s1, x)", "float4", {**same("texture1D(s1, x)", LEGACY), "330": "texture(s1, x)",
                                "300es": "texture(s1, vec2(x, 0.5))"}),   # ES: one texel high 2D
    ("tex1Dproj(s1, u2)", "float4", {**same("texture1DProj(s1, u2)", LEGACY), "330": "textureProj(s1, u2)",
                                     "300es": "cg_tex1Dproj(s1, u2)"}),   # helper: u2 is read twice
    ("tex1Dlod(s1, a)", "float4", {**same("texture1DLod(s1, a.x, a.w)", LEGACY),
                                   "330": "textureLod(s1, a.x, a.w)",
                                   "300es": "cg_tex1Dlod(s1, a)"}),
    ("tex2D(s2, u2)", "float4", split("texture2D(s2, u2)", "texture(s2, u2)")),
    # shadow compare: the result in all four lanes on every target (shadow2D's vec4 follows DEPTH_TEXTURE_MODE)
    ("tex2D(s2, u3)", "float4", split("vec4(shadow2D(s2, u3).x)", "vec4(texture(s2, u3))")),
    ("tex2D(s2, u2, v2, u2)", "float4", split("texture2DGradARB(s2, u2, v2, u2)", "textureGrad(s2, u2, v2, u2)")),
    ("tex2Dproj(s2, u3)", "float4", split("texture2DProj(s2, u3)", "textureProj(s2, u3)")),
    ("tex2Dproj(s2, a)", "float4", split("texture2DProj(s2, a)", "textureProj(s2, a)")),
    ("tex2Dlod(s2, a)", "float4", split("texture2DLod(s2, a.xy, a.w)", "textureLod(s2, a.xy, a.w)")),
    ("tex2Dbias(s2, a)", "float4", split("texture2D(s2, a.xy, a.w)", "texture(s2, a.xy, a.w)")),
    ("tex3D(s3, u3)", "float4", split("texture3D(s3, u3)", "texture(s3, u3)")),
    ("tex3Dproj(s3, a)", "float4", split("texture3DProj(s3, a)", "textureProj(s3, a)")),
    ("tex3Dlod(s3, a)", "float4", split("texture3DLod(s3, a.xyz, a.w)", "textureLod(s3, a.xyz, a.w)")),
    ("texCUBE(sc, u3)", "float4", split("textureCube(sc, u3)", "texture(sc, u3)")),
    ("texCUBElod(sc, a)", "float4", split("textureCubeLod(sc, a.xyz, a.w)", "textureLod(sc, a.xyz, a.w)")),
    ("texCUBEbias(sc, a)", "float4", split("textureCube(sc, a.xyz, a.w)", "texture(sc, a.xyz, a.w)")),
    ("texRECT(sr, u2)", "float4", {**same("texture2DRect(sr, u2)", LEGACY), "330": "texture(sr, u2)",
                                   "300es": Error("samplerRECT needs desktop GLSL 1.40 or later (no GLSL ES version has it)")}),
    ("texRECTproj(sr, u3)", "float4", {**same("texture2DRectProj(sr, u3)", LEGACY), "330": "textureProj(sr, u3)",
                                       "300es": Error("samplerRECT needs desktop GLSL 1.40 or later (no GLSL ES version has it)")}),
    # ---- misuse
    ("cross(u2, v2)", "float3", same(Error("no matching overload for 'cross(float2, float2)'"))),
    ("dot(u3)", "float", same(Error("'dot' takes 2 arguments, got 1"))),
]


@pytest.mark.parametrize("expr,rtype,expected", ROWS, ids=[r[0] for r in ROWS])
def test_builtin(expr, rtype, expected):
    check_expr(expr, expected, rtype)


def test_derivatives_are_fragment_only():
    from helpers import errors_of, translate
    r = translate("float4 main(float4 p : POSITION) : POSITION { return p + ddx(p); }", stage="vertex")
    assert not r.ok and "'ddx' is only available in fragment programs" in errors_of(r)


# ---- known bugs: these flip to passing when fixed -------------------------------------------------

def test_abs_int_vector_legacy():
    check_expr("abs(i2)", {"110": "ivec2(abs(vec2(i2)))", "120": "ivec2(abs(vec2(i2)))", "330": "abs(i2)"},
               "int2")


def test_int_modulo_legacy_is_exact():
    for target in LEGACY:
        got = glsl_expr("i % 3", target, "int")
        assert not isinstance(got, Error) and "fmod" not in got, got


def test_transpose_non_square_120():
    assert not isinstance(glsl_expr("transpose(A)", "120", "float3x2"), Error)


def test_texcube_proj():
    assert not isinstance(glsl_expr("texCUBEproj(sc, a)", "330"), Error)


def test_lit_zero_ndotl():
    """Cg (and cgc): specular = NdotL > 0 ? pow(max(0, NdotH), m) : 0, so lit(0, 1, m).z == 0."""
    from helpers import translate
    r = translate("float4 main(float3 a : TEXCOORD0) : COLOR { return lit(a.x, a.y, a.z); }")
    assert r.ok
    assert "NdotL > 0.0" in r.glsl or "NdotL <= 0.0" in r.glsl, r.glsl


def test_tex1dlod_es_no_duplicate():
    got = glsl_expr("tex1Dlod(s1, float4(x, 0, 0, y))", "300es")
    assert got.count("vec4(") <= 1, got


def test_tex1d_grad_es():
    assert not isinstance(glsl_expr("tex1D(s1, x, y, z)", "300es"), Error)


def test_overload_memo_is_keyed_by_argument_types():
    """sema remembers a built-in call's overload by (name, argument types) (sema/builtins._BEST): the
    same built-ins called with other argument types, resolved from the memo, read as when each call
    is resolved afresh (abs(int) on GLSL 1.10 is a helper form, abs(float) the plain one)."""
    from cg2glsl.sema import builtins
    exprs = [("abs(i)", "int"), ("abs(x)", "float"), ("abs(a)", "float4"), ("max(i2, i2)", "int2"),
             ("max(u2, v2)", "float2"), ("dot(u3, v3)", "float"), ("dot(a, b)", "float"), ("lerp(a, b, x)", "float4")]
    fresh = {}
    for e, rtype in exprs:
        builtins._BEST.clear()
        fresh[e] = glsl_expr(e, "110", rtype)
        assert isinstance(fresh[e], str), fresh[e]
    assert fresh["abs(i)"] != fresh["abs(x)"].replace("x", "i")
    for e, rtype in reversed(exprs):       # the memo now holds every one of them
        assert glsl_expr(e, "110", rtype) == fresh[e], e
    assert len(builtins._BEST) >= len(exprs)
