"""The front end's leniencies, against cgc: what cgc accepts, cg2glsl accepts, and they mean the same.

Source text (BOM, CRLF, Latin-1, __LINE__), RetroArch's #pragma parameter lines, annotations on
parameters and Cg 3.x's `precise` render the same through both compilers (cg2glsl.compare);
a Cg 3.x uniform buffer becomes a block of the same name and members in both; what cgc refuses
(an unknown type name, an undeclared name inside a macro) cg2glsl refuses too.
Include resolution is compared with cgc in tests/unit/test_includes.py.
"""
from __future__ import annotations

import re
import shutil

import pytest

from cg2glsl.compiler import Source
from cg2glsl.preprocess import read_text

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

_LINE_PROG = """float4 main(float2 uv : TEXCOORD0) : COLOR
{
  float l = __LINE__;
  return float4(uv * (l / 8.0), 0.25, 1);
}
"""

# name -> source bytes (fragment programs, entry main)
RENDERED = {
    "bom_crlf": b"\xef\xbb\xbf" + "// caf\u00e9 \u00a9\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n{\n"
    "  return float4(uv, 0.5, 1); // \u00bd\n}\n".replace("\n", "\r\n").encode("utf-8"),
    "latin1_comment": "// Fran\u00e7ois \u00a9 2011\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n{\n"
    "  return float4(uv.yx, 0.25, 1); // \u00e9\n}\n".encode("latin-1"),
    "line_macro": _LINE_PROG.encode(),
    "pragma_parameter": b'#pragma parameter GAIN "Gain" 0.5 0.0 1.0 0.05\n#ifndef PARAMETER_UNIFORM\n'
    b"#define GAIN 0.5\n#endif\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  return float4(uv * GAIN, 0, 1);\n}\n",
    "parameter_annotation": b"float4 main(float2 uv : TEXCOORD0,\n"
    b'            uniform float4 tint < string UIName = "Tint"; float UIMin = 0.0; >) : COLOR\n'
    b"{\n  return float4(uv, 0, 1) * tint;\n}\n",
    "precise": b"float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR\n{\n"
    b"  precise float3 w = a.xyz * b.w + b.xyz * a.w;\n  [precise] float k = dot(w, w) + 1;\n"
    b"  return float4(w / k, 1);\n}\n",
}


@needs_cgc
@pytest.mark.render
@pytest.mark.parametrize("name", sorted(RENDERED))
def test_renders_like_cgc(name):
    from cg2glsl.compare.diff import compare_source
    c = compare_source(read_text(RENDERED[name]), f"<front>/{name}.cg", "main")
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"


# cg2glsl takes `S s = 0;` (every member zero), which cgc refuses ("invalid initialization"):
# it must draw what cgc's `S s = (S)0;` draws
ZERO_FILL = """struct V2F { float4 color : COLOR0; float2 uv : TEXCOORD0; float3x3 m; bool on; };
float4 main(float2 uv : TEXCOORD0) : COLOR
{
  V2F o = ZERO;
  o.uv = uv;
  if (uv.x > 0.5) o.on = true;
  return o.color + float4(o.uv, o.m[2].z, o.on);
}
"""


@needs_cgc
@pytest.mark.render
def test_zero_fill_draws_like_cgcs_cast_of_zero():
    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.compare.diff import compare_source
    assert not run_cgc_text(ZERO_FILL.replace("ZERO", "0"), "main", "fragment").ok
    theirs = run_cgc_text(ZERO_FILL.replace("ZERO", "(V2F)0"), "main", "fragment")
    for target in ("330", "110"):
        c = compare_source(ZERO_FILL.replace("ZERO", "0"), "<front>/zero_fill.cg", "main", "fragment",
                           target=target, cgc=theirs)
        assert c.agrees, f"{target}: {c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"


