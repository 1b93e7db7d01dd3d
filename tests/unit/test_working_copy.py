"""One parse serves every entry of a Source: each translation checks its own working copy of the parsed
tree (cg2glsl/syntax/tree_copy.py), so entry B after entry A gives exactly what a fresh Source gives for B,
and the parsed tree stays as the parser made it."""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.check.discover import entry_points
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink
from cg2glsl.preprocess import read_text
from cg2glsl.records import fields, is_record
from cg2glsl.source import Span
from cg2glsl.syntax import ast
from cg2glsl.syntax.tree_copy import WorkingCopy, copy_module
from cg2glsl.syntax.parser import parse

HERE = Path(__file__).resolve().parents[1]
LIBRETRO = HERE.parent.parent / "shared" / "corpora" / "libretro-dev"
TARGETS = ["330", "100es"]


def _multi_entry_inputs():
    """tests/in programs with several entries (vertex/fragment, geometry, tessellation)."""
    out = []
    for f in sorted((HERE / "in").glob("*.cg")):
        src = Source(read_text(f.read_bytes()), str(f))
        module = src.parse(Sink())
        if module is not None and len(entry_points(module)) >= 2:
            out.append(f)
    return out


def _libretro_sample():
    """Every 60th .cg file of the libretro corpus (big headers, most of their functions unreached)."""
    return sorted(LIBRETRO.rglob("*.cg"))[::60] if LIBRETRO.is_dir() else []


def _outcome(results):
    return [(r.target, r.stage, r.glsl, r.reflection, r.line_spans, r.diagnostics) for r in results]


def same_tree(a, b) -> bool:
    """`a` and `b` are equal field for field and share nodes alike (a node under two parents in one is
    one node under the same two parents in the other)."""
    seen_a: dict = {}
    seen_b: dict = {}
    stack = [(a, b)]
    while stack:
        x, y = stack.pop()
        if x.__class__ is not y.__class__:
            return False
        if x.__class__ is list or is_record(x):
            if id(x) in seen_a or id(y) in seen_b:
                if seen_a.get(id(x)) != id(y) or seen_b.get(id(y)) != id(x):
                    return False
                continue
            seen_a[id(x)], seen_b[id(y)] = id(y), id(x)
            if x.__class__ is list:
                if len(x) != len(y):
                    return False
                stack.extend(zip(x, y))
            else:
                stack.extend((getattr(x, n), getattr(y, n)) for n in fields(x))
        elif x != y:
            return False
    return True


def _mutables(node) -> set:
    """ids of every list and mutable node under `node` (Spans are frozen and may be shared)."""
    out = set()
    stack = [node]
    while stack:
        x = stack.pop()
        if x.__class__ is list:
            out.add(id(x))
            stack.extend(x)
        elif is_record(x) and x.__class__ is not Span:
            out.add(id(x))
            stack.extend(getattr(x, n) for n in fields(x))
    return out


def _check_file(path: Path, naming=None, must_translate=True):
    text = read_text(path.read_bytes())
    src = Source(text, str(path))
    module = src.parse(Sink())
    assert module is not None
    entries = entry_points(module)
    assert len(entries) >= 2
    targets = ["retroarch"] if naming else TARGETS

    def kw():                        # a naming profile records what it renamed: one a translation
        return {"naming": naming()} if naming else {}
    # every entry twice on one Source (in order, then in reverse), each against a fresh Source
    order = entries + entries[::-1]
    shared = [_outcome(src.translate_targets(e, targets, stage=s, **kw())) for e, s in order]
    fresh = {(e, s): _outcome(Source(text, str(path)).translate_targets(e, targets, stage=s, **kw()))
             for e, s in entries}
    for (e, s), got in zip(order, shared):
        assert got == fresh[(e, s)], f"{path.name}: entry {e} differs after other translations of its Source"
    if must_translate:
        assert any(r[2] for got in shared for r in got), "nothing translated: the comparison proves little"
    assert src.parse(Sink()) is module                    # parsed once
    assert same_tree(module, parse(src.pre.text, Sink())), "the parsed tree changed in a translation"


@pytest.mark.parametrize("path", _multi_entry_inputs(), ids=lambda p: p.name)
def test_entries_of_one_source_translate_as_from_fresh_sources(path):
    _check_file(path)


@pytest.mark.skipif(not LIBRETRO.is_dir(), reason=f"libretro corpus not found at {LIBRETRO}")
@pytest.mark.parametrize("path", _libretro_sample(), ids=lambda p: str(p.relative_to(LIBRETRO)))
def test_libretro_entries_of_one_source_translate_as_from_fresh_sources(path):
    _check_file(path, must_translate=False)       # a program cg2glsl rejects: the same diagnostics


