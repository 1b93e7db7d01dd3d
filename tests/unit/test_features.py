"""The feature table (glsl/features.py) and targets built on it."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from cg2glsl.compiler import Source
from cg2glsl.glsl.features import FEATURES, needs
from cg2glsl.glsl.targets import TARGETS, Target
from cg2glsl.tables.intrinsics import INTRINSICS

GLSL = Path(__file__).resolve().parents[2] / "cg2glsl" / "glsl"


def test_versions_and_extensions_come_from_the_table():
    t110, t330, es2, es3 = TARGETS["110"], TARGETS["330"], TARGETS["100es"], TARGETS["300es"]
    assert not t110.has("texture_rect") and t110.extension("texture_rect") == \
        "#extension GL_ARB_texture_rectangle : require"
    assert t330.has("texture_rect") and t330.extension("texture_rect") is None
    assert not es3.available("texture_rect")
    assert es2.extension("derivatives") == "#extension GL_OES_standard_derivatives : enable"
    assert es3.has("derivatives") and es3.extension("derivatives") is None
    assert es2.extension("frag_depth") == "#extension GL_EXT_frag_depth : require"
    assert not t110.has("builtins_130") and not es2.has("builtins_130") and es3.has("builtins_130")


def test_a_new_version_is_one_line():
    # GLSL 1.40 and ES 3.10 are not offered, but a Target is all they would take
    t140, es31 = Target("140", 140), Target("310es", 310, es=True)
    assert t140.has("inverse") and t140.has("texture_rect") and not t140.has("determinant")
    assert t140.version_line() == "#version 140"
    assert es31.has("layout_binding") and not es31.has("geometry_shader")
    assert es31.extension("geometry_shader") == "#extension GL_EXT_geometry_shader : require"
    assert es31.version_line() == "#version 310 es"


def test_stage_rows_for_geometry_and_tessellation():
    g, t = FEATURES["geometry_shader"], FEATURES["tessellation_shader"]
    assert (g.desktop, g.es, t.desktop, t.es) == (150, 320, 400, 320)
    assert TARGETS["120"].extension("geometry_shader") == "#extension GL_EXT_geometry_shader4 : require"


def test_messages_name_the_family_of_the_target_first():
    assert needs("integer_ops", es=False) == "GLSL 1.30 or later"
    assert needs("integer_ops", es=True) == "GLSL ES 3.00 or later"
    assert needs("texture_rect", es=True) == "desktop GLSL 1.40 or later (no GLSL ES version has it)"


def _features_named_in(text: str) -> set[str]:
    return set(re.findall(r"""(?:require|has|extension|available)\(\s*["'](\w+)["']""", text))


def test_every_feature_the_code_asks_for_is_a_row():
    asked = set()
    for p in GLSL.glob("*.py"):
        asked |= _features_named_in(p.read_text())
    for row in INTRINSICS:
        if isinstance(row.emit, dict):
            asked |= {k for k in row.emit if k != "*"}
    assert asked, "the scan found no feature requests"
    assert asked - set(FEATURES) == set()


FRAG = """
uniform sampler2DARRAY layers;
uniform sampler2D image;
float4 main(float2 uv : TEXCOORD0, uniform int k) : COLOR
{
    float4 a = tex2DARRAY(layers, float3(uv, 0));
    float4 b = tex2DARRAY(layers, float3(uv, 1));
    int m = tex2Dsize(image, 0).x + tex2Dsize(image, 1).y;
    return a + b + (k % 3) + m;
}
"""


def test_every_missing_feature_once_at_its_first_construct():
    r = Source(FRAG, "t.cg").translate("main", target="110")
    errs = [d for d in r.diagnostics if d.is_error]
    assert not r.ok and r.glsl is None
    assert [d.code for d in errs] == ["unsupported", "unsupported"], [d.message for d in errs]
    assert "sampler2DARRAY needs GLSL 1.30" in errs[0].message
    assert "tex2Dsize() needs GLSL 1.30" in errs[1].message


THREE = """
uniform sampler2DARRAY layers;
uniform sampler2D image;
uniform sampler3D volume;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 a = tex2DARRAY(layers, float3(uv, 0));
    a += tex3D(volume, float3(uv, 0.5));
    return a + tex2Dsize(image, 0).x;
}
"""


def test_three_unsupported_constructs_get_three_diagnostics():
    r = Source(THREE, "t.cg").translate("main", target="100es")
    errs = [d for d in r.diagnostics if d.is_error]
    assert not r.ok and r.glsl is None
    lines = [THREE.count("\n", 0, d.span.start) + 1 for d in errs]     # each at its own construct
    assert [d.code for d in errs] == ["unsupported"] * 3 and lines == [2, 4, 9], [d.message for d in errs]
    assert ["sampler2DARRAY", "sampler3D", "tex2Dsize()"] == [d.message.split()[0] for d in errs]
    assert all("needs GLSL ES 3.00 or later (target 100es)" in d.message for d in errs)


@pytest.mark.parametrize("target", sorted(TARGETS))
def test_all_six_targets_translate_a_plain_program(target):
    r = Source("float4 main(float4 c : COLOR0) : COLOR { return c; }", "t.cg").translate("main", target=target)
    assert r.ok, r.diagnostics
    assert r.glsl.startswith(TARGETS[target].version_line())


def _vertex_with_varyings(n: int) -> str:
    outs = "".join(f", out float4 t{i} : TEXCOORD{i}" for i in range(min(n, 8)))
    outs += ", out float4 c0 : COLOR0" if n > 8 else ""
    body = "".join(f" t{i} = p;" for i in range(min(n, 8))) + (" c0 = p;" if n > 8 else "")
    return f"float4 main(float4 p : POSITION{outs}) : POSITION {{{body} return p; }}"


@pytest.mark.parametrize("n,warned", [(8, False), (9, True)])
def test_es2_warns_beyond_8_varying_vectors(n, warned):
    for target in ("100es", "110"):
        r = Source(_vertex_with_varyings(n), "t.cg").translate("main", target=target)
        assert r.ok
        got = any("OpenGL ES 2.0 guarantees 8" in d.message for d in r.diagnostics)
        assert got == (warned and target == "100es"), [d.message for d in r.diagnostics]
