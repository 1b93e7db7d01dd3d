"""Cases from the session-6 differential fuzz (base fcd06b3 against the speed work; harness outside the repo).

1. Random programs of many functions (prototypes, overloads, redefinitions with the same or another return
   type, prototypes never defined, struct and typedef parameters, unknown and array parameter types, globals
   whose initializers call functions, names shared with intrinsics and globals, functions after the entry)
   translate the same with sema's deferred declarations (sema/check.py `_defer`) as with every function
   declared where it stands, on a working copy and on the parsed tree (last=True). tests/fuzz/gen.py writes
   at most one helper and no prototype, so it does not reach these. Even seeds are mostly valid programs
   (the order of the written functions counts), odd seeds mostly fail. Checked to fail where `_defer`
   drops its redefinition error or a defined prototype's place in the order.
2. Positions through pcpp's path that cgc gives the same lines for (`cgc -profile glslf -entry main`):
   a macro name and its `(` on different lines, blank lines and comments in a macro's arguments, code after
   the `)` of arguments over lines, a #line file, tabs after a block comment.
"""
from __future__ import annotations

import random

import pytest

from cg2glsl.compiler import Source
from cg2glsl.sema import check

TYPES = ["float", "float2", "float4", "int", "half", "bool", "float", "float4", "float", "S0", "S1", "T0", "Foo"]
NAMES = ["f", "g", "h", "lerp", "u0", "S0", "main2"]


def _value(r, t, funcs, depth=0):
    if funcs and depth < 2 and r.random() < 0.5:
        name, ret, ps = r.choice(funcs)
        call = f"{name}({', '.join(_value(r, p, funcs, depth + 1) for p in ps)})"
        if ret == t:
            return call
        if ret in ("float", "int", "half"):
            return f"{t}({call})"
        return f"{call}.x" if t == "float" and ret in ("float2", "float4") else call
    if t in ("S0", "S1", "T0", "Foo"):
        return "s0"
    return {"bool": "true", "int": "2"}.get(t, f"{t}(0.5)" if t[-1].isdigit() else "1.5")


