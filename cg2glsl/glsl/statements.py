"""Statements: blocks, locals and their initializers, control flow, expression statements."""
from __future__ import annotations

from ..sema.types import Array, StructType
from ..source import Span
from ..syntax import ast
from ..lower import ops
from ..lower.lower import has_side_effects
from .flatten import flat_type
from .printer import PREC, Unsupported


class StatementWriter:
    def write_block(self, b: ast.Block, extra_first: list | None = None, extra_last: list | None = None):
        self.emit("{", b.span and Span(b.span.start, b.span.start + 1))
        self.indent += 1
        for line in extra_first or []:
            self.emit(line)
        for s in b.body:
            self.write_stmt(s)
        end = b.span.end
        if self.first_undone < self.n_comments and self.comment_pos[self.first_undone] <= end \
                and not self.quiet_lo < end <= self.quiet_hi:
            self.comments_before(end)           # (else none is left to write up to there)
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
        indent, n = self.indent, len(self.lines)     # what self.recovering() does, without its object
        try:
            self._write_stmt(s)
        except Unsupported:
            self.indent = indent
            del self.lines[n:]

    def _write_stmt(self, s):
        self.cur_span = s.span
        start = s.span.start
        if self.first_undone < self.n_comments and self.comment_pos[self.first_undone] <= start \
                and not self.quiet_lo < start <= self.quiet_hi:
            self.comments_before(start)         # (else none is left to write up to there)
        # the statements whose expressions run once, before anything else of the statement: an
        # array constructor used as a value may go into a temporary first (GLSL 1.10, ES 1.00)
        if not self.target.array_constructors and isinstance(s, (ast.DeclStmt, ast.ExprStmt, ast.Return, ast.If)) \
                and _no_writes_but_top(s):
            self.hoisted = []
        try:
            self._write_stmt_body(s)
        finally:
            self.hoisted = None

    def _write_stmt_body(self, s):
        cls = s.__class__
        if cls is ast.Block:
            self.write_block(s)
        elif cls is ast.DeclStmt:
            if s.struct is not None and s.struct.symbol is not None and s.struct.symbol not in self.struct_names:
                self.unsupported(s.span, "a struct declared inside a function")
            for d in s.decls:
                self.write_local(d)
        elif cls is ast.ExprStmt:
            self.write_expr_stmt(s.expr, s.span)
        elif cls is ast.If:
            self.emit(f"if ({self.expr(s.cond)})", s.span)
            self.hoisted = None
            self.write_body(s.then)
            other = s.other
            while isinstance(other, ast.If) and (self.target.array_constructors or not _array_value(other.cond)):
                # `else if` chains stay flat (but for a condition that needs a temporary first)
                self.comments_before(other.span.start)
                self.emit(f"else if ({self.expr(other.cond)})", other.span)
                self.write_body(other.then)
                other = other.other
            if other is not None:
                self.emit("else")
                self.write_body(other)
        elif cls is ast.For:
            init = self.for_init(s.init)
            self.hoisted = [] if not self.target.array_constructors and \
                self.loop_invariant_arrays(s.cond, s.step) else None
            cond = self.expr(s.cond) if s.cond is not None else ""
            step = self.expr(s.step) if s.step is not None else ""
            self.emit(f"for ({init}; {cond}; {step})", s.span)
            self.hoisted = None
            self.write_body(s.body)
        elif cls is ast.While:
            self.hoisted = [] if not self.target.array_constructors and self.loop_invariant_arrays(s.cond) else None
            self.emit(f"while ({self.expr(s.cond)})", s.span)
            self.hoisted = None
            self.write_body(s.body)
        elif cls is ast.DoWhile:
            self.emit("do", s.span)
            self.write_body(s.body)
            self.emit(f"while ({self.expr(s.cond)});")
        elif cls is ast.Jump:
            self.emit(f"{s.kind};", s.span)
        elif cls is ast.Return:
            if s.value is None:
                self.emit("return;", s.span)
            else:
                self.emit(f"return {self.expr(s.value)};", s.span)
        elif cls is ast.Empty:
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
        if "precise" in d.qualifiers and self.target.has("precise"):
            const = "precise " + const      # GLSL 4.00 / ES 3.20: no reassociation, no fused ops
        if d.init is None:
            self.emit(f"{self.decl(t, name, sym)};", d.span)
        elif self.elementwise(t):
            self.emit(f"{self.decl(t, name)};", d.span)
            for line in self.array_assignments(name, d.init, t):
                self.emit(line)
        else:
            self.emit(f"{const}{self.decl(t, name, sym)} = {self.init_expr(d.init, t)};", d.span)

    def loop_invariant_arrays(self, *exprs) -> bool:
        """A loop header whose array constructors have constant elements only: on GLSL 1.10 / ES 1.00
        their temporaries may be filled once, before the loop (one with a changing element may not)."""
        found = []
        for e in exprs:
            if e is not None and not _writes(e):
                _collect_ctors(e, found)
            elif e is not None and _array_value(e):
                return False
        return bool(found) and all(self.is_constant(c) for c in found)

    def elementwise(self, t) -> bool:
        """Is a value of type t filled element by element here? An array, or a struct holding one,
        on targets without array constructors (GLSL 1.10, ES 1.00)."""
        return not self.target.array_constructors and _holds_array(t)

    def array_assignments(self, name: str, init, t) -> list[str]:
        """`name = init` one element at a time, for targets without array constructors and
        array assignment (GLSL 1.10, ES 1.00): an initializer list or array constructor gives
        its items, another array value (a name, a member) is copied by index; a struct that holds
        an array, given by an initializer list, member by member."""
        out = []
        if isinstance(t, StructType):
            if not isinstance(init, ast.InitList):
                return [f"{name} = {self.expr(init)};"]
            for item, f in zip(init.items, t.fields):
                member = f"{name}.{self.field_names[(t, f.name)]}"
                if _holds_array(f.type):
                    out += self.array_assignments(member, item, f.type)
                else:
                    out.append(f"{member} = {self.init_expr(item, f.type)};")
            return out
        items = init.items if isinstance(init, ast.InitList) else None
        if self.flattens(t):
            if items is not None:
                init, t = self.flat_init(init, t)
                items = init.items
            else:
                t = flat_type(t)       # a flattened array copied element by element
        if items is None:
            if not self.target.has("array_assignment"):
                if has_side_effects(init):
                    self.require("array_assignment", init.span, "assigning an array computed with side effects")
                src = self.expr(init, PREC["postfix"])
                items = [_Printed(f"{src}[{i}]") for i in range(t.size or 0)]
            else:
                return [f"{name} = {self.expr(init)};"]
        for i, item in enumerate(items):
            if _holds_array(t.elem) and not isinstance(item, _Printed):
                out += self.array_assignments(f"{name}[{i}]", item, t.elem)
            elif isinstance(item, _Printed):
                out.append(f"{name}[{i}] = {item.text};")
            else:
                out.append(f"{name}[{i}] = {self.init_expr(item, t.elem)};")
        return out

    def init_expr(self, e, t) -> str:
        if isinstance(e, ast.InitList):
            if self.flattens(t):
                e, t = self.flat_init(e, t)
            if isinstance(t, Array):
                if e.ctor and not self.target.array_constructors and self.hoisted is not None:
                    return self.x_InitList(e)[0]       # a temporary filled first
                self.require("array_constructors", e.span, "an array constructor" if e.ctor else "an array initializer")
                inner = ", ".join(self.init_expr(i, t.elem) for i in e.items)
                return f"{self.type_name(t.elem, False)}{self.dims(t.elem)}[{len(e.items)}]({inner})"
            if isinstance(t, StructType):
                inner = ", ".join(self.init_expr(i, f.type) for i, f in zip(e.items, t.fields))
                return f"{self.struct_names[t]}({inner})"
        return self.expr(e, PREC["="])

    def write_expr_stmt(self, e, span):
        op = self.plan.statement(e)       # a statement-only construct (lower/ops.py), else None
        if isinstance(op, (ops.Emit, ops.EndPrimitive)):
            from .stages import write_emit
            return write_emit(self, e, op, span)
        if isinstance(op, ops.Discard):
            x = op.value
            if not op.vector:
                cond = f"{self.expr(x, PREC['<'] + 1)} < 0.0"
            else:
                cond = f"any(lessThan({self.expr(x)}, {self.type_name(x.ty, False)}(0.0)))"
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
        if isinstance(e, ast.Assign) and e.op == "=" and self.elementwise(e.ty) and \
                (isinstance(e.ty, Array) or isinstance(e.value, ast.InitList)) and not has_side_effects(e.target):
            # `a = float[](...)`, `a = b`, `s = (S)0`: GLSL 1.10 and ES 1.00 assign arrays element by element
            target = self.expr(e.target, PREC["postfix"])
            for k, line in enumerate(self.array_assignments(target, e.value, e.ty)):
                self.emit(line, span if k == 0 else None)
            return
        if isinstance(op, ops.SwizzleStore):
            # M._m30_m31 = v: GLSL has no matrix swizzles; one element at a time
            self.emit("{", span)
            self.indent += 1
            self.emit(f"{self.type_name(e.target.ty, False)} {op.temp} = {self.expr(e.value, PREC['='])};")
            for k, (r, c) in enumerate(op.elements):
                self.emit(f"{self.element(e.target.base, r, c)} {e.op} {op.temp}.{'xyzw'[k]};")
            self.indent -= 1
            self.emit("}")
            return
        self.emit(f"{self.expr(e)};", span)



