"""Sema declares a global of literals (`static const float x = 0.5;`) from the parsed declaration and copies
and converts it only where an entry reads it (sema/check.py, _declare_literals): the output and every
diagnostic must be what declaring it as any other global gives. Checked against that (`_declare_literals`
patched to decline every declaration), on programs that convert, fold, redefine and mix such globals, and
on every test input."""
from __future__ import annotations

import pytest
from helpers import outcome_with, same_lazy_and_eager, snapshot_and_error_inputs

from cg2glsl.diagnostics import Sink
from cg2glsl.sema.check import analyze
from cg2glsl.syntax.parser import parse
from cg2glsl.syntax.tree_copy import WorkingCopy


CASES = {
    "unread": "static const float a = 0.5;\nstatic const int n = 3;\nconst float c = 2;\n"
              "float4 main() : COLOR { return 1; }\n",
    # each conversion of a literal to the declared type, read as a value and folded as a size or condition
    "converted": "static const float f = 1;\nstatic const int i = 2.75;\nstatic const bool b = 2;\n"
                 "static const half h = 0.25h;\nstatic const float x = 0.5x;\nstatic const fixed k = 0.5;\n"
                 "static const int size = 3.0;\n"
                 "float4 main(float2 uv : TEXCOORD0) : COLOR { float v[size]; v[0] = f + i + h + x + k;\n"
                 "  v[1] = uv.x; v[2] = uv.y; if (b) return v[0]; return float4(v[1], v[2], i, 1); }\n",
    # a static condition folds the converted value (2.75 -> 2: the branch naming nothing declared is dropped)
    "folded_condition": "static const int i = 2.75;\nstatic const bool t = 0.0;\n"
                        "float4 main() : COLOR { if (i > 2) return nowhere; if (t) return nor_here; return i; }\n",
    "static_written": "static float counter = 1;\nstatic float other = 2;\n"
                      "float4 main() : COLOR { counter += 1; return counter; }\n",
    "redefined": "static const float a = 1;\nstatic const float a = 2;\nfloat4 main() : COLOR { return a; }\n",
    "redefined_unread": "static const float a = 1;\nstatic const int a = 2;\nfloat4 main() : COLOR { return 0; }\n",
    # an initializer that names a global reads it: that one is written even where nothing else reads it
    "read_by_unread_global": "static const float a = 1.0;\nstatic const float b = a * 2.0;\n"
                             "float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }\n",
    "read_by_read_global": "static const float c = 3.0;\nstatic const float e = c + 1.0;\n"
                           "static const float f = e * 2.0;\nstatic const float g = c;\n"
                           "float4 main() : COLOR { return float4(f); }\n",
    "mixed_declarators": "static const float a = 1, b = 2, c = a;\nstatic const float d = 4, e = 5;\n"
                         "float4 main() : COLOR { return b + e; }\n",
    "uniform_default": "float u = 1.5;\nuniform float w = 2;\nconst uniform float z = 3;\n"
                       "float4 main() : COLOR { return u + w + z; }\n",
    "not_scalars": "static const float2 v = 1;\nstatic const float s[2] = {1, 2};\n"
                   "struct S { float q; };\nstatic const S t = {1};\n"
                   "float4 main() : COLOR { return v.x + s[1] + t.q; }\n",
    "assigned_const": "static const float a = 1;\nfloat4 main() : COLOR { a = 2; return a; }\n",
    "typedef_name": "typedef float real;\nstatic const real r = 2;\nfloat4 main() : COLOR { return r; }\n",
    "semantic": "static const float a : C0 = 1;\nfloat4 main() : COLOR { return a; }\n",
}


_outcome = outcome_with("_declare_literals", ["330", "100es", "110"], reflection=True)


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("last", [False, True])
def test_literal_globals_give_what_declaring_them_as_any_global_gives(name, last, monkeypatch):
    text = CASES[name]
    lazy = _outcome(text, f"{name}.cg", "main", None, last, False, monkeypatch)
    assert lazy == _outcome(text, f"{name}.cg", "main", None, last, True, monkeypatch)
    said = "\n".join(d for _, _, ds in lazy for d in ds)
    expected = {"redefined": "redefinition of 'a'", "redefined_unread": "redefinition of 'a'"}
    if name in expected:
        assert expected[name] in said
    glsl = lazy[0][0] or ""
    if name == "converted":
        assert "float v[3]" in glsl and "const int i = 2;" in glsl
    if name == "read_by_unread_global":         # as cgc: a global only an unread global's initializer names goes too
        assert "const float a" not in glsl and " b " not in glsl
    if name == "read_by_read_global":           # ... and one a read global's initializer names (at any depth) stays
        assert "const float c = 3.0;" in glsl and "const float e = c + 1.0;" in glsl and "const float f" in glsl
    if name == "folded_condition":
        assert glsl and not said
    if name == "unread":
        assert "0.5" not in glsl and "const" not in glsl


@pytest.mark.parametrize("path", snapshot_and_error_inputs(), ids=lambda p: p.name)
def test_every_test_input_is_the_same_declared_either_way(path, monkeypatch):
    same_lazy_and_eager(path, _outcome, monkeypatch)


def test_a_literal_global_no_entry_reads_is_neither_copied_nor_annotated():
    module = parse("static const float unread = 0.5;\nstatic const float read = 2;\n"
                   "float4 main() : COLOR { return read; }\n", Sink())
    work = WorkingCopy(module)
    prog = analyze(work.module, "main", None, Sink(), work=work)
    assert prog is not None and [g.name for g in prog.globals] == ["read"]
    unread, read, _main = work.module.items
    assert unread is module.items[0] and unread.decls[0].symbol is None     # still the parsed one, unread
    assert unread.decls[0].init.ty is None
    assert read is not module.items[1] and read.decls[0].symbol is prog.globals[0]
    assert prog.globals[0].decl is read.decls[0] and read.decls[0].init.ty is not None   # 2 -> 2.0
    assert read.decls[0].init.value == 2.0 and isinstance(read.decls[0].init.value, float)
    parsed = module.items[1].decls[0]
    assert parsed.symbol is None and parsed.init.ty is None and parsed.init.value == 2   # the parsed tree untouched
