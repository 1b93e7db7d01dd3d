"""RetroArch's interface for a shader pass: Cg names -> RetroArch's GLSL names.

RetroArch's Cg driver finds a pass's inputs by Cg name (`IN.video_size`,
`ORIG.texture`, `PASS2.tex_coord`, `modelViewProj`, a look-up texture's id)
or by semantic (POSITION, TEXCOORD0, COLOR, TEXCOORD1); its GLSL driver
finds the same values under other names (`InputSize`, `OrigTexture`,
`Pass2TexCoord`, `MVPMatrix`, the id again). Both maps are tables below
(RetroArch's gfx/drivers_shader/shader_gl_cg.c and shader_glsl.c).

`RetroArchNaming` is the naming profile the writer's interface consults:
before writing, `lower()` rewrites uses of the Cg names into uses of
synthetic uniforms with RetroArch's names (`IN.frame_count` becomes
`float(FrameCount)`: RetroArch sets FrameCount with glUniform1i), and the
interface names vertex attributes with `attribute()`. The user's code keeps
its own names everywhere else.
"""
from __future__ import annotations

import copy
import re

from ..sema.calls import Mul
from ..sema.symbols import VarSym
from ..sema.types import Array, Numeric, Sampler, StructType
from ..source import Span
from ..syntax import ast
from .retroarch_params import split_sampler_struct_params
from .retroarch_walk import Holder, children, count, replace, rewrite, roots

# Cg struct variable -> prefix of its RetroArch GLSL names (texture, video_size, texture_size, tex_coord)
FRAME_PREFIXES = [
    (re.compile(r"^IN$"), lambda m: ""),
    (re.compile(r"^ORIG$"), lambda m: "Orig"),
    (re.compile(r"^FEEDBACK$"), lambda m: "Feedback"),
    (re.compile(r"^PREV$"), lambda m: "Prev"),
    (re.compile(r"^PREV([1-6])$"), lambda m: f"Prev{m.group(1)}"),
    (re.compile(r"^PASS(\d+)$"), lambda m: f"Pass{m.group(1)}"),
    (re.compile(r"^PASSPREV(\d+)$"), lambda m: f"PassPrev{m.group(1)}"),
]
FRAME_MEMBERS = {"texture": "Texture", "video_size": "InputSize", "texture_size": "TextureSize"}
# members a struct must consist of to be read as a pass alias (`uniform input ORIG_LINEARIZED`)
FRAME_SHAPE = {"texture", "video_size", "texture_size", "tex_coord", "output_size"}

# IN's other members: (GLSL name, GLSL-side Cg type); int ones are set with glUniform1i
IN_MEMBERS = {
    "output_size": ("OutputSize", Numeric("float", 2)),
    "frame_count": ("FrameCount", Numeric("int")),
    "frame_direction": ("FrameDirection", Numeric("int")),
}
MVP_NAMES = ("modelViewProj",)          # top-level uniform; IN.mvp_matrix too
MVP = "MVPMatrix"

# vertex inputs: by Cg name first (the driver's cgGetNamedParameter), then by semantic. The colour is
# `Color`: shader_glsl.c asks for that name (libretro's script-converted shaders say COLOR, which
# RetroArch never feeds, so their vertex colour reads (0, 0, 0, 1)).
ATTRIBUTES_BY_PATH = {"IN.vertex_coord": "VertexCoord", "IN.tex_coord": "TexCoord",
                      "IN.lut_tex_coord": "LUTTexCoord", "IN.color": "Color"}
ATTRIBUTES_BY_SEMANTIC = {"POSITION": "VertexCoord", "TEXCOORD0": "TexCoord", "COLOR0": "Color",
                          "TEXCOORD1": "LUTTexCoord"}

INPUT_TEXTURE = "Texture"               # the pass input: texture unit 0
# declaration order of RetroArch's uniforms (as its converted shaders have them); the rest follow in use order
ORDER = (MVP, "FrameDirection", "FrameCount", "OutputSize", "TextureSize", "InputSize", INPUT_TEXTURE)


def frame_prefix(name: str, t) -> str | None:
    for rx, fn in FRAME_PREFIXES:
        m = rx.match(name)
        if m:
            return fn(m)
    if isinstance(t, StructType) and t.fields and {f.name for f in t.fields} <= FRAME_SHAPE \
            and any(f.name in FRAME_MEMBERS for f in t.fields):
        return name                     # a pass alias: RetroArch uses the alias as the prefix
    return None


def _is_vec2(t) -> bool:
    return isinstance(t, Numeric) and t.is_float and t.rows == 2 and not t.cols


