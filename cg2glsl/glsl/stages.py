"""The interface of geometry and tessellation programs.

Vertex and fragment programs bind their parameters in interface.py; the
stages between them differ in four ways, all here:

- their varying inputs are arrays, one element per vertex of the primitive or
  patch: `AttribArray<float4> color : COLOR` becomes `in vec4 cg_FrontColorIn[]`
  (built-ins: `gl_in[i].gl_Position`), copied into a Cg-shaped local array that
  the entry function takes;
- a geometry program writes its outputs with emitVertex(), anywhere in its
  call tree: each call assigns the output variables and calls EmitVertex();
- a tessellation control program writes per control point
  (`cg_TexCoord0[gl_InvocationID]`) and per patch (EDGETESS, INNERTESS ->
  gl_TessLevelOuter/Inner);
- their layout declarations (primitive, max_vertices, patch size, domain,
  spacing, winding) come from the entry's profile modifiers (sema/stages.py).

Names follow the vertex/fragment rule (semantic -> `cg_TexCoord0`); an input
array of these stages takes the suffix `In` (`cg_TexCoord0In[]`, as cgc's
`gl_TexCoordIn`), so a stage can pass a semantic through. Stages link by
`layout(location = n)`, the same number for a semantic in every stage.
"""
from __future__ import annotations

from ..lower.ops import Emit
from ..sema.types import Array, Numeric
from ..tables import semantics as S
from .helpers import glsl_vec
from .interface import Interface, Slot
from .printer import PREC, Unsupported
from .targets import SSO

# built-in per-vertex members of gl_in[] / gl_out[]
PER_VERTEX_BUILTINS = {"POSITION": ("gl_Position", "vec4"), "PSIZE": ("gl_PointSize", "float"),
                       **{f"CLP{i}": (f"gl_ClipDistance[{i}]", "float") for i in range(8)}}
# non-array inputs: (stage, canonical semantic) -> (GLSL built-in, its type)
SCALAR_INPUTS = {
    ("geometry", "PRIMITIVEID"): ("gl_PrimitiveIDIn", "int"),
    ("geometry", "INSTANCEID"): ("gl_InvocationID", "int"),
    ("tess_control", "CONTROLPOINT_ID"): ("gl_InvocationID", "int"),
    ("tess_control", "PRIMITIVEID"): ("gl_PrimitiveID", "int"),
    ("tess_eval", "PRIMITIVEID"): ("gl_PrimitiveID", "int"),
    ("tess_eval", "UV"): ("gl_TessCoord", "vec3"),
    ("tess_eval", "TESSCOORD"): ("gl_TessCoord", "vec3"),
}
TESS_LEVEL_SEMANTICS = {"EDGETESS": "gl_TessLevelOuter", "INNERTESS": "gl_TessLevelInner"}
NEEDS = {"geometry": "geometry shaders", "tess_control": "tessellation shaders", "tess_eval": "tessellation shaders"}


def varying_location(semantic: str) -> int | None:
    """The location a varying takes in every stage (the same number, so stages translated apart link)."""
    return S.VARYING_LOCATIONS.get(semantic)


