"""What GLSL 1.10 / ES 1.00 lack, lowered, computes what Cg computes: rendered on every target.

Bitwise operators become arithmetic helpers (glsl/bitwise.py), arrays of arrays one flat array
(glsl/flatten.py), non-square matrices structs of rows and uniform vector arrays (glsl/matrices.py);
the same program runs natively where the target has the feature, and every result is checked
against a reference computed here (Python's integers, NumPy), and the matrix built-ins against
cgc's GLSL (compare.stdlib). The snapshot inputs (tests/in/matrices_1x, arrays_of_arrays, bitwise) are
rendered against cgc on 110 and 120 by tests/compare/test_snapshot_inputs.py (their `compare` key).
"""
import shutil

import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl.targets import TARGETS

pytestmark = pytest.mark.render

A = [0, 1, 0x5a5a, -1, -12345, 2147483647, -2147483647 - 1, 0x0f0f0f0f]
B = [0, 3, 0x0ff0, 7, 0x3039, -2, 0x55555555, -0x10101]
N = [0, 1, 3, 4, 7, 15, 30, 31]

BITWISE = """
uniform int A[8];
uniform int B[8];
uniform int N[8];

float2 halves(int r)    // exact in float: the high and the low 16 bits (C's division)
{
    return float2(r / 65536, r - (r / 65536) * 65536);
}

float4 main(float4 k : TEXCOORD0) : COLOR
{
    int i = (int)k.x;
    int row = 3 - (int)(k.y * 4);
    int a = A[i], b = B[i], n = N[i];
    if (row == 0) return float4(halves(a & b), halves(a | b));
    if (row == 1) return float4(halves(a ^ b), halves(~a));
    if (row == 2) return float4(halves(a << n), halves(a >> n));
    int2 v = int2(a, b);
    v ^= int2(b, a) & 0x70f0;
    return float4(halves(v.x), halves((v >> 1).y));
}
"""


def _i32(x: int) -> int:
    x &= 0xFFFFFFFF
    return x - (1 << 32) if x >= 1 << 31 else x


def _halves(r: int) -> list:
    hi = int(r / 65536)            # C's division truncates
    return [hi, r - hi * 65536]


def _bitwise_expected() -> np.ndarray:
    rows = []
    for row in range(4):
        out = []
        for a, b, n in zip(A, B, N):
            if row == 0:
                out.append(_halves(a & b) + _halves(a | b))
            elif row == 1:
                out.append(_halves(_i32(a ^ b)) + _halves(~a))
            elif row == 2:
                out.append(_halves(_i32(a << n)) + _halves(a >> n))
            else:
                vx, vy = a ^ (b & 0x70f0), b ^ (a & 0x70f0)
                out.append(_halves(_i32(vx)) + _halves(_i32(vy) >> 1))
        rows.append(out)
    return np.array(rows, dtype=np.float64)


def _render(ctx, program, target, size, **kw):
    from cg2glsl.render import harness
    if target not in harness.supported_targets(ctx):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    r = Source(program, "lowered.cg").translate("main", target=target)
    assert r.ok, [d.message for d in r.diagnostics]
    res = harness.render_fullscreen(ctx, harness.Program(r.glsl, r.reflection), size=size, **kw)
    return res.raw[..., :4].astype(np.float64), r.glsl


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_bitwise_operators_compute_twos_complement(ctx, target):
    got, glsl = _render(ctx, BITWISE, target, (8, 4), uniforms={"A": A, "B": B, "N": N},
                        varyings={"TEXCOORD0": lambda u, v: (u * 8, v)})
    if target in ("110", "120", "100es"):
        assert "cg_bitand(" in glsl and " & " not in glsl          # the lowering ran
    want = _bitwise_expected()
    assert np.array_equal(got, want), (np.argwhere(got != want)[:5], got[got != want][:5], want[got != want][:5])


GRID = """
uniform float4 W[2][3];

float2 pick(float2 g[2][2], int i)
{
    return g[i][1];
}

float4 main(float4 k : TEXCOORD0) : COLOR
{
    int i = (int)k.x;        // 0..3 across the image
    float2 crd[4][4];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++)
            crd[r][c] = float2(r, c) * 10 + k.z;
    crd[i][3 - i].y += 100;
    float2 q[2][2] = {{float2(1, 2), float2(3, 4)}, {float2(5, 6), float2(7, 8)}};
    return float4(crd[i][3 - i], pick(q, i / 2)) + W[i / 2][i - 2 * (i / 2) + 1];
}
"""


