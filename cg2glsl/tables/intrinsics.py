"""The Cg standard library as a table.

Each row is one overload family, written with shape patterns the way
glslang's hlslParseables writes HLSL's intrinsics:

    gF   float scalar or vector; every gF of a row has the same size N
    gI   int scalar or vector (size N)     gB  bool scalar or vector (size N)
    gN   any numeric scalar or vector (size N; float, int or bool)
    F    float scalar                       I   int scalar
    F2 F3 F4 (I2 ...)  fixed-size vectors
    Mq   square float matrix (size bound across the row)
    S1 S2 S3 SC SR SA1 SA2  samplers 1D, 2D, 3D, CUBE, RECT, 1DARRAY, 2DARRAY
    V    void (results only)
    &x   an `out` parameter of pattern x

`emit` says how the call prints in GLSL: a template over the arguments
({0}, {1}, ...; {T} is the result's GLSL type, {T0f} argument 0's as float).
Where targets differ it is a dict keyed by the feature (glsl/features.py)
each form needs, tried in order; "*" is the form for targets without them
(often a `cg_` helper from glsl/helpers.py, emitted once per type used;
None: no form, and the diagnostic names the feature). `mul` and the
texture functions have dedicated rows below; the writer reads them too.
"""
from __future__ import annotations

from ..records import dataclass


@dataclass(frozen=True)
class Intrinsic:
    name: str
    params: tuple[str, ...]
    result: str
    emit: object                        # str template, or {feature: template, ..., "*": fallback}
    stages: str = "vf"                  # "f": fragment only (ddx/ddy, clip, discard-like)
    helper: str | None = None           # key into HELPERS, emitted on use
    note: str = ""
    # Cg's meaning where GLSL's function is undefined for some inputs: the form used unless the
    # bounds (the arguments `bounds` names) are constants in order, where GLSL's means the same
    unordered: object = None
    bounds: tuple = (1, 2)
    helper_arg: int = 0                 # the argument whose type the helper is generated for


