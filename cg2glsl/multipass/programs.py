"""One pass's GL program and the names through which RetroArch feeds it.

Two kinds, one interface:

* ``GlslPass``: a RetroArch GLSL file (both stages in one file under ``#if defined(VERTEX)``
  / ``#elif defined(FRAGMENT)``), compiled the way gfx/drivers_shader/shader_glsl.c does:
  ``#version`` first (the file's own, else the context's), then ``#define VERTEX`` or
  ``FRAGMENT``, ``#define PARAMETER_UNIFORM`` and one ``#define ALIAS_ALIAS`` per aliased
  pass; ``#pragma parameter`` lines blanked. Names: ``MVPMatrix``, ``InputSize``,
  ``OrigTexture``, ``Pass2TexCoord`` ..., attributes ``VertexCoord``, ``TexCoord``,
  ``Color`` (and ``COLOR``), ``LUTTexCoord``.
* ``CgcPass``: a Cg program compiled by NVIDIA's cgc per stage (``main_vertex`` /
  ``main_fragment``, ``-DPARAMETER_UNIFORM`` and the alias defines, as shader_gl_cg.c
  does), fed by Cg names (``IN.video_size``, ``ORIG.texture``, ``modelViewProj``,
  attributes by semantic) through cgc's ``//var`` table. cgc's GLSL is patched only where
  it cannot compile at all (GLSL reserved words as struct names); its vertex-stage uniforms
  are renamed so that the two stages' differing copies of one Cg struct do not clash.

A frame slot is named neutrally (``"Orig"``, ``"Pass2"``, ``"PassPrev1"``, ``"Prev3"``,
``"Feedback"``, ``("alias", NAME)``) with the fields ``Texture``, ``InputSize``,
``TextureSize``, ``TexCoord``; each kind turns that into its own spelling.
"""
from __future__ import annotations

import os
import re

import numpy as np

from ..render.gldriver import members_of, resolve_member
from ..tables.semantics import CGC_ATTRIBUTES

FIELDS = ("Texture", "InputSize", "TextureSize", "TexCoord")


class CannotRender(Exception):
    """A pass cannot be built or driven (compile error, cgc output that cannot run ...).

    `environment`: the cause is a tool, not the preset (cgc missing): exit status 3, not 1."""

    def __init__(self, message: str, environment: bool = False):
        super().__init__(message)
        self.environment = environment


def _is_attribute(mem) -> bool:
    return type(mem).__name__ == "Attribute"


def write_uniform(mem, value, offset: int = 0) -> None:
    """Write floats/ints into a moderngl uniform, from element ``offset`` on."""
    kind = (mem.fmt or "f")[-1]
    dt = {"f": np.float32, "d": np.float64, "i": np.int32, "I": np.uint32}.get(kind, np.float32)
    flat = np.asarray(value, dtype=np.float64).reshape(-1)
    size = int(mem.array_length) * int(mem.dimension)
    if offset == 0 and flat.size >= size:
        mem.write(flat[:size].astype(dt).tobytes())
        return
    buf = np.frombuffer(mem.read(), dtype=dt).copy()
    start = offset * int(mem.dimension)
    n = max(0, min(flat.size, buf.size - start))
    buf[start:start + n] = flat[:n]
    mem.write(buf.tobytes())


class PassProgram:
    """A linked program; ``uniform(role)`` / ``attribute(role)`` find what a role is called here."""
    kind = ""

    def __init__(self, prog, notes=()):
        self.prog = prog
        self.members = members_of(prog)
        self.notes = list(notes)

    # --- spelled per kind
    def uniform_refs(self, name: str) -> list:
        """[(member, offset)] for a uniform called ``name`` in this kind's naming."""
        raise NotImplementedError

    def top_names(self, role: str) -> list[str]:
        raise NotImplementedError

    def frame_names(self, slot, field: str) -> list[str]:
        raise NotImplementedError

    def attribute(self, role: str) -> list[str]:
        """GLSL attribute names for 'vertex', 'tex', 'color', 'lut' or ('frame', slot)."""
        raise NotImplementedError

    # --- shared
    def first(self, names) -> list:
        for n in names:
            refs = self.uniform_refs(n)
            if refs:
                return refs
        return []

    def set(self, names, value) -> bool:
        refs = self.first(names)
        for mem, off in refs:
            if _is_attribute(mem):
                continue
            write_uniform(mem, value, off)
        return bool(refs)

    def apply_defaults(self) -> None:
        """Uniforms the program initializes (`float w[4] = {...}`) that the host must upload: none here."""

    def set_sampler(self, names, unit: int) -> bool:
        refs = self.first(names)
        for mem, _off in refs:
            mem.value = unit
        return bool(refs)

    def is_int(self, names) -> bool:
        refs = self.first(names)
        return bool(refs) and (refs[0][0].fmt or "f")[-1] in "iI"


