"""Cg's meaning where GLSL leaves a case undefined: clamp and smoothstep with bounds in any order.

GLSL's clamp(x, a, b) is undefined for a > b and smoothstep(e0, e1, x) for e0 >= e1; Cg defines
both (its reference manual; cgc emits exactly these forms). GLSL's functions are kept where the
bounds are constants in order, for readability. The differential tests are in
tests/compare/test_stdlib.py (inputs that reach the cases).
"""
import pytest

from cg2glsl.compiler import Source

CASES = [
    ("clamp(x, a, b)", "max(a, min(b, x))"),
    ("clamp(x, 0.0, 1.0)", "clamp(x, 0.0, 1.0)"),
    ("clamp(x, LO, 2.0)", "clamp(x, LO, 2.0)"),          # a const in order
    ("clamp(x, 1.0, 0.0)", "max(vec4(1.0), min(vec4(0.0), x))"),
    ("clamp(x, float4(0, 0, 0, 0), float4(1, 2, 3, 4))", "clamp(x, vec4(0.0, 0.0, 0.0, 0.0), vec4(1.0, 2.0, 3.0, 4.0))"),
    ("clamp(x, float4(0, 3, 0, 0), float4(1, 2, 3, 4))", "max(vec4(0.0, 3.0, 0.0, 0.0), min(vec4(1.0, 2.0, 3.0, 4.0), x))"),
    ("clamp(x, a.x, b.x)", "max(vec4(a.x), min(vec4(b.x), x))"),
    ("saturate(x)", "clamp(x, 0.0, 1.0)"),
    ("smoothstep(a, b, x)", "cg_smoothstep(a, b, x)"),
    ("smoothstep(0.0, 1.0, x)", "smoothstep(0.0, 1.0, x)"),
    ("smoothstep(1.0, 1.0, x)", "cg_smoothstep(1.0, 1.0, x)"),   # equal edges: Cg divides by zero
    ("smoothstep(a.x, b.x, x)", "cg_smoothstep(a.x, b.x, x)"),
]


@pytest.mark.parametrize("cg,glsl", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("target", ["110", "330", "100es"])
def test_bounds_in_order_or_not(cg, glsl, target):
    src = ("const float LO = 0.25;\n"
           "float4 main(float4 x : TEXCOORD0, float4 a : TEXCOORD1, float4 b : TEXCOORD2) : COLOR\n"
           f"{{ return {cg}; }}\n")
    r = Source(src, "t.cg").translate("main", target=target)
    assert r.ok, [d.message for d in r.diagnostics]
    assert f"return {glsl};" in r.glsl, r.glsl
