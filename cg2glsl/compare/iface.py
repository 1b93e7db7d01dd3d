"""One interface description for a GLSL program from either compiler.

cg2glsl's side comes from its reflection dict; cgc's from its ``//var`` lines and the
GLSL declarations (cgc names varyings after the semantic exactly as cg2glsl does with
``-po version=330``: cg_TexCoordN, cg_FrontColor, ...; attributes are ``cg_Vertex``
(POSITION), ``COLOR`` (COLOR0), ``SPECULAR`` (COLOR1), else the semantic).
Everything is keyed by a canonical semantic so both programs get the same data.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..tables import cg_type_names
from ..tables.semantics import CGC_ATTRIBUTES, VARYINGS, VERTEX_OUT_BUILTINS, host_semantic
from .cgc import CgcResult

def canon(sem: str) -> str:
    return host_semantic(sem)


# cgc's varyings carry our names (tables/semantics.py VARYINGS are "cgc's own names"; ATTRn between
# stages is ours alone), its vertex outputs POSITION and PSIZE the built-ins
_VARYING_NAMES = {**{sem: name for sem, (name, _n) in VARYINGS.items() if not sem.startswith("ATTR")},
                  **{sem: VERTEX_OUT_BUILTINS[sem].glsl for sem in ("POSITION", "PSIZE")}}
_NAME_TO_SEM = {v: k for k, v in _VARYING_NAMES.items()}


def varying_semantic(glsl_name: str) -> str | None:
    return _NAME_TO_SEM.get(glsl_name)


_DECL_RE = re.compile(
    r"^\s*(?:layout\s*\([^)]*\)\s*)?((?:(?:flat|noperspective|smooth|centroid|invariant)\s+)*)"
    r"(in|out|uniform|attribute|varying)\s+(?:(?:highp|mediump|lowp)\s+)?(\w+)\s+(\w+)\s*(\[\s*\d+\s*\])?\s*;",
    re.M)


@dataclass
class Decl:
    storage: str
    qualifiers: str
    type: str
    name: str
    array: str


def declarations(glsl: str) -> list[Decl]:
    return [Decl(m.group(2), m.group(1).strip(), m.group(3), m.group(4), m.group(5) or "")
            for m in _DECL_RE.finditer(glsl)]


_GLSL_WIDTH = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "ivec2": 2, "ivec3": 3,
               "ivec4": 4, "uint": 1, "uvec2": 2, "uvec3": 3, "uvec4": 4, "bool": 1}


def cg_width(cgtype: str) -> int:
    """Scalars in one element of a numeric Cg type (`float3` -> 3); 4 for anything else."""
    n = cg_type_names.parse(cgtype)
    return 4 if n is None else n.width


@dataclass
class Attribute:
    semantic: str          # canonical
    glsl: str
    gltype: str            # vec3, ivec4 ...


@dataclass
class Varying:
    semantic: str
    glsl: str
    gltype: str
    qualifiers: str = ""


@dataclass
class Output:
    semantic: str          # canonical: POSITION, COLOR0, TEXCOORD2, DEPTH ...
    glsl: str
    width: int             # components the Cg type has (compared); the GLSL may have more
    cgtype: str = ""


@dataclass
class UniformLeaf:
    cgname: str
    cgtype: str
    glsl: str              # GLSL reference: "_M1[3]" / "lights[0].position" / "M"
    rows: tuple = ()       # --reflect "rows": a cg_floatRxC struct member, set row by row


@dataclass
class SamplerUse:
    cgname: str
    cgtype: str            # sampler2D, samplerCUBE ...
    glsl: str
    gltype: str = ""       # sampler2DShadow, samplerCube ... from the GLSL declaration


@dataclass
class Interface:
    compiler: str
    stage: str
    glsl: str
    attributes: list = field(default_factory=list)
    varyings: list = field(default_factory=list)
    outputs: list = field(default_factory=list)
    uniforms: list = field(default_factory=list)
    samplers: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    target: str = ""       # cg2glsl's --target (from its reflection); "" for cgc's GLSL


# A sampler inside a uniform struct (`IN.texture`) has no declaration of its own to read the GLSL
# type from: the Cg type says it (the shadow forms are declared, so they are found above).
_CG_SAMPLER_GLSL = {"sampler1d": "sampler1D", "sampler2d": "sampler2D", "sampler3d": "sampler3D",
                    "samplercube": "samplerCube", "samplerrect": "sampler2DRect"}


def _sampler_type(st: dict, glsl_name: str, cgtype: str) -> str:
    return st.get(glsl_name) or ("" if "." not in glsl_name else _CG_SAMPLER_GLSL.get(cgtype.lower(), ""))


def _sampler_gltypes(glsl: str) -> dict:
    return {d.name: d.type for d in declarations(glsl) if d.storage == "uniform" and d.type.startswith(("sampler", "isampler", "usampler"))}


def from_reflection(glsl: str, refl: dict) -> Interface:
    """cg2glsl's side, from its reflection alone (glsl_type, interpolation): our GLSL is not parsed."""
    stage = refl["stage"]
    it = Interface("cg2glsl", stage, glsl, target=refl.get("target") or "")
    for i in refl.get("inputs", []):
        g = i.get("glsl") or ""
        if g.startswith("gl_"):
            continue
        gltype = i.get("glsl_type") or "vec4"
        if stage == "vertex":
            it.attributes.append(Attribute(canon(i["semantic"]), g, gltype))
        else:
            interp = i.get("interpolation") or ""
            it.varyings.append(Varying(canon(i["semantic"]), g, gltype, "" if interp == "smooth" else interp))
    for o in refl.get("outputs", []):
        it.outputs.append(Output(canon(o["semantic"]), o["glsl"], cg_width(o["type"]), o["type"]))
    for u in refl.get("uniforms", []):
        if u["type"].lower().startswith("sampler") or u["type"].lower().startswith("texture"):
            it.samplers.append(SamplerUse(u["name"], u["type"], u["glsl"], u.get("glsl_type") or ""))
        else:
            it.uniforms.append(UniformLeaf(u["name"], u["type"], u["glsl"], tuple(u.get("rows") or ())))
    return it


