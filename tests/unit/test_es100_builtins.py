"""GLSL ES 1.00 has GLSL 1.10's built-ins: trunc(), round() and transpose() become helpers there too."""
from __future__ import annotations

import pytest

from cg2glsl.compiler import compile

from conftest import needs_glslang

SRC = """
float4 main(float4 c : COLOR0, uniform float3x3 m) : COLOR
{
    return float4(mul(transpose(m), trunc(c.rgb * 4.0) + round(c.gbr)), 1.0);
}
"""


@needs_glslang
@pytest.mark.parametrize("target", ["100es", "110"])
def test_helpers_on_old_versions(target):
    r = compile(SRC, target=target, validate=True)
    assert r.ok, [d.message for d in r.diagnostics]
    assert "cg_trunc(" in r.glsl and "cg_transpose(" in r.glsl


@needs_glslang
def test_es300_has_them():
    r = compile(SRC, target="300es", validate=True)
    assert r.ok and "trunc(" in r.glsl and "cg_trunc" not in r.glsl
