"""The declaration memo (cg2glsl/syntax/decl_memo.py) changes nothing but speed: a tree built from stored
declarations is the tree the ordinary parse gives, at whatever offset the declarations lie, and so are
the diagnostics, the comments and the GLSL."""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl import compiler
from cg2glsl.check.discover import entry_points
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink, render
from cg2glsl.sema.check import analyze
from cg2glsl.syntax import ast, decl_memo
from cg2glsl.syntax.parser import parse
from cg2glsl.syntax.tree_copy import WorkingCopy, copy_module

LIBRETRO = Path(__file__).resolve().parents[2].parent / "shared" / "corpora" / "libretro-dev"

HEADER = """// the header's own comment
struct Light { float3 dir; /* inside */ float4 colour; };
struct S { float a; } s_global;
typedef struct { float2 uv; } Coords;
static const float K[3] = { 1.0, 2.0, 3.0 };
float4 shade(Light l, float3 n)   // a trailing comment
{
    float d = max(dot(n, l.dir), 0.0);
    return l.colour * d + K[1] * s_global.a;
}
Coords make(float2 uv) { Coords c; c.uv = uv; return c; }
Light default_light() { Light l; l.dir = float3(0, 0, 1); l.colour = 1; return l; }
float helper(float x) { return x * 0.5 + 1.0 - (x > 2.0 ? 1.0 : 0.0); }
"""
MAIN = """
float4 main(float3 n : TEXCOORD0, float2 uv : TEXCOORD1) : COLOR
{
    Coords c = make(uv);   // uses the header
    return shade(default_light(), n) * helper(c.uv.x);
}
"""


@pytest.fixture(autouse=True)
def _fresh_memo(monkeypatch):
    monkeypatch.delenv("CG2GLSL_NO_DECL_MEMO", raising=False)
    monkeypatch.delenv("CG2GLSL_DECL_MEMO", raising=False)
    monkeypatch.setattr(decl_memo, "MIN_CHARS", 0)          # these texts are short; a blur file is 115k
    decl_memo.clear()
    decl_memo.stats.update(hits=0, stored=0, fallbacks=0)
    decl_memo.enable()
    yield
    decl_memo.enable(False)
    decl_memo.clear()


def _both(text):
    """(memo parse, its diagnostics, plain parse, its diagnostics)"""
    s1, s2 = Sink(), Sink()
    a = decl_memo.parse(text, s1)
    b = parse(text, s2)
    return a, [str(d) for d in s1.items], b, [str(d) for d in s2.items]


def _same(text):
    a, da, b, db = _both(text)
    assert a == b
    assert da == db
    if b is not None:
        assert a.comments == b.comments
    return a


def test_a_hit_is_the_fresh_parse_at_another_offset():
    texts = [HEADER + MAIN, "float pad;\n// moved\n" + HEADER + MAIN, "\n\n\n" + HEADER + MAIN.replace("0.5", "0.25"),
             "uniform float4 tint;" + HEADER + MAIN]
    for t in texts:
        _same(t)
    hits = decl_memo.stats["hits"]
    for t in texts:
        m = _same(t)
    assert decl_memo.stats["hits"] > hits                        # the header came from the memo
    shade = next(i for i in m.items if isinstance(i, ast.Function) and i.name == "shade")
    at = texts[-1].index("shade(Light")
    assert shade.name_span.start == at and shade.name_span.end == at + len("shade")


@pytest.mark.parametrize("last", [False, True])      # a working copy's bodies, or the handed-out tree's own
def test_diagnostics_inside_a_reused_declaration_point_at_the_right_place(last):
    header = HEADER.replace("return x * 0.5", "return x * undefined_name")
    outs = {}
    for on in (True, False):
        decl_memo.clear()
        decl_memo.enable(on)
        got = []
        for k in range(4):
            text = "\n" * k + "float pad%d;\n" % k + header + MAIN
            r = Source(text, f"f{k}.cg").translate("main", target="330", last=last)
            assert not r.ok
            got.append([render(d, r.line_map, default_file=f"f{k}.cg") for d in r.diagnostics])
        outs[on] = got
    assert outs[True] == outs[False]
    line = 5 + HEADER.count("\n", 0, HEADER.index("float helper"))        # 3 blank lines, pad, header
    col = header.split("\n")[line - 5].index("undefined_name") + 1
    assert f"f3.cg:{line}:{col}: error: undeclared identifier 'undefined_name'" in outs[True][3][0]


