"""The entry point's interface: binding semantics -> GLSL globals and main().

The user's entry function is kept as an ordinary GLSL function (their names,
their structure); a generated `main()` feeds it from attributes, varyings and
built-ins and stores its results. Uniform parameters become uniforms under
their Cg names. The same facts become the `--reflect` JSON: the plan is records (Slot for
each input/output leaf, which the writer declares and main() reads and writes; UniformLeaf for
each value a host sets), and reflection only serialises them (Slot.json, UniformLeaf.json), so a
tool reads `--reflect` and never our GLSL.
"""
from __future__ import annotations

import re

from ..diagnostics import Diagnostic, Severity
from ..records import dataclass

from ..sema.check import VarSym
from ..sema.types import Array, Numeric, Sampler, StructType
from ..tables import semantics as S
from . import free_slots
from .helpers import glsl_vec
from .printer import Unsupported


@dataclass
class Slot:
    """One leaf of the entry's inputs or outputs."""
    path: str                 # Cg path: "IN.position", "oColor", "main" (a returned value)
    semantic: str             # canonical (TEXCOORD0, POSITION, COLOR0...)
    written_as: str           # the Cg semantic as written
    type: Numeric
    access: str               # GLSL expression of the leaf in main() ("IN.position", "oColor")
    glsl: str = ""            # attribute / varying / built-in it binds to
    glsl_type: str = ""
    location: int | None = None
    kind: str = ""            # attribute | varying | builtin | fragout
    interpolation: str = ""   # FLAT | NOPERSPECTIVE | CENTROID (Cg's `: TEXCOORD0.FLAT`)
    auto: bool = False        # written without a semantic: free_slots.assign gives it one

    def json(self, entry: str) -> dict:
        """This slot in --reflect's "inputs" / "outputs" (a returned value is named after the entry)."""
        interp = None
        if self.kind == "varying":
            interp = INTERPOLATION[self.interpolation] if self.interpolation else "smooth"
        out = {"name": self.path if not self.path.startswith("cg_result") else entry + self.path[9:],
               "semantic": self.written_as.upper(), "type": self.type.cg(), "glsl": self.glsl,
               "location": self.location, "glsl_type": self.glsl_type or None, "interpolation": interp}
        if self.auto:
            out["assigned"] = True      # no semantic in the source: free_slots chose it
        return out


_NUMBERED = re.compile(r"^(TEXCOORD|TEX|ATTR)(\d+)$")      # a semantic that numbers its slots


