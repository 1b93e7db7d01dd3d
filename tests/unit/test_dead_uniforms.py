"""A global uniform the entry assigns whole before anything reads it is a plain global (sema/dead_uniforms.py).

cgc keeps no uniform for it (its value is never seen); RetroArch could not set it. One that is read
first (directly or in a function called first) stays a uniform with the program's copy.
"""
from cg2glsl.compiler import Source

HEAD = ("struct input { float2 video_size; float2 texture_size; };\ninput IN_global;\n"
        "float2 scale(float2 uv) { return uv * IN_global.texture_size; }\n")


def _glsl(body):
    r = Source(HEAD + "float4 main(float2 uv : TEXCOORD0, uniform input IN) : COLOR\n{\n" + body + "}\n",
               "t.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    return r


def test_assigned_first_is_a_plain_global():
    r = _glsl("  IN_global = IN;\n  return float4(scale(uv), 0, 1);\n")
    assert "\ninput_ IN_global;\n" in r.glsl and "uniform input_ IN_global" not in r.glsl, r.glsl
    assert "IN_global" not in [u["name"] for u in r.reflection["uniforms"]]


def test_read_first_stays_a_uniform():
    r = _glsl("  float2 a = scale(uv);\n  IN_global = IN;\n  return float4(a + scale(uv), 0, 1);\n")
    assert "uniform input_ IN_global;" in r.glsl and "IN_global_copy" in r.glsl, r.glsl


def test_read_by_its_own_assignment_stays_a_uniform():
    r = _glsl("  IN_global.texture_size = IN_global.texture_size * 2;\n  return float4(scale(uv), 0, 1);\n")
    assert "uniform input_ IN_global;" in r.glsl, r.glsl