class RetroArchNaming:
    """The naming profile for one translation (one stage of one pass)."""

    def __init__(self, luts=()):
        self.luts = set(luts)                 # the preset's look-up texture ids: samplers bound by name
        self.synthetic: dict[str, VarSym] = {}
        self.dropped: set[int] = set()        # ids of uniform symbols fully replaced
        self.reserved: set[str] = {INPUT_TEXTURE, MVP, "FragColor", "PARAMETER_UNIFORM", "VertexCoord",
                                   "TexCoord", "Color", "LUTTexCoord"} | {
            n for n, _ in IN_MEMBERS.values()}
        self.notes: list[tuple] = []          # (span, message) warnings for the caller's sink
        self.attributes: dict[str, VarSym] = {}   # vertex inputs reached through uniform structs
        self.stage = None
        self.unset: dict[str, tuple] = {}     # uniforms for members RetroArch never sets: name -> (struct, member)

    # ---- the interface's questions
    def keeps_uniform(self, sym) -> bool:
        return id(sym) not in self.dropped

    def attribute(self, slot, taken: set[str]) -> str | None:
        name = None
        path = slot.path
        head, _, member = path.partition(".")
        if head != "IN" and member == "tex_coord":
            p = frame_prefix(head, getattr(slot.sym, "type", None) if slot.sym else None)
            if p is not None:
                name = p + "TexCoord"
        if name is None:
            name = ATTRIBUTES_BY_SEMANTIC.get(slot.semantic) or ATTRIBUTES_BY_PATH.get(path)
        if name is None or name in taken:
            return None
        taken.add(name)
        return name

    # ---- lowering: Cg names -> RetroArch's uniforms
    def uniform(self, name: str, t) -> VarSym:
        s = self.synthetic.get(name)
        if s is None:
            s = VarSym(name, t, "uniform", used=True)
            s.glsl = name
            self.synthetic[name] = s
            self.reserved.add(name)
        return s

    def attribute_input(self, name: str, t) -> VarSym:
        """A vertex attribute RetroArch feeds (`PrevTexCoord`) read through a uniform struct's member."""
        s = self.attributes.get(name)
        if s is None:
            s = VarSym(name, t, "global", used=True)
            s.glsl = name
            self.attributes[name] = s
            self.reserved.add(name)
        return s

    def _probe(self, fn):
        """fn() without keeping the synthetic names it creates (asking is not using)."""
        saved = dict(self.synthetic), dict(self.attributes), set(self.reserved), dict(self.unset)
        try:
            return fn()
        finally:
            self.synthetic, self.attributes, self.reserved, self.unset = saved

    def lower(self, prog, warn, error=None) -> None:
        entry = prog.entry
        self.stage = prog.stage
        uniforms = [p for p in entry.params if p.kind == "uniform"] + [g for g in prog.globals if g.kind == "uniform"]
        input_tex = self._input_sampler(uniforms)
        tops = {id(input_tex): input_tex} if input_tex is not None else {}
        structs = {id(u): u for u in uniforms if isinstance(u.type, StructType)}
        mvps = {id(u): u for u in uniforms if u.name in MVP_NAMES and _is_mat4(u.type)}
        remaining: dict[int, int] = {}

        def member(e):
            if isinstance(e, ast.Name) and id(e.symbol) in tops:
                # the pass input, however the program names it (IN.texture may name it too)
                return ast.Name(e.span, INPUT_TEXTURE, ty=e.ty, symbol=self.uniform(INPUT_TEXTURE, e.ty))
            if isinstance(e, ast.Member) and isinstance(e.base, ast.Name) and id(e.base.symbol) in structs:
                rep = self._leaf(e.base.symbol, e.name, e.ty)
                if rep is not None:
                    return replace(rep, span=e.span)
            if isinstance(e, ast.Call) and isinstance(e.target, Mul):
                rep = self._mul(e, mvps, structs)
                if rep is not None:
                    return rep
            return e

        _inline_sampler_locals(prog)
        split_sampler_struct_params(prog, list(roots(prog)))   # f(IN) -> f(IN.texture, IN.video_size)
        for root in roots(prog):
            rewrite(root, member)
        # whole uses left: a sampler-free struct whose every member has a RetroArch name is rebuilt
        for root in roots(prog):
            rewrite(root, lambda e: self._whole(e, structs))
        for root in roots(prog):
            count(root, remaining)
        for u in tops.values():
            if remaining.get(id(u), 0) == 0:
                self.dropped.add(id(u))
        for u in list(structs.values()) + list(mvps.values()):
            if remaining.get(id(u), 0) == 0:
                self.dropped.add(id(u))
            elif id(u) in mvps:
                warn(u.span, f"'{u.name}' is used other than as mul({u.name}, v): it stays a uniform of its own, "
                     f"which RetroArch does not set (it sets {MVP})")
            else:
                unmapped = self._probe(lambda: [f.name for f in u.type.fields
                                                if self._leaf(u, f.name, f.type) is None])
                why = (f"members {', '.join(unmapped)} have no RetroArch GLSL name" if unmapped else
                       "it is used whole and holds a sampler")
                if error is not None:
                    # RetroArch sets its uniforms by name only (Texture, Pass1Texture, TextureSize...): a pass
                    # reading a struct uniform nobody sets renders wrong, so it is refused rather than written
                    error(u.span, f"uniform '{u.name}' would stay a struct uniform ({why}), which RetroArch "
                          "never sets: not supported yet")
                    continue
                warn(u.span, f"uniform '{u.name}' stays a struct uniform ({why}); RetroArch does not set it")
        for glsl, (u, name) in self.unset.items():
            if glsl in self.synthetic:
                warn(u.span, f"RetroArch sets no uniform for '{u.name}.{name}' (under its Cg driver it reads 0 too): "
                     f"it becomes the uniform '{glsl}', which stays 0")
        first = {n: i for i, n in enumerate(ORDER)}
        synth = sorted(self.synthetic.values(), key=lambda s: first.get(s.name, len(ORDER)))   # stable
        prog.globals[:0] = synth
        prog.globals[:] = [g for g in prog.globals if id(g) not in self.dropped]
        # a struct only the replaced uniforms had (`struct input`) is not written
        used = _used_structs(prog, self.dropped)
        prog.structs[:] = [st for st in prog.structs if st in used]

    def _input_sampler(self, uniforms):
        """The sampler RetroArch binds the pass input to (unit 0): IN.texture, else TEXUNIT0, else the first
    that is not a look-up texture."""
        top = [u for u in uniforms if isinstance(u.type, Sampler) and u.name not in self.luts]
        for u in top:
            sem = u.semantic.name.upper() if u.semantic is not None else ""
            if sem in ("TEXUNIT0", "TEX0") or (u.semantic is not None and (u.semantic.argument or "").lower() == "s0"):
                return u
        if any(u.name == "IN" and isinstance(u.type, StructType) and u.type.field("texture") for u in uniforms):
            return None
        return top[0] if top else None

    def _leaf(self, u, name, ty):
        """The replacement of `u.name` (a struct uniform's member), or None when RetroArch has no name for it."""
        prefix = frame_prefix(u.name, u.type)
        if prefix is None:
            return None
        span = Span(0, 0)
        if u.name == "IN" and name == "mvp_matrix" and _is_mat4(ty):
            return None                   # only through mul(), like modelViewProj
        if u.name == "IN" and name in IN_MEMBERS:
            glsl, gt = IN_MEMBERS[name]
            if not (isinstance(ty, Numeric) and not ty.cols and (ty.rows == gt.rows or gt.rows == 0 and ty.rows == 0)):
                return None
            s = self.uniform(glsl, gt)
            n = ast.Name(span, glsl, ty=gt, symbol=s)
            return n if gt == ty else ast.Convert(span, n, ty=ty)
        if name == "tex_coord" and self.stage == "vertex" and _is_vec2(ty):
            # RetroArch feeds <frame>.tex_coord as a vertex attribute, however the struct is declared
            gt = Numeric("float", 2)
            return ast.Name(span, prefix + "TexCoord", ty=gt, symbol=self.attribute_input(prefix + "TexCoord", gt))
        attr = ATTRIBUTES_BY_PATH.get(f"{u.name}.{name}")
        if attr is not None and self.stage == "vertex" and isinstance(ty, Numeric) and ty.is_float and not ty.cols:
            # IN.vertex_coord / IN.color / IN.lut_tex_coord: RetroArch's Cg driver feeds them as attributes by name
            return ast.Name(span, attr, ty=ty, symbol=self.attribute_input(attr, ty))
        if name not in FRAME_MEMBERS:
            return self._unset(u, name, ty, span)
        glsl = prefix + FRAME_MEMBERS[name]
        if name == "texture":
            if not isinstance(ty, Sampler):
                return None
            return ast.Name(span, glsl, ty=ty, symbol=self.uniform(glsl, ty))
        if not _is_vec2(ty):
            return None
        gt = Numeric("float", 2)
        n = ast.Name(span, glsl, ty=gt, symbol=self.uniform(glsl, gt))
        return n if ty == gt else ast.Convert(span, n, ty=ty)

    def _unset(self, u, name, ty, span):
        """A member RetroArch has no name for (`IN.frame_rotation`): neither of its drivers sets it, so it
        reads 0 under RetroArch's Cg driver too; it becomes a uniform of its own, `IN_frame_rotation`."""
        if u.name == "IN" and name == "mvp_matrix" or not _plain(ty):
            return None
        glsl = f"{u.name}_{name}"
        if glsl in self.reserved and glsl not in self.synthetic:
            return None
        self.unset.setdefault(glsl, (u, name))
        return ast.Name(span, glsl, ty=ty, symbol=self.uniform(glsl, ty))

    def _mul(self, e, mvps, structs):
        """mul(modelViewProj, v) -> mul(v, MVPMatrix): GLSL's MVPMatrix is Cg's matrix transposed."""
        a, b = e.args
        def is_mvp(x):
            if isinstance(x, ast.Name) and id(x.symbol) in mvps:
                return True
            return (isinstance(x, ast.Member) and x.name == "mvp_matrix" and isinstance(x.base, ast.Name)
                    and id(x.base.symbol) in structs and x.base.symbol.name == "IN" and _is_mat4(x.ty))
        if e.target.form == ("matrix", "vector") and is_mvp(a):
            m = ast.Name(a.span, MVP, ty=a.ty, symbol=self.uniform(MVP, a.ty))
            return replace(e, args=[b, m], target=Mul(("vector", "matrix")))
        if e.target.form == ("vector", "matrix") and is_mvp(b):
            m = ast.Name(b.span, MVP, ty=b.ty, symbol=self.uniform(MVP, b.ty))
            return replace(e, args=[m, a], target=Mul(("matrix", "vector")))
        return None

    def _whole(self, e, structs):
        if isinstance(e, ast.Name) and id(e.symbol) in structs:
            u = e.symbol
            if any(isinstance(f.type, Sampler) for f in u.type.fields):
                return e
            leaves = self._probe(lambda: [self._leaf(u, f.name, f.type) for f in u.type.fields])
            if all(x is not None for x in leaves):
                leaves = [self._leaf(u, f.name, f.type) for f in u.type.fields]
                return ast.Construct(e.span, ast.TypeRef(u.type.name, e.span), leaves, ty=u.type)
        return e


