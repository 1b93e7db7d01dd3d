"""The lowering pass (cg2glsl/lower): the operations it decides for given programs and targets."""
from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

import cg2glsl.lower.lower as lowering
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink
from cg2glsl.glsl import targets as tg
from cg2glsl.lower import ops
from cg2glsl.preprocess import preprocess, read_text
from cg2glsl.sema.check import analyze
from cg2glsl.syntax.parser import parse

IN = Path(__file__).resolve().parents[1] / "in"


def plan_of(src, target="330", entry="main", stage=None):
    sink = Sink(20)
    prog = analyze(parse(preprocess(src, "t.cg").text, sink), entry, stage, sink)
    assert prog is not None and not sink.has_errors, [d.message for d in sink.items]
    return lowering.lower(prog, tg.get(target))


def of_type(plan, kind, where="ops"):
    pairs = plan.operations() if where == "ops" else getattr(plan, where).values()
    return [o for _node, o in pairs if isinstance(o, kind)]


FRAG = """
float4 main(float2 uv : TEXCOORD0, float4 p : TEXCOORD1, uniform sampler2D s, uniform sampler2D d,
            uniform sampler1D r, uniform samplerCUBE c) : COLOR
{
    float4 x = tex2D(s, uv) + tex2Dproj(s, p);     // s: never compared
    x += tex2D(d, p.xyz);                          // d: compared (float3: xy and a depth)
    x += tex2Dproj(d, p);                          // so its projective lookup compares too
    x += tex1D(r, uv.x) + texCUBEproj(c, p);
    return x;
}
"""


def test_texture_lookups():
    plan = plan_of(FRAG)
    got = sorted((o.kind, o.form, o.n, o.shadow, o.via) for o in of_type(plan, ops.Lookup))
    assert got == [("1D", "plain", 1, False, ""), ("2D", "plain", 2, False, ""), ("2D", "plain", 3, True, ""),
                   ("2D", "proj", 4, False, ""), ("2D", "proj", 4, True, ""), ("CUBE", "proj", 4, False, "cube_proj")]


def test_1d_lookups_on_es_are_2d():
    plan = plan_of(FRAG, "300es")
    assert [o.via for o in of_type(plan, ops.Lookup) if o.kind == "1D"] == ["1d_as_2d"]


MUL = """
float4 main(float2 uv : TEXCOORD0, uniform float4 w, uniform float4x4 m) : COLOR
{
    float3 a = float3(uv, 1), b = a.yzx, c = a.zxy, d = a;
    float3 sum = mul(w, float4x3(a, b, c, d));
    float3 other = mul(w * 2.0, float4x3(a, b, c, d));
    return mul(m, float4(sum + other, 1));
}
"""


@pytest.mark.parametrize("target,rows", [("110", [False, False, True]), ("100es", [False, False, True]),
                                         ("330", [False, False, False])])
def test_mul_by_rows_only_without_non_square_matrices(target, rows):
    got = sorted((o.form, o.rows) for o in of_type(plan_of(MUL, target), ops.Product))
    assert got == sorted(zip([("matrix", "vector"), ("vector", "matrix"), ("vector", "matrix")], rows))


STATEMENTS = """
float f(float x) { if (x > 0) return x; }           // may end without return
float4 main(float4 v : TEXCOORD0, uniform float4x4 m) : COLOR
{
    clip(v.x), clip(v);
    m._m00_m11 = v.xy;
    float4 r = v;
    for (int i = 0; i < 2; clip(v.x))
        i++;
    r.xy += (m._m02_m12 = v.zw);
    return r * f(v.y);
}
"""


def test_statement_only_constructs():
    plan = plan_of(STATEMENTS)
    assert sorted(o.vector for o in of_type(plan, ops.Discard, "statements")) == [False, True]
    assert [o.elements for o in of_type(plan, ops.SwizzleStore, "statements")] == [((0, 0), (1, 1))]
    refused = sorted(o.message for o in of_type(plan, ops.Refused) if o is not None)
    # in a for step and inside an expression: refused there (the writer reports them where it reaches them)
    assert any(m.startswith("clip() is a statement") for m in refused)
    assert any(m.startswith("assignment through matrix swizzle '._m02_m12' inside") for m in refused)
    assert [str(z.type) for z in plan.tails.values()] == ["float"]
    assert [f.name for f in plan.tails] == ["f"]