@pytest.mark.parametrize("last", [False, True])
def test_comments_around_reused_declarations_stay_where_they_were(last):
    # a dropped function's comments stay out: the writer reads where its body ends, never copied (ast.Shifted)
    dropped = "// about the dropped one\nfloat dropped(float x)\n{\n    // inside the dropped one\n    return x;\n}\n"
    outs = {}
    for on in (True, False):
        decl_memo.clear()
        decl_memo.enable(on)
        outs[on] = [Source(f"// file {k}\n" + "/* lead */\n" * k + HEADER + dropped + MAIN, f"c{k}.cg")
                    .translate("main", target="330", last=last).glsl for k in range(4)]
    assert outs[True] == outs[False]
    assert all(g is not None and "a trailing comment" in g and "dropped" not in g for g in outs[True])


@pytest.mark.parametrize("text", [
    "struct S { float a; } s; float4 main() : COLOR { return s.a; }",
    "struct S { float a; }; S f() { S x; x.a = 1; return x; } S g() { return f(); } float4 main() : COLOR { return g().a; }",
    "float4 f() { return 1; } float4 g() { return 2; } struct T { float b; } t; float4 main() : COLOR { return f() + t.b; }",
    "typedef struct { float a; } P; P p; uniform float4 u; float4 main() : COLOR { return p.a * u; }",
    "float x = 1;; ; float4 main() : COLOR { return x; } ;",
    "float a <string UIName = \"a; }\"; > = 1.0; float4 main() : COLOR { return a; }",
    "/* } ; { */ float b; // ; }\nfloat4 main() : COLOR { return b; }",
    "float4 main() : COLOR { { return 1; } }\nfloat4 other() : COLOR { return 2; }",
    "uniform Buf { float4 k; } buf : BUFFER[0]; float4 main() : COLOR { return buf.k; }",
    "float f(float x);\nfloat f(float x) { return x; }\nfloat4 main() : COLOR { return f(1); }",
])
def test_boundaries(text):
    for _ in range(3):                                  # stored, reused, reused
        _same(text)
        _same("float pad;\n" + text)


def test_the_region_that_followed_last_time_is_taken_only_where_it_ends_the_same():
    # a hit takes the region that followed it last time without scanning for its end, where the text
    # goes on with it and next_end would end it there too (a `}` ends one only before a declaration)
    base = "float a;\nfloat4 f() { return 1; }\n"
    texts = [base + "float b;\nfloat4 main() : COLOR { return f() + b; }",
             base + ";\nfloat4 main() : COLOR { return f(); }",
             base + "struct S { float x; } s;\nfloat4 main() : COLOR { return f() + s.x; }",
             "float a;\nfloat4 f() { return 1; }",
             "float a;\nfloat4 f() { return 1; }  ",
             base + "float bb;\nfloat4 main() : COLOR { return f() + bb; }"]
    for _ in range(3):
        for t in texts:
            _same(t)
            _same("float pad;\n" + t)
    calls = []
    real = decl_memo.next_end
    try:
        decl_memo.next_end = lambda *a: calls.append(1) or real(*a)
        for t in texts:
            _same(t)
    finally:
        decl_memo.next_end = real
    assert 0 < len(calls) < sum(len(decl_memo.split(t)) for t in texts)


def test_a_region_lexed_in_another_state_is_not_reused():
    # ` float g = T(1.0);` is a constructor after `typedef float T;` and a call after a function T
    a = "typedef float T; float g = T(1.0); float4 main() : COLOR { return g; }"
    b = "float T(float x) { return x; } float g = T(1.0); float4 main() : COLOR { return g; }"
    for _ in range(3):
        ma, mb = _same(a), _same(b)
    assert isinstance(ma.items[1].decls[0].init, ast.Construct)
    assert isinstance(mb.items[1].decls[0].init, ast.Call)


def test_a_struct_name_declared_as_a_variable_sends_the_file_to_the_ordinary_parse():
    # after `S S;` the lexer reads S as an identifier: ` float g = S(1.0);` is a call there, not a constructor
    plain = "struct S { float a; }; float v; float g = S(1.0); float4 main() : COLOR { return v; }"
    shadow = plain.replace("float v;", "float v; S S;")
    for _ in range(3):
        _same(plain)
    for _ in range(3):
        m = _same(shadow)
    assert isinstance(m.items[3].decls[0].init, ast.Call)


def test_syntax_errors_are_reported_exactly_as_without_the_memo():
    good = HEADER + MAIN
    for _ in range(3):
        _same(good)
    bad = HEADER.replace("float d = max", "float d = = max") + "float4 broken( { return 1 }\n" + MAIN
    for _ in range(2):
        m, da, b, db = _both(bad)
        assert m is None and b is None and da == db and len(da) >= 2