class Interface:
    def __init__(self, writer):
        self.w = writer
        self.prog = writer.prog
        self.stage = self.prog.stage
        self.inputs: list[Slot] = []
        self.outputs: list[Slot] = []
        self.uniforms: list[VarSym] = []
        self.locals: list[tuple[str, object]] = []    # (name, VarSym/type) declared in main()

    # ---- planning (before names are assigned)
    def plan(self):
        entry = self.prog.entry
        naming = self.w.naming
        for p in entry.params:
            if p.kind == "uniform":
                if naming is None or naming.keeps_uniform(p):
                    self.uniforms.append(p)
            elif p.direction == "in":
                self.collect(p, self.inputs, "in")
            elif p.direction == "out":
                self.collect(p, self.outputs, "out")
            else:
                self.collect(p, self.inputs, "in")
                self.collect(p, self.outputs, "out")
        if entry.ret is not None and not isinstance(entry.ret, type(None)) and entry.ret.cg() != "void":
            if isinstance(entry.ret, StructType):
                self.leaves(entry.ret, "cg_result", None, self.outputs, entry.decl.name_span, "cg_result")
            else:
                sem = entry.semantic
                if sem is None:
                    self.w.sink.error(entry.decl.name_span, f"entry '{entry.name}' returns a value without "
                                      "a binding semantic (add ': COLOR' or ': POSITION')", code="semantic")
                    raise Unsupported()
                self.add_slot(self.outputs, entry.name, sem.name, entry.ret, "cg_result", entry.decl.name_span)
        self.uniforms += self.global_uniforms()
        free_slots.assign(self)
        self.bind_inputs()
        self.bind_outputs()

    def global_uniforms(self) -> list:
        """The global uniforms that stay uniforms. A global with an initializer is a uniform with a
        default in Cg; where the target has no uniform initializers (110, ES) and
        `--uniform-defaults const` (the default), one the host is not expected to set (a global, not
        an entry parameter nor a #pragma parameter) becomes a constant, so a host that never sets it
        (RetroArch does not) still gets its default rather than zero (Writer.default_constants)."""
        w = self.w
        tg = w.target
        params = {p.name for p in w.parameters}
        keep = []
        for g in self.prog.globals:
            if g.kind != "uniform":
                continue
            init = getattr(g.decl, "init", None)
            if (init is not None and w.uniform_defaults == "const" and not tg.uniform_initializers
                    and g.name not in params and not _has_sampler(g.type) and w.is_constant(init)):
                w.default_constants.add(g)
                what = "a global variable" if getattr(g, "written", False) else "a constant"
                w.sink.add(Diagnostic(
                    Severity.NOTE, f"uniform '{g.name}' with a default becomes {what}: GLSL {tg.name} has no "
                    "uniform initializers (--uniform-defaults uniform keeps it a uniform the host must set)",
                    init.span, code="uniform-default"))
            else:
                keep.append(g)
        return keep

    def collect(self, p: VarSym, slots, direction):
        if p.semantic is not None:
            self.add_slot(slots, p.name, p.semantic.name, p.type, p.name, p.span, p)
        else:
            self.leaves(p.type, p.name, None, slots, p.span, p.name, p)

    def leaves(self, t, path, sem, slots, span, access, sym=None):
        if isinstance(t, StructType):
            for f in t.fields:
                fa = f"{access}.{f.name}"
                if f.semantic:
                    self.add_slot(slots, f"{path}.{f.name}", f.semantic, f.type, fa, span, sym, field_of=(t, f.name))
                elif isinstance(f.type, StructType):
                    self.leaves(f.type, f"{path}.{f.name}", None, slots, span, fa, sym)
                else:
                    self.add_auto(slots, f"{path}.{f.name}", f.type, fa, span, sym, (t, f.name))
            return
        self.add_auto(slots, path, t, access, span, sym, None)

    def add_auto(self, slots, path, t, access, span, sym, field_of):
        """A leaf without a binding semantic: free_slots.assign binds it (or leaves it out)."""
        if isinstance(t, Array) and t.size and isinstance(t.elem, Numeric) and not t.elem.is_matrix:
            for i in range(t.size):
                self.add_auto(slots, f"{path}[{i}]", t.elem, f"{access}[{i}]", span, sym, field_of)
            return
        slot = Slot(path, "", "", t, access, auto=True)
        slot.interpolation = ""
        slot.span, slot.sym, slot.field_of = span, sym, field_of
        slots.append(slot)

    def add_slot(self, slots, path, semantic, t, access, span, sym=None, field_of=None):
        m = _NUMBERED.match(semantic.upper())
        if isinstance(t, Array) and t.size and isinstance(t.elem, Numeric) and not t.elem.is_matrix and m:
            # `float3 v[4] : TEXCOORD0` takes TEXCOORD0..3, one element each (as cgc binds it)
            for i in range(t.size):
                self.add_slot(slots, f"{path}[{i}]", f"{m.group(1)}{int(m.group(2)) + i}", t.elem,
                              f"{access}[{i}]", span, sym, field_of)
            return
        if isinstance(t, Array) or not isinstance(t, Numeric) or t.is_matrix:
            self.w.sink.error(span, f"varying '{path}' of type {t}: only scalars and vectors can be bound "
                              f"to a semantic ({semantic})", code="semantic")
            raise Unsupported()
        base, _, modifier = semantic.partition(".")
        if modifier and modifier.upper() not in INTERPOLATION:
            base, modifier = semantic, ""
        slot = Slot(path, S.canonical(base), semantic, t, access)
        slot.interpolation = modifier.upper()
        slot.span = span
        slot.sym = sym
        slot.field_of = field_of
        slots.append(slot)

    def bind_inputs(self):
        used_locations = {}
        self.attribute_names: set[str] = set()
        for s in self.inputs:
            if s.kind == "unbound":
                continue
            if self.stage == "vertex":
                loc = S.ATTRIBUTE_LOCATIONS.get(s.semantic)
                if loc is None:
                    self.w.sink.error(s.span, f"semantic {s.written_as} is not a vertex input", code="semantic")
                    raise Unsupported()
                if loc in used_locations:
                    free = next(i for i in range(16) if i not in used_locations)
                    self.w.sink.warning(s.span, f"{s.written_as} shares attribute {loc} with "
                                        f"{used_locations[loc]}; '{s.path}' moves to location {free}")
                    loc = free
                used_locations[loc] = s.written_as
                # without layout(location) (GLSL 1.x) the host binds by name: no number to report
                s.kind, s.location = "attribute", loc if self.w.target.layout_locations else None
                s.glsl = s.path.replace(".", "_").replace("[", "_").replace("]", "")
                if self.w.naming is not None:
                    s.glsl = self.w.naming.attribute(s, self.attribute_names) or s.glsl
                s.glsl_type = self.w.type_name(s.type.with_base("float"), False)
            else:
                if s.semantic == "POSITION":
                    # A vertex-output struct reused as fragment input: cgc drops its
                    # POSITION member when unread and rejects reading it (C5119).
                    read = (s.field_of in self.prog.member_reads) if s.field_of else s.sym.used
                    if read:
                        self.w.sink.error(s.span, f"'{s.path}' has semantic POSITION, which fragment programs "
                                          "cannot read (use WPOS for the window position)", code="semantic")
                        raise Unsupported()
                    s.kind = "unbound"
                    continue
                if s.semantic in S.VARYINGS and not free_slots.used(self, s):
                    # cgc drops an input the program never reads; declaring one that no earlier stage
                    # writes (an unused `color : COLOR`) would be a link error where locations are explicit
                    s.kind = "unbound"
                    continue
                if s.semantic in S.FRAGMENT_IN_BUILTINS:
                    b = S.FRAGMENT_IN_BUILTINS[s.semantic]
                    s.kind, s.glsl, s.glsl_type = "builtin", b.glsl, b.glsl_type
                elif s.semantic in S.VARYINGS:
                    name, n = S.VARYINGS[s.semantic]
                    s.kind, s.glsl, s.glsl_type = "varying", name, glsl_vec(n)
                else:
                    self.w.sink.error(s.span, f"semantic {s.written_as} is not a fragment input", code="semantic")
                    raise Unsupported()

    def bind_outputs(self):
        tg = self.w.target
        self.outputs = [s for s in self.outputs if s.kind != "unbound"]
        if self.stage == "vertex":
            for s in self.outputs:
                if s.semantic in S.VERTEX_OUT_BUILTINS:
                    b = S.VERTEX_OUT_BUILTINS[s.semantic]
                    s.kind, s.glsl, s.glsl_type = "builtin", b.glsl, b.glsl_type
                    if s.semantic.startswith("CLP") and not tg.modern_texture:
                        s.glsl = "gl_ClipVertex"
                        self.w.sink.error(s.span, f"{s.written_as}: clip distances need GLSL 1.30 or later",
                                          code="unsupported")
                        raise Unsupported()
                elif s.semantic in S.VARYINGS:
                    name, n = S.VARYINGS[s.semantic]
                    s.kind, s.glsl, s.glsl_type = "varying", name, glsl_vec(n)
                else:
                    self.w.sink.error(s.span, f"semantic {s.written_as} is not a vertex output", code="semantic")
                    raise Unsupported()
            if not any(s.glsl == "gl_Position" for s in self.outputs):
                self.w.sink.warning(self.prog.entry.decl.name_span,
                                    f"vertex program '{self.prog.entry.name}' writes no POSITION")
        else:
            colors = [S.color_output_index(s.semantic) for s in self.outputs]
            multi = any(c is not None and c > 0 for c in colors)
            for s, ci in zip(self.outputs, colors):
                if ci is not None:
                    s.kind = "fragout"
                    s.glsl_type = "vec4"
                    if tg.frag_out_variable:
                        s.glsl = "cg_FragColor" if ci == 0 else f"cg_FragData{ci}"
                        s.location = ci
                    else:
                        s.glsl = f"gl_FragData[{ci}]" if multi else "gl_FragColor"
                elif s.semantic == "DEPTH":
                    s.kind, s.glsl, s.glsl_type = "builtin", "gl_FragDepth", "float"
                    if not tg.has("frag_depth"):
                        # ES 1.00: EXT_frag_depth's gl_FragDepthEXT (WebGL 1's EXT_frag_depth)
                        self.w.extensions.add(tg.extension("frag_depth"))
                        s.glsl = "gl_FragDepthEXT"
                else:
                    self.w.sink.error(s.span, f"semantic {s.written_as} is not a fragment output", code="semantic")
                    raise Unsupported()
        seen = {}
        for s in self.outputs:
            if s.glsl in seen:
                self.w.sink.error(s.span, f"'{s.path}' and '{seen[s.glsl]}' are both bound to {s.written_as}",
                                  code="semantic")
                raise Unsupported()
            seen[s.glsl] = s.path

    def reserved_names(self) -> set[str]:
        names = {s.glsl for s in self.inputs + self.outputs if s.kind in ("attribute",)}
        return names | {"main"} | (self.w.naming.reserved if self.w.naming is not None else set())

    def name_uniforms(self):
        """Uniform parameters of the entry keep their Cg names (binding by name)."""
        taken = {s.glsl for s in self.inputs if s.kind == "attribute"}
        taken |= {g.glsl for g in self.prog.globals if g.glsl}
        for u in self.uniforms:
            if u.glsl is None or u.kind == "uniform" and u in self.prog.entry.params:
                u.glsl = self.w._global_unique(u.name, taken) if u.glsl is None else u.glsl
        # a uniform the program writes: the uniform keeps its name (the host sets it);
        # the code works on a global copy that main() fills first, as cgc's temporaries do
        taken |= {f.glsl for f in self.prog.functions} | set(self.w.struct_names.values())
        for u in self.uniforms:
            if getattr(u, "written", False):
                u.uniform_glsl = u.glsl
                u.glsl = self.w._global_unique(u.name + "_copy", taken)
        # textures: TEXUNITn honoured (on parameters and struct members), the rest
        # numbered in declaration order, per leaf (`IN.texture`, `lights[1].shadow`)
        self.bindings: dict[str, int] = {}
        leaves = []
        for u in self.uniforms:
            sem = u.semantic.name if u.semantic is not None else None
            if sem and u.semantic.argument and S.is_texunit(sem) is None:
                sem = u.semantic.argument
            leaves += [(path, sem_) for path, t, sem_ in _sampler_leaves(u.type, u.name, sem)]
        fixed = set()
        for path, sem in leaves:
            unit = S.is_texunit(sem) if sem else None
            if unit is None and sem:
                unit = _register_unit(sem)
            if unit is not None:
                self.bindings[path] = unit
                fixed.add(unit)
        nxt = 0
        for path, _sem in leaves:
            if path not in self.bindings:
                while nxt in fixed:
                    nxt += 1
                self.bindings[path] = nxt
                nxt += 1

    # ---- emission
    def write_declarations(self):
        w = self.w
        tg = w.target
        # an unused uniform parameter of a type the target lacks (samplerRECT on ES) is left out
        # rather than failing the whole translation
        for u in list(self.uniforms):
            if not u.used and not self.expressible(u):
                self.uniforms.remove(u)
        if tg.es and tg.version == 100:
            self.check_es2_limits()
        for u in self.uniforms:
            with w.recovering():
                if w.block_types and u.type in w.block_types and tg.has("uniform_buffers"):
                    self.write_block(u)
                else:
                    self.write_uniform(u)
        if self.uniforms:
            w.emit("")
        declared = set()
        naming = w.naming
        for a in (naming.attributes.values() if naming is not None else ()):
            if a.glsl not in {s.glsl for s in self.inputs if s.kind == "attribute"}:
                w.emit(f"{'in' if tg.in_out else 'attribute'} {w.type_name(a.type, False)} {a.glsl};")
        for s in self.inputs:
            if s.kind == "attribute":
                qual = "in" if tg.in_out else "attribute"
                loc = f"layout(location = {s.location}) " if tg.layout_locations else ""
                w.emit(f"{loc}{qual} {s.glsl_type} {s.glsl};  // {s.written_as}")
            elif s.kind == "varying" and s.glsl not in declared:
                declared.add(s.glsl)
                qual = "in" if tg.in_out else "varying"
                w.emit(f"{self.varying_location(s)}{_interpolation(w, s)}{qual} {s.glsl_type} {s.glsl};"
                       f"  // {s.written_as}")
        for s in self.outputs:
            if s.kind == "varying" and s.glsl not in declared:
                declared.add(s.glsl)
                qual = "out" if tg.in_out else "varying"
                w.emit(f"{self.varying_location(s)}{_interpolation(w, s)}{qual} {s.glsl_type} {s.glsl};"
                       f"  // {s.written_as}")
            elif s.kind == "fragout" and tg.frag_out_variable and s.glsl not in declared:
                declared.add(s.glsl)
                loc = f"layout(location = {s.location}) " if tg.layout_locations else ""
                w.emit(f"{loc}out {w.type_name(Numeric('float', 4))} {s.glsl};  // {s.written_as}")

    def check_es2_limits(self):
        """GLES2 guarantees only 8 varying vectors and 16 vertex attributes (gl_MaxVaryingVectors,
        gl_MaxVertexAttribs minimums): more may not link on a device with the minimum."""
        w = self.w
        varyings = {s.glsl for s in self.inputs + self.outputs if s.kind == "varying"}
        attributes = [s for s in self.inputs if s.kind == "attribute"]
        columns = sum(int(s.glsl_type[-1]) if s.glsl_type.startswith("mat") else 1 for s in attributes)
        where = self.prog.entry.decl.name_span
        if len(varyings) > 8:
            w.sink.warning(where, f"{len(varyings)} varying vectors: OpenGL ES 2.0 guarantees 8 "
                           "(gl_MaxVaryingVectors); this program may not link on every device", code="limit")
        if columns > 16:
            w.sink.warning(where, f"{columns} vertex attribute slots: OpenGL ES 2.0 guarantees 16 "
                           "(gl_MaxVertexAttribs)", code="limit")

    def write_uniform(self, u):
        w = self.w
        tg = w.target
        init = getattr(u.decl, "init", None) if u.kind == "uniform" else None
        w.cur_span = u.span
        if init is not None and tg.uniform_initializers and w.is_constant(init):
            w.emit(f"uniform {w.uniform_decl(u.type, _uniform_name(u), u)} = {w.init_expr(init, u.type)};", u.span)
        else:
            if init is not None:
                w.sink.warning(init.span, f"initializer of uniform '{u.name}' dropped: GLSL {tg.name} has no "
                               "uniform initializers, so the application must set it (its default is in "
                               "--reflect)", code="dropped")
            w.emit(f"uniform {w.uniform_decl(u.type, _uniform_name(u), u)};", u.span)
        if getattr(u, "written", False):
            w.emit(f"{w.decl(u.type, u.glsl, u)};  // the program's own copy: it writes '{u.name}'")

    def varying_location(self, s: Slot) -> str:
        """`layout(location = n) ` where the target locates varyings (tables/semantics.py
        VARYING_LOCATIONS: one number per semantic in every stage)."""
        tg = self.w.target
        loc = S.VARYING_LOCATIONS.get(s.semantic)
        if not tg.varying_locations or loc is None:
            return ""
        if tg.varying_locations != "core":
            self.w.extensions.add(f"#extension {tg.varying_locations} : require")
        s.location = loc
        return f"layout(location = {loc}) "

    def expressible(self, u) -> bool:
        from ..diagnostics import Sink
        w = self.w
        saved, w.sink = w.sink, Sink()
        missing = set(w.missing_features)      # a probe reports nothing, so it marks nothing reported
        try:
            w.decl(u.type, u.glsl or u.name, u)
            return True
        except Unsupported:
            return False
        finally:
            w.sink = saved
            w.missing_features = missing

    def begin_main(self, init_globals):
        """`void main() {`, then what runs before the entry: the copies of uniforms the program writes, and
        globals whose initializers GLSL cannot take at file scope. Every stage's main() starts so."""
        w = self.w
        w.emit("void main()")
        w.emit("{")
        w.indent += 1
        for u in self.uniforms:
            if getattr(u, "written", False):
                w.emit(f"{u.glsl} = {w.uniform_value(u)};")
        for g in init_globals:
            if w.elementwise(g.type):
                for line in w.array_assignments(g.glsl, g.decl.init, g.type):
                    w.emit(line)
            else:
                w.emit(f"{g.glsl} = {w.init_expr(g.decl.init, g.type)};")

    def write_main(self, init_globals):
        w = self.w
        entry = self.prog.entry
        self.begin_main(init_globals)
        args = []
        declared_locals = set()
        for p in entry.params:
            if p.kind == "uniform":
                continue
            name = w.local_name(p)
            slot = next((s for s in self.inputs if s.sym is p), None)
            if slot is not None and p.direction == "in" and not isinstance(p.type, (Array, StructType)):
                args.append(self.read_slot(slot) if slot.kind != "unbound" else
                            f"{w.type_name(p.type, False)}(0.0)")
                continue
            # a local in main(): structs, out and inout parameters
            w.emit(f"{w.decl(p.type, name, p)};")
            declared_locals.add(name)
            if p.direction in ("in", "inout"):
                for s in self.inputs:
                    if s.sym is p and s.kind != "unbound":
                        w.emit(f"{self.access(s)} = {self.read_slot(s)};")
            args.append(name)
        call = f"{entry.glsl}({', '.join(args)})"
        ret = entry.ret
        if ret.cg() == "void":
            w.emit(f"{call};")
        elif isinstance(ret, StructType):
            w.emit(f"{w.type_name(ret)} cg_result = {call};")
        else:
            w.emit(f"{w.type_name(ret)} cg_result = {call};")
        for s in self.outputs:
            w.emit(f"{s.glsl} = {self.write_value(s)};")
        w.indent -= 1
        w.emit("}")

    def access(self, s: Slot) -> str:
        """The GLSL spelling of a slot's Cg path inside main()."""
        parts = s.access.split(".")
        first, _, index = parts[0].partition("[")
        if first == "cg_result":
            head = "cg_result"
            t = self.prog.entry.ret
        else:
            sym = s.sym
            head = self.w.local_name(sym)
            t = sym.type
        out = head + (f"[{index}" if index else "")
        if index and isinstance(t, Array):
            t = t.elem
        for part in parts[1:]:
            name, _, index = part.partition("[")
            out += "." + self.w.field_names[(t, name)] + (f"[{index}" if index else "")
            t = t.field(name).type
            if index and isinstance(t, Array):
                t = t.elem
        return out

    def read_slot(self, s: Slot) -> str:
        """An input slot's value, converted to the Cg parameter's type."""
        w = self.w
        t = s.type
        gt = w.type_name(t, False)
        if s.kind == "attribute":
            src = s.glsl
            return src if not (t.is_int or t.is_bool) else f"{gt}({src})"
        if s.glsl == "gl_FrontFacing":
            # Cg's FACE is +1 for front-facing fragments, -1 for back-facing
            if t.is_bool:
                return "gl_FrontFacing"
            one = "1.0" if t.is_float else "1"
            if t.is_scalar:
                return f"(gl_FrontFacing ? {one} : -{one})"
            return f"(gl_FrontFacing ? {gt}({one}) : {gt}(-{one}))"
        n = 4 if s.glsl_type == "vec4" else 1
        src = s.glsl
        if t.size < n:
            src = f"{src}.{'xyzw'[:t.size]}"
        elif t.size > n:
            src = f"{glsl_vec(t.size)}({src}{', 0.0' * (t.size - n - 1)}{', 1.0' if t.size - n >= 1 else ''})"
        if not t.is_float:
            src = f"{gt}({src})"
        return src

    def write_value(self, s: Slot) -> str:
        """An output slot's value widened to its GLSL variable (vec4 varyings get 0, 0, 1 padding)."""
        t = s.type
        v = self.access(s)
        if not t.is_float:
            v = f"{self.w.type_name(t.with_base('float'), False)}({v})"
        want = {"vec4": 4, "vec3": 3, "vec2": 2, "float": 1, "bool": 1}.get(s.glsl_type, 4)
        have = t.size
        if have == want:
            return v
        if have > want:
            return f"{v}.{'xyzw'[:want]}" if want > 1 else f"{v}.x"
        pad = ["0.0", "0.0", "0.0", "1.0"][have:want]
        return f"{s.glsl_type}({v}, {', '.join(pad)})"

    def write_block(self, u):
        """A Cg 3.x uniform buffer: a std140 block named as in Cg, its members in order."""
        w = self.w
        st = u.type
        sem = getattr(u.decl, "semantic", None)
        layout = "std140"
        if w.lines and w.lines[-1][0] != "":
            w.emit("")
        if sem is not None and sem.argument is not None and w.target.has("layout_binding"):
            layout += f", binding = {sem.argument}"          # BUFFER[n]
        w.emit(f"layout({layout}) uniform {w.struct_names[st]}", u.span)
        w.emit("{")
        w.indent += 1
        for f in st.fields:
            w.emit(f"{w.decl(f.type, w.field_names[(st, f.name)])};")
        w.indent -= 1
        w.emit(f"}} {u.glsl};")

    # ---- reflection (the --reflect JSON): the plan's records, serialised
    def uniform_leaves(self) -> list:
        """Every value a host sets, one UniformLeaf each, from the uniforms as declared (names final)."""
        w = self.w
        prog = self.prog
        leaves = []
        for u in self.uniforms:
            init = getattr(u.decl, "init", None) if u.kind == "uniform" else None
            default = w.constant_components(init, matrices=True) if init is not None else None
            for path, t, gpath in _uniform_leaves(w, u.type, u.name, _uniform_name(u)):
                sampler = isinstance(t, Sampler)
                if sampler:
                    gtype = w.sampler_type(t, path == u.name and u in prog.shadow_samplers)
                else:
                    gtype = w.uniform_glsl_type(t, u if path == u.name else None)
                leaves.append(UniformLeaf(
                    path, t.cg(), gpath, gtype, self.bindings.get(path) if sampler else None,
                    default if path == u.name else None,
                    w.member_rows(t, gpath) if path != u.name else None))
        return leaves

    def reflection(self) -> dict:
        entry = self.prog.entry.name
        return {
            "stage": self.prog.stage,
            "entry": entry,
            "target": self.w.target.name,
            "inputs": [s.json(entry) for s in self.inputs if s.kind != "unbound"],
            "outputs": [s.json(entry) for s in self.outputs],
            "uniforms": [leaf.json() for leaf in self.uniform_leaves()],
        }