# ----------------------------------------------------------------------------- RetroArch GLSL

_GLSL_TOP = {"MVP": ["MVPMatrix"], "InputSize": ["InputSize"], "TextureSize": ["TextureSize"],
             "OutputSize": ["OutputSize"], "FrameCount": ["FrameCount"],
             "FrameDirection": ["FrameDirection"], "Texture": ["Texture"]}
_GLSL_ATTR = {"vertex": ["VertexCoord"], "tex": ["TexCoord"], "color": ["Color", "COLOR"],
              "lut": ["LUTTexCoord"]}
_GLSL_PREFIXES = ("", "ruby")     # shader_glsl.c's glsl_prefixes


def _glsl_base(slot) -> str:
    return slot[1] if isinstance(slot, tuple) else slot


class GlslPass(PassProgram):
    kind = "glsl"

    def uniform_refs(self, name):
        for p in _GLSL_PREFIXES:
            mem = self.members.get(p + name)
            if mem is None:
                mem = self.members.get(p + name + "[0]")
            if mem is not None and not _is_attribute(mem):
                return [(mem, 0)]
        return []

    def top_names(self, role):
        return _GLSL_TOP[role]

    def frame_names(self, slot, field):
        return [_glsl_base(slot) + field]

    def attribute(self, role):
        names = _GLSL_ATTR[role] if isinstance(role, str) else [_glsl_base(role[1]) + "TexCoord"]
        out = []
        for n in names:
            for p in _GLSL_PREFIXES:
                mem = self.members.get(p + n)
                if mem is not None and _is_attribute(mem):
                    out.append(p + n)
                    break
        return out[:1] if isinstance(role, str) and role != "color" else out


_VERSION = re.compile(r"^[ \t]*#[ \t]*version[ \t]+(\d+)([ \t]+\w+)?[^\n]*", re.M)
_PRAGMA_PARAM = re.compile(r"^[ \t]*#pragma[ \t]+parameter[^\n]*", re.M)


def glsl_stage_source(text: str, stage: str, aliases=(), version: str = "330") -> str:
    """What shader_glsl.c hands the driver for one stage of a RetroArch GLSL file."""
    text = _PRAGMA_PARAM.sub(lambda m: " " * len(m.group(0)), text)
    m = _VERSION.search(text)
    if m:
        head = f"#version {m.group(1)}{m.group(2) or ''}\n"
        text = text[:m.start()] + text[m.end():]
    else:
        head = "#version 300 es\n" if version == "300es" else f"#version {version}\n"
    defines = f"#define {stage.upper()}\n#define PARAMETER_UNIFORM\n"
    defines += "".join(f"#define {a}_ALIAS\n" for a in aliases if a)
    return head + defines + "#line 1\n" + text


def build_glsl_pass(ctx, path: str, aliases=(), version: str = "330", cache=None) -> GlslPass:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        raise CannotRender(f"{path}: cannot read: {e.strerror or e}") from None
    vs = glsl_stage_source(text, "vertex", aliases, version)
    fs = glsl_stage_source(text, "fragment", aliases, version)
    prog = _link(ctx, vs, fs, path, cache)
    return GlslPass(prog)


def _unhook_includes(text: str) -> str:
    """moderngl expands ``#include "x"`` anywhere in the text, comments too (and fails on a name it
    was not given); a GL compiler ignores comments. Split the word where it is not a directive."""
    if "#include" not in text:
        return text
    return "\n".join(ln.replace("#include", "# include") if "#include" in ln and not ln.lstrip().startswith("#")
                     else ln for ln in text.split("\n"))