GEOM = """
TRIANGLE void gs(AttribArray<float4> p : POSITION, AttribArray<float4> c : COLOR0)
{
    for (int i = 0; i < 3; i++)
        emitVertex(p[i] : POSITION, c[i] : COLOR0);
    restartStrip();
}
"""


def test_geometry_emits():
    plan = plan_of(GEOM, "450", entry="gs", stage="geometry")
    assert [o.semantics for o in of_type(plan, ops.Emit, "statements")] == [("POSITION", "COLOR0")]
    assert len(of_type(plan, ops.EndPrimitive, "statements")) == 1


def test_the_walk_reaches_every_node_the_writer_prints(monkeypatch):
    """Nothing is lowered on demand while the snapshot inputs are written: the one walk decided it all."""
    plans = []
    real = lowering.lower
    monkeypatch.setattr(lowering, "lower", lambda prog, target: plans.append(real(prog, target)) or plans[-1])
    for cg in sorted(IN.glob("*.cg")):
        cfg_path = cg.with_suffix(".toml")
        cfg = tomllib.loads(cfg_path.read_text()) if cfg_path.exists() else {}
        src = Source(read_text(cg.read_bytes()), str(cg), defines=cfg.get("defines", {}))
        for entry, stage in cfg.get("entries", [["main", None]]):
            listed = cfg.get("targets", ["110", "450"])
            ts = [t for t in ("110", "450") if t in listed] or listed[:1]
            src.translate_targets(entry, ts, stage=stage, options=cfg.get("options", []))
    assert len(plans) > 120      # about 90 inputs, most on two targets
    assert [p.late for p in plans if p.late] == []


LOGIC = """
float4 main(float4 v : TEXCOORD0, float4 w : TEXCOORD1) : COLOR
{
    int4 a = int4(v), b = int4(w);
    int i = a.x;
    int k = (i++) % 3;
    a[i++] %= 3;
    a.y &= 6;
    bool4 both = v > w && !(w > v);
    float4 pick = both ? v : w;
    int4 ipick = both ? a : b;
    return pick + float4(ipick) + (v.x % w.x) + k;
}
"""


def _decided(plan, kind):
    return sorted(o.how if kind is ops.VectorLogic else (o.helper, o.inout) for o in of_type(plan, kind))


def test_vector_logic():
    # a float ?: mixes with the bool vector from GLSL 1.30 on, before that with it as floats
    assert _decided(plan_of(LOGIC, "120"), ops.VectorLogic) == \
        ["and", "compare", "compare", "mix_cast", "not", "select"]
    assert _decided(plan_of(LOGIC, "330"), ops.VectorLogic) == ["and", "compare", "compare", "mix", "not", "select"]
    # GLSL 4.50 mixes bool vectors of every base
    assert _decided(plan_of(LOGIC, "450"), ops.VectorLogic) == ["and", "compare", "compare", "mix", "mix", "not"]


def test_operators_through_helpers():
    # `%` of ints always through cg_imod (GLSL's is undefined for negatives), bitwise only without integer ops;
    # the target of a compound assignment with a side effect is the helper's inout argument
    assert _decided(plan_of(LOGIC, "330"), ops.Through) == [("fmod", False), ("imod", False), ("imod", True)]
    assert _decided(plan_of(LOGIC, "110"), ops.Through) == \
        [("bitand", False), ("fmod", False), ("imod", False), ("imod", True)]
    unsigned = LOGIC.replace("int k = (i++) % 3;", "uint u = 7u; uint k = u % 2u;")
    assert ("imod", False) not in _decided(plan_of(unsigned, "330"), ops.Through)