def _rows():
    R = []

    def add(name, params, result, emit, **kw):
        R.append(Intrinsic(name, tuple(params.split()) if params else (), result, emit, **kw))

    # ---- same name, same meaning in GLSL
    for fn in ("sin", "cos", "tan", "asin", "acos", "exp", "exp2", "log", "log2", "sqrt",
               "floor", "ceil", "radians", "degrees", "normalize"):
        add(fn, "gF", "gF", f"{fn}({{0}})")
    add("atan", "gF", "gF", "atan({0})")
    add("abs", "gF", "gF", "abs({0})")
    add("abs", "gI", "gI", {"builtins_130": "abs({0})", "*": "{T}(abs({T0f}({0})))"})
    add("sign", "gF", "gF", "sign({0})")
    add("sign", "gI", "gI", {"builtins_130": "sign({0})", "*": "{T}(sign({T0f}({0})))"})
    add("pow", "gF gF", "gF", "pow({0}, {1})")
    add("min", "gF gF", "gF", "min({0}, {1})")
    add("max", "gF gF", "gF", "max({0}, {1})")
    add("min", "gI gI", "gI", {"builtins_130": "min({0}, {1})", "*": "{T}(min({T0f}({0}), {T0f}({1})))"})
    add("max", "gI gI", "gI", {"builtins_130": "max({0}, {1})", "*": "{T}(max({T0f}({0}), {T0f}({1})))"})
    # Cg's clamp is max(a, min(b, x)) (its reference manual; exactly what cgc emits); GLSL's
    # clamp is undefined for a > b (Mesa returns b where Cg returns a)
    add("clamp", "gF gF gF", "gF", "clamp({0}, {1}, {2})", unordered="max({1}, min({2}, {0}))")
    add("clamp", "gI gI gI", "gI", {"builtins_130": "clamp({0}, {1}, {2})",
                                   "*": "{T}(clamp({T0f}({0}), {T0f}({1}), {T0f}({2})))"},
        unordered={"builtins_130": "max({1}, min({2}, {0}))",
                   "*": "{T}(max({T0f}({1}), min({T0f}({2}), {T0f}({0}))))"})
    add("step", "gF gF", "gF", "step({0}, {1})")
    # Cg's smoothstep is its reference implementation (cgc emits it): defined for a >= b too
    add("smoothstep", "gF gF gF", "gF", "smoothstep({0}, {1}, {2})", unordered="cg_smoothstep({0}, {1}, {2})",
        helper="smoothstep", helper_arg=2, bounds=(0, 1))
    add("length", "gF", "F", "length({0})")
    add("distance", "gF gF", "F", "distance({0}, {1})")
    add("dot", "gF gF", "F", "dot({0}, {1})")
    add("dot", "gI gI", "I", "int(dot({T0f}({0}), {T0f}({1})))")
    add("cross", "F3 F3", "F3", "cross({0}, {1})")
    add("reflect", "gF gF", "gF", "reflect({0}, {1})")
    add("refract", "gF gF F", "gF", "refract({0}, {1}, {2})")
    add("faceforward", "gF gF gF", "gF", "faceforward({0}, {1}, {2})")
    add("fwidth", "gF", "gF", "fwidth({0})", stages="f")
    add("ddx", "gF", "gF", "dFdx({0})", stages="f")
    add("ddy", "gF", "gF", "dFdy({0})", stages="f")

    # ---- renamed
    # gp5's fused multiply-add: GLSL's fma() is 4.00 / ES 3.20 only; a * b + c elsewhere (the same to
    # within one rounding, which is what fma() may differ by in GLSL too unless `precise`)
    add("fma", "gF gF gF", "gF", "({0} * {1} + {2})")
    add("lerp", "gF gF gF", "gF", "mix({0}, {1}, {2})")
    add("lerp", "gF gF F", "gF", "mix({0}, {1}, {2})")
    add("clamp", "gF F F", "gF", "clamp({0}, {1}, {2})", unordered="max({T}({1}), min({T}({2}), {0}))")
    add("min", "gF F", "gF", "min({0}, {1})")
    add("max", "gF F", "gF", "max({0}, {1})")
    add("step", "F gF", "gF", "step({0}, {1})")
    add("smoothstep", "F F gF", "gF", "smoothstep({0}, {1}, {2})", unordered="cg_smoothstep({0}, {1}, {2})",
        helper="smoothstep_s", helper_arg=2, bounds=(0, 1))
    add("frac", "gF", "gF", "fract({0})")
    add("rsqrt", "gF", "gF", "inversesqrt({0})")
    add("atan2", "gF gF", "gF", "atan({0}, {1})")
    add("saturate", "gF", "gF", "clamp({0}, 0.0, 1.0)")

    # ---- GLSL spellings cgc accepts (tables/glsl_spellings.py; pinned against cgc)
    add("fract", "gF", "gF", "fract({0})")
    add("mod", "gF gF", "gF", "mod({0}, {1})", note="GLSL's x - y * floor(x / y), as cgc computes it")
    add("mod", "gF F", "gF", "mod({0}, {1})")
    add("mix", "gF gF gF", "gF", "mix({0}, {1}, {2})")
    add("mix", "gF gF F", "gF", "mix({0}, {1}, {2})")
    add("atan", "gF gF", "gF", "atan({0}, {1})")
    add("inversesqrt", "gF", "gF", "inversesqrt({0})")
    add("dFdx", "gF", "gF", "dFdx({0})", stages="f")
    add("dFdy", "gF", "gF", "dFdy({0})", stages="f")
    for fn in ("lessThan", "lessThanEqual", "greaterThan", "greaterThanEqual", "equal", "notEqual"):
        for n in "234":
            add(fn, f"F{n} F{n}", f"B{n}", f"{fn}({{0}}, {{1}})")

    # ---- Cg meaning differs from GLSL's nearest function: helpers
    add("fmod", "gF gF", "gF", "cg_fmod({0}, {1})", helper="fmod",
        note="sign of x, like C's fmod; GLSL's mod() takes the sign of y")
    add("log10", "gF", "gF", "(log2({0}) * 0.30102999566398120)")
    add("round", "gF", "gF", "floor({0} + 0.5)",
        note="halves round up (towards +inf), exactly as cgc's GLSL profiles compute it (floor(x + 0.5))")
    add("trunc", "gF", "gF", {"builtins_130": "trunc({0})", "*": "cg_trunc({0})"}, helper="trunc")
    add("lit", "F F F", "F4", "cg_lit({0}, {1}, {2})", helper="lit")
    add("sincos", "gF &gF &gF", "V", "cg_sincos({0}, {1}, {2})", helper="sincos")
    add("modf", "gF &gF", "gF", {"builtins_130": "modf({0}, {1})", "*": "cg_modf({0}, {1})"}, helper="modf")
    add("frexp", "gF &gF", "gF", "cg_frexp({0}, {1})", helper="frexp")
    add("frexp", "gF &gI", "gF", "cg_frexpi({0}, {1})", helper="frexpi",
        note="cgc's own signature: the exponent is an int (cgc rejects the documented float one)")
    # cgc converts the exponent to int (truncation towards zero) before scaling
    add("ldexp", "gF gF", "gF", {"builtins_130": "({0} * exp2(trunc({1})))", "*": "({0} * exp2(cg_trunc({1})))"},
        helper="trunc")
    add("ldexp", "gF gI", "gF", "({0} * exp2({T0f}({1})))")
    add("isnan", "gF", "gB", {"builtins_130": "isnan({0})", "*": "cg_isnan({0})"}, helper="isnan")
    add("isinf", "gF", "gB", {"builtins_130": "isinf({0})", "*": "cg_isinf({0})"}, helper="isinf")
    add("isfinite", "gF", "gB", "cg_isfinite({0})", helper="isfinite")
    add("sinh", "gF", "gF", {"builtins_130": "sinh({0})", "*": "cg_sinh({0})"}, helper="sinh")
    add("cosh", "gF", "gF", {"builtins_130": "cosh({0})", "*": "cg_cosh({0})"}, helper="cosh")
    add("tanh", "gF", "gF", {"builtins_130": "tanh({0})", "*": "cg_tanh({0})"}, helper="tanh")
    add("any", "gN", "B", "cg_any")        # writer: scalar -> bool(x); vector -> any(bvecN(x))
    add("all", "gN", "B", "cg_all")
    add("clip", "gF", "V", "cg_clip", stages="f")   # writer: if (any(lessThan(x, 0))) discard;

    # ---- matrices (Cg row-major meaning; GLSL matrix columns hold Cg rows)
    add("determinant", "Mq", "F", {"determinant": "determinant({0})", "*": "cg_determinant({0})"}, helper="determinant")
    add("transpose", "M", "Mt", {"transpose": "transpose({0})", "*": "cg_transpose({0})"}, helper="transpose")
    # inverse(M^T) == inverse(M)^T, so GLSL's inverse of the column-stored Cg rows is the Cg inverse
    add("inverse", "Mq", "Mq", {"inverse": "inverse({0})", "*": "cg_inverse({0})"}, helper="inverse")
    return R