def _link(ctx, vs, fs, what, cache, outputs=None):
    vs, fs = _unhook_includes(vs), _unhook_includes(fs)
    key = (vs, fs)
    if cache is not None and key in cache:
        return cache[key]
    try:
        prog = ctx.program(vertex_shader=vs, fragment_shader=fs, fragment_outputs=outputs)
    except Exception as e:
        msg = str(e).strip().replace("\n\n", "\n")
        raise CannotRender(f"{what}: the GL driver rejects the program: {msg[:1500]}") from None
    if cache is not None:
        cache[key] = prog
    return prog


# ----------------------------------------------------------------------------- cgc

_CG_TOP = {"MVP": ["modelViewProj", "IN.mvp_matrix"], "InputSize": ["IN.video_size"],
           "TextureSize": ["IN.texture_size"], "OutputSize": ["IN.output_size"],
           "FrameCount": ["IN.frame_count"], "FrameDirection": ["IN.frame_direction"], "Texture": []}
_CG_FIELD = {"Texture": "texture", "InputSize": "video_size", "TextureSize": "texture_size",
             "TexCoord": "tex_coord"}
# shader_gl_cg.c's set_program_base_attrib: vertex inputs found by semantic
_CG_ATTR_SEM = {"vertex": ("POSITION",), "tex": ("TEXCOORD0",), "color": ("COLOR0",), "lut": ("TEXCOORD1",)}
# ... and by name (cgGetNamedParameter): the roles of IN's vertex inputs
_CG_IN_ATTRS = {"IN.vertex_coord": "vertex", "IN.tex_coord": "tex", "IN.color": "color", "IN.lut_tex_coord": "lut"}


def _cg_base(slot) -> str:
    if isinstance(slot, tuple):
        return slot[1]
    m = re.fullmatch(r"(Orig|Feedback|Pass|PassPrev|Prev)(\d*)", slot)
    return {"Orig": "ORIG", "Feedback": "FEEDBACK", "Pass": "PASS", "PassPrev": "PASSPREV",
            "Prev": "PREV"}[m.group(1)] + m.group(2)


_UNIFORM_DECL = re.compile(r"^(\s*uniform\s+(?:(?:highp|mediump|lowp)\s+)?\w+\s+)(\w+)", re.M)


def patch_cgc_glsl(glsl: str) -> str:
    """cgc passes Cg struct names through; where one is a GLSL reserved word (``struct input``)
    its own GLSL cannot compile: rename that type (``input`` -> ``input_``) and nothing else."""
    from ..tables.glsl_reserved import is_reserved
    at = glsl.find("#version")
    if at < 0:
        return glsl
    head, body = glsl[:at], glsl[at:]
    for name in sorted(set(re.findall(r"\bstruct\s+(\w+)", body))):
        if is_reserved(name):
            body = re.sub(rf"\b{name}\b", name + "_", body)
    return head + body


def _rename_vertex_uniforms(glsl: str) -> tuple[str, dict]:
    """Suffix every uniform of cgc's vertex stage with ``_vs``: returns (text, {old: new})."""
    at = glsl.find("#version")
    head, body = glsl[:at], glsl[at:]
    names = {m.group(2) for m in _UNIFORM_DECL.finditer(body)}
    ren = {n: n + "_vs" for n in names}
    for n, new in ren.items():
        body = re.sub(rf"\b{re.escape(n)}\b", new, body)
    return head + body, ren



_cgc_cache: dict = {}


def run_cgc_cached(path: str, entry: str, stage: str, defines: tuple):
    from ..compare.cgc import run_cgc
    try:
        st = os.stat(path)
    except OSError:
        st = None
    key = (os.path.abspath(path), entry, stage, defines, st.st_mtime_ns if st else 0)
    if key not in _cgc_cache:
        _cgc_cache[key] = run_cgc(path, entry, stage, defines=list(defines))
    return _cgc_cache[key]


