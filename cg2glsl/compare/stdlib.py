"""The standard-library differential suite: every Cg built-in, cgc against cg2glsl.

One generated fragment program per function (all its overloads) computes many cases in
one render: pixel column j is input case j, pixel row k is overload (variant) k. Inputs
come from RGBA32F textures A, B, C, D (edge values of the function's domain, a different
case in every lane) and I (small integers), read with nearest filtering at pixel
centres; each variant's result is padded to a float4 and written to an RGBA32F target
that is read back raw. cgc's GLSL and cg2glsl's run through the same driver
(compare/gl.py) on the same GL context, so a difference is a difference in translation.

    python -m cg2glsl.compare.stdlib [--target T] [NAME ...]   # a table; exit 1 on disagreement
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import gl as drv
from .cgc import run_cgc_text
from .iface import from_cgc, from_reflection

W = 64                                # cases per row
INF, NAN = float("inf"), float("nan")

EDGE = [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.25, -0.75, 3.7, -3.7, 1e-30, -1e-30,
        1e-7, -1e-7, 1e20, -1e20, 100.0, -100.0, 7.0, -7.0, 0.999, 1.001, 3.14159, -6.2831, 12.3, 0.1,
        -0.3, 2.0, 4.0, 0.125, 1e-3, -42.5]
SPECIAL = [INF, -INF, NAN]
SMALL = [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.25, -0.75, 0.1, -0.3, 0.999, -0.999,
         1e-7, -1e-7, 2.0, -2.0, 0.75, 0.3, -1.25, 1.75, 3.0, -3.0, 0.6, -0.6, 1.2, -1.8]
POS = [0.0, 1e-30, 1e-7, 1e-3, 0.1, 0.25, 0.5, 0.999, 1.0, 1.001, 1.5, 2.0, 2.5, 3.7, 4.0, 7.0, 12.3,
       100.0, 1e4, 1e20, 0.125, 0.3, 0.75, 10.0, 1000.0]
UNIT = [-1.0, -0.999, -0.75, -0.5, -0.3, -0.1, -1e-7, 0.0, -0.0, 1e-7, 0.1, 0.25, 0.5, 0.6, 0.75, 0.9,
        0.999, 1.0, 0.3, -0.6]
TRIG = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1.5707963, -1.5707963, 3.14159, -3.14159, 6.2831, -6.2831, 10.0,
        -10.0, 0.1, 1e-7, -1e-7, 2.5, -2.5, 4.0, 0.785398, 100.0, -37.0]
HYP = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 2.0, -2.0, 5.0, -5.0, 10.0, -10.0, 20.0, -20.0, 1e-7, -1e-7,
       0.1, -0.1, 3.0, 40.0, -40.0]
EXPO = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, 0.5, -0.5, 1.5, -1.5, 2.7, -2.7, 10.0, -10.0, 20.0, -20.0, 0.9,
        -0.9, 4.0, 100.0, -100.0, 126.0, -126.0]
MAT = [1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 0.25, 1.5, -1.5, 3.0, 0.0, 0.75, -0.75, 1.25, -0.3, 0.6, 2.5,
       -2.25, 0.1, 1.1, -1.7, 0.9]

FLOATS = [("float", 1), ("float1", 1), ("float2", 2), ("float3", 3), ("float4", 4), ("half", 1),
          ("half2", 2), ("half4", 4), ("fixed", 1), ("fixed3", 3), ("fixed4", 4)]
INTS = [("int", 1), ("int2", 2), ("int3", 3), ("int4", 4)]
SW = {1: "x", 2: "xy", 3: "xyz", 4: "xyzw"}


def pad(expr: str, n: int) -> str:
    return expr if n == 4 else f"float4({expr}{', 0' * (4 - n)})"


def arg(v: str, t: str, n: int) -> str:
    return f"(({t}){v}.{SW[n]})"


@dataclass
class Probe:
    name: str                      # the Cg function (key of the table)
    variants: list                 # [(label, float4 expression over a b c d i)]
    domains: tuple = (EDGE,)       # value lists for A, B, C, D
    rtol: float = 1e-4
    atol: float = 1e-6
    extra_decl: str = ""
    note: str = ""
    part: str = ""                 # which overloads, where a probe runs as several programs


def _gen_n(fn, nargs, types=FLOATS, result_scalar=False, letters="abc", bool_result=False):
    out = []
    for t, n in types:
        args = ", ".join(arg(letters[k], t, n) for k in range(nargs))
        rn = 1 if result_scalar else n
        e = f"{fn}({args})"
        if bool_result:
            e = f"(float{rn if rn > 1 else ''})({e})"
        out.append((f"{fn}({', '.join([t] * nargs)})", pad(e, rn)))
    return out


def probes() -> list[Probe]:
    P = []
    add = P.append
    # ---- component-wise, one argument
    for fn, dom in [("abs", EDGE + SPECIAL), ("acos", UNIT), ("asin", UNIT), ("atan", EDGE), ("ceil", EDGE),
                    ("cos", TRIG), ("sin", TRIG), ("tan", TRIG), ("degrees", EDGE), ("radians", EDGE),
                    ("exp", EXPO), ("exp2", EXPO), ("floor", EDGE), ("frac", EDGE), ("log", POS),
                    ("log2", POS), ("log10", POS), ("round", EDGE), ("rsqrt", POS[1:]), ("saturate", EDGE + SPECIAL[:2]),
                    ("sign", EDGE + SPECIAL[:2]), ("sqrt", POS), ("trunc", EDGE), ("normalize", SMALL[2:]),
                    ("sinh", HYP), ("cosh", HYP), ("tanh", HYP)]:
        variants = _gen_n(fn, 1)
        if fn in ("abs", "sign"):
            variants += [(f"{fn}({t})", pad(f"(float{n if n > 1 else ''}){fn}(({t})i.{SW[n]})", n)) for t, n in INTS]
        # cgc computes asin/acos/atan with the Cg reference polynomials (abs error <= 7e-5,
        # asin(0) = 6.7e-5); cg2glsl uses GLSL's built-ins: compared at abs 2e-4
        add(Probe(fn, variants, (dom,), atol=5e-4 if fn in ("asin", "acos", "atan") else 1e-6))
    for fn in ("isnan", "isinf", "isfinite"):
        add(Probe(fn, _gen_n(fn, 1, bool_result=True), (EDGE + SPECIAL * 4,)))
    # ---- two / three arguments
    for fn, doms in [("atan2", ([x for x in EDGE if x != 0 or math.copysign(1, x) > 0], EDGE)), ("fmod", (EDGE, [x for x in EDGE if x != 0] + [0.0])),
                     ("max", (EDGE, EDGE)), ("min", (EDGE, EDGE)), ("pow", (POS, EXPO)), ("step", (EDGE, EDGE)),
                     ("ldexp", (SMALL, EXPO))]:
        variants = _gen_n(fn, 2)
        if fn in ("max", "min"):
            variants += [(f"{fn}({t}, {t})", pad(f"(float{n if n > 1 else ''}){fn}(({t})i.{SW[n]}, ({t})i.{SW[n][::-1] if n > 1 else 'y'})", n)) for t, n in INTS]
        if fn == "ldexp":
            variants += [(f"ldexp({t}, int)", pad(f"ldexp(({t})a.{SW[n]}, (int{n if n > 1 else ''})i.{SW[n]})", n)) for t, n in FLOATS[:5]]
        add(Probe(fn, variants, doms, atol=2e-4 if fn == "atan2" else 1e-6))
    for fn, doms in [("clamp", (EDGE, [x for x in SMALL if x <= 0], [x for x in POS if x < 1e3])),
                     ("lerp", (SMALL + [100.0, -42.5], SMALL, SMALL)),
                     ("smoothstep", ([-1.0, 0.0, 0.2, -0.5], [1.0, 2.0, 0.9, 0.5], EDGE))]:
        variants = _gen_n(fn, 3)
        if fn == "clamp":
            variants += [(f"clamp({t}, {t}, {t})", pad(f"(float{n if n > 1 else ''})clamp(({t})i.{SW[n]}, -2, 3)", n)) for t, n in INTS]
            variants += [("clamp(float4, float, float)", "clamp(a, b.x, b.x + c.x)")]
        if fn == "lerp":
            variants += [("lerp(float4, float4, float)", "lerp(a, b, c.x)")]
        add(Probe(fn, variants, doms))
    # ---- where GLSL leaves a case undefined and Cg does not (or cgc emits the same GLSL): inputs
    # that reach the case; the probes share the function's name, so its known deviations apply
    add(Probe("clamp", _gen_n("clamp", 3) + [("clamp(float4, float, float), bounds in any order",
                                              "clamp(a, b.x, c.x)")], (EDGE, SMALL, SMALL),
              note="bounds in either order: Cg's max(a, min(b, x))"))
    add(Probe("smoothstep", _gen_n("smoothstep", 3) + [("smoothstep(float, float, float4), edge0 >= edge1",
                                                        "smoothstep(a.x, b.x, c)")],
              ([1.0, 2.0, 0.5, 0.3, 0.0, -1.0], [0.0, -1.0, 0.5, 0.3, 0.2, -2.0], EDGE),
              note="edge0 >= edge1 (equal edges divide by zero in Cg's formula too)"))
    add(Probe("pow", _gen_n("pow", 2), ([-2.0, -1.0, -0.5, 0.0, -0.0, -3.7], [2.0, 3.0, 0.5, -1.0, 0.0, 1.0]),
              note="negative and zero bases: cgc emits GLSL pow as well"))
    add(Probe("log", _gen_n("log", 1), ([0.0, -0.0, -1.0, -1e-30],), note="log of 0 and negatives"))
    div = [-4.0, -3.0, -2.0, -1.0, 1.0, 2.0, 3.0, 5.0]
    add(Probe("int / %", [(f"{t} {op} {t}", pad(f"(float{n if n > 1 else ''})(({t})i.{SW[n]} {op} ({t})b.{SW[n]})", n))
                          for op in ("/", "%") for t, n in INTS], (EDGE, div),
              note="integer division and remainder of negative operands truncate, as in C"))
    # ---- geometric
    V = [(t, n) for t, n in FLOATS if n > 1 or t == "float"]
    add(Probe("dot", _gen_n("dot", 2, V, result_scalar=True), (SMALL, SMALL)))
    add(Probe("length", _gen_n("length", 1, V, result_scalar=True), (SMALL,)))
    add(Probe("distance", _gen_n("distance", 2, V, result_scalar=True), (SMALL, SMALL)))
    add(Probe("cross", [("cross(float3, float3)", pad("cross(a.xyz, b.xyz)", 3)),
                        ("cross(half3, half3)", pad("cross((half3)a.xyz, (half3)b.xyz)", 3))], (SMALL, SMALL)))
    add(Probe("reflect", _gen_n("reflect", 2, [(t, n) for t, n in V if t.startswith("float")]), (SMALL, SMALL)))
    add(Probe("refract", [(f"refract({t}, {t}, float)", pad(f"refract(normalize({arg('a', t, n)}), normalize({arg('b', t, n)}), c.x)", n))
                          for t, n in V if n >= 2], (SMALL[2:], SMALL[2:], [0.5, 0.9, 1.0, 1.33, 0.66, 2.0, 1.5])))
    add(Probe("faceforward", _gen_n("faceforward", 3, V), (SMALL, SMALL, SMALL)))
    add(Probe("lit", [("lit(float, float, float)", "lit(a.x, b.x, c.x)"), ("lit(half, half, half)", "lit((half)a.x, (half)b.x, (half)c.x)")],
              (SMALL, SMALL, [0.0, 1.0, 2.0, 8.0, 0.5, 32.0, 3.0])))
    add(Probe("any", [(f"any({t})", pad(f"(float)any(({t}){'a'}.{SW[n]})", 1)) for t, n in FLOATS[:5] + INTS]
              + [("any(bool4)", pad("(float)any(a > b)", 1)), ("any(bool)", pad("(float)any(a.x > b.x)", 1))],
              ([0.0, 0.0, 1.0, 0.0, -0.5, 0.0, 0.0, 0.0, 2.0], SMALL)))
    add(Probe("all", [(f"all({t})", pad(f"(float)all(({t}){'a'}.{SW[n]})", 1)) for t, n in FLOATS[:5] + INTS]
              + [("all(bool4)", pad("(float)all(a > b)", 1)), ("all(bool)", pad("(float)all(a.x > b.x)", 1))],
              ([1.0, 2.0, 0.0, -1.0, 0.5, 1.0, 3.0, 1.0], SMALL)))
    # ---- out parameters: value and out value in separate lanes (or rows for 4-vectors)
    for fn, dom in [("modf", EDGE), ("frexp", [x for x in EDGE if abs(x) < 1e19 and x not in (1e-30, -1e-30)])]:
        vs = []
        for t, n in FLOATS:
            et = t if fn == "modf" else f"int{n if n > 1 else ''}"
            if t.endswith("1"):
                et = t if fn == "modf" else "int1"
            body = f"{et} o; {t} r = {fn}({arg('a', t, n)}, o);"
            if n <= 2:
                vs.append((f"{fn}({t}, out {et})", f"f_{fn}_{t}(a)", (t, n, body, f"float4(r, o{', 0, 0' if n == 1 else ''})" if n == 1 else "float4(r, o)")))
            else:
                vs.append((f"{fn}({t}, out {et}) value", f"f_{fn}_{t}_v(a)", (t, n, body, pad("r", n))))
                vs.append((f"{fn}({t}, out {et}) out", f"f_{fn}_{t}_o(a)", (t, n, body, pad("o", n))))
        add(_with_functions(fn, vs, (dom,)))
    sv = []
    for t, n in FLOATS:
        body = f"{t} s, c; sincos({arg('a', t, n)}, s, c);"
        if n <= 2:
            sv.append((f"sincos({t})", f"f_sincos_{t}(a)", (t, n, body, f"float4(s, c, 0, 0)" if n == 1 else "float4(s, c)")))
        else:
            sv.append((f"sincos({t}) sin", f"f_sincos_{t}_v(a)", (t, n, body, pad("s", n))))
            sv.append((f"sincos({t}) cos", f"f_sincos_{t}_o(a)", (t, n, body, pad("c", n))))
    add(_with_functions("sincos", sv, (TRIG,)))
    # ---- matrices: rows of a float4x4 from textures a, b, c, d
    M = {2: "float2x2(a.xy, b.xy)", 3: "float3x3(a.xyz, b.xyz, c.xyz)", 4: "float4x4(a, b, c, d)"}
    md = (MAT, MAT[3:] + MAT[:3], MAT[7:] + MAT[:7], MAT[11:] + MAT[:11])
    add(Probe("determinant", [(f"determinant(float{n}x{n})", pad(f"determinant({M[n]})", 1)) for n in (2, 3, 4)]
              + [("determinant(half3x3)", pad("determinant((half3x3)" + M[3] + ")", 1))], md))
    shapes = [(r, c) for r in (2, 3, 4) for c in (2, 3, 4)]
    rows_of = {2: "ab", 3: "abc", 4: "abcd"}
    def mat(r, c):
        return f"float{r}x{c}(" + ", ".join(f"{x}.{SW[c]}" for x in rows_of[r]) + ")"
    tv = []
    for r, c in shapes:
        for k in range(c):
            tv.append((f"transpose(float{r}x{c})[{k}]", pad(f"transpose({mat(r, c)})[{k}]", r)))
    add(Probe("transpose", tv, md))
    iv = []
    for n in (2, 3, 4):
        for k in range(n):
            iv.append((f"inverse(float{n}x{n})[{k}]", pad(f"inverse({M[n]})[{k}]", n)))
    add(Probe("inverse", iv, md, rtol=2e-4, atol=1e-5))
    mv = []
    for r, c in shapes:
        mv.append((f"mul(float{r}x{c}, float{c})", pad(f"mul({mat(r, c)}, d.{SW[c]})", r)))
        mv.append((f"mul(float{r}, float{r}x{c})", pad(f"mul(d.{SW[r]}, {mat(r, c)})", c)))
    for r, c in ((2, 3), (3, 4), (4, 4), (4, 2)):
        other = f"float{c}x{r}(" + ", ".join(f"{x}.{SW[r]}" for x in "dcba"[:c]) + ")"
        for k in range(r):
            mv.append((f"mul(float{r}x{c}, float{c}x{r})[{k}]", pad(f"mul({mat(r, c)}, {other})[{k}]", r)))
    mv.append(("mul(float4, float4)", pad("mul(a, b)", 1)))
    add(Probe("mul", mv, md))
    # ---- derivatives (fragment only): of a smooth function of the pixel position
    for fn in ("ddx", "ddy", "fwidth"):
        add(Probe(fn, [(f"{fn}({t})", pad(f"{fn}(({t})(a.{SW[n]} * wpos.x * wpos.y))", n)) for t, n in FLOATS[:5] + FLOATS[7:8]],
                  (SMALL,)))
    return P


def _with_functions(name, vs, domains):
    """Variants that need statements (out parameters): each gets a small Cg function."""
    decls = []
    variants = []
    for label, call, (t, n, body, ret) in vs:
        fname = call.split("(")[0]
        decls.append(f"float4 {fname}(float4 a)\n{{\n    {body}\n    return {ret};\n}}")
        variants.append((label, call))
    return Probe(name, variants, domains, extra_decl="\n".join(decls))


# ---- texture functions: one program per sampler kind --------------------------------

TEX_KINDS = {
    "1D": ("sampler1D", [("tex1D(s, float)", "tex1D(s, a.x)"), ("tex1Dproj(s, float2)", "tex1Dproj(s, float2(a.x, b.w))"),
                         ("tex1Dlod(s, float4)", "tex1Dlod(s, float4(a.x, 0, 0, b.x))"),
                         ("tex1Dbias(s, float4)", "tex1Dbias(s, float4(a.x, 0, 0, b.x))"),
                         ("tex1D(s, float, dx, dy)", "tex1D(s, a.x, b.x * 0.05, b.y * 0.05)"),
                         ("tex1Dsize(s, int)", "(float4)(tex1Dsize(s, 0).xyzz)"),
                         ("tex1Dfetch(s, int4)", "tex1Dfetch(s, int4(abs(i.x) * 5, 0, 0, 0))")]),
    "2D": ("sampler2D", [("tex2D(s, float2)", "tex2D(s, a.xy)"), ("tex2Dproj(s, float3)", "tex2Dproj(s, float3(a.xy, b.w))"),
                         ("tex2Dlod(s, float4)", "tex2Dlod(s, float4(a.xy, 0, b.x))"),
                         ("tex2Dbias(s, float4)", "tex2Dbias(s, float4(a.xy, 0, b.x))"),
                         ("tex2D(s, float2, dx, dy)", "tex2D(s, a.xy, b.xy * 0.05, b.yx * 0.05)"),
                         ("tex2Dsize(s, int)", "(float4)(tex2Dsize(s, 1).xyzz)"),
                         ("tex2Dfetch(s, int4)", "tex2Dfetch(s, int4(abs(i.xy) * 5, 0, 0))"),
                         ("tex2D(half2)", "tex2D(s, (half2)a.xy)")]),
    "3D": ("sampler3D", [("tex3D(s, float3)", "tex3D(s, a.xyz)"), ("tex3Dproj(s, float4)", "tex3Dproj(s, float4(a.xyz, b.w))"),
                         ("tex3Dlod(s, float4)", "tex3Dlod(s, float4(a.xyz, b.x))"),
                         ("tex3Dbias(s, float4)", "tex3Dbias(s, float4(a.xyz, b.x))"),
                         ("tex3D(s, float3, dx, dy)", "tex3D(s, a.xyz, b.xyz * 0.05, b.zyx * 0.05)"),
                         ("tex3Dsize(s, int)", "(float4)(tex3Dsize(s, 0).xyzz)"),
                         ("tex3Dfetch(s, int4)", "tex3Dfetch(s, int4(abs(i.xyz), 0))")]),
    "CUBE": ("samplerCUBE", [("texCUBE(s, float3)", "texCUBE(s, a.xyz)"),
                             ("texCUBElod(s, float4)", "texCUBElod(s, float4(a.xyz, b.x))"),
                             ("texCUBEbias(s, float4)", "texCUBEbias(s, float4(a.xyz, b.x))"),
                             ("texCUBE(s, float3, dx, dy)", "texCUBE(s, a.xyz, b.xyz * 0.05, b.zyx * 0.05)"),
                             ("texCUBEsize(s, int)", "(float4)(texCUBEsize(s, 0).xyzz)")]),
    "RECT": ("samplerRECT", [("texRECT(s, float2)", "texRECT(s, a.xy * 64)"),
                             ("texRECTproj(s, float3)", "texRECTproj(s, float3(a.xy * 64, b.w))"),
                             ]),
    "2DSHADOW": ("sampler2D", [("tex2D(s, float3) shadow", "tex2D(s, float3(a.xy, b.z))"),
                               ]),
}
TEX_COORDS = [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 0.33, 0.66, 0.05, 0.95, 0.4, 0.6, -0.2, 1.2, 0.15, 0.85]
TEX_B = [0.5, 1.0, 2.0, 0.0, 1.5, 0.25, 0.75, 3.0, 0.9, 1.25]


def texture_probes():
    return [Probe(f"tex ({k})", v, (TEX_COORDS, TEX_B), rtol=0, atol=1.5 / 255) for k, (_s, v) in TEX_KINDS.items()]


def _inputs(domains, nrows):
    rng = np.random.default_rng(12345)
    data = []
    for t in range(4):
        dom = list(domains[t] if t < len(domains) else domains[-1])
        arr = np.zeros((nrows, W, 4), np.float32)
        for lane in range(4):
            off = (7 * lane + 3 * t)
            perm = [(j + off) % len(dom) for j in range(W)]
            if t > 0 and len(dom) > 1 and lane == 0:
                perm = list(rng.permutation(W) % len(dom))
            arr[:, :, lane] = np.array([dom[p] for p in perm], np.float32)[None, :]
        data.append(arr)
    ints = np.tile(((np.arange(W)[:, None] * np.array([1, 3, 5, 7]) % 11) - 5).astype(np.float32)[None], (nrows, 1, 1))
    data.append(ints)
    return data


def source(p: Probe, sampler_decl: str = "") -> str:
    h = len(p.variants)
    lines = [p.extra_decl, "",
             "float4 main(float4 wpos : WPOS, uniform sampler2D A, uniform sampler2D B, uniform sampler2D C,",
             f"            uniform sampler2D D, uniform sampler2D I{', ' + sampler_decl if sampler_decl else ''}) : COLOR",
             "{",
             f"    float2 uv = wpos.xy / float2({W}.0, {h}.0);",
             "    float4 a = tex2D(A, uv);", "    float4 b = tex2D(B, uv);",
             "    float4 c = tex2D(C, uv);", "    float4 d = tex2D(D, uv);",
             "    int4 i = (int4)tex2D(I, uv);",
             "    float4 r = float4(0, 0, 0, 0);"]
    for k, (_label, expr) in enumerate(p.variants):
        kw = "if" if k == 0 else "else if"
        lines.append(f"    {kw} (wpos.y < {k + 1}.0) r = {expr};")
    lines += ["    return r;", "}", ""]
    return "\n".join(lines)


LACKS = "target lacks it"             # refused with a diagnostic that says the target lacks the construct


@dataclass
class ProbeResult:
    probe: Probe
    status: str                          # agree | disagree | cannot compare | LACKS
    reason: str = ""
    bad: list = field(default_factory=list)    # (variant label, case column, lane, inputs, cgc, ours)
    seconds: float = 0.0


def run_probe(p: Probe, ctx=None, *, sampler: tuple | None = None, mutate=None, target: str = "330") -> ProbeResult:
    """Compile p with both compilers (ours for `target`), render, compare. `mutate(glsl) -> glsl`
    (tests) damages ours."""
    from ..compiler import Source
    t0 = time.time()
    ctx = ctx or _context()
    sdecl = ""
    textures = {}
    if sampler is not None:
        sdecl = f"uniform {sampler[0]} s"
    text = source(p, sdecl)
    cg = run_cgc_text(text, "main", "fragment")
    if not cg.ok:
        return ProbeResult(p, "cannot compare", "cgc rejects it: " + cg.messages.strip().splitlines()[-1], seconds=time.time() - t0)
    ours = Source(text, "<stdlib>").translate("main", stage="fragment", target=target)
    if not ours.ok:
        from ..diagnostics import render
        msgs = [render(d, ours.line_map, default_file="<stdlib>").splitlines()[0] for d in ours.errors]
        # an expected refusal: every error says the target lacks the construct (the writer's
        # "unsupported" diagnostics end in "(target T)"); any other error is a real disagreement
        lacks = all(d.code == "unsupported" and d.message.endswith(f"(target {target})") for d in ours.errors)
        return ProbeResult(p, LACKS if lacks else "disagree", "cg2glsl refuses it: " + "; ".join(msgs),
                           seconds=time.time() - t0)
    glsl = mutate(ours.glsl) if mutate else ours.glsl
    h = len(p.variants)
    data = _inputs(p.domains, h)
    for name, arr in zip("ABCDI", data):
        textures[name] = (arr, "nearest")
    if sampler is not None:
        from . import inputs
        kind = sampler[1]
        textures["s"] = (inputs.texture_data("s", "SHADOW" if kind.endswith("SHADOW") else kind, 16), "mipmap")
    ia = from_cgc(cg, "fragment")
    ib = from_reflection(glsl, ours.reflection)
    try:
        ra = drv.render_fragment(ctx, ia, size=(W, h), cells=1, textures=textures)
    except drv.CannotRun as e:
        return ProbeResult(p, "cannot compare", str(e), seconds=time.time() - t0)
    try:
        rb = drv.render_fragment(ctx, ib, size=(W, h), cells=1, textures=textures)
    except drv.CannotRun as e:
        return ProbeResult(p, "disagree", str(e), seconds=time.time() - t0)
    x = ra.colors[0][::-1].astype(np.float64)       # GL rows: row k = variant k
    y = rb.colors[0][::-1].astype(np.float64)
    both_nan = np.isnan(x) & np.isnan(y)
    eq = (x == y) | both_nan
    with np.errstate(invalid="ignore"):
        close = np.abs(x - y) <= p.atol + p.rtol * np.maximum(np.abs(x), np.abs(y))
    ok = eq | np.nan_to_num(close, nan=0).astype(bool)
    # half and fixed: cgc emulates their precision (constants and results rounded); compare
    # those overloads at half precision
    for k, (label, _e) in enumerate(p.variants):
        if "half" in label or "fixed" in label:
            with np.errstate(invalid="ignore"):
                ok[k] |= np.nan_to_num(np.abs(x[k] - y[k]) <= 2e-3 + 2e-3 * np.maximum(np.abs(x[k]), np.abs(y[k])), nan=0).astype(bool)
    bad = []
    known = []
    for k, j, lane in zip(*np.nonzero(~ok)):
        label = p.variants[k][0]
        why = known_deviation(p.name, label, float(x[k, j, lane]))
        if p.name == "int / %" and "%" in label:
            why = _c_remainder(data, k, j, lane, float(y[k, j, lane]))
        if why:
            known.append((label, why))
            continue
        ins = tuple(float(data[t][k, j, lane]) for t in range(3))
        bad.append((p.variants[k][0], int(j), "xyzw"[lane], ins, float(x[k, j, lane]), float(y[k, j, lane])))
    st = "agree" if not bad else "disagree"
    reason = f"{h} overloads x {W} cases" if not bad else f"{len(bad)} values differ"
    if known:
        reason += "; known cgc deviations: " + "; ".join(sorted({f"{l}: {w}" for l, w in known}))
    return ProbeResult(p, st, reason, bad, time.time() - t0)


# Where cgc itself is wrong or less exact, cg2glsl keeps GLSL's (correct) answer. Each entry:
# (function, substring of the overload label) -> why the values differ. docs/stdlib.md lists them.
KNOWN = {
    ("saturate", "half4"): "cgc bug: saturate(half4) truncates to int (max(ivec4(0), ivec4(x)))",
    ("atan", "half4"): "cgc bug: atan(half4) clamps its argument to [-1, 1] through an int overload",
    ("atan2", ""): "cgc's atan2(0, 0) (and with -0) is NaN; GLSL's atan gives a finite angle",
    ("max", "half4"): "cgc bug: max(half4, half4) truncates to int",
    ("clamp", "half4"): "cgc bug: clamp(half4, ...) truncates to int",
    ("smoothstep", "half4"): "cgc bug: smoothstep(half4) clamps through the int overload",
    ("isnan", "fixed"): "cgc's fixed has no NaN (it is a clamped fixed-point type); cg2glsl's fixed is a float",
    ("isinf", "fixed"): "cgc's fixed has no infinity",
    ("isfinite", "fixed"): "cgc's fixed is always finite",
    ("tanh", ""): "cgc computes tanh as (e^2x - 1) / (e^2x + 1), NaN for |x| > 44; GLSL's tanh is +-1",
}


def known_deviation(name: str, label: str, cgc_value: float = 0.0) -> str | None:
    if "half4" in label and name in ("atan2", "saturate", "max", "clamp", "smoothstep", "atan"):
        return ("cgc bug: with half4 arguments cgc picks the int4 overload of min/max inside this "
                "function and truncates the values (e.g. max(ivec4(0), ivec4(x)))")
    if "fixed" in label and (abs(cgc_value) >= 1.99 or name in ("atan2",)):
        return ("cgc's fixed is fixed point in [-2, 2) and clamps values (inputs and intermediates) "
                "to that range; cg2glsl's fixed is a float (lowp on ES)")
    if name in ("tanh", "atan2") and not math.isnan(cgc_value):
        return None
    if ("half" in label or "fixed" in label) and name in ("exp", "sinh", "cosh", "tanh", "radians", "degrees",
                                                         "log", "log10", "exp2", "log2"):
        return ("cgc rounds the constant (e, pi/180, log10(2)) to half/fixed precision, so large "
                "arguments differ by more than half precision")
    for (fn, sub), why in KNOWN.items():
        if fn == name and sub in label:
            return why
    return None


def _c_remainder(data, k, j, lane, ours: float) -> str | None:
    """`(int)i % (int)b` where cgc's differs: cgc writes GLSL's '%', undefined for negative
    operands (Mesa's llvmpipe computes it unsigned: -7 % 3 = 0); cg2glsl's cg_imod is C's, which
    Cg's reference manual names. Known only where ours is exactly C's remainder."""
    a, b = int(data[4][k, j, lane]), int(data[1][k, j, lane])
    if b == 0 or ours != a - b * int(a / b):
        return None
    return "cgc writes GLSL's '%', undefined for negative operands; cg2glsl gives C's remainder (Cg's meaning)"


_ctx = None


def _context():
    global _ctx
    if _ctx is None:
        from ..render.harness import get_context
        _ctx = get_context(330)
    return _ctx


def _by_precision(p: Probe) -> list[Probe]:
    """ES 1.00: a probe's float/int overloads and its half/fixed (mediump/lowp) ones as two programs.
    Mesa 22.3's llvmpipe computes a highp branch at fp16 when another branch of the same if/else
    chain calls the same helper (sign/abs inside it) from mediump code, although the program
    defines GL_FRAGMENT_PRECISION_HIGH and declares the helper highp (docs/stdlib.md has the
    8-line reproducer): apart, each overload is still compared at its own tolerance."""
    low = [v for v in p.variants if "half" in v[0] or "fixed" in v[0]]
    high = [v for v in p.variants if v not in low]
    if not low or not high:
        return [p]
    return [Probe(p.name, high, p.domains, p.rtol, p.atol, p.extra_decl, p.note, "float/int"),
            Probe(p.name, low, p.domains, p.rtol, p.atol, p.extra_decl, p.note, "half/fixed")]


def run_all(names=None, target: str = "330"):
    results = []
    for p in probes():
        if names and p.name not in names:
            continue
        for q in (_by_precision(p) if target == "100es" else [p]):
            results.append(run_probe(q, target=target))
    for p, (k, (stype, _v)) in zip(texture_probes(), TEX_KINDS.items()):
        if names and p.name not in names and "tex" not in names:
            continue
        results.append(run_probe(p, sampler=(stype, k), target=target))
    return results


def summary(res, target: str) -> tuple[str, list]:
    """(the verdict line, the real disagreements): refusals where the target lacks the construct
    are counted and listed apart; anything else that does not agree is a disagreement."""
    lacks = sorted({r.probe.name for r in res if r.status == LACKS})
    bad = [r for r in res if r.status not in ("agree", LACKS)]
    n_var = sum(len(r.probe.variants) for r in res)
    n_lacks = sum(r.status == LACKS for r in res)
    listed = f" ({', '.join(lacks)})" if lacks else ""
    return (f"target {target}: {len(res)} programs, {n_var} overload variants, "
            f"{len(res) - n_lacks - len(bad)} agree, {n_lacks} refused as the target lacks them{listed}, "
            f"{len(bad)} disagree"), bad


def main(argv=None):
    args = list(argv if argv is not None else sys.argv[1:])
    target = "330"
    if "--target" in args:                       # python -m cg2glsl.compare.stdlib --target 100es [NAME ...]
        i = args.index("--target")
        target = args[i + 1]
        del args[i:i + 2]
    names = set(args)
    t = time.time()
    res = run_all(names or None, target)
    for r in res:
        name = r.probe.name + (f" [{r.probe.part}]" if r.probe.part else "")
        print(f"{name:14s} {r.status:15s} {r.reason} ({r.seconds:.2f} s)")
        for b in r.bad[:6]:
            print(f"      {b[0]} case {b[1]}.{b[2]} inputs {b[3]}: cgc {b[4]!r} cg2glsl {b[5]!r}")
    line, bad = summary(res, target)
    print(f"{line}, {time.time() - t:.1f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
