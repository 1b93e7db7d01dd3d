"""The lowering pass: between sema and the writer, once per target.

Sema says what the Cg program means (types, conversions, resolved calls:
sema/calls.py); the writer prints GLSL. What lies between, a decision that
depends on the target or on where a construct stands, is taken here, in one
walk over the program, and handed to the writer as operations (ops.py) keyed
by the node they replace:

- texture lookups: the shadow comparison (a projective lookup on a sampler that
  sema saw compared), ES's missing 1D textures, projective cube lookups;
- mul(): spelled out by rows where a non-square matrix is built in place on a
  target without non-square matrices;
- statement-only constructs: clip() (a conditional discard), emitVertex() and
  restartStrip(), stores through a matrix swizzle; refused inside an expression;
- the zeros a function returns when it may end without `return`.

A node the walk did not reach (an expression the writer makes up) is lowered
when the writer asks for it and counted in `Plan.late`, which tests keep at 0.
"""
from __future__ import annotations

from ..sema import calls
from ..sema.types import Numeric
from ..sema.walk import children
from ..syntax import ast
from ..tables.intrinsics import TEXTURE_DIMS, Intrinsic
from . import ops

CLIP_IN_EXPRESSION = ops.Refused("clip() is a statement; it cannot be used inside an expression")


def lower(prog, target) -> "Plan":
    plan = Plan(prog, target)
    plan.walk()
    return plan


class Plan:
    """The operations of one program on one target."""
    __slots__ = ("prog", "target", "ops", "statements", "tails", "late")

    def __init__(self, prog, target):
        self.prog = prog
        self.target = target
        self.ops: dict[int, object] = {}          # id(expression) -> its operation
        self.statements: dict[int, object] = {}   # id(expression of a statement) -> the statement's operation
        self.tails: dict = {}                     # FuncSym -> ops.ZeroReturn
        self.late = 0                             # nodes lowered on demand (the walk missed them)

    # ---- what the writer asks
    def op(self, e):
        """The operation of expression `e` (a call with a sema.calls target, clip(), a matrix-swizzle store)."""
        o = self.ops.get(id(e))
        if o is None:
            o = self.expression(e)
            if o is not None:
                self.late += 1
                self.ops[id(e)] = o
        return o

    def statement(self, e):
        """The operation of `e` standing as a statement of its own (None: print it as an expression)."""
        key = id(e)
        if key in self.statements:
            return self.statements[key]
        o = self.top(e)
        if o is not None:
            self.late += 1
        self.statements[key] = o
        return o

    # ---- the walk
    def walk(self):
        prog = self.prog
        for g in prog.globals:
            init = getattr(g.decl, "init", None)
            if init is not None:
                self.exprs(init)
        for f in prog.functions:
            for p in f.params:
                init = getattr(p.decl, "init", None) if p.decl is not None else None
                if init is not None:
                    self.exprs(init)
            if f.falls_off:
                self.tails[f] = ops.ZeroReturn(f.ret)
            body = getattr(f.decl, "body", None)
            if body is not None:
                self.stmt(body)

    def stmt(self, s):
        if s is None:
            return
        if isinstance(s, ast.Block):
            for x in s.body:
                self.stmt(x)
        elif isinstance(s, ast.ExprStmt):
            self.top_level(s.expr)
            self.exprs(s.expr)
        elif isinstance(s, ast.DeclStmt):
            for d in s.decls:
                if d.init is not None:
                    self.exprs(d.init)
        elif isinstance(s, ast.If):
            self.exprs(s.cond)
            self.stmt(s.then)
            self.stmt(s.other)
        elif isinstance(s, ast.For):
            init = s.init          # written as an expression: no statement-only construct there
            if isinstance(init, ast.ExprStmt):
                self.exprs(init.expr)
            elif isinstance(init, ast.DeclStmt):
                self.stmt(init)
            for e in (s.cond, s.step):
                if e is not None:
                    self.exprs(e)
            self.stmt(s.body)
        elif isinstance(s, (ast.While, ast.DoWhile)):
            self.exprs(s.cond)
            self.stmt(s.body)
        elif isinstance(s, ast.Return):
            if s.value is not None:
                self.exprs(s.value)

    def top_level(self, e):
        """An expression statement (a comma's items are statements each, as the writer prints them)."""
        if isinstance(e, ast.Comma):
            for item in e.items:
                self.top_level(item)
            return
        o = self.top(e)
        if o is not None:
            self.statements[id(e)] = o

    def exprs(self, e):
        stack = [e]
        ops_ = self.ops
        while stack:
            e = stack.pop()
            if isinstance(e, (ast.Call, ast.Assign)):
                o = self.expression(e)
                if o is not None:
                    ops_[id(e)] = o
            stack.extend(children(e))

    # ---- the decisions
    def top(self, e):
        if isinstance(e, ast.Call):
            t = e.target
            if isinstance(t, calls.EmitVertex):
                return ops.Emit(tuple(canon for canon, _written in t.bindings))
            if isinstance(t, calls.RestartStrip):
                return ops.EndPrimitive()
            if isinstance(t, Intrinsic) and t.name == "clip":
                return ops.Discard(e.args[0], not e.args[0].ty.is_scalar)
        elif isinstance(e, ast.Assign) and isinstance(e.target, ast.Member) and e.target.matrix_swizzle \
                and len(e.target.matrix_swizzle) > 1:
            return ops.SwizzleStore(e.target.matrix_swizzle)
        return None

    def expression(self, e):
        if isinstance(e, ast.Call):
            t = e.target
            if isinstance(t, calls.Texture):
                return self.lookup(e, t)
            if isinstance(t, calls.Mul):
                return self.product(e, t)
            if isinstance(t, Intrinsic) and t.name == "clip":
                return CLIP_IN_EXPRESSION
        elif isinstance(e, ast.Assign) and isinstance(e.target, ast.Member) and e.target.matrix_swizzle \
                and len(e.target.matrix_swizzle) > 1:
            return ops.Refused(f"assignment through matrix swizzle '.{e.target.name}' inside an expression "
                               "(write it as a statement of its own)")
        return None

    def lookup(self, e, t: calls.Texture) -> ops.Lookup:
        kind, form, shadow, n = t.kind, t.form, t.shadow, t.n
        if kind == "1D" and not self.target.texture_1d:
            return ops.Lookup(kind, form, n, shadow, "1d_as_2d")
        if kind == "CUBE" and form == "proj":
            return ops.Lookup(kind, form, n, shadow, "cube_proj")
        root = e.args[0]
        if form == "proj" and isinstance(root, ast.Name) and root.symbol in self.prog.shadow_samplers:
            # tex2Dproj(s, float4) on a sampler compared elsewhere: a shadow sampler, so this is a comparison too
            shadow = shadow or (kind in ("1D", "2D", "RECT") and n == TEXTURE_DIMS[kind] + 2)
        return ops.Lookup(kind, form, n, shadow)

    def product(self, e, t: calls.Mul) -> ops.Product:
        form = t.form
        rows = not self.target.non_square_matrices and form in (("vector", "matrix"), ("matrix", "vector")) \
            and rows_operands(e, form) is not None
        return ops.Product(form, rows)


