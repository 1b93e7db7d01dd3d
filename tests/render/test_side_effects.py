"""Operands with side effects are evaluated exactly once on every target, rendered.

GLSL 1.x has no integer '%' and no vector select, and no target has a vector && or ||:
each is lowered (to a helper call) so that `i++ % 3`, `a[i++] %= 3` and a vector `?:`
whose operands have side effects run those side effects once, as Cg does.
"""
import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl.targets import TARGETS

pytestmark = pytest.mark.render

PROGRAM = """
float4 main(float4 k : TEXCOORD0) : COLOR
{
    int i = (int)k.x;                    // 4
    int r = (i++) % 3;                   // 4 % 3 = 1, i = 5
    int a[4] = {7, 8, 9, 10};
    a[i++ - 4] %= 3;                     // a[1] = 8 % 3 = 2, i = 6
    float g[2] = {k.y, 2.5};             // k.y = 1.75
    g[i++ - 6] %= 0.5;                   // g[0] = 0.25, i = 7
    bool4 c = bool4(true, false, true, false);
    int4 v = c ? int4(i++, 1, 2, 3) : int4(10, 20, 30, 40);   // i = 8, v = (7, 20, 2, 40)
    bool4 l = c && (k > 0.5) || !c;      // (true, true, false, true)
    return float4(r + 10 * a[1], g[0], v.x + 100 * i, v.y + v.z + v.w + 1000 * dot((float4)l, float4(1, 2, 4, 8))) / 1000.0;
}
"""
# Cg's (and C's) answer: each side effect once
EXPECTED = np.array([1 + 10 * 2, 0.25, 7 + 100 * 8, 20 + 2 + 40 + 1000 * (1 + 2 + 8)]) / 1000.0


def _first_pixel(ctx, program: str, target: str, varyings: dict, **inputs):
    """Translate `program` for `target`, draw it over a 4x4 image, and give the first pixel's RGBA."""
    from cg2glsl.render import harness
    if target not in harness.supported_targets(ctx):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    r = Source(program, "side_effects.cg").translate("main", target=target)
    assert r.ok, [d.message for d in r.diagnostics]
    res = harness.render_fullscreen(ctx, harness.Program(r.glsl, r.reflection), size=(4, 4),
                                    varyings=varyings, **inputs)
    return res.raw[..., :4].reshape(-1, 4), r.glsl


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_each_operand_is_evaluated_once(ctx, target):
    got, glsl = _first_pixel(ctx, PROGRAM, target, {"TEXCOORD0": (4.0, 1.75, 0.0, 0.0)})
    assert np.allclose(got, EXPECTED, atol=1e-6), (got[0], EXPECTED, glsl)


LOOKUPS = """
float4 next(inout float4 p) { p.x += 0.25; return p; }
float4 main(float4 k : TEXCOORD0, uniform sampler2D s) : COLOR
{
    float4 p = float4(k.xy, 0, 0);
    float4 a = tex2Dlod(s, next(p));                   // reads its coordinate as .xy and .w
    float4 b = tex2Dbias(s, next(p) + float4(0, 0, 0, 1));
    return float4(p.x, a.w * 0.0 + b.w * 0.0, 0, 1);   // p.x: next() ran twice, not four times
}
"""


@pytest.mark.parametrize("target", ["110", "330", "300es"])   # ES 1.00: llvmpipe lacks EXT_shader_texture_lod
def test_lookup_coordinates_are_evaluated_once(ctx, target):
    from cg2glsl.render import harness
    white = harness.Texture(np.ones((2, 2, 4), np.float32), filter="nearest")
    got, glsl = _first_pixel(ctx, LOOKUPS, target, {"TEXCOORD0": (0.125, 0.5, 0.0, 0.0)}, textures={"s": white})
    assert "cg_tex2Dlod(s, next(p))" in glsl, glsl
    assert np.allclose(got, [0.625, 0.0, 0.0, 1.0], atol=1e-6), (got[0], glsl)


MATRIX_TIMES = """
float4 main(float4 k : TEXCOORD0) : COLOR
{
    float2x2 ms[2] = { float2x2(1, 2, 3, 4), float2x2(5, 6, 7, 8) };
    float2x2 n = float2x2(k.x, k.x, k.y, k.y);        // k = (2, 3)
    int i = 0;
    ms[i++] *= n;                                      // component by component: ms[0] = (2, 4, 9, 12)
    ms[1] *= n;                                        // (10, 12, 21, 24)
    return float4(ms[0][0].y, ms[1][1].x, i, 1) / 100.0;
}
"""


@pytest.mark.parametrize("target", ["110", "330", "100es", "300es"])
def test_matrix_times_target_is_evaluated_once(ctx, target):
    got, glsl = _first_pixel(ctx, MATRIX_TIMES, target, {"TEXCOORD0": (2.0, 3.0, 0.0, 0.0)})
    assert np.allclose(got, np.array([4, 21, 1, 1]) / 100.0, atol=1e-6), (got[0], glsl)


MATRIX_CASTS = """
float4 main(float4 k : TEXCOORD0, uniform float3x3 big) : COLOR
{
    int i = (int)k.x;                                  // 1
    float3x3 m = (float3x3)(k.y * (i++));              // every element 2 * 1, i = 2
    float4x3 w = (float4x3)(i++);                      // every element 2, i = 3 (rows on 1.x/ES 1.00)
    float2x2 n = (float2x2)(big * (float)(i++));       // upper-left of big * 3, i = 4 (rows on 1.10)
    return float4(m[2][1], w[3][2], n[1][0], i) / 100.0;
}
"""


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_matrix_cast_operands_are_evaluated_once(ctx, target):
    """A scalar cast to a matrix is written once per row, and GLSL 1.10 takes a smaller matrix's rows one
    by one: an operand with side effects goes through a helper (cg_fill_*, cg_to_*) instead."""
    big = np.arange(1, 10, dtype=np.float32).reshape(3, 3)          # Cg rows: big[1][0] = 4
    got, glsl = _first_pixel(ctx, MATRIX_CASTS, target, {"TEXCOORD0": (1.0, 2.0, 0.0, 0.0)}, uniforms={"big": big})
    assert np.allclose(got, np.array([2, 2, 4 * 3, 4]) / 100.0, atol=1e-6), (got[0], glsl)