class StageInterface(Interface):
    """Interface of a geometry, tessellation control or tessellation evaluation entry."""

    def __init__(self, writer):
        super().__init__(writer)
        self.info = self.prog.stage_info
        self.n = self.info.array_size
        self.emitted: dict[str, Slot] = {}     # geometry outputs by canonical semantic

    # ---- planning
    def plan(self):
        w = self.w
        tg = w.target
        stage = self.stage
        if not tg.stage_support(stage):
            w.unsupported(self.prog.entry.decl.name_span, f"{NEEDS[stage]} need {tg.stage_needs(stage)}")
        if stage == "geometry" and tg.geometry_ext:
            w.extensions.add(tg.geometry_ext)
        entry = self.prog.entry
        if entry.ret.cg() != "void":
            w.sink.error(entry.decl.name_span, f"{stage.replace('_', ' ')} program '{entry.name}' must return "
                         "void (its outputs are out parameters or emitVertex() arguments)", code="semantic")
            raise Unsupported()
        for p in entry.params:
            if p.kind == "uniform":
                self.uniforms.append(p)
                continue
            if p.semantic is None:
                w.sink.error(p.span, f"'{p.name}' has no binding semantic", code="semantic")
                raise Unsupported()
            sem = S.canonical(p.semantic.name)
            if p.direction in ("in", "inout"):
                self.inputs.append(self.input_slot(p, sem))
            if p.direction in ("out", "inout"):
                if stage == "geometry":
                    w.sink.error(p.span, f"out parameter '{p.name}' of a geometry program: write outputs "
                                 "with emitVertex()", code="semantic")
                    raise Unsupported()
                self.outputs.append(self.output_slot(p, sem))
        self.uniforms += self.global_uniforms()
        for canon, (written, t) in self.info.emitted.items():
            s = Slot(canon, canon, written, t, "")
            s.span, s.sym, s.field_of = entry.decl.name_span, None, None
            self.bind_out(s)
            self.emitted[canon] = s
            self.outputs.append(s)
        seen = {}
        for s in self.outputs:
            if s.glsl in seen and s.kind != "tesslevel":
                w.sink.error(s.span, f"'{s.path}' and '{seen[s.glsl]}' are both bound to {s.written_as}",
                             code="semantic")
                raise Unsupported()
            seen[s.glsl] = s.path

    def input_slot(self, p, sem) -> Slot:
        w = self.w
        per_vertex = isinstance(p.type, Array) and p.decl.type.name.startswith("AttribArray<")
        t = p.type.elem if per_vertex else p.type
        s = Slot(p.name, sem, p.semantic.name, t, p.name)
        s.span, s.sym, s.field_of = p.span, p, None
        s.per_vertex = per_vertex
        if (self.stage, sem) in SCALAR_INPUTS and not per_vertex:
            s.kind, (s.glsl, s.glsl_type) = "builtin", SCALAR_INPUTS[(self.stage, sem)]
            return s
        if self.stage == "tess_eval" and sem in TESS_LEVEL_SEMANTICS:
            s.kind, s.glsl, s.glsl_type = "tesslevel", TESS_LEVEL_SEMANTICS[sem], "float"
            return s
        if not isinstance(t, Numeric) or t.is_matrix or isinstance(t, Array):
            w.sink.error(p.span, f"varying '{p.name}' of type {p.type}: only scalars, vectors and "
                         "AttribArrays of them can be bound to a semantic", code="semantic")
            raise Unsupported()
        if sem in PER_VERTEX_BUILTINS:
            name, gt = PER_VERTEX_BUILTINS[sem]
            s.kind, s.glsl, s.glsl_type = "gl_in", name, gt
        elif sem == "PATCH" or sem.startswith("PATCH") and sem[5:].isdigit():
            s.kind, s.glsl, s.glsl_type = "patch_in", f"cg_Patch{sem[5:] or '0'}", "vec4"
        elif sem in S.VARYINGS:
            name, k = S.VARYINGS[sem]
            s.kind, s.glsl, s.glsl_type = "stage_in", name + "In", glsl_vec(k)
            s.location = self.location(sem)
        else:
            w.sink.error(p.span, f"semantic {p.semantic.name} is not a {self.stage.replace('_', ' ')} input",
                         code="semantic")
            raise Unsupported()
        return s

    def output_slot(self, p, sem) -> Slot:
        s = Slot(p.name, sem, p.semantic.name, p.type, p.name)
        s.span, s.sym, s.field_of = p.span, p, None
        if self.stage == "tess_control" and sem in TESS_LEVEL_SEMANTICS:
            if not (isinstance(p.type, Array) and isinstance(p.type.elem, Numeric) and p.type.elem.is_scalar):
                self.w.sink.error(p.span, f"'{p.name}' : {p.semantic.name} must be a float array", code="semantic")
                raise Unsupported()
            s.kind, s.glsl, s.glsl_type = "tesslevel", TESS_LEVEL_SEMANTICS[sem], "float"
            s.count = min(p.type.size or 0, 4 if sem == "EDGETESS" else 2)   # gl_TessLevelOuter[4], Inner[2]
            return s
        if isinstance(p.type, Array) or not isinstance(p.type, Numeric) or p.type.is_matrix:
            self.w.sink.error(p.span, f"varying '{p.name}' of type {p.type}: only scalars and vectors can be "
                              f"bound to a semantic ({p.semantic.name})", code="semantic")
            raise Unsupported()
        self.bind_out(s)
        return s

    def bind_out(self, s: Slot):
        sem = s.semantic
        per_cp = self.stage == "tess_control"
        if sem in PER_VERTEX_BUILTINS:
            name, gt = PER_VERTEX_BUILTINS[sem]
            s.kind, s.glsl_type = "builtin", gt
            s.glsl = f"gl_out[gl_InvocationID].{name}" if per_cp else name
        elif per_cp and (sem == "PATCH" or sem.startswith("PATCH") and sem[5:].isdigit()):
            s.kind, s.glsl, s.glsl_type = "patch_out", f"cg_Patch{sem[5:] or '0'}", "vec4"
        elif sem in S.VARYINGS:
            name, k = S.VARYINGS[sem]
            s.kind, s.glsl, s.glsl_type = "stage_out", name, glsl_vec(k)
            s.location = self.location(sem)
        else:
            self.w.sink.error(s.span, f"semantic {s.written_as} is not a {self.stage.replace('_', ' ')} output",
                              code="semantic")
            raise Unsupported()

    def location(self, sem):
        """Varyings of these stages are always located (GLSL 1.x geometry shaders have no locations)."""
        tg = self.w.target
        if tg.geometry_ext:
            return None
        if tg.varying_locations != "core":
            self.w.extensions.add(f"#extension {tg.varying_locations or SSO} : require")
        return varying_location(sem)

    def bind_inputs(self):
        pass

    def bind_outputs(self):
        pass

    # ---- declarations
    def write_declarations(self):
        super().write_declarations()        # uniforms (the slots here are kinds it leaves alone)
        w = self.w
        tg = w.target
        info = self.info
        if self.stage == "geometry":
            from ..sema.stages import INPUT_PRIMITIVES, OUTPUT_PRIMITIVES
            prim_in, prim_out = INPUT_PRIMITIVES[info.input_primitive][0], OUTPUT_PRIMITIVES[info.output_primitive]
            if tg.geometry_ext:
                # GL_EXT_geometry_shader4 takes these from the application (glProgramParameteriEXT)
                w.emit(f"// GEOMETRY_INPUT_TYPE_EXT {prim_in}, GEOMETRY_OUTPUT_TYPE_EXT {prim_out}, "
                       f"GEOMETRY_VERTICES_OUT_EXT {info.max_vertices}")
            else:
                w.emit(f"layout({prim_in}) in;")
                w.emit(f"layout({prim_out}, max_vertices = {info.max_vertices}) out;")
        elif self.stage == "tess_control":
            w.emit(f"layout(vertices = {info.patch}) out;")
        elif self.stage == "tess_eval":
            parts = [info.domain, info.spacing]
            if info.domain != "isolines":
                parts.append(info.order)
            if info.point_mode:
                parts.append("point_mode")
            w.emit(f"layout({', '.join(parts)}) in;")
        declared = set()
        old = bool(tg.geometry_ext)           # GLSL 1.x + GL_EXT_geometry_shader4: varying in / varying out
        for s in self.inputs:
            if s.kind in ("stage_in", "patch_in") and s.glsl not in declared:
                declared.add(s.glsl)
                loc = f"layout(location = {s.location}) " if s.location is not None else ""
                if s.kind == "patch_in":
                    w.emit(f"patch in {s.glsl_type} {s.glsl};  // {s.written_as}")
                else:
                    qual = "varying in" if old else "in"
                    w.emit(f"{loc}{qual} {s.glsl_type} {s.glsl}[];  // {s.written_as}")
        for s in self.outputs:
            if s.kind in ("stage_out", "patch_out") and s.glsl not in declared:
                declared.add(s.glsl)
                loc = f"layout(location = {s.location}) " if s.location is not None else ""
                if s.kind == "patch_out":
                    w.emit(f"patch out {s.glsl_type} {s.glsl};  // {s.written_as}")
                elif self.stage == "tess_control":
                    w.emit(f"{loc}out {s.glsl_type} {s.glsl}[];  // {s.written_as}")
                else:
                    qual = "varying out" if old else "out"
                    w.emit(f"{loc}{qual} {s.glsl_type} {s.glsl};  // {s.written_as}")

    # ---- main()
    def source(self, s: Slot, index: str) -> str:
        """GLSL of input slot `s` for vertex `index` (None: a per-primitive input)."""
        if s.kind == "gl_in":
            if self.w.target.geometry_ext:
                return f"{s.glsl}In[{index}]"          # GL_EXT_geometry_shader4: gl_PositionIn[i]
            return f"gl_in[{index}].{s.glsl}"
        if s.kind == "stage_in":
            return f"{s.glsl}[{index}]"
        return s.glsl

    def read(self, s: Slot, index: str) -> str:
        return convert_in(self.w, self.source(s, index), s.glsl_type, s.type)

    def write_main(self, init_globals):
        w = self.w
        entry = self.prog.entry
        self.begin_main(init_globals)
        args = []
        for p in entry.params:
            if p.kind == "uniform":
                continue
            name = w.local_name(p)
            ins = [s for s in self.inputs if s.sym is p]
            if p.direction == "in" and ins and not ins[0].per_vertex and ins[0].kind != "tesslevel":
                args.append(self.read(ins[0], "0"))
                continue
            w.emit(f"{w.decl(p.type, name, p)};")
            for s in ins:
                if s.per_vertex:
                    w.emit(f"for (int i = 0; i < {self.n}; ++i)")
                    w.indent += 1
                    w.emit(f"{name}[i] = {self.read(s, 'i')};")
                    w.indent -= 1
                elif s.kind == "tesslevel":
                    for k in range(min(p.type.size or 0, 4) if isinstance(p.type, Array) else 1):
                        w.emit(f"{name}[{k}] = {s.glsl}[{k}];")
                else:
                    w.emit(f"{name} = {self.read(s, '0')};")
            args.append(name)
        w.emit(f"{entry.glsl}({', '.join(args)});")
        for s in self.outputs:
            if s.sym is None:
                continue                        # emitVertex() writes these
            if s.kind == "tesslevel":
                for k in range(s.count):
                    w.emit(f"{s.glsl}[{k}] = {w.local_name(s.sym)}[{k}];")
            elif self.stage == "tess_control" and s.kind == "stage_out":
                w.emit(f"{s.glsl}[gl_InvocationID] = {self.write_value(s)};")
            else:
                w.emit(f"{s.glsl} = {self.write_value(s)};")
        w.indent -= 1
        w.emit("}")

    # ---- reflection
    def reflection(self) -> dict:
        r = super().reflection()
        info = self.info
        from ..sema.stages import INPUT_PRIMITIVES, OUTPUT_PRIMITIVES
        if self.stage == "geometry":
            r["geometry"] = {"input": INPUT_PRIMITIVES[info.input_primitive][0],
                             "output": OUTPUT_PRIMITIVES[info.output_primitive],
                             "max_vertices": info.max_vertices, "vertices_in": self.n}
        else:
            r["tessellation"] = {"patch_vertices": info.patch, "domain": info.domain,
                                 "spacing": info.spacing if self.stage == "tess_eval" else None,
                                 "order": info.order if self.stage == "tess_eval" else None,
                                 "point_mode": info.point_mode}
        return r