UBO = """struct Light { float4 position; float3 color; };
uniform LightBuffer { Light lights[2]; float3 ambient; } lighting : BUFFER[1];
float4 main(float3 n : TEXCOORD0) : COLOR
{
  float3 c = lighting.ambient;
  for (int i = 0; i < 2; i++) c += lighting.lights[i].color * max(dot(n, lighting.lights[i].position.xyz), 0);
  return float4(c, 1);
}
"""


@needs_cgc
def test_uniform_buffer_is_the_same_block_as_cgcs():
    from cg2glsl.compare.cgc import run_cgc_text
    c = run_cgc_text(UBO, "main", "fragment")
    assert c.ok, c.messages
    theirs = re.search(r"uniform (\w+) \{(.*?)\} (\w+);", c.glsl, re.S)
    r = Source(UBO, "ubo.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    ours = re.search(r"layout\(std140\) uniform (\w+)\n\{(.*?)\} (\w+);", r.glsl, re.S)
    members = lambda body: [m.lstrip("_") for m in re.findall(r"(\w+)(?:\[\d+\])?;", body)]   # noqa: E731
    assert (ours.group(1), members(ours.group(2)), ours.group(3)) == \
        (theirs.group(1), members(theirs.group(2)), theirs.group(3).lstrip("_"))


REFUSED = {
    "unknown_type": "float4 main(float4 c : COLOR) : COLOR\n{\n  colour3 t = c.rgb;\n  return c;\n}\n",
    "unknown_type_global": "vec5 thing;\nfloat4 main(float4 c : COLOR) : COLOR { return c; }\n",
    "undeclared_in_macro": "#define GAIN (k * 2.0)\nfloat4 main(float4 c : COLOR) : COLOR { return c * GAIN; }\n",
    # array constructors: one element per argument, each of the element's shape
    "array_ctor_count": "float4 main(float4 c : COLOR) : COLOR { float a[3] = float[3](1, 2); return a[0]; }\n",
    "array_ctor_smear": "float4 main(float4 c : COLOR) : COLOR { float2 a[2] = float2[](1, c.xy); return a[0].x; }\n",
    # flat initializer lists: arrays of vectors and matrices only, all scalars, no mix
    "flat_struct_array": "struct S { float2 a; float b; };\nfloat4 main(float4 c : COLOR) : COLOR\n"
                         "{ S s[2] = {1, 2, 3, 4, 5, c.x}; return s[1].b; }\n",
    "flat_mixed": "float4 main(float4 c : COLOR) : COLOR { float2 a[2] = {{1, 2}, 3, c.x}; return a[1].y; }\n",
    "flat_too_few": "float4 main(float4 c : COLOR) : COLOR { float2 a[2] = {1, 2, c.x}; return a[1].y; }\n",
    "cast_of_one_to_struct": "struct S { float2 a; float b; };\nfloat4 main(float4 c : COLOR) : COLOR\n"
                             "{ S s = (S)1; return s.b; }\n",
    # the generic sampler: one kind of lookup only; cgc has no precision-suffixed sampler types
    "generic_sampler_two_kinds": "uniform sampler s;\nfloat4 main(float3 t : TEXCOORD0) : COLOR\n"
                                 "{ return tex2D(s, t.xy) + texCUBE(s, t); }\n",
    "sampler2D_half": "uniform sampler2D_half s;\nfloat4 main(float2 t : TEXCOORD0) : COLOR { return tex2D(s, t); }\n",
    "sampler2D_float": "float4 main(float2 t : TEXCOORD0, uniform sampler2D_float s) : COLOR { return tex2D(s, t); }\n",
    "array_ctor_truncate": "float4 main(float4 c : COLOR) : COLOR { float a[1] = float[](c.xy); return a[0]; }\n",
}


@needs_cgc
@pytest.mark.parametrize("name", sorted(REFUSED))
def test_refused_by_both(name):
    from cg2glsl.compare.cgc import run_cgc_text
    assert not run_cgc_text(REFUSED[name], "main", "fragment").ok
    assert not Source(REFUSED[name], f"{name}.cg").translate("main").ok