def test_retroarch_naming_of_one_source_translates_as_from_fresh_sources():
    """The RetroArch naming profile rewrites the checked program (renamed and split uniforms)."""
    from cg2glsl.glsl.retroarch import RetroArchNaming
    _check_file(HERE / "in" / "libretro_scanlines.cg", naming=lambda: RetroArchNaming(()))


def test_a_deep_program_is_retried_from_the_kept_tree():
    """A 3,000-term sum runs out of the default recursion limit: the retry in the deep thread copies
    the kept tree again (the first attempt's copy is dropped half-checked)."""
    terms = "c + c - " * 1500
    text = ("float4 fmain(float4 c : TEXCOORD0) : COLOR { return " + terms + "c; }\n"
            "float4 vmain(float4 p : POSITION) : POSITION { return p; }\n")
    src = Source(text, "deep.cg")
    a = _outcome(src.translate_targets("fmain", ["330"]))
    b = _outcome(src.translate_targets("fmain", ["330"]))
    assert a[0][2] is not None and a == b == _outcome(Source(text, "deep.cg").translate_targets("fmain", ["330"]))
    module = src.parse(Sink())
    assert same_tree(module, parse(src.pre.text, Sink()))


def _copy_inputs():
    files = sorted((HERE / "in").glob("*.cg"))[::5] + _libretro_sample()[:3]
    return [f for f in files if Source(read_text(f.read_bytes()), str(f)).parse(Sink()) is not None]


@pytest.mark.parametrize("path", _copy_inputs(), ids=lambda p: p.name)
def test_a_copy_is_the_parsed_tree_node_for_node_and_shares_nothing_mutable(path):
    """Every syntax field copied, every analysis field at the default a parse leaves (a field misfiled as
    sema's would differ here), the parser's sharing kept, and no list or node in common."""
    module = Source(read_text(path.read_bytes()), str(path)).parse(Sink())
    copy = copy_module(module)
    assert same_tree(copy, module)
    assert not _mutables(copy) & _mutables(module)


def test_a_working_copy_copies_a_head_and_a_body_when_sema_asks():
    module = parse("float f(float x) { return x * 2; }\nfloat g(float x) { return x; }\n", Sink())
    work = WorkingCopy(module)
    assert work.module.items == module.items and all(a is b for a, b in zip(work.module.items, module.items))
    f = work.own_function(module.items[0])
    assert f is not module.items[0] and work.module.items[0] is f and same_tree(f, module.items[0])
    assert f.params[0] is not module.items[0].params[0] and f.params[0].type is not module.items[0].params[0].type
    assert work.own_function(module.items[0]) is f and work.own_function(f) is f    # once only
    assert f.body is module.items[0].body                 # not copied yet
    work.own_body(f)
    assert f.body is not module.items[0].body and same_tree(f.body, module.items[0].body)
    copied = f.body
    work.own_body(f)                                       # once only: sema's annotations stay
    assert f.body is copied and work.module.items[1] is module.items[1]


def test_the_parser_shares_what_the_copy_must_share():
    """`struct S {...} a, b;` and `float[2] u, v;`: one TypeRef, StructDef, qualifier list and size
    expression for both declarators; the copy keeps them one (sema and the writer look the struct up
    through the declaration)."""
    module = parse("uniform struct S { float x; } a, b;\nuniform float[2] u, v;\nfloat4 main() : COLOR "
                   "{ return 0; }\n", Sink())
    copy = copy_module(module)
    s, arr = copy.items[0], copy.items[1]
    assert isinstance(s, ast.GlobalDecl) and s.decls[0].type is s.decls[1].type and s.struct is s.decls[0].type.struct
    assert s.decls[0].qualifiers is s.decls[1].qualifiers
    assert arr.decls[0].dims[0] is arr.decls[1].dims[0]
    assert same_tree(copy, module)


def test_the_last_translation_checks_the_parsed_tree_itself(monkeypatch):
    """`last=True` (a CLI run, `compile`): no copy and no kept tree; the output is the same, and a
    translation after it parses again."""
    import cg2glsl.syntax.parser as P
    path = HERE / "in" / "two_stages.cg"
    text = read_text(path.read_bytes())
    fresh = {e: _outcome(Source(text, str(path)).translate_targets(e, TARGETS)) for e in ("vmain", "fmain")}
    calls = []
    real = P.parse
    monkeypatch.setattr(P, "parse", lambda text, sink: calls.append(1) or real(text, sink))
    src = Source(text, str(path))
    assert _outcome(src.translate_targets("vmain", TARGETS)) == fresh["vmain"]
    assert _outcome(src.translate_targets("fmain", TARGETS, last=True)) == fresh["fmain"]
    assert len(calls) == 1 and src._tree is None
    assert _outcome(src.translate_targets("vmain", TARGETS, last=True)) == fresh["vmain"] and len(calls) == 2