@dataclass
class UniformLeaf:
    """One value a host sets: a uniform, or a member or element of a struct or sampler-array uniform."""
    name: str                 # Cg path: "L.xf", "lights[1].shadow"
    type: str                 # Cg type
    glsl: str                 # GLSL path
    glsl_type: str            # declared GLSL type ("vec3[4]" for a float4x3 as rows; sampler type)
    binding: int | None = None       # a sampler's texture unit
    default: list | None = None      # the initializer, flat, Cg order (matrices row by row)
    rows: list | None = None         # a cg_floatRxC struct member's GLSL rows, in Cg order

    def json(self) -> dict:
        out = {"name": self.name, "type": self.type, "glsl": self.glsl, "binding": self.binding,
               "glsl_type": self.glsl_type}
        if self.rows:
            out["rows"] = self.rows
        if self.default is not None:
            out["default"] = self.default     # what a host uploads where the target has no initializers
        return out


# Cg interpolation modifiers -> GLSL qualifier, and the first versions that have it
INTERPOLATION = {"FLAT": "flat", "NOPERSPECTIVE": "noperspective", "CENTROID": "centroid"}


def _interpolation(w, s) -> str:
    """`flat ` etc. for a varying declaration; an error where the target lacks the qualifier."""
    if not s.interpolation:
        return ""
    q = INTERPOLATION[s.interpolation]
    tg = w.target
    # flat/noperspective/centroid need in/out storage too (GLSL 1.20's centroid varying aside)
    w.require(q, s.span, f"'{s.written_as}': {q} interpolation")
    if q != "centroid" and not tg.in_out:
        w.require("in_out", s.span, f"'{s.written_as}': {q} interpolation")
    return q + " "


