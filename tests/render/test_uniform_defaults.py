"""A uniform with a default (a Cg global with an initializer) that the host never sets,
rendered on the targets without uniform initializers (110, ES): the program sees its
default, as under Cg's runtime, because --uniform-defaults const (the default) made it a
constant. With --uniform-defaults uniform it stays a uniform and reads zero until the host
sets it from --reflect's "default" (the option's documented price). (Targets with uniform
initializers keep `uniform T x = ...;`; the harness zeroes unset uniforms, as a cached
program must be reset, so it cannot show GL's initial value there.)"""
import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl import targets as tg

pytestmark = pytest.mark.render

PROGRAM = """
uniform float3x3 M = float3x3(0, 1, 0,  0, 0, 1,  1, 0, 0);   // row by row: a permutation
float4 tint = { 0.5, 0.25, 1, 1 };
float4 main(float4 k : TEXCOORD0) : COLOR { return float4(mul(M, k.xyz), 1) * tint; }
"""
INPUT = (0.2, 0.4, 0.8, 0.0)
EXPECTED = np.array([0.4 * 0.5, 0.8 * 0.25, 0.2, 1.0])


def _draw(ctx, target, mode):
    from cg2glsl.render import harness
    if target not in harness.supported_targets(ctx):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    r = Source(PROGRAM, "defaults.cg").translate("main", target=target, uniform_defaults=mode)
    assert r.ok, [d.message for d in r.diagnostics]
    res = harness.render_fullscreen(ctx, harness.Program(r.glsl, r.reflection), size=(2, 2),
                                    varyings={"TEXCOORD0": INPUT}, allow_missing=True)
    return r, res.raw[..., :4].reshape(-1, 4)


@pytest.mark.parametrize("target", sorted(t for t in tg.TARGETS if not tg.get(t).uniform_initializers))
def test_unset_uniform_reads_its_default(ctx, target):
    r, got = _draw(ctx, target, "const")
    assert np.allclose(got, EXPECTED, atol=1e-6), (got[0], r.glsl)


def test_uniform_mode_leaves_it_to_the_host(ctx):
    r, got = _draw(ctx, "110", "uniform")
    assert [u["default"] for u in r.reflection["uniforms"]] == [[0, 1, 0, 0, 0, 1, 1, 0, 0], [0.5, 0.25, 1, 1]]
    assert np.allclose(got, 0.0, atol=1e-6), got[0]