def _plain(t) -> bool:
    while isinstance(t, Array):
        t = t.elem
    return isinstance(t, Numeric)


def _is_mat4(t) -> bool:
    return isinstance(t, Numeric) and t.rows == 4 and t.cols == 4


def _inline_sampler_locals(prog) -> None:
    """`const sampler2D t = big ? tex_large : tex_small;` as a local: GLSL has no sampler variables, so
    each use of `t` reads its initializer (a uniform or a struct member) instead."""
    alias: dict[int, object] = {}

    def collect(node):
        for _name, v in children(node):
            for x in (v if isinstance(v, list) else [v]):
                if isinstance(x, ast.Block):
                    keep = []
                    for st in x.body:
                        if isinstance(st, ast.DeclStmt) and st.decls and all(
                                isinstance(getattr(d.symbol, "type", None), Sampler) and d.init is not None
                                and isinstance(d.init, (ast.Name, ast.Member)) for d in st.decls):
                            for d in st.decls:
                                alias[id(d.symbol)] = d.init
                            continue
                        keep.append(st)
                    x.body[:] = keep
                if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                    collect(x)

    for f in prog.functions:
        if f.decl is not None and getattr(f.decl, "body", None) is not None:
            collect(Holder(f.decl.body))
    if alias:
        def sub(e):
            while isinstance(e, ast.Name) and id(e.symbol) in alias:
                e = copy.copy(alias[id(e.symbol)])
            return e
        for root in roots(prog):
            rewrite(root, sub)


def _used_structs(prog, dropped) -> set:
    seen: set = set()

    def add(t):
        while hasattr(t, "elem"):
            t = t.elem
        if isinstance(t, StructType) and t not in seen:
            seen.add(t)
            for f in t.fields:
                add(f.type)

    for f in prog.functions:
        add(f.ret)
        for p in f.params:
            if id(p) not in dropped:
                add(p.type)
    for g in prog.globals:
        add(g.type)

    def walk(node):
        for _name, v in children(node):
            for x in (v if isinstance(v, list) else [v]):
                if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                    add(getattr(x, "ty", None))
                    sym = getattr(x, "symbol", None)
                    if sym is not None and hasattr(sym, "type"):
                        add(sym.type)
                    walk(x)
    for root in roots(prog):
        walk(root)
    return seen


def _portable_target():
    """What the writer writes for a pass that must compile under whatever #version RetroArch prepends:
    the GLSL ES 1.00 feature set (a subset of 1.10's), legacy spellings that passfile.py turns into
    COMPAT_ macros, and no precision qualifiers (the pass file sets default precisions for ES)."""
    from .targets import Target
    return Target("retroarch", 100, es=True, without=frozenset({"precision"}))


TARGET = _portable_target()
RetroArchNaming.target = TARGET
