"""Sema declares a function when a call or the entry first names it (sema/check.py, _defer): the output and
every diagnostic must be what declaring each function where it stands gives. Checked against that eager
declaration (`_defer` patched to decline every function), on programs that weigh overloads, prototypes,
redefinitions, types redefined after a use and names that cannot wait, and on every test input."""
from __future__ import annotations

import pytest
from helpers import outcome_with, same_lazy_and_eager, snapshot_and_error_inputs

from cg2glsl.diagnostics import Sink
from cg2glsl.sema.check import analyze
from cg2glsl.syntax.parser import parse
from cg2glsl.syntax.tree_copy import WorkingCopy


CASES = {
    "redefined_unreached": "float f(float x) { return x; }\nfloat f(float x) { return 2 * x; }\n"
                           "float4 main() : COLOR { return 0; }\n",
    # a defined function takes its prototype's place in the order: written before b
    "prototype_then_definition": "float f(float x);\nfloat b(float x) { return x + 1; }\n"
                                 "float4 main(float2 uv : TEXCOORD0) : COLOR { return b(uv.x) + f(uv.y); }\n"
                                 "float f(float x) { return x * 3; }\nfloat f(float x);\n",
    "ambiguous": "float f(float x, int y) { return x; }\nfloat f(int x, float y) { return y; }\n"
                 "float4 main() : COLOR { return f(1, 1); }\n",
    "overloads_in_order": "float3 f(float3 x) { return x; }\nfloat f(float x) { return x + 1; }\n"
                          "float4 f(float4 x) { return x.wzyx; }\n"
                          "float4 main(float4 c : COLOR0) : COLOR { return f(c) + f(c.x) + f(c.xyz).x; }\n",
    "struct_redefined_after_use": "struct S { float a; };\nfloat g(S s) { return s.a; }\n"
                                  "struct S { float b; };\n"
                                  "float4 main() : COLOR { S t; t.a = 1; return g(t); }\n",
    "unknown_type_unreached": "float h(Foo x) { return 1; }\nfloat h(float x) { return x; }\n"
                              "float4 main() : COLOR { return h(2.0); }\n",
    "cannot_wait_after_records": "float k(float x) { return x; }\nfloat k(float x[2]) { return x[1]; }\n"
                                 "float k(float x) { return 0; }\n"
                                 "float4 main() : COLOR { float a[2] = {1, 2}; return k(a) + k(1.0); }\n",
    "global_initializer": "float early(float x) { return x * 2; }\nstatic float e = early(2);\n"
                          "static float l = late(2);\nfloat late(float x) { return x; }\n"
                          "float4 main() : COLOR { return e + l; }\n",
    "entry_missing": "float a1(float x) { return x; }\nfloat b2(float2 x) { return x.y; }\nfloat b2(float x);\n"
                     "float proto_only(float x);\n",
    "function_as_value": "float f(float x) { return x; }\nfloat4 main() : COLOR { return f; }\n",
    "local_struct_shadows": "struct P { float v; };\nfloat use(P p) { return p.v; }\n"
                            "float4 main() : COLOR { struct P { float2 w; }; P q; q.w = 1; P0 r; return 0; }\n",
    "unreached_errors_in_body": "float bad(float x) { return y; }\nfloat4 main() : COLOR { return 1; }\n",
}


_outcome = outcome_with("_defer", ["330", "100es"])


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("last", [False, True])
def test_deferred_declaration_gives_what_eager_declaration_gives(name, last, monkeypatch):
    text = CASES[name]
    lazy = _outcome(text, f"{name}.cg", "main", None, last, False, monkeypatch)
    assert lazy == _outcome(text, f"{name}.cg", "main", None, last, True, monkeypatch)
    said = "\n".join(d for _, ds in lazy for d in ds)
    expected = {"redefined_unreached": "redefinition of function 'f'", "ambiguous": "ambiguous call",
                "unknown_type_unreached": "unknown type 'Foo'", "entry_missing": "functions defined: a1, b2",
                "function_as_value": "is a function", "global_initializer": "undeclared function 'late'"}
    if name in expected:
        assert expected[name] in said
    if name in ("prototype_then_definition", "overloads_in_order"):
        assert all(glsl for glsl, _ in lazy)


@pytest.mark.parametrize("path", snapshot_and_error_inputs(), ids=lambda p: p.name)
def test_every_test_input_is_the_same_declared_either_way(path, monkeypatch):
    same_lazy_and_eager(path, _outcome, monkeypatch)


def test_a_function_no_entry_reaches_is_neither_declared_nor_copied():
    module = parse("float unused(float x) { return x; }\nfloat used(float x) { return x; }\n"
                   "float4 main() : COLOR { return used(1); }\n", Sink())
    work = WorkingCopy(module)
    prog = analyze(work.module, "main", None, Sink(), work=work)
    assert prog is not None and [f.name for f in prog.functions] == ["used", "main"]
    unused, used, main = work.module.items
    assert unused is module.items[0] and unused.symbol is None            # still the parsed one, unread
    assert used is not module.items[1] and used.symbol is prog.functions[0]
    assert module.items[1].symbol is None and module.items[2].symbol is None   # the parsed tree untouched