def test_lexical_errors_and_effect_files_fall_back():
    for text in ["float a; float b = 1 @ 2;", "technique T { pass P { } } float4 main() : COLOR { return 1; }",
                 "unsigned int u; float4 main() : COLOR { return u; }", "float a; /* never closed"]:
        for _ in range(3):
            _same(text)


def _nodes(n, out):
    if isinstance(n, list):
        for x in n:
            _nodes(x, out)
    elif hasattr(n, "__record_fields__") and n.__class__.__module__ == ast.__name__:
        out.append(n)
        for f in n.__record_fields__:
            _nodes(getattr(n, f), out)
    return out


@pytest.mark.parametrize("last", [False, True])
def test_hand_outs_at_one_offset_share_nodes_and_no_translation_changes_them(last):
    # one moved copy serves every file with the region at that offset (Entry.at): read-only, so every
    # translation of such a tree checks a working copy, the last one (last=True) too
    text = HEADER + MAIN
    for _ in range(2):
        decl_memo.parse("\n" + text, Sink())                       # stored one line further on
    a = decl_memo.parse(text, Sink())
    b, shared = decl_memo.parse_shared(text, Sink())
    assert shared and a == b
    na, nb = _nodes(a.items, []), _nodes(b.items, [])
    assert len(na) > 50 and {id(x) for x in na} & {id(x) for x in nb}
    moved = decl_memo.parse("float pad;\n" + text, Sink())         # another offset: copies of its own
    assert not {id(x) for x in na} & {id(x) for x in _nodes(moved.items, [])}
    fresh = parse(text, Sink())
    for k in range(3):
        src = Source(text, f"t{k}.cg")
        assert src.translate("main", target="330", last=last).ok
    assert a == b == fresh == decl_memo.parse(text, Sink())         # nothing annotated, no body moved in place
    assert all(isinstance(x.body, ast.Shifted) for x in a.items if isinstance(x, ast.Function) and x.body)


def test_the_tree_checked_in_place_is_a_copy():
    text = HEADER + MAIN
    first = [Source(text, "t.cg").translate("main", target="330", last=True).glsl for _ in range(4)]
    decl_memo.enable(False)
    assert first == [Source(text, "t.cg").translate("main", target="330", last=True).glsl] * 4


def test_memory_is_bounded(monkeypatch):
    monkeypatch.setattr(decl_memo, "MAX_TOKENS", 400)
    texts = [HEADER.replace("Light", f"Light{k}") + MAIN.replace("Light", f"Light{k}") for k in range(6)]
    for _ in range(3):
        for t in texts:
            _same(t)
            assert decl_memo.held_tokens() <= 400
    assert decl_memo.stats["stored"] > 0 and decl_memo.held_tokens() > 0


def test_a_region_is_reused_from_its_second_sighting_on():
    text = HEADER + MAIN
    _same(text)
    assert decl_memo.stats["hits"] == 0 and decl_memo.stats["stored"] > 5
    _same("float pad;\n" + text)
    assert decl_memo.stats["hits"] > 5


def test_regions_not_reused_yet_go_first(monkeypatch):
    # a file's own code (stored on its first sighting) must not push out a header that files share
    monkeypatch.setattr(decl_memo, "MAX_TOKENS", 2000)
    text = HEADER + MAIN
    for k in range(2):
        _same("\n" * k + text)                           # stored, reused: kept as reused
    shared = decl_memo.stats["hits"]
    for k in range(40):                                   # ~100 tokens of a file's own code each
        _same("".join(f"float own{k}_{i} = {i}.0;\n" for i in range(20)) + f"float4 main{k}() : COLOR {{ return 1; }}")
        assert decl_memo.held_tokens() <= 2000
    hits = decl_memo.stats["hits"]
    _same(text)
    assert decl_memo.stats["hits"] - hits >= shared


def test_a_tree_too_deep_to_copy_falls_back():
    text = "static const float g = " + " + ".join(["1.0"] * 3000) + ";\nfloat4 main() : COLOR { return g; }"
    before = decl_memo.stats["fallbacks"]
    for k in range(3):                  # stored where it lies (no copy), reused at other offsets
        a, da, b, db = _both(f"float p{'a' * k};" + text)
        assert compiler.deep_call(lambda: a == b) and da == db == []
    assert decl_memo.stats["fallbacks"] > before