def _uniform_name(u) -> str:
    """The declared uniform (a written uniform's code name is its copy's)."""
    return getattr(u, "uniform_glsl", None) or u.glsl


def _has_sampler(t) -> bool:
    while isinstance(t, Array):
        t = t.elem
    return isinstance(t, Sampler)


def _sampler_leaves(t, path, sem):
    """(path, sampler type, semantic) of every sampler inside a uniform's type."""
    if isinstance(t, Sampler):
        yield path, t, sem
    elif isinstance(t, StructType):
        # `prev PASSPREV4 : TEXUNIT2`: a unit on the struct goes to its samplers
        # that name none (cgc binds PASSPREV4.texture to unit 2), one unit each
        unit = S.is_texunit(sem) if sem else None
        for f in t.fields:
            own = f.semantic
            if own is None and unit is not None and _has_sampler(f.type) and isinstance(f.type, Sampler):
                own, unit = f"TEXUNIT{unit}", unit + 1
            yield from _sampler_leaves(f.type, f"{path}.{f.name}", own)
    elif isinstance(t, Array) and t.size is not None:
        for i in range(t.size):
            yield from _sampler_leaves(t.elem, f"{path}[{i}]", None)


def _register_unit(arg: str):
    a = arg.lower()
    if a.startswith("s") and a[1:].isdigit():
        return int(a[1:])
    return None


def _uniform_leaves(w, t, path, gpath):
    """(Cg path, Cg type, GLSL path) for each leaf a host sets."""
    if isinstance(t, StructType):
        for f in t.fields:
            yield from _uniform_leaves(w, f.type, f"{path}.{f.name}", f"{gpath}.{w.field_names[(t, f.name)]}")
    elif isinstance(t, Array) and isinstance(t.elem, StructType) and t.size is not None:
        for i in range(t.size):
            yield from _uniform_leaves(w, t.elem, f"{path}[{i}]", f"{gpath}[{i}]")
    elif isinstance(t, Array) and isinstance(t.elem, Sampler) and t.size is not None:
        for i in range(t.size):
            yield f"{path}[{i}]", t.elem, f"{gpath}[{i}]"
    else:
        yield path, t, gpath
