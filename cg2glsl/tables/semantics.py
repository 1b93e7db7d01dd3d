"""Binding semantics: where each Cg semantic lives in GLSL.

Vertex attributes take NVIDIA's conventional generic-attribute aliasing
(POSITION = 0, NORMAL = 2, TEXCOORD0 = 8 ...), the numbers a cgGL
application already uses, so core-profile code can bind the same slots.
Varyings are named after the semantic, never after the Cg variable, so a
vertex and a fragment program translated separately still link; the names
are cgc's own (`cg_TexCoord0`, `cg_FrontColor`), so our stages link with
cgc's `-po version=330` output too.
"""
from __future__ import annotations

import re
from ..records import dataclass

# Aliases Cg accepts, mapped to one canonical spelling.
ALIASES = {
    "POSITION0": "POSITION", "VPOS": "WPOS", "HPOS": "POSITION", "SV_POSITION": "POSITION",
    "NORMAL0": "NORMAL", "COLOR": "COLOR0", "COL": "COLOR0", "COL0": "COLOR0", "COL1": "COLOR1",
    "DIFFUSE": "COLOR0", "SPECULAR": "COLOR1", "TEXCOORD": "TEXCOORD0", "FOGCOORD": "FOG", "FOGC": "FOG",
    "PSIZ": "PSIZE", "BLENDWEIGHT0": "BLENDWEIGHT", "BLENDINDICES0": "BLENDINDICES",
    "TANGENT0": "TANGENT", "BINORMAL0": "BINORMAL", "BCOL0": "BCOL0", "BCOL1": "BCOL1",
    "DEPR": "DEPTH", "DEPTH0": "DEPTH", "SV_TARGET": "COLOR0", "SV_DEPTH": "DEPTH",
}
_NUMBERED = re.compile(r"^(TEXCOORD|TEX|ATTR|COLOR|COL|CLP|SV_TARGET|TEXUNIT)(\d+)$")


def canonical(semantic: str) -> str:
    s = semantic.upper()
    if s in ALIASES:
        return ALIASES[s]
    m = _NUMBERED.match(s)
    if m:
        head, n = m.group(1), int(m.group(2))
        head = {"TEX": "TEXCOORD", "COL": "COLOR", "SV_TARGET": "COLOR"}.get(head, head)
        return f"{head}{n}"
    return s


# ATTRn as the conventional attribute it aliases (NVIDIA's numbering; 8..15 are TEXCOORD0..7)
_ATTR_ALIASED = {0: "POSITION", 1: "BLENDWEIGHT", 2: "NORMAL", 3: "COLOR0", 4: "COLOR1", 5: "FOG",
                 6: "PSIZE", 7: "BLENDINDICES", **{8 + i: f"TEXCOORD{i}" for i in range(8)}}
_HOST_ALIASES = {"FOG0": "FOG", "PSIZE0": "PSIZE"}


def host_semantic(semantic: str) -> str:
    """The one key the render harness and compare give a semantic when they match a program's
    inputs to data: canonical(), with ATTRn read as the attribute it aliases."""
    s = canonical((semantic or "").strip())
    m = re.fullmatch(r"ATTR(\d+)", s)
    if m and int(m.group(1)) in _ATTR_ALIASED:
        return _ATTR_ALIASED[int(m.group(1))]
    return _HOST_ALIASES.get(s, s)


# Vertex attribute locations (NVIDIA's aliasing of conventional attributes).
ATTRIBUTE_LOCATIONS = {
    "POSITION": 0, "BLENDWEIGHT": 1, "NORMAL": 2, "COLOR0": 3, "COLOR1": 4, "FOG": 5,
    "PSIZE": 6, "BLENDINDICES": 7, "TANGENT": 14, "BINORMAL": 15,
    **{f"TEXCOORD{i}": 8 + i for i in range(8)},
    **{f"ATTR{i}": i for i in range(16)},
}

# Varyings (vertex out = fragment in): canonical semantic -> (GLSL name, components)
VARYINGS = {
    "COLOR0": ("cg_FrontColor", 4),
    "COLOR1": ("cg_FrontSecondaryColor", 4),
    "BCOL0": ("cg_BackColor", 4),
    "BCOL1": ("cg_BackSecondaryColor", 4),
    "FOG": ("cg_FogFragCoord", 1),
    **{f"TEXCOORD{i}": (f"cg_TexCoord{i}", 4) for i in range(16)},
    # generic ATTRn between the stages of gp5 programs (vertex inputs ATTRn are attributes)
    **{f"ATTR{i}": (f"cg_Attr{i}", 4) for i in range(16)},
}

# cgc's GLSL names of the conventional vertex attributes (its other attributes are named after the
# semantic): read back by the tools that bind cgc's GLSL (compare, multipass)
CGC_ATTRIBUTES = {"cg_Vertex": "POSITION", "COLOR": "COLOR0", "SPECULAR": "COLOR1"}

# layout(location) of each varying where the target has varying locations: the same number in
# every stage, so stages translated one at a time link (a geometry or tessellation stage between
# them too, whose inputs and outputs of one semantic cannot share a name). All below 32, the
# smallest GL_MAX_VARYING_VECTORS of a 4.x driver.
VARYING_LOCATIONS = {
    **{f"TEXCOORD{i}": i for i in range(16)},
    **{f"ATTR{i}": 16 + i for i in range(8)},
    "COLOR0": 24, "COLOR1": 25, "BCOL0": 26, "BCOL1": 27, "FOG": 28,
}


@dataclass(frozen=True)
class Builtin:
    glsl: str                  # GLSL built-in variable
    components: int            # its component count (1..4)
    glsl_type: str
    note: str = ""


VERTEX_OUT_BUILTINS = {
    "POSITION": Builtin("gl_Position", 4, "vec4"),
    "PSIZE": Builtin("gl_PointSize", 1, "float"),
    **{f"CLP{i}": Builtin(f"gl_ClipDistance[{i}]", 1, "float") for i in range(8)},
}
FRAGMENT_IN_BUILTINS = {
    "WPOS": Builtin("gl_FragCoord", 4, "vec4"),
    "FACE": Builtin("gl_FrontFacing", 1, "bool", "Cg's FACE is +1 front-facing, -1 back-facing"),
}


def color_output_index(semantic: str) -> int | None:
    s = canonical(semantic)
    m = re.match(r"^COLOR(\d)$", s)
    return int(m.group(1)) if m else None


def is_texunit(semantic: str) -> int | None:
    m = re.match(r"^TEXUNIT(\d+)$", semantic.upper())
    return int(m.group(1)) if m else None