@pytest.mark.parametrize("last", [False, True])
def test_a_body_too_deep_to_copy_is_moved_where_sema_recurses(last):
    # a body is copied when sema checks it, so a deep one goes to compiler.deep_call with the rest of sema
    body = "float f(float x) { return " + " + ".join(["x"] * 3000) + "; }\nfloat4 main() : COLOR { return f(1); }\n"
    outs = {}
    for on in (True, False):
        decl_memo.clear()
        decl_memo.enable(on)
        outs[on] = [Source(f"float pad{k};\n" + body, f"d{k}.cg").translate("main", target="330", last=last)
                    for k in range(3)]
        if on:
            assert decl_memo.stats["hits"] > 0 and decl_memo.stats["fallbacks"] == 0
    assert [(r.glsl, r.line_spans, r.diagnostics) for r in outs[True]] == \
        [(r.glsl, r.line_spans, r.diagnostics) for r in outs[False]]
    assert all(r.ok for r in outs[True])


def _functions(module):
    return {f.name: f for f in module.items if isinstance(f, ast.Function)}


def test_a_body_is_copied_moved_when_sema_checks_it_and_only_then():
    text = HEADER + "float unused(float x) { float y = x * 3.0; return y; }\n" + MAIN
    for _ in range(2):
        decl_memo.parse(text, Sink())                           # stored, reused
    moved = "uniform float pad;\n\n" + text
    module = decl_memo.parse(moved, Sink())
    fns = _functions(module)
    assert all(isinstance(f.body, ast.Shifted) for f in fns.values())
    work = WorkingCopy(module)          # as every translation of a memo's tree, the last one too
    checked = work.module
    assert analyze(checked, "main", None, Sink(), work=work) is not None
    fresh = _functions(parse(moved, Sink()))
    got = _functions(checked)
    assert isinstance(got["unused"].body, ast.Shifted)         # reached by no entry: never copied
    assert got["unused"].body.block is fns["unused"].body.block
    for name in ("shade", "make", "default_light", "helper", "main"):
        b, f = got[name].body, fresh[name].body
        assert b.__class__ is ast.Block and b.span == f.span
        assert [x.span for x in b.body] == [x.span for x in f.body]
    assert all(isinstance(f.body, ast.Shifted) for f in fns.values())     # the hand-out stays as handed out
    assert copy_module(decl_memo.parse(moved, Sink())) == parse(moved, Sink())


def test_entries_are_found_through_bodies_not_yet_moved():
    # a function with binding semantics that another calls is a helper, not an entry: the call is in a
    # reused body the memo has not copied
    text = HEADER + ("float4 vs_helper(float4 p : POSITION) : POSITION { return p * 2.0; }\n"
                     "float4 vs_main(float4 p : POSITION) : POSITION { return vs_helper(p); }\n") + MAIN
    want = entry_points(parse(text, Sink()))
    assert ("vs_main", None) in want and all(n != "vs_helper" for n, _ in want)
    for k in range(3):
        module = decl_memo.parse("\n" * k + text, Sink())     # stored, reused at other offsets
        if k == 2:
            assert isinstance(_functions(module)["vs_main"].body, ast.Shifted)
        assert entry_points(module) == want


def test_short_texts_are_parsed_as_without_the_memo(monkeypatch):
    monkeypatch.setattr(decl_memo, "MIN_CHARS", len(HEADER + MAIN) + 1)
    for _ in range(3):
        _same(HEADER + MAIN)
    assert decl_memo.stats["hits"] == decl_memo.stats["stored"] == 0 and not decl_memo.held_tokens()


def test_off_unless_turned_on(monkeypatch):
    decl_memo.enable(False)
    assert compiler._decl_memo() is None
    decl_memo.enable()
    assert compiler._decl_memo() is decl_memo
    monkeypatch.setenv("CG2GLSL_NO_DECL_MEMO", "1")
    assert compiler._decl_memo() is None


@pytest.mark.skipif(not LIBRETRO.is_dir(), reason="../shared/corpora/libretro-dev is absent")
def test_libretro_blurs_reuse_their_headers():
    files = sorted((LIBRETRO / "blurs").glob("blur*.cg"))[:4]
    assert len(files) == 4
    for f in files:
        src = Source(f.read_text(encoding="utf-8", errors="replace"), str(f))
        _same(src.pre.text)
    assert decl_memo.stats["hits"] > 100


def test_on_where_a_process_handles_several_files():
    from cg2glsl import include_cache
    from cg2glsl.compiler import for_files
    decl_memo.enable(False)
    include_cache.enable(False)
    import gc
    from cg2glsl.gcpause import MANY_FILES_YOUNG
    default = gc.get_threshold()
    for_files(1)
    assert not decl_memo.enabled() and not include_cache.enabled()
    assert gc.get_threshold() == default        # one file: the collector as CPython sets it
    for_files(3)
    assert decl_memo.enabled() and include_cache.enabled()
    assert gc.get_threshold() == (max(default[0], MANY_FILES_YOUNG),) + default[1:] and gc.isenabled()