class CgcPass(PassProgram):
    kind = "cgc"

    def __init__(self, prog, refs: dict, attrs: dict, notes=(), frame_attrs=None, defaults=None):
        super().__init__(prog, notes)
        self._defaults = defaults or {}        # Cg name -> initializer values, flat, Cg order
        self._refs = refs          # Cg name -> [GLSL ref]
        self._attrs = attrs        # canonical semantic -> GLSL attribute name
        self._frame_attrs = frame_attrs or {}    # Cg struct name (PREV) -> attribute for its tex_coord

    def uniform_refs(self, name):
        out = []
        for ref in self._refs.get(name, ()):
            mem, off = resolve_member(self.members, ref)
            if mem is not None:
                out.append((mem, off))
        return out

    def apply_defaults(self) -> None:
        """The Cg runtime uploads each initialized uniform's value when it loads a program (RetroArch's Cg
        driver never sets them); cgc's GLSL carries no initializer, so they are uploaded here."""
        for name, flat in self._defaults.items():
            if self.set([name], flat):
                continue
            n = sum(1 for k in self._refs if k.startswith(name + "["))       # an array: one //var an element
            per = len(flat) // n if n else 0
            for i in range(n if per else 0):
                self.set([f"{name}[{i}]"], flat[i * per:(i + 1) * per])

    def top_names(self, role):
        return _CG_TOP[role]

    def frame_names(self, slot, field):
        return [f"{_cg_base(slot)}.{_CG_FIELD[field]}"]

    def attribute(self, role):
        if not isinstance(role, str):          # ("frame", slot): X.tex_coord (frame_coords_as_attributes)
            name = self._frame_attrs.get(_cg_base(role[1]))
            return [name] if name and name in self.members else []
        if role in self._frame_attrs and self._frame_attrs[role] in self.members:
            return [self._frame_attrs[role]]       # IN.vertex_coord ... without a semantic
        for sem in _CG_ATTR_SEM[role]:
            name = self._attrs.get(sem)
            if name and name in self.members:
                return [name]
        return []


def _glsl_type(cgtype: str) -> str | None:
    """The GLSL type of a scalar or vector Cg type (`half3` -> vec3), None for anything else."""
    from ..tables.cg_type_names import parse
    n = parse(cgtype)
    if n is None or n.cols or n.dims or n.base not in ("float", "half", "fixed", "int", "bool"):
        return None
    size = max(n.rows, 1)
    if size == 1:
        return "float" if n.base in ("half", "fixed") else n.base
    return {"int": "ivec", "bool": "bvec"}.get(n.base, "vec") + str(size)


def _member_path(cgname: str) -> str:
    """``OUT.one`` / ``main_vertex.one`` -> ``one`` (a struct member); a plain parameter keeps its name."""
    return cgname.split(".", 1)[1] if "." in cgname else cgname


def _insert_before_main(text: str, decls: str) -> str:
    i = text.find("void main()")
    return text[:i] + decls + text[i:]


def carry_varyings(vs: str, fs: str, vvars, fvars, what: str) -> tuple[str, str]:
    """Carry varyings that have no semantic from cgc's vertex stage to its fragment stage.

    cgc's GLSL profile keeps such struct members in plain globals (``_ret_0._one`` written
    by the vertex stage, ``_VOUT1._one1`` read by the fragment stage), so the value never
    crosses; Cg's other profiles give them spare interpolants. They are matched by their
    Cg member name (``one``; a plain ``out float x`` parameter by its name) and passed as extra
    ``out``/``in`` variables.
    """
    outs = {}
    for v in vvars:
        if v.direction == "out" and v.glsl.startswith("_"):
            outs[_member_path(v.name)] = v
    pairs = []
    for v in fvars:
        if v.direction != "in" or not v.referenced or not v.glsl.startswith("_"):
            continue
        if re.search(rf"^\s*(?:\w+\s+)*in\s+\w+\s+{re.escape(v.glsl)}\s*;", fs, re.M):
            continue                # a plain parameter: cgc declared it as an input itself
        path = _member_path(v.name)
        src = outs.get(path)
        ty = _glsl_type(v.cgtype)
        if src is None or ty is None:
            raise CannotRender(f"cgc's GLSL for {what} reads the fragment input {v.name} (no semantic) "
                               "from a plain global that no vertex output fills")
        pairs.append((re.sub(r"\W", "_", "cgx_" + path), ty, src.glsl, v.glsl))
    if not pairs:
        return vs, fs
    flat = lambda ty: "flat " if ty.startswith(("int", "ivec", "bool", "bvec")) else ""
    vdecl = "".join(f"{flat(t)}out {t.replace('bool', 'int').replace('bvec', 'ivec')} {n};\n" for n, t, _a, _b in pairs)
    fdecl = "".join(f"{flat(t)}in {t.replace('bool', 'int').replace('bvec', 'ivec')} {n};\n" for n, t, _a, _b in pairs)
    vs = _insert_before_main(vs, vdecl)
    copy = "".join(f"    {n} = {t.replace('bool', 'int').replace('bvec', 'ivec')}({a});\n" for n, t, a, _b in pairs)
    start = vs.index("void main()")
    end = vs.rindex("}")
    body = re.sub(r"\breturn\s*;", lambda m: "{\n" + copy + "    return;\n    }", vs[start:end])
    vs = vs[:start] + body + copy + vs[end:]
    fs = _insert_before_main(fs, fdecl)
    start = fs.index("{", fs.index("void main()")) + 1
    fs = fs[:start] + "\n" + "".join(f"    {b} = {t}({n});\n" for n, t, _a, b in pairs) + fs[start:]
    return vs, fs


