"""One parser of Cg type names (tables/cg_type_names.py), used by sema, the render driver and compare."""
import pytest

from cg2glsl.compare.iface import cg_width
from cg2glsl.compare.inputs import parse_cgtype
from cg2glsl.render.gldriver import _cg_component_count
from cg2glsl.sema.types import Numeric, builtin_type
from cg2glsl.tables import cg_type_names as N
from cg2glsl.tables.semantics import host_semantic


@pytest.mark.parametrize("text,want", [
    ("float", N.TypeName("float", 0, 0)),
    ("half3", N.TypeName("half", 3, 0)),
    ("float3x4", N.TypeName("float", 3, 4)),
    ("float3x4[2]", N.TypeName("float", 3, 4, (2,))),
    (" int2 [ 4 ][3] ", N.TypeName("int", 2, 0, (4, 3))),
    ("unsigned int", N.TypeName("uint", 0, 0)),
    ("cfloat2", N.TypeName("float", 2, 0)),
    ("short4", N.TypeName("int", 4, 0)),
])
def test_parse(text, want):
    assert N.parse(text) == want


@pytest.mark.parametrize("text", ["sampler2D", "float5", "float4x0", "Light", "", None, "floatx2", "float2[n]"])
def test_not_numeric(text):
    assert N.parse(text) is None


def test_sizes():
    t = N.parse("float3x4[2]")
    assert (t.width, t.components) == (12, 24)
    assert N.parse("bool").components == 1 and N.parse("half2[3]").components == 6


def test_sema_takes_only_source_spellings():
    assert builtin_type("float1") == Numeric("float")          # float1 is float
    assert builtin_type("float1x1") == Numeric("float", 1, 1)
    assert builtin_type("cint3") == Numeric("int", 3)
    assert builtin_type("half4x2") == Numeric("half", 4, 2)
    assert builtin_type("vec3") == Numeric("float", 3)         # GLSL spelling, as cgc takes it
    for host_only in ("short", "long2", "unsigned int", "float2[3]"):
        assert builtin_type(host_only) is None


def test_every_user_agrees():
    for text in ("float", "float2", "half3x3", "int4[2]", "float4x4[3]", "uint2", "bool3"):
        t = N.parse(text)
        assert _cg_component_count(text) == t.components
        assert cg_width(text) == t.width
        base, rows, cols, dims = parse_cgtype(text)
        assert (base, rows * (cols or 1), dims) == (t.base, t.width, list(t.dims))
    assert _cg_component_count("sampler2D") is None and parse_cgtype("Light") is None
    assert cg_width("sampler2D") == 4


def test_one_semantic_alias_table():
    """The harness and compare key data by tables.semantics.host_semantic, one table."""
    from cg2glsl.compare.iface import canon
    from cg2glsl.render.gldriver import canon_semantic
    for sem, want in [("FOGCOORD", "FOG"), ("FOG0", "FOG"), ("FOGC", "FOG"), ("TANGENT0", "TANGENT"),
                      ("TANGENT", "TANGENT"), ("ATTR5", "FOG"), ("ATTR8", "TEXCOORD0"),
                      ("texcoord", "TEXCOORD0"), ("COL1", "COLOR1"), ("PSIZE0", "PSIZE")]:
        assert host_semantic(sem) == canon(sem) == canon_semantic(sem) == want, sem