def rows_operands(e, form):
    """(the matrix constructor, the vector) of `mul(w, float4x3(a, b, c, d))` (or matrix first) when the
    product can be spelled out by rows: a non-square matrix built from its rows right there, and a
    vector that may be read once a row (a plain value); else None."""
    mi, vi = (1, 0) if form == ("vector", "matrix") else (0, 1)
    m, v = e.args[mi], e.args[vi]
    while isinstance(m, ast.Convert) and isinstance(m.operand.ty, Numeric) and \
            (m.operand.ty.rows, m.operand.ty.cols) == (m.ty.rows, m.ty.cols):
        m = m.operand
    t = m.ty
    if isinstance(m, ast.Construct) and isinstance(t, Numeric) and t.is_matrix and t.rows != t.cols \
            and len(m.args) == t.rows and all(isinstance(a.ty, Numeric) and a.ty.rows == t.cols and not a.ty.cols
                                              for a in m.args) and pure(v):
        return m, v
    return None


def pure(e) -> bool:
    """An expression that may be evaluated twice: names, members, constant indices, literals."""
    while isinstance(e, (ast.Convert, ast.Member)):
        e = e.operand if isinstance(e, ast.Convert) else e.base
    if isinstance(e, ast.Index):
        return pure(e.base) and isinstance(e.index, (ast.Literal, ast.Name))
    return isinstance(e, (ast.Name, ast.Literal))
