"""Typed Cg program -> GLSL text for one target.

The writer prints what sema decided: types are read from `.ty`, implicit
conversions are `ast.Convert` nodes, overloads are resolved. What it owns is
GLSL spelling: names (names.py), per-target facts (targets.py), built-in
templates (tables/intrinsics.py), helper functions (helpers.py), the entry
point's interface (interface.py) and minimal parentheses from one
precedence table (printer.py). It also records which Cg span produced each output line,
so glslangValidator's messages can point back at the user's source.
"""
from __future__ import annotations

from ..sema.check import FuncSym, VarSym
from ..sema import types as T
from ..sema.types import Array, Numeric, Sampler, StructType
from ..source import Span
from ..syntax import ast
from .expressions import ExpressionWriter
from .flatten import ArrayFlattening, flat_type
from .matrices import MatrixLowering
from .helpers import glsl_vec, helper_source
from .interface import Interface
from .stages import StageInterface
from .names import Namer
from ..tables.charset import ascii_text
from .printer import SAMPLER_FEATURES, Output, Printer, Unsupported, comment_lines
from .statements import StatementWriter
from .targets import PRECISION
from .textures import TextureWriter

__all__ = ["Output", "Unsupported", "Writer"]


class Writer(StatementWriter, ExpressionWriter, ArrayFlattening, MatrixLowering, TextureWriter, Printer):
    """Types, names and top-level declarations; the parts are mixed in."""
    # ---- types
    def type_name(self, t, precision=True) -> str:
        if t.__class__ is Numeric and (t.cols == 0 or t.rows == t.cols):
            # a scalar, vector or square matrix: its name depends on the target only (kept by id: the
            # entry holds the type, so no other takes its id; no hash of the type a lookup)
            names = self.numeric_names if precision else self.numeric_names_plain
            hit = names.get(id(t))
            if hit is not None and hit[0] is t:
                return hit[1]
            name = self._type_name(t, precision)
            names[id(t)] = (t, name)
            return name
        return self._type_name(t, precision)

    def _type_name(self, t, precision) -> str:
        if isinstance(t, Numeric):
            if t.is_matrix:
                if t.rows == t.cols:
                    name = f"mat{t.rows}"
                elif self.lowers(t):
                    return self.matrix_struct(t)      # rows of vectors (matrices.py)
                else:
                    self.require("non_square_matrices", None, f"non-square matrix {t.cg()}")
                    name = f"mat{t.rows}x{t.cols}"
                if t.base not in T.FLOAT_BASES:
                    name = name  # GLSL matrices are float; int matrices become float ones
            else:
                kind = "float" if t.is_float else ("bool" if t.is_bool else ("uint" if t.base == "uint" else "int"))
                if kind == "uint" and not self.target.integer_ops:
                    kind = "int"
                name = glsl_vec(t.size if t.rows else 1, kind)
            if precision and self.target.precision and t.base in ("half", "fixed"):
                return f"{PRECISION[t.base]} {name}"
            return name
        if isinstance(t, Sampler):
            return self.sampler_type(t, False)
        if isinstance(t, StructType):
            return self.struct_names[t]
        if isinstance(t, Array):
            return self.type_name(t.elem, precision)
        if isinstance(t, T.Void):
            return "void"
        self.unsupported(None, f"type {t} has no GLSL equivalent")

    def sampler_type(self, t: Sampler, shadow: bool) -> str:
        kind = t.kind
        if kind == "":
            self.unsupported(None, "a generic 'sampler' needs a dimension (sampler2D, samplerCUBE...)")
        if kind == "1D" and not self.target.texture_1d:
            kind = "2D"       # emulated: a 2D texture one texel high (see texture())
        if kind in SAMPLER_FEATURES:
            self.require(SAMPLER_FEATURES[kind], None, f"sampler{kind}")
        if shadow:
            self.require("shadow_samplers", None, f"a shadow lookup on sampler{kind}")
        name = {"1D": "sampler1D", "2D": "sampler2D", "3D": "sampler3D", "CUBE": "samplerCube",
                "RECT": "sampler2DRect", "1DARRAY": "sampler1DArray", "2DARRAY": "sampler2DArray",
                "CUBEARRAY": "samplerCubeArray", "BUF": "samplerBuffer"}[kind]
        if shadow:
            name += "Shadow"
        if self.target.precision:
            self.precision_samplers.add(name)
        return name

    def dims(self, t) -> str:
        if not isinstance(t, Array):
            return ""
        out = ""
        if self.flattens(t):
            t = flat_type(t)           # `float2 crd[4][4]` -> `vec2 crd[16]` (flatten.py)
        while isinstance(t, Array):
            out += f"[{'' if t.size is None else t.size}]"
            t = t.elem
        return out

    def decl(self, t, name: str, sym: VarSym | None = None) -> str:
        if isinstance(t, Sampler) and sym is not None:
            return f"{self.sampler_type(t, sym in self.prog.shadow_samplers)} {name}"
        if t.__class__ is not Array:
            return f"{self.type_name(t)} {name}"          # (dims() is "" for it)
        return f"{self.type_name(t)} {name}{self.dims(t)}"

    # ---- names
    def assign_names(self, interface_names: set[str]):
        prog = self.prog
        taken = set(interface_names)
        self.namer = Namer(taken)
        self.struct_names: dict[StructType, str] = {}
        self.field_names: dict[tuple, str] = {}
        for st in prog.structs:
            self.struct_names[st] = self._global_unique(st.name, taken)
            for f in st.fields:
                self.field_names[(st, f.name)] = self.namer.safe(f.name)
        for g in prog.globals:
            if g.glsl is None:
                g.glsl = self._global_unique(g.name, taken)
        # functions: GLSL overloads by parameter types, which half/float share
        sigs: dict[tuple, str] = {}
        struct_glsl = set(self.struct_names.values())       # (neither changes in the loop)
        global_glsl = {g.glsl for g in prog.globals}
        for f in prog.functions:
            base = self.namer.safe(f.name)
            if base in struct_glsl or base in global_glsl:
                base = self._global_unique(base + "_fn", taken)
            key = (base, tuple([self.type_name(p.type, False) + self.dims(p.type)
                                for p in f.params if not self.is_entry_uniform(f, p)]))
            name = base
            n = 1
            while (name,) + key[1:] in sigs:
                name = f"{base}_{n}"
                n += 1
            sigs[(name,) + key[1:]] = f.name
            taken.add(name)
            f.glsl = name

    def _global_unique(self, name: str, taken: set[str]) -> str:
        cand = self.namer.safe(name)
        base = cand
        n = 1
        while cand in taken:
            cand = f"{base}_{n}"
            n += 1
        taken.add(cand)
        return cand

    def local_name(self, sym: VarSym) -> str:
        if sym.glsl is None:
            sym.glsl = self.namer.safe(sym.name)
        return sym.glsl

    def is_entry_uniform(self, f: FuncSym, p: VarSym) -> bool:
        return f is self.prog.entry and p.kind == "uniform"

    # ---- top level
    def write(self) -> Output:
        prog = self.prog
        decl = ast.GlobalDecl
        self.block_types = {i.struct.symbol for i in prog.module.items
                            if i.__class__ is decl and i.struct is not None and i.struct.block}
        iface = Interface(self) if prog.stage in ("vertex", "fragment") else StageInterface(self)
        self.iface = iface
        iface.plan()
        self.assign_names(iface.reserved_names())
        iface.name_uniforms()

        # structs (a uniform buffer's type is its block, written with the uniforms)
        self.lines = []
        for st in prog.structs:
            if st in self.block_types and self.target.has("uniform_buffers"):
                continue
            with self.recovering():
                self.write_struct(st)
        struct_lines = self.lines

        # uniforms, attributes, varyings, outputs (before the functions, whose comments
        # would otherwise take the ones written beside uniform parameters)
        self.lines = []
        iface.write_declarations()
        interface_lines = self.lines

        # globals other than uniforms: static and const
        self.lines = []
        init_globals = []
        for g in prog.globals:
            if g.kind == "uniform" and g not in self.default_constants:
                continue
            with self.recovering():
                self.write_global(g, init_globals)
        global_lines = self.lines

        # functions, callees first
        self.lines = []
        for f in prog.functions:
            with self.recovering():
                self.write_function(f)
        function_lines = self.lines

        # main(): the entry point's interface
        self.lines = []
        iface.write_main(init_globals)
        main_lines = self.lines

        # helpers last: writing the rest is what requests them
        self.lines = []
        for name in sorted(self.helpers_needed):
            for t in sorted(self.helpers_needed[name], key=lambda t: (t.rows, t.cols, t.base)):
                try:
                    src = helper_source(name, t, self.target)
                except KeyError as e:
                    self.sink.error(None, f"{e.args[0]} (target {self.target.name})", code="unsupported")
                    continue
                for line in src.split("\n"):
                    self.emit(line)
                self.emit("")
        for key in sorted(self.raw_helpers):
            for line in self.raw_helpers[key].split("\n"):
                self.emit(line)
            self.emit("")
        helper_lines = self.lines

        self.lines = []
        self.emit(self.target.version_line())
        for ext in sorted(self.extensions):
            self.emit(ext)
        if self.target.precision and self.target.version == 100 and prog.stage == "fragment":
            # highp is optional in ES 2.0 fragment shaders
            self.emit("#ifdef GL_FRAGMENT_PRECISION_HIGH")
            for q in ("float", "int", *sorted(self.precision_samplers)):
                self.emit(f"precision highp {q};")
            self.emit("#else")
            for q in ("float", "int", *sorted(self.precision_samplers)):
                self.emit(f"precision mediump {q};")
            self.emit("#endif")
        elif self.target.precision:
            # samplers too: ES defaults them to lowp, and a lookup returns its sampler's precision, so
            # a float texture (a float framebuffer pass) would be read at 8-10 bits where Cg reads floats
            for q in ("float", "int", *sorted(self.precision_samplers)):
                self.emit(f"precision highp {q};")
        self.emit("")
        self.emit(f"// Translated from Cg by cg2glsl: {prog.stage} program '{prog.entry.name}'")
        self.emit("")
        if self.header_comments:
            for text in self.header_comments:
                for line in comment_lines(text, self.target.has("utf8_comments")):
                    self.emit(line)
            self.emit("")
        if self.parameters:
            # RetroArch reads these from the GLSL too; GLSL compilers ignore a #pragma they do not know
            for p in self.parameters:
                self.emit(f"#pragma {ascii_text(p.text)}")
            self.emit("")
        header = self.lines

        sections = [header, self.matrix_struct_lines(), struct_lines, interface_lines, global_lines, helper_lines, function_lines, main_lines]
        all_lines: list[tuple[str, Span | None]] = []
        for sec in sections:
            if not sec:
                continue
            all_lines.extend(sec)
            if all_lines and all_lines[-1][0] != "":
                all_lines.append(("", None))
        while all_lines and all_lines[-1][0] == "":
            all_lines.pop()
        text = "\n".join(l for l, _ in all_lines) + "\n"
        spans = [s for _, s in all_lines]
        if self.sink.has_errors:
            raise Unsupported()       # every one is reported; nothing is written
        reflection = iface.reflection()
        reflection["parameters"] = [p.as_json() for p in self.parameters]
        return Output(text, spans, reflection, dict(self.namer.renamed))

    def write_struct(self, st: StructType):
        defs = self.struct_defs
        if defs is None:        # the first definition of each struct, by the type's id (one scan of the items)
            defs = self.struct_defs = {}
            kinds = (ast.TypeRef, ast.GlobalDecl)
            for i in self.prog.module.items:
                if i.__class__ in kinds and i.struct is not None and i.struct.symbol is not None:
                    defs.setdefault(id(i.struct.symbol), i.struct)
        sd = defs.get(id(st))
        if sd is not None:
            self.comments_before(sd.span.start)
        self.emit(f"struct {self.struct_names[st]}", sd.span if sd else None)
        self.emit("{")
        self.indent += 1
        for i, f in enumerate(st.fields):
            if sd is not None and i < len(sd.fields):
                self.comments_before(sd.fields[i].span.end)
            self.emit(f"{self.decl(f.type, self.field_names[(st, f.name)])};"
                      + (f"  // : {f.semantic}" if f.semantic else ""),
                      sd.fields[i].span if sd is not None and i < len(sd.fields) else None)
        self.indent -= 1
        self.emit("};")
        self.emit("")

    def write_global(self, g: VarSym, init_globals: list):
        d = g.decl
        self.cur_span = d.span
        self.comments_before(d.span.start)
        init = d.init
        constant = init is not None and self.is_constant(init)
        kind = g.kind
        if g in self.default_constants:      # a uniform with a default the target cannot declare
            kind = "static" if getattr(g, "written", False) else "const"
        if kind == "const" and constant and (self.target.const_global_arrays or not isinstance(g.type, Array)):
            self.emit(f"const {self.decl(g.type, g.glsl)} = {self.init_expr(init, g.type)};", d.span)
        elif init is not None and constant and not isinstance(g.type, Array) and kind != "const":
            self.emit(f"{self.decl(g.type, g.glsl)} = {self.init_expr(init, g.type)};", d.span)
        else:
            self.emit(f"{self.decl(g.type, g.glsl)};", d.span)
            if init is not None:
                init_globals.append(g)

    def is_constant(self, e) -> bool:
        if isinstance(e, ast.Literal):
            return True
        if isinstance(e, (ast.Convert,)):
            return self.is_constant(e.operand)
        if isinstance(e, (ast.Construct, ast.InitList)):
            return all(self.is_constant(a) for a in (e.args if isinstance(e, ast.Construct) else e.items))
        if isinstance(e, ast.Unary) and e.op in ("-", "+", "!"):
            return self.is_constant(e.operand)
        if isinstance(e, ast.Binary):
            return self.is_constant(e.left) and self.is_constant(e.right)
        if isinstance(e, ast.Name):
            s = e.symbol
            return isinstance(s, VarSym) and s.kind == "const" and s.decl is not None and \
                s.decl.init is not None and self.is_constant(s.decl.init)
        return False

    def write_function(self, f: FuncSym):
        fn = f.decl
        self.comments_before(fn.span.start)
        params = []
        for p in f.params:
            self.cur_span = p.span
            if self.is_entry_uniform(f, p):
                continue
            q = "" if p.direction == "in" else p.direction + " "
            params.append(q + self.decl(p.type, self.local_name(p), p))
        ret = self.type_name(f.ret) if not isinstance(f.ret, Array) else None
        if ret is None:
            self.unsupported(fn.name_span, "a function returning an array")
        if isinstance(f.ret, StructType) and self.elementwise(f.ret):
            self.require("array_assignment", fn.name_span, "a function returning a struct that holds an array")
        head = f"{ret} {f.glsl}("
        kept = [p for p in f.params if not self.is_entry_uniform(f, p)]
        notes = [self.trailing_comment(p.span.start) for p in kept]
        if any(notes):
            # parameters commented in the source: one a line, each with its comment
            pad = " " * len(head)
            for k, (text, note) in enumerate(zip(params, notes)):
                end = ")" if k == len(params) - 1 else ","
                self.emit((head if k == 0 else pad) + text + end + note, fn.name_span if k == 0 else None)
        else:
            self.emit(f"{head}{', '.join(params)})", fn.name_span)
        # a path that ends without `return` returns zeros (lower/ops.ZeroReturn)
        zero = self.plan.tails.get(f)
        tail = [f"return {self.zero_value(zero.type)};"] if zero is not None else []
        self.write_block(fn.body, extra_last=tail)
        self.emit("")

    def zero_value(self, t) -> str:
        if self.lowers(t):
            return self.matrix_zero(t)
        if isinstance(t, Numeric):
            if t.is_bool:
                return "false" if t.is_scalar else f"{self.type_name(t, False)}(false)"
            z = "0.0" if t.is_float or t.is_matrix else "0"
            return z if t.is_scalar else f"{self.type_name(t, False)}({z})"
        if isinstance(t, StructType):
            return f"{self.struct_names[t]}({', '.join(self.zero_value(f.type) for f in t.fields)})"
        if isinstance(t, Array):
            return f"{self.type_name(t.elem, False)}[{t.size}]({', '.join([self.zero_value(t.elem)] * (t.size or 0))})"
        self.unsupported(None, f"a function returning {t} that may end without a return")