def cgc_defines(aliases=()) -> tuple:
    return ("PARAMETER_UNIFORM",) + tuple(f"{a}_ALIAS" for a in aliases if a)


def build_cgc_pass(ctx, path: str, aliases=(), cache=None) -> CgcPass:
    from ..compare.cgc import CgcMissing
    from ..compare.iface import canon, declarations
    defines = cgc_defines(aliases)
    try:
        rv = run_cgc_cached(path, "main_vertex", "vertex", defines)
        rf = run_cgc_cached(path, "main_fragment", "fragment", defines)
    except CgcMissing as e:
        raise CannotRender(str(e), environment=True) from None
    for r, entry in ((rv, "main_vertex"), (rf, "main_fragment")):
        if not r.ok:
            msg = r.messages.strip().splitlines()
            raise CannotRender(f"cgc rejects {os.path.basename(path)} ({entry}): {msg[-1] if msg else 'no output'}")
    _check_semantics_cross(rv.vars, rf.vars, os.path.basename(path))
    vglsl, frame_attrs = frame_coords_as_attributes(rv.glsl, rv.vars, os.path.basename(path))
    vtext, ftext = carry_varyings(patch_cgc_glsl(vglsl), patch_cgc_glsl(rf.glsl), rv.vars, rf.vars,
                                  os.path.basename(path))
    vs, ren = _rename_vertex_uniforms(vtext)
    fs = ftext
    refs: dict = {}
    for r, rename in ((rf, {}), (rv, ren)):
        for v in r.vars:
            if v.direction != "uniform" or not v.glsl:
                continue
            head = re.match(r"\w+", v.glsl)
            ref = v.glsl
            if head and head.group(0) in rename:
                ref = rename[head.group(0)] + v.glsl[head.end():]
            refs.setdefault(v.name, []).append(ref)
    attrs = {}
    for d in declarations(vs):
        if d.storage in ("in", "attribute"):
            attrs.setdefault(canon(CGC_ATTRIBUTES.get(d.name, d.name)), d.name)
    outputs = {"cg_FragColor": 0} if "cg_FragColor" in fs else None
    prog = _link(ctx, vs, fs, f"cgc's GLSL for {path}", cache, outputs)
    return CgcPass(prog, refs, attrs, frame_attrs=frame_attrs, defaults=_uniform_defaults(path, defines, rv.vars + rf.vars))


_KNOWN_CG = re.compile(r"^(IN|ORIG|FEEDBACK|PREV\d*|PASS\d+|PASSPREV\d+|modelViewProj)\b")


