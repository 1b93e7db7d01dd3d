"""Typed Cg program -> GLSL text for one target.

The writer prints what sema decided: types are read from `.ty`, implicit
conversions are `ast.Convert` nodes, overloads are resolved. What it owns is
GLSL spelling: names (names.py), per-target facts (targets.py), built-in
templates (tables/intrinsics.py), helper functions (helpers.py), the entry
point's interface (interface.py) and minimal parentheses from one
precedence table. It also records which Cg span produced each output line,
so glslangValidator's messages can point back at the user's source.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..diagnostics import Sink
from ..sema.check import FuncSym, Program, VarSym
from ..sema import types as T
from ..sema.types import Array, Numeric, Sampler, StructType
from ..source import Span
from ..syntax import ast
from ..tables import intrinsics as itab
from .helpers import glsl_vec, helper_source
from .names import Namer
from .targets import PRECISION, Target


class Unsupported(Exception):
    """The target cannot express a construct; already reported."""


@dataclass
class Output:
    text: str
    line_spans: list[Span | None]
    reflection: dict
    renamed: dict = field(default_factory=dict)


# GLSL (= C) operator precedence, higher binds tighter.
PREC = {
    ",": 1, "=": 2, "?:": 3, "||": 4, "^^": 5, "&&": 6, "|": 7, "^": 8, "&": 9,
    "==": 10, "!=": 10, "<": 11, ">": 11, "<=": 11, ">=": 11, "<<": 12, ">>": 12,
    "+": 13, "-": 13, "*": 14, "/": 14, "%": 14, "unary": 15, "postfix": 16, "primary": 17,
}
COMPARE_FUNCS = {"<": "lessThan", ">": "greaterThan", "<=": "lessThanEqual", ">=": "greaterThanEqual",
                 "==": "equal", "!=": "notEqual"}


def _fmt_float(v: float) -> str:
    if v != v:
        return "(0.0 / 0.0)"
    if v in (float("inf"), float("-inf")):
        return "(1.0 / 0.0)" if v > 0 else "(-1.0 / 0.0)"
    r = repr(float(v))
    if "e" in r or "E" in r:
        mant, exp = r.split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}e{exp}"
    return r


class Writer:
    def __init__(self, prog: Program, target: Target, sink: Sink, comments: list | None = None,
                 header_comments: list | None = None, line_map=None):
        self.prog = prog
        self.target = target
        self.sink = sink
        self.helpers_needed: dict[str, set] = {}
        self.extensions: set[str] = set()
        self.precision_samplers: set[str] = set()
        self.lines: list[tuple[str, Span | None]] = []
        self.indent = 0
        header = list(header_comments or [])
        self.header_comments = header
        # the header block is printed once, at the top: drop it from the positioned comments
        remaining = list(header)
        kept = []
        for c in sorted(comments or [], key=lambda c: c[0]):
            if remaining and c[1] == remaining[0]:
                remaining.pop(0)
                continue
            kept.append(c)
        self.comments = kept
        self.line_map = line_map
        self.comment_done = [False] * len(self.comments)
        self.namer = Namer()
        self.cur_span: Span | None = None     # the construct being written, for errors without a span
        self.raw_helpers: dict[str, str] = {}  # helpers written out whole (ES 1D lookups, texCUBEproj)

    # ---- output helpers
    def emit(self, text: str, span: Span | None = None):
        line = "    " * self.indent + text if text else ""
        if span is not None and text and self.comments:
            line += self.trailing_comment(span.start)
        self.lines.append((line, span))

    def line_start(self, offset: int) -> int:
        lm = self.line_map
        return lm.line_start(lm.line_of(offset)) if lm is not None else -1

    def trailing_comment(self, offset: int) -> str:
        """`  // ...` for a one-line comment that followed this statement's code in the source."""
        start = self.line_start(offset)
        for i, c in enumerate(self.comments):
            if c[0] > start:
                break
            if c[0] == start and len(c) > 2 and c[2] and not self.comment_done[i] and "\n" not in c[1]:
                self.comment_done[i] = True
                return "  " + _comment_lines(c[1])[0]
        return ""

    def unsupported(self, span, message):
        self.sink.error(span or self.cur_span, f"{message} (target {self.target.name})", code="unsupported")
        raise Unsupported()

    # ---- comments carried over from the Cg source
    def comments_before(self, offset: int, lo: int = -1):
        own_line = self.line_start(offset)
        for i, c in enumerate(self.comments):
            pos, text = c[0], c[1]
            if pos > offset:
                break
            if pos == own_line and len(c) > 2 and c[2] and "\n" not in text:
                continue              # it trails the code about to be written on this line
            if pos > lo and not self.comment_done[i]:
                self.comment_done[i] = True
                for line in _comment_lines(text):
                    self.emit(line)

    # ---- types
    def type_name(self, t, precision=True) -> str:
        if isinstance(t, Numeric):
            if t.is_matrix:
                if t.rows == t.cols:
                    name = f"mat{t.rows}"
                else:
                    if not self.target.non_square_matrices:
                        self.unsupported(None, f"non-square matrix {t.cg()} needs GLSL 1.20 or later")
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
        if kind == "RECT" and not self.target.texture_rect:
            self.unsupported(None, "samplerRECT: OpenGL ES has no rectangle textures")
        if kind in ("1DARRAY", "2DARRAY", "CUBEARRAY", "BUF") and not self.target.modern_texture:
            self.unsupported(None, f"sampler{kind}: texture arrays and buffers need GLSL 1.30 / ES 3.00")
        if kind == "CUBEARRAY" and (self.target.es or self.target.version < 400):
            self.unsupported(None, "samplerCUBEARRAY needs GLSL 4.00")
        if kind == "3D" and not self.target.texture_3d:
            self.unsupported(None, "sampler3D: OpenGL ES 2.0 has no 3D textures (OES_texture_3D is not core)")
        if shadow and not self.target.shadow_samplers:
            self.unsupported(None, f"a shadow lookup on sampler{kind}: OpenGL ES 2.0 has no shadow samplers")
        if kind == "RECT" and "texture_rect" in self.target.extensions:
            self.extensions.add(self.target.extensions["texture_rect"])
        name = {"1D": "sampler1D", "2D": "sampler2D", "3D": "sampler3D", "CUBE": "samplerCube",
                "RECT": "sampler2DRect", "1DARRAY": "sampler1DArray", "2DARRAY": "sampler2DArray",
                "CUBEARRAY": "samplerCubeArray", "BUF": "samplerBuffer"}[kind]
        if shadow:
            name += "Shadow"
        if self.target.precision and name not in ("sampler2D", "samplerCube"):
            self.precision_samplers.add(name)
        return name

    def dims(self, t) -> str:
        out = ""
        while isinstance(t, Array):
            out += f"[{'' if t.size is None else t.size}]"
            t = t.elem
        return out

    def decl(self, t, name: str, sym: VarSym | None = None) -> str:
        if isinstance(t, Sampler) and sym is not None:
            return f"{self.sampler_type(t, sym in self.prog.shadow_samplers)} {name}"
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
        for f in prog.functions:
            base = self.namer.safe(f.name)
            if base in self.struct_names.values() or any(g.glsl == base for g in prog.globals):
                base = self._global_unique(base + "_fn", taken)
            key = (base, tuple(self.type_name(p.type, False) + self.dims(p.type)
                               for p in f.params if not self.is_entry_uniform(f, p)))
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
        from .interface import Interface
        prog = self.prog
        iface = Interface(self)
        iface.plan()
        self.assign_names(iface.reserved_names())
        iface.name_uniforms()

        # structs
        self.lines = []
        for st in prog.structs:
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
            if g.kind == "uniform":
                continue
            self.write_global(g, init_globals)
        global_lines = self.lines

        # functions, callees first
        self.lines = []
        for f in prog.functions:
            self.write_function(f)
        function_lines = self.lines

        # main(): the entry point's interface
        self.lines = []
        iface.write_main(init_globals)
        main_lines = self.lines

        # helpers last: writing the rest is what requests them
        self.lines = []
        for name in sorted(self.helpers_needed):
            for t in sorted(self.helpers_needed[name], key=lambda t: (t.rows, t.cols)):
                try:
                    src = helper_source(name, t, self.target)
                except KeyError as e:
                    self.sink.error(None, f"{e.args[0]} (target {self.target.name})", code="unsupported")
                    raise Unsupported()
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
            self.emit("precision highp float;")
            self.emit("precision highp int;")
            self.emit("#else")
            self.emit("precision mediump float;")
            self.emit("precision mediump int;")
            self.emit("#endif")
        elif self.target.precision:
            self.emit("precision highp float;")
            self.emit("precision highp int;")
            for s in sorted(self.precision_samplers):
                self.emit(f"precision highp {s};")
        self.emit("")
        self.emit(f"// Translated from Cg by cg2glsl: {prog.stage} program '{prog.entry.name}'")
        self.emit("")
        if self.header_comments:
            for text in self.header_comments:
                for line in _comment_lines(text):
                    self.emit(line)
            self.emit("")
        header = self.lines

        sections = [header, struct_lines, interface_lines, global_lines, helper_lines, function_lines, main_lines]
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
        return Output(text, spans, iface.reflection(), dict(self.namer.renamed))

    def write_struct(self, st: StructType):
        sd = next((i.struct for i in self.prog.module.items
                   if isinstance(i, (ast.TypeRef, ast.GlobalDecl)) and i.struct is not None and i.struct.symbol is st),
                  None)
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
        if g.kind == "const" and constant and (self.target.const_global_arrays or not isinstance(g.type, Array)):
            self.emit(f"const {self.decl(g.type, g.glsl)} = {self.init_expr(init, g.type)};", d.span)
        elif init is not None and constant and not isinstance(g.type, Array) and g.kind != "const":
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
        # Cg lets a function end without `return` (the value is undefined); GLSL
        # compilers reject or warn, so such a path returns zeros
        tail = [f"return {self.zero_value(f.ret)};"] if f.falls_off else []
        self.write_block(fn.body, extra_last=tail)
        self.emit("")

    def zero_value(self, t) -> str:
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

    # ---- statements
    def write_block(self, b: ast.Block, extra_first: list | None = None, extra_last: list | None = None):
        self.emit("{", b.span and Span(b.span.start, b.span.start + 1))
        self.indent += 1
        for line in extra_first or []:
            self.emit(line)
        for s in b.body:
            self.write_stmt(s)
        self.comments_before(b.span.end)
        for line in extra_last or []:
            self.emit(line)
        self.indent -= 1
        self.emit("}")

    def write_body(self, s):
        """A statement used as a body (if/for/while): always braced."""
        if isinstance(s, ast.Block):
            self.write_block(s)
        else:
            self.emit("{")
            self.indent += 1
            if s is not None:
                self.write_stmt(s)
            self.indent -= 1
            self.emit("}")

    def write_stmt(self, s):
        if s is None:
            return
        self.cur_span = s.span
        self.comments_before(s.span.start)
        if isinstance(s, ast.Block):
            self.write_block(s)
        elif isinstance(s, ast.DeclStmt):
            if s.struct is not None and s.struct.symbol is not None and s.struct.symbol not in self.struct_names:
                self.unsupported(s.span, "a struct declared inside a function")
            for d in s.decls:
                self.write_local(d)
        elif isinstance(s, ast.ExprStmt):
            self.write_expr_stmt(s.expr, s.span)
        elif isinstance(s, ast.If):
            self.emit(f"if ({self.expr(s.cond)})", s.span)
            self.write_body(s.then)
            other = s.other
            while isinstance(other, ast.If):      # `else if` chains stay flat
                self.comments_before(other.span.start)
                self.emit(f"else if ({self.expr(other.cond)})", other.span)
                self.write_body(other.then)
                other = other.other
            if other is not None:
                self.emit("else")
                self.write_body(other)
        elif isinstance(s, ast.For):
            init = self.for_init(s.init)
            cond = self.expr(s.cond) if s.cond is not None else ""
            step = self.expr(s.step) if s.step is not None else ""
            self.emit(f"for ({init}; {cond}; {step})", s.span)
            self.write_body(s.body)
        elif isinstance(s, ast.While):
            self.emit(f"while ({self.expr(s.cond)})", s.span)
            self.write_body(s.body)
        elif isinstance(s, ast.DoWhile):
            self.emit("do", s.span)
            self.write_body(s.body)
            self.emit(f"while ({self.expr(s.cond)});")
        elif isinstance(s, ast.Jump):
            self.emit(f"{s.kind};", s.span)
        elif isinstance(s, ast.Return):
            if s.value is None:
                self.emit("return;", s.span)
            else:
                self.emit(f"return {self.expr(s.value)};", s.span)
        elif isinstance(s, ast.Empty):
            pass

    def for_init(self, init) -> str:
        if init is None:
            return ""
        if isinstance(init, ast.ExprStmt):
            return self.expr(init.expr)
        if isinstance(init, ast.DeclStmt):
            parts = []
            for i, d in enumerate(init.decls):
                sym = d.symbol
                name = self.local_name(sym)
                text = name + self.dims(sym.type)
                if d.init is not None:
                    text += f" = {self.init_expr(d.init, sym.type)}"
                parts.append(text)
            return f"{self.type_name(init.decls[0].symbol.type)} " + ", ".join(parts)
        return ""

    def write_local(self, d: ast.VarDecl):
        sym = d.symbol
        name = self.local_name(sym)
        t = sym.type
        const = "const " if sym.is_const and d.init is not None and self.is_constant(d.init) and \
            (self.target.array_constructors or not isinstance(t, Array)) else ""
        if d.init is None:
            self.emit(f"{self.decl(t, name, sym)};", d.span)
        elif isinstance(t, Array) and not self.target.array_constructors:
            self.emit(f"{self.decl(t, name)};", d.span)
            for line in self.array_assignments(name, d.init, t):
                self.emit(line)
        else:
            self.emit(f"{const}{self.decl(t, name, sym)} = {self.init_expr(d.init, t)};", d.span)

    def array_assignments(self, name: str, init, t: Array) -> list[str]:
        out = []
        items = init.items if isinstance(init, ast.InitList) else None
        if items is None:
            return [f"{name} = {self.expr(init)};"]
        for i, item in enumerate(items):
            if isinstance(t.elem, Array):
                out += self.array_assignments(f"{name}[{i}]", item, t.elem)
            else:
                out.append(f"{name}[{i}] = {self.init_expr(item, t.elem)};")
        return out

    def init_expr(self, e, t) -> str:
        if isinstance(e, ast.InitList):
            if isinstance(t, Array):
                if not self.target.array_constructors:
                    self.unsupported(e.span, "an array initializer needs GLSL 1.20 or later")
                inner = ", ".join(self.init_expr(i, t.elem) for i in e.items)
                return f"{self.type_name(t.elem, False)}{self.dims(t.elem)}[{len(e.items)}]({inner})"
            if isinstance(t, StructType):
                inner = ", ".join(self.init_expr(i, f.type) for i, f in zip(e.items, t.fields))
                return f"{self.struct_names[t]}({inner})"
        return self.expr(e, PREC["="])

    def write_expr_stmt(self, e, span):
        # Statement-only built-ins: clip() becomes a conditional discard.
        if isinstance(e, ast.Call) and isinstance(e.target, itab.Intrinsic) and e.target.name == "clip":
            x = e.args[0]
            t = x.ty
            if t.is_scalar:
                cond = f"{self.expr(x, PREC['<'] + 1)} < 0.0"
            else:
                cond = f"any(lessThan({self.expr(x)}, {self.type_name(t, False)}(0.0)))"
            self.emit(f"if ({cond})", span)
            self.emit("{")
            self.indent += 1
            self.emit("discard;")
            self.indent -= 1
            self.emit("}")
            return
        if isinstance(e, ast.Comma):
            for item in e.items:
                self.write_expr_stmt(item, span)
            return
        if isinstance(e, ast.Assign) and isinstance(e.target, ast.Member) and e.target.matrix_swizzle \
                and len(e.target.matrix_swizzle) > 1:
            # M._m30_m31 = v: GLSL has no matrix swizzles; one element at a time
            m = self.expr(e.target.base, PREC["postfix"])
            self.emit("{", span)
            self.indent += 1
            self.emit(f"{self.type_name(e.target.ty, False)} cg_swizzle = {self.expr(e.value, PREC['='])};")
            for k, (r, c) in enumerate(e.target.matrix_swizzle):
                self.emit(f"{m}[{r}][{c}] {e.op} cg_swizzle.{'xyzw'[k]};")
            self.indent -= 1
            self.emit("}")
            return
        self.emit(f"{self.expr(e)};", span)

    # ---- expressions
    def expr(self, e, min_prec: int = 0) -> str:
        text, prec = self.expr_p(e)
        if prec < min_prec:
            return f"({text})"
        return text

    def expr_p(self, e) -> tuple[str, int]:
        m = getattr(self, "x_" + type(e).__name__)
        return m(e)

    def x_Literal(self, e):
        t = e.ty
        if e.kind == "bool" or (isinstance(t, Numeric) and t.is_bool):
            return ("true" if e.value else "false"), PREC["primary"]
        if isinstance(t, Numeric) and t.is_float:
            text = _fmt_float(float(e.value))
            return text, PREC["primary"] if not text.startswith(("-", "(")) else PREC["unary"]
        v = int(e.value)
        if isinstance(t, Numeric) and t.base == "uint" and self.target.integer_ops:
            return f"{v}u", PREC["primary"]
        if e.kind == "int" and e.text[:2].lower() == "0x" and v >= 0:
            return e.text.rstrip("uU"), PREC["primary"]
        return str(v), PREC["primary"] if v >= 0 else PREC["unary"]

    def x_Name(self, e):
        sym = e.symbol
        return self.local_name(sym) if sym.glsl is None else sym.glsl, PREC["primary"]

    def x_Comma(self, e):
        return ", ".join(self.expr(i, PREC["="]) for i in e.items), PREC[","]

    def x_Member(self, e):
        base = e.base
        bt = base.ty
        if isinstance(bt, StructType):
            return f"{self.expr(base, PREC['postfix'])}.{self.field_names[(bt, e.name)]}", PREC["postfix"]
        if e.matrix_swizzle is not None:
            b = self.expr(base, PREC["postfix"])
            parts = [f"{b}[{r}][{c}]" for r, c in e.matrix_swizzle]
            if len(parts) == 1:
                return parts[0], PREC["postfix"]
            return f"{self.type_name(e.ty, False)}({', '.join(parts)})", PREC["primary"]
        if bt.is_scalar:
            # GLSL before 4.20 has no swizzles on scalars: smear instead
            b = self.expr(base, PREC["="])
            n = len(e.swizzle)
            return (b if n == 1 else f"{self.type_name(e.ty, False)}({b})"), PREC["primary"] if n > 1 else self.expr_p(base)[1]
        return f"{self.expr(base, PREC['postfix'])}.{e.name}", PREC["postfix"]

    def x_Index(self, e):
        return f"{self.expr(e.base, PREC['postfix'])}[{self.expr(e.index)}]", PREC["postfix"]

    def x_Convert(self, e):
        return self.conversion(e.operand, e.operand.ty, e.ty)

    def conversion(self, x, s, t) -> tuple[str, int]:
        if not (isinstance(s, Numeric) and isinstance(t, Numeric)):
            return self.expr_p(x)
        gs, gt = self.type_name(s, False), self.type_name(t, False)
        if gs == gt:
            return self.expr_p(x)
        if s.is_scalar:
            if t.is_matrix:
                col = glsl_vec(t.cols)
                v = self.expr(x, PREC["="])
                inner = self.conversion(x, s, Numeric("float"))[0] if not s.is_float else v
                return f"{gt}({', '.join([f'{col}({inner})'] * t.rows)})", PREC["primary"]
            if isinstance(x, ast.Literal) and not t.is_bool:
                lit = ast.Literal(x.span, x.kind, x.value, x.text, ty=t.scalar().with_base("float" if t.is_float else t.base))
                return f"{gt}({self.expr(lit, PREC['='])})", PREC["primary"]
            return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]
        if s.is_vector and (t.is_vector or t.is_scalar) and t.size < s.size:
            sw = "xyzw"[:t.size]
            if s.base == t.base or (s.is_float and t.is_float):
                return f"{self.expr(x, PREC['postfix'])}.{sw}", PREC["postfix"]
            return f"{gt}({self.expr(x, PREC['postfix'])}.{sw})", PREC["primary"]
        if s.is_matrix and t.is_matrix:
            if not self.target.matrix_from_matrix:
                # GLSL 1.10 cannot build a matrix from a matrix: take its rows one by one
                m = self.expr(x, PREC["postfix"])
                sw = "xyzw"[:t.cols]
                rows = [f"{m}[{i}].{sw}" if t.cols < s.cols else f"{m}[{i}]" for i in range(t.rows)]
                return f"{gt}({', '.join(rows)})", PREC["primary"]
            return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]
        return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]

    def x_Unary(self, e):
        op = e.op
        t = e.ty
        if op in ("++pre", "--pre"):
            return f"{op[:2]}{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        if op in ("++post", "--post"):
            return f"{self.expr(e.operand, PREC['postfix'])}{op[:2]}", PREC["postfix"]
        if op == "!":
            if t.is_vector:
                return f"not({self.expr(e.operand)})", PREC["primary"]
            return f"!{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        if op == "~":
            if not self.target.integer_ops:
                self.unsupported(e.span, "operator '~' needs GLSL 1.30 or later")
            return f"~{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        inner = self.expr(e.operand, PREC["unary"])
        if op == "+":
            return inner, self.expr_p(e.operand)[1]
        if inner.startswith("-"):
            inner = f"({inner})"
        return f"-{inner}", PREC["unary"]

    def x_Binary(self, e):
        op = e.op
        lt, rt, t = e.left.ty, e.right.ty, e.ty
        if op in COMPARE_FUNCS:
            if lt.is_vector or rt.is_vector:
                return f"{COMPARE_FUNCS[op]}({self.expr(e.left)}, {self.expr(e.right)})", PREC["primary"]
            p = PREC[op]
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        if op in ("||", "|", "^"):
            # keep the parentheses a reader expects around && in ||, & in | and ^
            p = PREC[op]
            mixed = {"||": ("&&",), "|": ("&", "^"), "^": ("&",)}[op]
            if not t.is_vector and not (op in ("|", "^") and t.is_bool):
                parts = []
                for side, need in ((e.left, p), (e.right, p + 1)):
                    txt, sp = self.expr_p(side)
                    if sp < need or (isinstance(side, ast.Binary) and side.op in mixed):
                        txt = f"({txt})"
                    parts.append(txt)
                if op in ("|", "^") and not self.target.integer_ops:
                    self.unsupported(e.op_span or e.span, f"operator '{op}' needs GLSL 1.30 or later")
                return f"{parts[0]} {op} {parts[1]}", p
        if op in ("&&", "||"):
            if t.is_vector:
                vt = glsl_vec(t.size)
                fn = "min" if op == "&&" else "max"
                return (f"{self.type_name(t, False)}({fn}({vt}({self.expr(e.left)}), {vt}({self.expr(e.right)})))",
                        PREC["primary"])
            p = PREC[op]
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        if op in ("&", "|", "^") and t.is_bool and not t.is_vector:
            # bool & bool: logical in effect
            lop = {"&": "&&", "|": "||", "^": "^^"}[op]
            p = PREC[lop]
            return f"{self.expr(e.left, p)} {lop} {self.expr(e.right, p + 1)}", p
        if op in ("&", "|", "^", "<<", ">>") and not self.target.integer_ops:
            self.unsupported(e.op_span or e.span, f"operator '{op}' needs GLSL 1.30 or later")
        if op == "%":
            if t.is_float:
                self.need_helper("fmod", t)
                return f"cg_fmod({self.expr(e.left)}, {self.expr(e.right)})", PREC["primary"]
            if not self.target.integer_ops:
                # GLSL 1.x has no '%': a - b * (a / b), in integers (truncating, as C's %)
                a = self.expr(e.left, PREC["*"] + 1)
                b = self.expr(e.right, PREC["*"] + 1)
                return f"{a} - {b} * ({a} / {b})", PREC["-"]
        if op == "*" and lt.is_matrix and rt.is_matrix:
            return f"matrixCompMult({self.expr(e.left)}, {self.expr(e.right)})", PREC["primary"]
        if op == "/" and t.is_int and not self.target.integer_ops:
            pass  # GLSL 1.10 int division truncates as Cg's does
        p = PREC[op]
        return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p

    def x_Assign(self, e):
        op = e.op
        if isinstance(e.target, ast.Member) and e.target.matrix_swizzle and len(e.target.matrix_swizzle) > 1:
            self.unsupported(e.span, f"assignment through matrix swizzle '.{e.target.name}' inside an expression "
                             "(write it as a statement of its own)")
        target = self.expr(e.target, PREC["unary"])
        tt = e.target.ty
        if op == "=":
            return f"{target} = {self.expr(e.value, PREC['='])}", PREC["="]
        bop = op[:-1]
        if bop == "*" and isinstance(tt, Numeric) and tt.is_matrix and e.value.ty.is_matrix:
            return f"{target} = matrixCompMult({target}, {self.expr(e.value)})", PREC["="]
        if bop == "%" and (tt.is_float or not self.target.integer_ops):
            fake = ast.Binary(e.span, "%", e.target, e.value, ty=tt)
            return f"{target} = {self.expr(fake, PREC['='])}", PREC["="]
        if bop in ("&", "|", "^", "<<", ">>") and not self.target.integer_ops:
            self.unsupported(e.span, f"operator '{op}' needs GLSL 1.30 or later")
        return f"{target} {op} {self.expr(e.value, PREC['='])}", PREC["="]

    def x_Ternary(self, e):
        ct = e.cond.ty
        if ct.is_vector:
            t = e.ty
            if self.target.mix_bvec:
                return f"mix({self.expr(e.other)}, {self.expr(e.then)}, {self.expr(e.cond)})", PREC["primary"]
            if t.is_float:
                return (f"mix({self.expr(e.other)}, {self.expr(e.then)}, {glsl_vec(ct.size)}({self.expr(e.cond)}))",
                        PREC["primary"])
            c, a, b = (self.expr(x, PREC["postfix"]) for x in (e.cond, e.then, e.other))
            parts = [f"{c}.{s} ? {a}.{s} : {b}.{s}" for s in "xyzw"[:ct.size]]
            return f"{self.type_name(t, False)}({', '.join(parts)})", PREC["primary"]
        p = PREC["?:"]
        return (f"{self.expr(e.cond, p + 1)} ? {self.expr(e.then, PREC['='])} : {self.expr(e.other, p)}", p)

    def x_Construct(self, e):
        t = e.ty
        args = ", ".join(self.expr(a, PREC["="]) for a in e.args)
        if isinstance(t, StructType):
            return f"{self.struct_names[t]}({args})", PREC["primary"]
        return f"{self.type_name(t, False)}({args})", PREC["primary"]

    def x_InitList(self, e):
        return self.init_expr(e, e.ty), PREC["primary"]

    def x_Call(self, e):
        tgt = e.target
        if isinstance(tgt, FuncSym):
            args = ", ".join(self.expr(a, PREC["="]) for a in e.args)
            return f"{tgt.glsl}({args})", PREC["primary"]
        if isinstance(tgt, tuple) and tgt[0] == "mul":
            return self.mul(e, tgt[1])
        if isinstance(tgt, tuple) and tgt[0] == "texture":
            return self.texture(e, *tgt[1:])
        if isinstance(tgt, itab.Intrinsic):
            return self.intrinsic(e, tgt)
        raise AssertionError(f"unresolved call {e.name}")

    def need_helper(self, name, t):
        self.helpers_needed.setdefault(name, set()).add(t.with_base("float") if isinstance(t, Numeric) else t)

    def intrinsic(self, e, row: itab.Intrinsic):
        if row.name in ("any", "all"):
            x = e.args[0]
            t = x.ty
            if t.is_scalar:
                if t.is_bool:
                    return self.expr_p(x)
                zero = "0.0" if t.is_float else "0"
                return f"{self.expr(x, PREC['!='] + 1)} != {zero}", PREC["!="]
            inner = self.expr(x) if t.is_bool else f"{glsl_vec(t.size, 'bool')}({self.expr(x)})"
            return f"{row.name}({inner})", PREC["primary"]
        if row.name == "clip":
            self.unsupported(e.span, "clip() is a statement; it cannot be used inside an expression")
        if row.name == "transpose" and not self.target.transpose and e.args[0].ty.rows != e.args[0].ty.cols:
            self.unsupported(e.span, "transpose of a non-square matrix needs GLSL 1.20 or later")
        template = row.emit
        if isinstance(template, dict):
            # "has:<flag>" rows win on targets with that capability (transpose on 1.20),
            # then the target family ("110" for GLSL 1.x, "*" for the rest)
            caps = [v for k, v in template.items() if k.startswith("has:") and getattr(self.target, k[4:], False)]
            template = caps[0] if caps else template.get(self.target.family, template.get("*"))
        if template is None:
            self.unsupported(e.span, row.min_version.get(self.target.family)
                             or f"{row.name}() has no GLSL {self.target.name} equivalent")
        if row.helper and "cg_" in template:
            self.need_helper(row.helper, e.args[0].ty)
        if row.name in ("ddx", "ddy", "fwidth") and "derivatives" in self.target.extensions:
            self.extensions.add(self.target.extensions["derivatives"])
        if row.name in ("ddx", "ddy", "fwidth") and self.prog.stage != "fragment":
            self.unsupported(e.span, f"{row.name}() is only available in fragment programs")
        t0 = e.args[0].ty if e.args else None
        fmt = {
            "T": self.type_name(e.ty, False) if isinstance(e.ty, Numeric) else "",
            "T0f": self.type_name(t0.with_base("float"), False) if isinstance(t0, Numeric) else "",
        }
        text = template
        for k, v in fmt.items():
            text = text.replace("{" + k + "}", v)
        text = re.sub(r"\{(\d)\}", lambda m: self.template_arg(e.args[int(m.group(1))], text, m), text)
        return text, PREC["primary"]

    def template_arg(self, arg, template, m):
        """An argument at a call position of a template needs no parentheses; elsewhere it might."""
        before = template[:m.start()].rstrip()
        after = template[m.end():].lstrip()
        in_call = before.endswith(("(", ",")) and after.startswith((")", ","))
        return self.expr(arg, PREC["="] if in_call else PREC["postfix"])

    def mul(self, e, form):
        # The forms are a table (intrinsics.MUL_FORMS): GLSL sees the transpose of every
        # Cg matrix (its columns are Cg's rows), so each Cg product swaps its operands.
        template = itab.MUL_FORMS[form]
        if template.startswith("dot"):
            text = re.sub(r"\{(\d)\}", lambda m: self.template_arg(e.args[int(m.group(1))], template, m), template)
            return text, PREC["primary"]
        # `{1} * {0}`: the left operand binds as * does, the right one tighter
        first, second = (int(x) for x in re.findall(r"\{(\d)\}", template))
        return (f"{self.expr(e.args[first], PREC['*'])} * {self.expr(e.args[second], PREC['*'] + 1)}",
                PREC["*"])

    def texture(self, e, kind, form, shadow, n):
        tg = self.target
        s = self.expr(e.args[0], PREC["="])
        c = e.args[1] if len(e.args) > 1 else None
        dims = itab.TEXTURE_DIMS[kind]
        if kind == "1D" and not tg.texture_1d:
            return self.texture_1d_as_2d(e, form, shadow)
        if kind == "CUBE" and form == "proj":
            return self.texture_cube_proj(e)
        root = e.args[0]
        if form == "proj" and isinstance(root, ast.Name) and root.symbol in self.prog.shadow_samplers:
            shadow = shadow or (kind in ("1D", "2D", "RECT") and n == dims + 2)
        if kind == "RECT" and not tg.texture_rect:
            self.unsupported(e.span, f"{e.name}(): OpenGL ES has no rectangle textures")
        if kind in ("1DARRAY", "2DARRAY") and not tg.modern_texture:
            self.unsupported(e.span, f"{e.name}(): texture arrays need GLSL 1.30 or later")
        stage_frag = self.prog.stage == "fragment"
        coord = self.expr(c, PREC["="]) if c is not None else ""
        cpost = self.expr(c, PREC["postfix"]) if c is not None else ""
        if form in ("size", "fetch") and not tg.modern_texture:
            self.unsupported(e.span, f"{e.name}() needs GLSL 1.30 or later")
        if form == "size":
            lod = self.expr(e.args[1], PREC["="]) if len(e.args) > 1 else "0"
            size = f"textureSize({s})" if kind == "RECT" else f"textureSize({s}, {lod})"
            if kind == "CUBE":
                return f"ivec3({size}, 0)", PREC["primary"]
            pad = {1: f"ivec3({size}, 0, 0)", 2: f"ivec3({size}, 0)", 3: size}[dims if kind != "CUBE" else 2]
            return pad, PREC["primary"]
        if form == "fetch":
            n_c = {1: "x", 2: "xy", 3: "xyz"}[dims]
            if kind == "RECT":
                return f"texelFetch({s}, {cpost}.{n_c})", PREC["primary"]
            lod = f"{cpost}.w" if c.ty.size == 4 else "0"
            return f"texelFetch({s}, {cpost}.{n_c}, {lod})", PREC["primary"]
        if tg.modern_texture:
            if form == "plain":
                text = f"texture({s}, {coord})"
            elif form == "grad":
                dx, dy = (self.expr(x, PREC["="]) for x in e.args[2:4])
                text = f"textureGrad({s}, {coord}, {dx}, {dy})"
            elif form == "proj":
                text = f"textureProj({s}, {coord})"
            elif form in ("lod", "bias"):
                coords, last = self.split_coord(c, dims)
                fn = "textureLod" if form == "lod" else "texture"
                text = f"{fn}({s}, {coords}, {last})"
            if shadow:
                text = f"vec4({text})"
            return text, PREC["primary"]
        # GLSL 1.10/1.20: one function name per sampler kind
        base = (itab.LEGACY_SHADOW if shadow else itab.LEGACY_TEXTURE).get(kind)
        if base is None:
            self.unsupported(e.span, f"{e.name}() has no GLSL {tg.name} equivalent")
        if form == "plain":
            return f"{base}({s}, {coord})", PREC["primary"]
        if form == "grad":
            self.require_extension("texture_grad", e)
            dx, dy = (self.expr(x, PREC["="]) for x in e.args[2:4])
            return f"{base}Grad{tg.grad_suffix}({s}, {coord}, {dx}, {dy})", PREC["primary"]
        if form == "proj":
            return f"{base}Proj({s}, {coord})", PREC["primary"]
        if form in ("lod", "bias"):
            suffix = ""
            if form == "lod" and stage_frag:
                self.require_extension("texture_lod_fragment", e)
                suffix = tg.frag_lod_suffix
            coords, last = self.split_coord(c, dims)
            return f"{base}{'Lod' + suffix if form == 'lod' else ''}({s}, {coords}, {last})", PREC["primary"]
        raise AssertionError(form)

    def split_coord(self, c, dims) -> tuple[str, str]:
        """(the first `dims` components, the w component) of a float4 texture coordinate.

        `tex2Dlod(s, float4(uv, 0, lod))` is the idiom: take its pieces rather
        than swizzling the constructor twice."""
        if isinstance(c, ast.Construct) and isinstance(c.ty, Numeric):
            pieces, at = [], 0
            for a in c.args:
                pieces.append((at, a.ty.components, a))
                at += a.ty.components
            head = [a for start, n, a in pieces if start + n <= dims]
            if sum(a.ty.components for a in head) == dims and pieces[-1][0] == 3 and pieces[-1][1] == 1:
                if len(head) == 1:
                    coords = self.expr(head[0], PREC["="])
                else:
                    coords = f"{glsl_vec(dims)}({', '.join(self.expr(a, PREC['=']) for a in head)})"
                return coords, self.expr(pieces[-1][2], PREC["="])
        cpost = self.expr(c, PREC["postfix"])
        return f"{cpost}.{'xyzw'[:dims]}", f"{cpost}.w"

    def texture_1d_as_2d(self, e, form, shadow):
        """OpenGL ES has no 1D textures: the sampler is a 2D texture one texel high.

        Each form is a small helper function, so the coordinate expression is
        evaluated once however many of its components the lookup needs."""
        if not getattr(self, "_warned_1d", False):
            self._warned_1d = True
            self.sink.warning(e.span, f"{e.name}(): OpenGL ES has no 1D textures; the sampler becomes a "
                              "sampler2D that the application fills with a texture one texel high",
                              code="emulated")
        if shadow or form not in ("plain", "proj", "lod", "bias", "grad"):
            self.unsupported(e.span, f"{e.name}() on a 1D texture has no OpenGL ES equivalent")
        c = e.args[1]
        n = c.ty.size
        ct = glsl_vec(n)
        s = self.expr(e.args[0], PREC["="])
        if form == "plain":       # the coordinate is used once: no helper needed
            fn = "texture" if self.target.modern_texture else "texture2D"
            return f"{fn}({s}, vec2({self.expr(c, PREC['='])}, 0.5))", PREC["primary"]
        if form == "grad":
            if self.target.modern_texture:
                fn = "textureGrad"
            else:
                self.require_extension("texture_grad", e)
                fn = f"texture2DGrad{self.target.grad_suffix}"
            x, dx, dy = (self.expr(a, PREC["="]) for a in e.args[1:4])
            return f"{fn}({s}, vec2({x}, 0.5), vec2({dx}, 0.0), vec2({dy}, 0.0))", PREC["primary"]
        tex = "texture" if self.target.modern_texture else "texture2D"
        lod = "textureLod" if self.target.modern_texture else "texture2DLod" + (
            self.target.frag_lod_suffix if self.prog.stage == "fragment" else "")
        if form == "lod" and not self.target.modern_texture and self.prog.stage == "fragment":
            self.require_extension("texture_lod_fragment", e)
        sources = {
            "proj": f"vec4 cg_tex1Dproj(sampler2D s, {ct} c)\n{{\n"
                    f"    return {tex}(s, vec2(c.x / c.{'y' if n == 2 else 'w'}, 0.5));\n}}",
            "lod": f"vec4 cg_tex1Dlod(sampler2D s, vec4 c)\n{{\n    return {lod}(s, vec2(c.x, 0.5), c.w);\n}}",
            "bias": f"vec4 cg_tex1Dbias(sampler2D s, vec4 c)\n{{\n    return {tex}(s, vec2(c.x, 0.5), c.w);\n}}",
        }
        name = {"plain": "cg_tex1D", "proj": "cg_tex1Dproj", "lod": "cg_tex1Dlod", "bias": "cg_tex1Dbias",
                "grad": "cg_tex1Dgrad"}[form]
        self.raw_helpers[f"{name}/{ct}"] = sources[form]
        args = ", ".join(self.expr(a, PREC["="]) for a in e.args)
        return f"{name}({args})", PREC["primary"]

    def texture_cube_proj(self, e):
        """texCUBEproj: GLSL has no projective cube lookup; divide the direction by w."""
        fn = "texture" if self.target.modern_texture else "textureCube"
        self.raw_helpers["cg_texCUBEproj"] = ("vec4 cg_texCUBEproj(samplerCube s, vec4 c)\n{\n"
                                              f"    return {fn}(s, c.xyz / c.w);\n}}")
        return f"cg_texCUBEproj({self.expr(e.args[0], PREC['='])}, {self.expr(e.args[1], PREC['='])})", PREC["primary"]

    def require_extension(self, feature, e):
        ext = self.target.extensions.get(feature)
        if ext is None:
            self.unsupported(e.span, f"{e.name}() is not available")
        self.extensions.add(ext)


def _comment_lines(text: str) -> list[str]:
    # GLSL's character set is ASCII (before 4.20 even in comments): keep the text, not the bytes
    text = "".join(c if (32 <= ord(c) < 127 or c in "\n\t") else "?" for c in text.replace("\r\n", "\n"))
    if text.startswith("//"):
        return [text.rstrip()]
    # keep block comments as written, re-indented by the writer
    lines = text.split("\n")
    out = [lines[0].rstrip()]
    for l in lines[1:]:
        out.append(" " + l.strip() if l.strip().startswith("*") else l.rstrip())
    return out
