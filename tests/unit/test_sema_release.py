"""A translation leaves no cyclic garbage behind (compiler._GC_NOTE, Program.release).

What a translation builds (its working copy, symbols, the writer) must go by reference counting as
soon as the results are all that is left: a cycle kept the whole checked tree alive until the
collector ran, and that first collection after the paused translation walked every object of it
(0.2 s after a 1 MiB program, inside the next translation of a batch).
"""
from __future__ import annotations

import gc

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink

PROGRAM = """struct Light { float3 dir; float4 color; };
uniform Light light;
uniform float4x4 mvp;
static const float K = 0.5;

float shade(float3 n, inout float acc)
{
    float d = max(dot(n, light.dir), 0.0);   // a local, a parameter, a global
    acc += d * K;
    return d;
}

float4 main(float3 n : TEXCOORD0, float4 p : TEXCOORD1, out float4 pos : POSITION) : COLOR
{
    float acc = 0;
    pos = mul(mvp, p);
    for (int i = 0; i < 2; i++)
        acc += shade(n, acc);
    return light.color * acc;
}
"""
SEMA_ERROR = PROGRAM.replace("acc += d * K;", "acc += d * undeclared;")
RECURSIVE = PROGRAM.replace("return d;", "return d + shade(n, acc);")


def _garbage(translate) -> int:
    """Objects the collector finds unreachable once `translate()` returned and its results are dropped."""
    gc.collect()
    was_on = gc.isenabled()
    gc.disable()
    try:
        translate()
        return gc.collect()
    finally:
        if was_on:
            gc.enable()


@pytest.mark.parametrize("text, ok", [(PROGRAM, True), (SEMA_ERROR, False), (RECURSIVE, False)],
                         ids=["translated", "sema-error", "recursion"])
@pytest.mark.parametrize("last", [False, True], ids=["working-copy", "last"])
def test_translation_leaves_no_cycles(text, ok, last):
    def translate():        # the Source goes too (a last translation's tree stays with it)
        src = Source(text, "t.cg")
        src.parse(Sink())
        rs = src.translate_targets("main", ["110", "330", "300es"], last=last)
        assert all(r.ok for r in rs) is ok, [str(d) for r in rs for d in r.diagnostics]
    Source(text, "warm.cg").translate_targets("main", ["110", "330", "300es"])   # lazy imports: their garbage
    assert _garbage(translate) == 0


def test_the_check_can_see_a_cycle():
    """The measure itself: a symbol cycle left in place is found."""
    from cg2glsl.sema.check import analyze
    src = Source(PROGRAM, "t.cg")
    module = src.parse(Sink())

    def translate():
        from cg2glsl.syntax.tree_copy import copy_module
        assert analyze(copy_module(module), "main", None, Sink()) is not None    # never released
    assert _garbage(translate) > 0
