"""GLSL spellings in Cg source, pinned against cgc (the table is cg2glsl/tables/glsl_spellings.py).

Each GLSL type name cgc takes is, for cgc, the Cg type of the same shape: its own reflection
(`//var float2x3 u`) names the Cg type, and cg2glsl must resolve the spelling to that same type.
The names cgc refuses, both refuse. What the functions (fract, mod, mix, atan(y, x), ...) and
mat2(k) mean is drawn against cgc by the snapshot tests/in/glsl_spellings.cg
(tests/compare/test_snapshot_inputs.py); `matNxM`, which 1.10 cannot draw yet, is drawn here.
"""
from __future__ import annotations

import re
import shutil

import pytest

from cg2glsl.compiler import Source
from cg2glsl.tables.glsl_spellings import GLSL_TYPE_ALIASES

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

REFUSED_BY_CGC = ["vec1", "mat1", "imat2", "mat3x1", "vec5", "ivec1"]


def _program(name: str, shape) -> str:
    read = "u.x" if shape.is_vector else "u[0][0]"
    return f"uniform {name} u;\nfloat4 main(float4 c : COLOR) : COLOR {{ return c + (float){read}; }}\n"


@needs_cgc
def test_each_type_spelling_is_cgcs_type():
    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.sema.types import builtin_type
    wrong = []
    for name, cg in sorted(GLSL_TYPE_ALIASES.items()):
        t = builtin_type(name)
        assert t is not None and t.cg() == builtin_type(cg).cg(), name
        r = run_cgc_text(_program(name, t), "main", "fragment")
        m = re.search(r"^//var (\w+) u ", r.glsl or "", re.M)
        if not r.ok or m is None or m.group(1) != t.cg():
            wrong.append(f"{name}: cgc says {m.group(1) if m else r.messages.strip()[:80]!r}, cg2glsl {t.cg()}")
            continue
        if t.base != "double":          # no double before GLSL 4.00: 330 refuses those, rightly
            ours = Source(_program(name, t), f"{name}.cg").translate("main", target="330")
            if not ours.ok:
                wrong.append(f"{name}: cg2glsl refuses it: {[d.message for d in ours.diagnostics]}")
    assert not wrong, "\n".join(wrong)


@needs_cgc
@pytest.mark.parametrize("name", REFUSED_BY_CGC)
def test_spellings_cgc_refuses_are_refused(name):
    from cg2glsl.compare.cgc import run_cgc_text
    text = f"uniform {name} u;\nfloat4 main(float4 c : COLOR) : COLOR {{ return c + u.x; }}\n"
    assert not run_cgc_text(text, "main", "fragment").ok
    assert not Source(text, f"{name}.cg").translate("main").ok


NON_SQUARE = """float4 main(float2 uv : TEXCOORD0) : COLOR
{
  vec3 c = vec3(uv, uv.x * uv.y);
  mat2x3 wide = mat2x3(c, c.zxy);          // 2 rows of 3, as float2x3
  mat3x2 tall = mat3x2(uv, uv.yx, 0.5, 0.25);
  vec3 w = mul(vec2(0.5, 0.25), wide) + wide[1] * 0.25;
  vec2 t = mul(vec3(0.25, 0.5, 0.125), tall);
  return vec4(w, t.x + t.y * 0.5);
}
"""


@needs_cgc
@pytest.mark.render
def test_non_square_spellings_draw_like_cgc():
    from cg2glsl.compare.diff import compare_source
    c = compare_source(NON_SQUARE, "<spellings>/non_square.cg", "main")
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}\n--- cgc:\n{c.cgc_glsl}"
