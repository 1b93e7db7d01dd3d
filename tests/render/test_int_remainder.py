"""Integer '%' and '/' of negative operands, rendered on every target.

Cg's meaning is C's: division truncates toward zero and the remainder takes the sign of
the dividend (-7 % 3 = -1, 7 % -3 = 1). GLSL leaves '%' undefined when an operand is
negative; cgc still emits the native operator (`_a%_b`, on glslf and -po version=330
alike), and so does cg2glsl on 1.30+ and ES 3.00, while 1.10, 1.20 and ES 1.00 use
cg_imod (a - b * (a / b)). This measures what Mesa (llvmpipe) gives on each, with the
operands from uniforms so that no compiler folds them.
"""
import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl.targets import TARGETS

pytestmark = pytest.mark.render

PROGRAM = """
float4 main(uniform float4 A, uniform float4 B, uniform float op) : COLOR
{
    int4 a = (int4)A;
    int4 b = (int4)B;
    int s = (int)B.x;
    if (op > 1.5) return (float4)(a % s);     // a vector by a scalar
    return op > 0.5 ? (float4)(a / b) : (float4)(a % b);
}
"""
A = (-7, 7, -7, 7)
B = (3, -3, -3, 3)


def _c(a, b, op):
    q = int(a / b)                 # C truncates toward zero
    return q if op == "/" else a - b * q


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_negative_operands_as_in_c(ctx, target):
    from cg2glsl.render import harness
    if target not in harness.supported_targets(ctx):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    r = Source(PROGRAM, "imod.cg").translate("main", target=target)
    assert r.ok, [d.message for d in r.diagnostics]
    prog = harness.Program(r.glsl, r.reflection)
    for op, sel, divisors in (("%", 0.0, B), ("/", 1.0, B), ("%", 2.0, (B[0],) * 4)):
        res = harness.render_fullscreen(ctx, prog, size=(1, 1), uniforms={"A": A, "B": B, "op": sel})
        got = res.raw[..., :4].reshape(-1, 4)[0]
        want = [_c(a, b, op) for a, b in zip(A, divisors)]
        assert np.array_equal(got, want), (op, sel, got, want, r.glsl)