def _uniform_defaults(path: str, defines, cgvars) -> dict:
    """{Cg name: initializer values} of the program's initialized uniforms, read by cg2glsl's front end
    (cgc's GLSL drops them); asked only where cgc lists a numeric uniform that RetroArch does not set
    (not IN, ORIG, PASSn..., modelViewProj or a #pragma parameter)."""
    from ..compiler import Source
    from .chain import pragma_parameters
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            text = fh.read()
    except OSError:
        return {}
    params = set(pragma_parameters(text))
    if not any(v.direction == "uniform" and not v.cgtype.startswith("sampler") and not _KNOWN_CG.match(v.name)
               and v.name.split("[")[0] not in params for v in cgvars):
        return {}
    src = Source(text, path, defines={d: "1" for d in defines})
    out = {}
    for entry, stage in (("main_vertex", "vertex"), ("main_fragment", "fragment")):
        r = src.translate(entry, stage=stage, target="330")
        for u in (r.reflection or {}).get("uniforms", []) if r.ok else []:
            if u.get("default") is not None and u["name"] not in params:
                out.setdefault(u["name"], [float(x) for x in u["default"]])
    return out


def _check_semantics_cross(vvars, fvars, what: str) -> None:
    """Cg gives a vertex output without a semantic a spare TEXCOORDn, which a fragment input bound to that
    TEXCOORDn reads; cgc's GLSL profile keeps such outputs in plain globals instead. A fragment input by
    semantic that the vertex stage fills only that way cannot be rendered through cgc."""
    def sem_of(v):
        s = v.binding.split(".", 1)[1].upper() if "." in v.binding else ""
        return s + "0" if s in ("TEXCOORD", "COLOR") else s        # TEXCOORD is TEXCOORD0
    unbound = [v.name for v in vvars if v.direction == "out" and v.referenced and v.glsl.startswith("_")]
    written = {sem_of(v) for v in vvars if v.direction == "out"}
    for v in fvars:
        sem = sem_of(v) if v.binding.startswith("$vin.") else ""
        if unbound and v.referenced and sem and not v.glsl.startswith("_") and sem not in written:
            raise CannotRender(f"cgc's GLSL for {what}: the fragment input {v.name} ({sem}) is filled by vertex "
                               f"outputs without a semantic ({', '.join(unbound[:3])}), which cgc's GLSL profile "
                               "does not pass on")


def frame_coords_as_attributes(vs: str, vvars, what: str) -> tuple[str, dict]:
    """``PREV.tex_coord`` (a frame struct's member, no semantic) as a vertex attribute.

    RetroArch's Cg driver feeds it per vertex by name (cgGLSetParameterPointer), and cgc's own
    ``//var`` table says it is a vertex input (``$vin._PREV7._tex_coord``), but cgc's GLSL
    profile declares it inside a uniform struct, where it cannot vary. Its reads become an
    attribute of their own (``cgx_PREV_tex_coord``), which the renderer feeds as RetroArch
    would; so do IN's own vertex inputs read by name (``IN.vertex_coord``, ``IN.color``...). Any other
    input without a semantic still cannot be rendered through cgc.
    Returns (the vertex text, {Cg struct name or attribute role: attribute name})."""
    found = {}
    for v in vvars:
        if v.direction != "in" or not v.referenced or not v.glsl.startswith("_"):
            continue
        m = re.fullmatch(r"(\w+)\.tex_coord", v.name)
        ty = _glsl_type(v.cgtype)
        if v.name in _CG_IN_ATTRS and ty in ("vec2", "vec3", "vec4"):     # IN.vertex_coord, IN.color ...
            found[_CG_IN_ATTRS[v.name]] = (f"cgx_{v.name.replace('.', '_')}", v.glsl, ty)
            continue
        if m is None or ty != "vec2":
            raise CannotRender(f"cgc's GLSL for {what} turns the vertex input {v.name} (no semantic) into a "
                               "uniform: it cannot vary per vertex")
        found[m.group(1)] = (f"cgx_{m.group(1)}_tex_coord", v.glsl, ty)
    if not found:
        return vs, {}
    for name, glsl, _t in found.values():
        vs = re.sub(rf"(?<![\w.]){re.escape(glsl)}(?!\w)", name, vs)
    decls = "".join(f"in {t} {name};\n" for name, _g, t in found.values())
    end = vs.index("\n", vs.index("#version")) + 1 if "#version" in vs else 0
    return vs[:end] + decls + vs[end:], {k: n for k, (n, _g, _t) in found.items()}
