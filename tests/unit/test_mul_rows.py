"""mul() with a non-square matrix built from its rows, on targets without non-square matrices."""
from __future__ import annotations

import pytest

from cg2glsl.compiler import compile

from conftest import needs_glslang

SRC = """
float4 main(float2 uv : TEXCOORD0, uniform sampler2D s, uniform float4 w) : COLOR
{
    float3 a = tex2D(s, uv).rgb, b = a.gbr, c = a * 0.5, d = a.bgr;
    float3 sum = mul(w, float4x3(a, b, c, d));     // the weights times each row
    float4 dots = mul(float4x3(a, b, c, d), sum);  // each row dotted with a vector
    return float4(sum, 1.0) + dots;
}
"""


@needs_glslang
@pytest.mark.parametrize("target", ["110", "100es"])
def test_rows_expand(target):
    r = compile(SRC, target=target, validate=True)
    assert r.ok, [d.message for d in r.diagnostics]
    assert "vec3 sum = w.x * a + w.y * b + w.z * c + w.w * d;" in r.glsl
    assert "vec4 dots = vec4(dot(a, sum), dot(b, sum), dot(c, sum), dot(d, sum));" in r.glsl


def test_impure_vector_goes_through_the_helper():
    # w * 2.0 would be computed once per row: the matrix is built (rows) and cg_mul takes both once
    src = SRC.replace("mul(w, float4x3", "mul(w * 2.0, float4x3")
    r = compile(src, target="110")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "vec3 sum = cg_mul(w * 2.0, cg_float4x3(a, b, c, d));" in r.glsl