def program(seed: int) -> str:
    r = random.Random(seed)
    types = TYPES if seed % 2 else ["float", "float2", "float4", "half"]     # odd seeds: also errors
    funcs, later = [], []
    out = [r.choice(["struct S0 { float a; };", "struct S0 { float2 a; };", ""]),
           r.choice(["struct S1 { float4 a; float b; };", ""]), r.choice(["typedef S0 T0;", "typedef float2 T0;", ""])]
    for _ in range(r.randint(3, 12)):
        k = r.random()
        if k < 0.1:
            out.append(r.choice(["struct S0 { float a; };", "struct S1 { float4 a; float b; };",
                                 "struct S0 { float2 a; };", "typedef float2 T0;"]))
            continue
        if k < 0.16:
            t = r.choice(["float", "float4"])
            out.append(f"{r.choice(['uniform ', 'static ', ''])}{t} {r.choice(['u0', 'k', 'f'])}"
                       f"{' = ' + _value(r, t, funcs) if r.random() < 0.5 else ''};")
            continue
        if funcs and k < 0.45 and seed % 2:
            name, ret, ps = r.choice(funcs)
            ret = ret if r.random() < 0.6 else r.choice(types)
            ps = list(ps) if r.random() < 0.7 else [r.choice(types)]
        else:
            name, ret, ps = r.choice(NAMES), r.choice(types), [r.choice(types) for _ in range(r.randint(0, 2))]
        if not seed % 2 and any(n == name and len(q) == len(ps) for n, _, q in funcs):
            name += str(len(funcs))             # even seeds: overloads by their number of parameters only
        quals = ['', 'in ', 'inout ', 'uniform '] if seed % 2 else ['', 'in ', 'uniform ']
        params = ", ".join(f"{r.choice(quals)}{p} p{i}"
                           f"{'[2]' if seed % 2 and r.random() < 0.05 else ''}" for i, p in enumerate(ps))
        head = f"{ret} {name}({params})"
        funcs.append((name, ret, ps))
        if r.random() < 0.3:
            out.append(head + ";")
            if r.random() < 0.7:      # defined after the entry
                later.append(f"{head} {{ return {_value(r, ret, [])}; }}" if ret not in ("S0", "T0") else "")
        else:
            body = "S0 s0; return s0;" if ret in ("S0", "T0") else f"return {_value(r, ret, funcs[:-1])};"
            out.append(f"{head} {{ {body} }}")
    calls = " ".join(f"acc.x += {_value(r, 'float', funcs)};" for _ in range(r.randint(0, 4)))
    entry = f"float4 main(float2 uv : TEXCOORD0) : COLOR {{ float4 acc = 0; {calls} return acc; }}"
    out.insert(r.randint(len(out) // 2, len(out)), entry)
    return "\n".join(out + later) + "\n"


def _outcome(text, last, eager, monkeypatch):
    with monkeypatch.context() as m:
        if eager:
            m.setattr(check._Checker, "_defer", lambda self, fn: False)
        src = Source(text, "fuzz.cg")
        if not last:
            src.translate_targets("main", ["330"])
        rs = src.translate_targets("main", ["110", "330", "300es"], last=last)
    return [(r.glsl, [str(d) for d in r.diagnostics]) for r in rs]


def test_the_programs_reach_what_they_are_for():
    results = [Source(program(s), "fuzz.cg").translate("main", last=True) for s in range(60)]
    said = "\n".join(d.message for r in results for d in r.diagnostics)
    for what in ("redefinition of function", "unknown type", "defined again with other members",
                 "implicit truncation"):
        assert what in said, what
    assert sum(r.ok for r in results) >= 10


@pytest.mark.parametrize("chunk", range(4))
def test_deferred_declarations_as_eager_ones_on_random_programs(chunk, monkeypatch):
    for seed in range(chunk * 15, chunk * 15 + 15):
        text = program(seed)
        for last in (False, True):
            assert _outcome(text, last, False, monkeypatch) == _outcome(text, last, True, monkeypatch), \
                (seed, last, text)


POSITIONS = {
    "a macro's name, then its ( on the next line":
        ("#define M(a, b) ((a) * (b))\nfloat4 main() : COLOR {\n  float a = M\n  (1, 2) + bad1;\n"
         "  return a;\n}\n", ["bad1"]),
    "blank lines and a comment in a macro's arguments":
        ("#define F(a) a\nfloat4 main() : COLOR {\n  float q = F(1 +\n /* x\n */ 2) + F(\n\n3);\n"
         "  return q + bad1;\n}\n", ["bad1"]),
    "code after the ) of arguments over lines":
        ("#define F(a,b) a b\nfloat4 main() : COLOR {\n  float q = F(1\n, +\n2)F(+,\n3)\n; return q + bad1;\n}\n",
         ["bad1"]),
    "tabs after a block comment":
        ("#define Y 1\nfloat4 main() : COLOR {\n\t/* c\n\t*/\tfloat a = bad1;\n  return a;\n}\n", ["bad1"]),
}


@pytest.mark.parametrize("name", sorted(POSITIONS))
def test_positions_cgc_agrees_with(name):
    text, names = POSITIONS[name]
    r = Source(text, "t.cg").translate("main")
    got = {}
    for d in r.diagnostics:
        if d.message.startswith("undeclared identifier"):
            loc = r.line_map.locate(d.span.start)
            got[d.message.split("'")[1]] = (loc.file, loc.line, loc.column)
    want = {}
    for n in names:
        at = text.index(n)
        want[n] = ("t.cg", text.count("\n", 0, at) + 1, at - (text.rfind("\n", 0, at) + 1) + 1)
    assert got == want


def test_a_line_directive_and_arguments_over_lines():
    text = ('#define F(a) a\n#line 40 "other.cg"\nfloat4 main() : COLOR {\n  float q = F(1\n ) + bad1;\n'
            "  /* c\n */ return q + bad2;\n}\n")
    r = Source(text, "t.cg").translate("main")
    got = [(loc.file, loc.line, loc.column) for loc in (r.line_map.locate(d.span.start) for d in r.diagnostics)]
    assert got == [("other.cg", 42, 6), ("other.cg", 44, 16)]       # cgc: other.cg(42), other.cg(44)