class _Printed:
    """An element already printed (`b[2]` of a copied array)."""
    __slots__ = ("text",)

    def __init__(self, text):
        self.text = text


_ONE = ("operand", "left", "right", "cond", "then", "other", "base", "index", "expr")
_MANY = ("args", "items")


def _spec(e, cls=None):
    """(is a Unary, its single-expression fields, its list fields): what _writes reads of `e` (or of
    every instance of the record class `cls`, whose slots __init__ always fills)."""
    x = cls if cls is not None else e
    return ((issubclass(cls, ast.Unary) if cls is not None else isinstance(e, ast.Unary)),
            tuple(n for n in _ONE if hasattr(x, n)), tuple(n for n in _MANY if hasattr(x, n)))


_SPECS = {c: _spec(None, c) for c in vars(ast).values() if isinstance(c, type) and issubclass(c, ast.Expr)}


def _writes(e, depth=0) -> bool:
    """Does evaluating `e` assign anything (=, +=, ++, --)?"""
    if depth > 64 or isinstance(e, ast.Assign):
        return True
    spec = _SPECS.get(type(e))
    if spec is None:
        spec = _spec(e)
    unary, one, many = spec
    if unary and e.op.startswith(("++", "--")):
        return True
    depth += 1
    for name in one:
        x = getattr(e, name)
        if isinstance(x, ast.Expr) and _writes(x, depth):
            return True
    for name in many:
        for x in getattr(e, name) or ():
            if _writes(x, depth):
                return True
    return False