# where the target has arrays of arrays (4.30+, ES 3.10+) GL lists W[0] and W[1] as two uniforms,
# which the harness does not set from one Cg value: the flattening targets only
@pytest.mark.parametrize("target", sorted(t for t, tg in TARGETS.items() if not tg.has("arrays_of_arrays")))
def test_arrays_of_arrays_flattened_index_as_cg(ctx, target):
    w = np.arange(24, dtype=np.float64).reshape(2, 3, 4) * 1000
    got, glsl = _render(ctx, GRID, target, (4, 1), uniforms={"W": w.reshape(-1)},
                        varyings={"TEXCOORD0": lambda u, v: (u * 4, v, 0.25)})
    assert "vec2 crd[16];" in glsl and "uniform vec4 W[6];" in glsl
    crd = np.array([[[r * 10 + 0.25, c * 10 + 0.25] for c in range(4)] for r in range(4)])
    q = np.array([[[1, 2], [3, 4]], [[5, 6], [7, 8]]], dtype=np.float64)
    want = []
    for i in range(4):
        c = crd[i, 3 - i] + [0, 100]
        want.append(np.concatenate([c, q[i // 2, 1]]) + w[i // 2, i % 2 + 1])
    assert np.allclose(got[0], np.array(want), atol=1e-3), (got[0], want)


MATRICES = """
uniform float3x4 bones[2];
uniform float4x3 tint;

float3x4 twice(float3x4 m) { return m * 2.0; }

float4 main(float4 k : TEXCOORD0) : COLOR
{
    int i = (int)k.x;                            // 0 or 1 across the image
    int row = 3 - (int)(k.y * 4);
    float4 v = float4(1.0, -2.0, 0.5, k.z);
    if (row == 0) return float4(mul(bones[i], v), bones[i][2][i]);
    if (row == 1) return float4(mul(v, tint), tint._m31);
    float3x4 b = twice(bones[1 - i]) - bones[i];
    if (row == 2) return float4(mul(transpose(tint), v) + mul(v.xyz, b).xyz, b[2][3]);
    float4x3 t = float4x3(v.xyz, v.yzw, v.zwx, v.wxy);
    t[i + 1] = t[3 - i] * 3.0;
    t._m01_m32 = float2(7, 9);
    return float4(t[i + 1], t[3][2]);
}
"""


def _matrices_expected(bones, tint, z) -> np.ndarray:
    out = np.zeros((4, 2, 4))
    for i in range(2):
        v = np.array([1.0, -2.0, 0.5, z])
        out[0, i] = np.append(bones[i] @ v, bones[i][2][i])
        out[1, i] = np.append(v @ tint, tint[3, 1])
        b = 2 * bones[1 - i] - bones[i]
        out[2, i] = np.append(tint.T @ v + (v[:3] @ b)[:3], b[2, 3])
        t = np.array([v[[0, 1, 2]], v[[1, 2, 3]], v[[2, 3, 0]], v[[3, 0, 1]]])
        t[i + 1] = t[3 - i] * 3
        t[0, 1], t[3, 2] = 7, 9
        out[3, i] = np.append(t[i + 1], t[3, 2])
    return out


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_non_square_matrices_compute_as_cg(ctx, target):
    rng = np.random.default_rng(7)
    bones = rng.uniform(-1, 1, (2, 3, 4))
    tint = rng.uniform(-1, 1, (4, 3))
    # the host uploads Cg's floats row by row on every target (mat3x4 columns on 1.20+, vec4 rows on 1.x)
    got, glsl = _render(ctx, MATRICES, target, (2, 4), uniforms={"bones": bones.reshape(-1), "tint": tint.reshape(-1)},
                        varyings={"TEXCOORD0": lambda u, v: (u * 2, v, 0.75)})
    if target in ("110", "100es"):
        assert "uniform vec4 bones[6];" in glsl and "uniform vec3 tint[4];" in glsl and "struct cg_float4x3" in glsl
    want = _matrices_expected(bones, tint, 0.75)
    assert np.allclose(got, want, atol=1e-5), (got, want)


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
@pytest.mark.parametrize("target", ["110", "120"])
def test_matrix_builtins_agree_with_cgc_on_1x(target):
    # every overload of mul, transpose (non-square ones too), inverse and determinant, cgc against ours
    from cg2glsl.compare import stdlib
    probes = [p for p in stdlib.probes() if p.name in ("mul", "transpose", "inverse", "determinant")]
    assert len(probes) == 4
    bad = [(p.name, r.reason) for p in probes for r in [stdlib.run_probe(p, target=target)] if r.status != "agree"]
    assert not bad, bad
