"""A non-square matrix member of a struct uniform on 1.10 and ES 1.00, where it stays a
`cg_floatRxC` struct of rows: `--reflect` lists its GLSL rows ("rows", Cg order) and both
binders (the render harness, compare's) set them, so the program computes what Cg means:
against NumPy on every target the context runs, and against cgc's own GLSL through compare.
"""
import shutil

import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl.targets import TARGETS

pytestmark = pytest.mark.render

PROGRAM = """
struct Light { float4 color; float4x3 xf; float3x2 m[2]; };
float4 main(float4 k : TEXCOORD0, uniform Light L, uniform Light Ls[2]) : COLOR
{
    int i = (int)k.x;                        // 0 or 1 across the image
    float4 a = mul(L.xf, k.xyz) + L.color;
    float3 b = mul(L.m[i], k.yz) + mul(Ls[1].m[1 - i], k.xy);
    return a + float4(b, Ls[i].xf[2][1]) + mul(k, Ls[0].xf).xyzz;
}
"""


def _light(rng):
    return {"color": rng.uniform(-1, 1, 4), "xf": rng.uniform(-1, 1, (4, 3)), "m": rng.uniform(-1, 1, (2, 3, 2))}


def _uniforms(L, Ls):
    out = {}
    for prefix, light in [("L", L)] + [(f"Ls[{j}]", x) for j, x in enumerate(Ls)]:
        for name, value in light.items():
            out[f"{prefix}.{name}"] = value.reshape(-1)       # Cg row-major, as a Cg host uploads it
    return out


def _expected(L, Ls, k_of_pixel):
    out = []
    for k in k_of_pixel:
        i = int(k[0])
        a = L["xf"] @ k[:3] + L["color"]
        b = L["m"][i] @ k[1:3] + Ls[1]["m"][1 - i] @ k[:2]
        c = k @ Ls[0]["xf"]
        out.append(a + np.append(b, Ls[i]["xf"][2, 1]) + c[[0, 1, 2, 2]])
    return np.array(out)


def test_reflection_lists_the_rows_of_a_lowered_member():
    for target in ("110", "100es"):
        r = Source(PROGRAM, "rows.cg").translate("main", target=target)
        assert r.ok, [d.message for d in r.diagnostics]
        u = {x["name"]: x for x in r.reflection["uniforms"]}
        assert u["L.xf"]["glsl_type"] == "cg_float4x3"
        assert u["L.xf"]["rows"] == ["L.xf.row0", "L.xf.row1", "L.xf.row2", "L.xf.row3"]
        assert u["Ls[1].m"]["rows"] == [f"Ls[1].m[{k}].row{i}" for k in range(2) for i in range(3)]
        assert "rows" not in u["L.color"]
    r = Source(PROGRAM, "rows.cg").translate("main", target="120")
    assert not any("rows" in x for x in r.reflection["uniforms"])      # mat4x3 members: set whole


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_struct_member_rows_render_as_numpy(ctx, target):
    from cg2glsl.render import harness
    if target not in harness.supported_targets(ctx):
        pytest.skip(f"this GL context cannot run GLSL {target}")
    rng = np.random.default_rng(11)
    L, Ls = _light(rng), [_light(rng), _light(rng)]
    r = Source(PROGRAM, "rows.cg").translate("main", target=target)
    assert r.ok, [d.message for d in r.diagnostics]
    if target in ("110", "100es"):
        assert "cg_float4x3 xf;" in r.glsl
    k_of = lambda u, v: (u * 2, 0.25, 0.5, 0.75)
    res = harness.render_fullscreen(ctx, harness.Program(r.glsl, r.reflection), size=(2, 1),
                                    uniforms=_uniforms(L, Ls), varyings={"TEXCOORD0": k_of})
    got = res.raw[0, :, :4].astype(np.float64)
    ks = [np.array([0.5, 0.25, 0.5, 0.75]), np.array([1.5, 0.25, 0.5, 0.75])]     # pixel centres
    assert np.allclose(got, _expected(L, Ls, ks), atol=1e-5), (got, _expected(L, Ls, ks))


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
@pytest.mark.parametrize("target", ["110", "100es"])
def test_struct_member_rows_agree_with_cgc(target):
    # compare sets cgc's `vec3 _xf[4]` member and our cg_float4x3 rows from the same Cg values
    from cg2glsl.compare.diff import compare_source
    c = compare_source(PROGRAM, "<rows>/rows.cg", "main", "fragment", target=target)
    assert c.status == "agree", c.reason