def _no_writes_but_top(s) -> bool:
    """A statement whose values are read before it writes anything: `x = v`, `return v`, `T x = v`,
    `if (c)` with no assignment inside v or c (a temporary filled first reads what the statement would)."""
    if isinstance(s, ast.DeclStmt):
        return not any(d.init is not None and _writes(d.init) for d in s.decls)
    if isinstance(s, ast.ExprStmt):
        e = s.expr
        if isinstance(e, ast.Assign):
            return not _writes(e.target) and not _writes(e.value)
        return not _writes(e)
    if isinstance(s, ast.Return):
        return s.value is None or not _writes(s.value)
    return not _writes(s.cond)


def _array_value(e, depth=0) -> bool:
    """Does `e` hold an array constructor used as a value?"""
    if depth > 64:
        return False
    if isinstance(e, ast.InitList) and e.ctor:
        return True
    for name in ("operand", "left", "right", "cond", "then", "other", "base", "index", "expr", "target", "value"):
        x = getattr(e, name, None)
        if isinstance(x, ast.Expr) and _array_value(x, depth + 1):
            return True
    return any(_array_value(x, depth + 1) for name in ("args", "items") for x in getattr(e, name, None) or ())


def _holds_array(t) -> bool:
    if isinstance(t, Array):
        return True
    return isinstance(t, StructType) and any(_holds_array(f.type) for f in t.fields)


def _collect_ctors(e, out: list, depth=0):
    """The array constructors used as values inside `e`."""
    if depth > 64:
        return
    if isinstance(e, ast.InitList) and e.ctor:
        out.append(e)
        return
    for name in ("operand", "left", "right", "cond", "then", "other", "base", "index", "expr", "target", "value"):
        x = getattr(e, name, None)
        if isinstance(x, ast.Expr):
            _collect_ctors(x, out, depth + 1)
    for name in ("args", "items"):
        for x in getattr(e, name, None) or ():
            _collect_ctors(x, out, depth + 1)