BOOLS = """
float4 main(float4 v : TEXCOORD0, float4 w : TEXCOORD1) : COLOR
{
    bool4 a = v > w, b = v < w;
    bool c = v.x > 0;
    a |= b;
    c ^= v.y > 0;
    bool4 x = a ^ b;
    return float4(x) + float4(a & b) + c;
}
"""


def test_bool_bitwise_operators_are_logical():
    plan = plan_of(BOOLS, "110")
    expands = of_type(plan, ops.Expand)
    assert sorted(x.value.op for x in expands) == ["^", "|"]
    # a |= b on bool4 is a = cg_or(a, b): the assigned operation is decided with it
    logic = sorted(o.how for o in of_type(plan, ops.VectorLogic))
    assert logic == ["and", "compare", "compare", "or", "xor"]
    with_effect = BOOLS.replace("a |= b;", "bool4 arr[2] = {a, b}; int i = 0; arr[i++] |= b;")
    refused = [o.message for o in of_type(plan_of(with_effect, "110"), ops.Refused)]
    assert refused == ["'|=' on a bool target with side effects (write the target to a variable first)"]


def test_lod_coordinate_pieces():
    src = """
float4 main(float2 uv : TEXCOORD0, float4 p : TEXCOORD1, uniform sampler2D s) : COLOR
{
    return tex2Dlod(s, float4(uv, 0, 2)) + tex2Dlod(s, float4(uv.x, uv.y, 0, p.w)) + tex2Dlod(s, p)
         + tex2Dlod(s, float4(p.xyz, 1));
}
"""
    got = []
    for o in of_type(plan_of(src), ops.Lookup):
        head, last = o.pieces or ((), None)
        got.append(([type(h).__name__ for h in head], type(last).__name__))
    # uv and the literal 2; uv.x, uv.y and p.w; p as it is; float4(p.xyz, 1) has no piece of two components
    assert sorted(got) == [([], "NoneType"), ([], "NoneType"), (["Member", "Member"], "Member"), (["Name"], "Literal")]


def test_a_coordinate_with_side_effects_read_twice_goes_in_once():
    src = """
float4 next(inout float4 p) { p.x += 0.25; return p; }
float4 main(float4 p : TEXCOORD0, uniform sampler2D s) : COLOR
{
    float4 q = p;
    return tex2Dlod(s, next(q)) + tex2Dlod(s, q) + tex2Dlod(s, float4(next(q).xy, 0, 1)) + tex2D(s, next(q).xy);
}
"""
    got = sorted((o.form, o.once) for o in of_type(plan_of(src), ops.Lookup))
    # read as .xy and .w: once through a helper; in pieces, or read whole by tex2D: as it is
    assert got == [("lod", False), ("lod", False), ("lod", True), ("plain", False)]


def test_builtin_templates():
    src = """
float4 main(float4 v : TEXCOORD0, uniform float lo) : COLOR
{
    int i = (int)v.x;
    return float4(clamp(v.x, 0.0, 1.0), clamp(v.y, lo, 1.0), abs(i), trunc(v.w));
}
"""
    def templates(target):
        return sorted(o.template for o in of_type(plan_of(src, target), ops.Builtin))
    # constant bounds in order keep GLSL's clamp; a computed bound is Cg's max(a, min(b, x))
    assert templates("330") == ["abs({0})", "clamp({0}, {1}, {2})", "max({1}, min({2}, {0}))", "trunc({0})"]
    # GLSL 1.10: integer abs through float, trunc through a helper
    assert templates("110") == ["cg_trunc({0})", "clamp({0}, {1}, {2})", "max({1}, min({2}, {0}))",
                                "{T}(abs({T0f}({0})))"]


def test_matrix_times_with_a_side_effect_in_its_target():
    src = """
float4 main(float4 k : TEXCOORD0) : COLOR
{
    float2x2 ms[2] = { float2x2(1, 2, 3, 4), float2x2(5, 6, 7, 8) };
    int i = 0;
    ms[i++] *= ms[1];
    ms[1] *= ms[0];
    return float4(ms[0][0], ms[1][1]);
}
"""
    assert [(o.helper, o.inout) for o in of_type(plan_of(src), ops.Through)] == [("times", True)]