def from_cgc(res: CgcResult, stage: str) -> Interface:
    glsl = res.glsl
    it = Interface("cgc", stage, glsl)
    decls = declarations(glsl)
    st = _sampler_gltypes(glsl)
    for v in res.vars:
        if v.direction != "uniform":
            continue
        if v.cgtype.lower().startswith("sampler"):
            it.samplers.append(SamplerUse(v.name, v.cgtype, v.glsl, _sampler_type(st, v.glsl, v.cgtype)))
        elif v.glsl:
            it.uniforms.append(UniformLeaf(v.name, v.cgtype, v.glsl))
    if stage == "vertex":
        for d in decls:
            if d.storage in ("in", "attribute"):
                it.attributes.append(Attribute(canon(CGC_ATTRIBUTES.get(d.name, d.name)), d.name, d.type))
    else:
        for d in decls:
            if d.storage in ("in", "varying"):
                sem = varying_semantic(d.name)
                if sem is None:
                    it.notes.append(f"cgc reads varying {d.name!r} of unknown semantic")
                    continue
                it.varyings.append(Varying(sem, d.name, d.type, d.qualifiers))
        if "gl_FragCoord" in glsl:
            pass
    outs = [v for v in res.vars if v.direction == "out"]
    for v in outs:
        sem = canon(v.semantic)
        if stage == "vertex":
            name = _VARYING_NAMES.get(sem)
        else:
            if sem == "DEPTH":
                name = "gl_FragDepth"
            elif re.fullmatch(r"COLOR\d", sem):
                name = "cg_FragColor" if sem == "COLOR0" else f"cg_FragData{sem[5:]}"
            else:
                name = None
        if name is None:
            it.notes.append(f"cgc output {v.name} ({v.semantic}) has no known GLSL name")
            continue
        it.outputs.append(Output(sem, name, cg_width(v.cgtype), v.cgtype))
    return it