def convert_in(w, src: str, glsl_type: str, t: Numeric) -> str:
    """A GLSL input of `glsl_type` read as Cg type `t` (vec4 varyings truncated or padded)."""
    n = {"vec4": 4, "vec3": 3, "vec2": 2}.get(glsl_type, 1)
    gt = w.type_name(t, False)
    if t.size < n:
        src = f"{src}.{'xyzw'[:t.size]}"
    elif t.size > n:
        pad = ["0.0", "0.0", "0.0", "1.0"][n:t.size]
        src = f"{glsl_vec(t.size)}({src}, {', '.join(pad)})"
    want_int = not t.is_float
    if (glsl_type == "int") != want_int or want_int and t.base != "int":
        src = f"{gt}({src})"
    return src


def widen(w, value: str, t: Numeric, glsl_type: str) -> str:
    """A Cg value of type `t` stored into a GLSL output of `glsl_type` (vec4 padding 0, 0, 1)."""
    if not t.is_float:
        value = f"{w.type_name(t.with_base('float'), False)}({value})"
    want = {"vec4": 4, "vec3": 3, "vec2": 2}.get(glsl_type, 1)
    have = t.size
    if have == want:
        return value
    if have > want:
        return f"{value}.{'xyzw'[:want]}" if want > 1 else f"{value}.x"
    pad = ["0.0", "0.0", "0.0", "1.0"][have:want]
    return f"{glsl_type}({value}, {', '.join(pad)})"


def write_emit(w, e, op, span):
    """emitVertex(...) -> the outputs, then EmitVertex(); restartStrip() -> EndPrimitive() (lower/ops.py)."""
    if not isinstance(op, Emit):
        w.emit("EndPrimitive();", span)
        return
    iface = w.iface
    first = True
    for canon, arg in zip(op.semantics, e.args):
        s = iface.emitted[canon]
        w.emit(f"{s.glsl} = {widen(w, w.expr(arg, PREC['=']), arg.ty, s.glsl_type)};", span if first else None)
        first = False
    w.emit("EmitVertex();", span if first else None)