INTRINSICS: list[Intrinsic] = _rows()

# mul(): every vector/matrix form. GLSL sees the transposes of Cg's matrices,
# so each Cg product reverses its operands.
MUL_FORMS = {
    ("matrix", "vector"): "{1} * {0}",     # mul(M, v): v as a column, M's rows dotted with v
    ("vector", "matrix"): "{1} * {0}",     # mul(v, M): v as a row
    ("matrix", "matrix"): "{1} * {0}",     # mul(A, B) = A.B  ->  B^T.A^T in GLSL's view
    ("vector", "vector"): "dot({0}, {1})",
    ("scalar", "any"): "{0} * {1}",
}

# ---- textures ----------------------------------------------------------------
# (Cg name, sampler kind, coordinate size, form) -> GLSL
#   form: plain | proj | lod | bias | grad | shadow | shadow_proj | size | fetch
# Cg rule (Reference Manual, tex2D): one coordinate more than the texture has
# dimensions is a shadow comparison; tex*proj divides by the last component.
TEXTURE_DIMS = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3, "RECT": 2, "1DARRAY": 2, "2DARRAY": 3}

TEXTURE_FUNCS = {}
for _kind in ("1D", "2D", "3D", "CUBE", "RECT", "1DARRAY", "2DARRAY"):
    _suffix = _kind
    TEXTURE_FUNCS[f"tex{_suffix}"] = (_kind, "plain")
    TEXTURE_FUNCS[f"tex{_suffix}proj"] = (_kind, "proj")
    TEXTURE_FUNCS[f"tex{_suffix}lod"] = (_kind, "lod")
    TEXTURE_FUNCS[f"tex{_suffix}bias"] = (_kind, "bias")
    TEXTURE_FUNCS[f"tex{_suffix}size"] = (_kind, "size")
    TEXTURE_FUNCS[f"tex{_suffix}fetch"] = (_kind, "fetch")

# Lookups with the result's precision and size in the name, which cgc takes (probed with cgc 3.1,
# glslf): h (half), f (float), x (fixed) then 1-4, before tex1D/2D/3D/CUBE/RECT and their proj
# forms: `h3tex2D(s, uv)` is `(half3)tex2D(s, uv)`. No lod/bias/size/fetch or ARRAY forms, no
# i/u/b prefixes. name -> (the plain lookup, result base, components)
PRECISION_LOOKUPS = {
    f"{p}{n}{base}{form}": (f"{base}{form}", {"h": "half", "f": "float", "x": "fixed"}[p], n)
    for p in "hfx" for n in (1, 2, 3, 4)
    for base in ("tex1D", "tex2D", "tex3D", "texCUBE", "texRECT") for form in ("", "proj")
}

# Legacy (GLSL 1.10) names per sampler kind.
LEGACY_TEXTURE = {"1D": "texture1D", "2D": "texture2D", "3D": "texture3D", "CUBE": "textureCube",
                  "RECT": "texture2DRect"}
LEGACY_SHADOW = {"1D": "shadow1D", "2D": "shadow2D", "RECT": "shadow2DRect"}

def by_name() -> dict[str, list[Intrinsic]]:
    table: dict[str, list[Intrinsic]] = {}
    for row in INTRINSICS:
        table.setdefault(row.name, []).append(row)
    return table


INTRINSICS_BY_NAME = by_name()
ALL_NAMES = set(INTRINSICS_BY_NAME) | {"mul"} | set(TEXTURE_FUNCS) | set(PRECISION_LOOKUPS)
