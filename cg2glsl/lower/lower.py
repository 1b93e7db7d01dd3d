"""The lowering pass: between sema and the writer, once per target.

Sema says what the Cg program means (types, conversions, resolved calls:
sema/calls.py); the writer prints GLSL. What lies between, a decision that
depends on the target or on where a construct stands, is taken here, in one
walk over the program, and handed to the writer as operations (ops.py) keyed
by the node they replace:

- texture lookups: the shadow comparison (a projective lookup on a sampler that
  sema saw compared), ES's missing 1D textures, projective cube lookups, the pieces
  of a lod/bias coordinate, a coordinate with side effects read twice (once, through a helper);
- mul(): spelled out by rows where a non-square matrix is built in place on a
  target without non-square matrices;
- statement-only constructs: clip() (a conditional discard), emitVertex() and
  restartStrip(), stores through a matrix swizzle; refused inside an expression;
- the zeros a function returns when it may end without `return`;
- operators through helpers (`%` as cg_fmod / cg_imod, bitwise operators on GLSL 1.x), each operand a
  call argument evaluated once, and a compound assignment's target the helper's inout argument where
  it has side effects (`a[i++] %= 3`);
- vector logic: `!`, `&&`, `||`, comparisons and `?:` on vectors, `&`, `|`, `^` on bools;
- the template of each table built-in: Cg's meaning where GLSL's function is undefined for some
  inputs (clamp, smoothstep with bounds not known to be in order), the target's form of the rest.

A node the walk did not reach (an expression the writer makes up) is lowered
when the writer asks for it and counted in `Plan.late`, which tests keep at 0.
"""
from __future__ import annotations

from operator import attrgetter

from ..glsl.bitwise import BINARY as BITWISE
from ..glsl.features import needs
from ..records import fields, is_record
from ..sema import calls
from ..sema.symbols import FuncSym
from ..sema.types import Numeric
from ..sema.walk import child_list
from ..syntax import ast
from ..tables.intrinsics import TEXTURE_DIMS, Intrinsic
from . import ops
from .constants import constants_in_order

CLIP_IN_EXPRESSION = ops.Refused("clip() is a statement; it cannot be used inside an expression")
NOT, COMPARE_VECTORS, AND, OR, XOR = (ops.VectorLogic(h) for h in ("not", "compare", "and", "or", "xor"))
MIX, MIX_CAST, SELECT = (ops.VectorLogic(h) for h in ("mix", "mix_cast", "select"))
COMPARE = frozenset(("<", ">", "<=", ">=", "==", "!="))
_DECIDED = frozenset((ast.Call, ast.Assign, ast.Binary, ast.Unary, ast.Ternary))   # nodes with operations
# the commonest nodes' children at C speed (sema/walk.child_list gives the same, in the same order)
_LEAVES = frozenset((ast.Name, ast.Literal))
_MANY = {ast.Binary: attrgetter("left", "right"), ast.Assign: attrgetter("target", "value"),
         ast.Index: attrgetter("base", "index"), ast.Ternary: attrgetter("cond", "then", "other"),
         ast.Construct: attrgetter("args")}
_ONE = {ast.Unary: attrgetter("operand"), ast.Convert: attrgetter("operand"), ast.Member: attrgetter("base")}


def lower(prog, target) -> "Plan":
    plan = Plan(prog, target)
    plan.walk()
    return plan


class Plan:
    """The operations of one program on one target."""
    __slots__ = ("prog", "target", "ops", "statements", "tails", "late", "templates")

    def __init__(self, prog, target):
        self.prog = prog
        self.target = target
        # id(node) -> (node, its operation), or the node itself where it has none: the node is held, so
        # no node made up later reuses its id
        self.ops: dict[int, object] = {}          # expressions
        self.statements: dict[int, tuple] = {}    # expressions standing as statements (operation or None)
        self.tails: dict = {}                     # FuncSym -> ops.ZeroReturn
        self.late = 0                             # nodes lowered on demand (the walk missed them)
        self.templates: dict = {}                 # template -> its ops.Builtin (one record each)

    def operations(self):
        """(node, operation) of each expression the walk decided that has an operation."""
        return [v for v in self.ops.values() if v.__class__ is tuple]

    # ---- what the writer asks
    def op(self, e):
        """The operation of expression `e` (ops.py), None where it is printed as it is. The walk keeps every
        node it decided; one it did not see (made up by the writer) is decided now and counted."""
        hit = self.ops.get(id(e))
        if hit is e:
            return None                # decided: printed as it is
        if hit is not None and hit.__class__ is tuple and hit[0] is e:
            return hit[1]
        o = self.expression(e)         # a node the walk did not see (one the writer made up): not kept
        if o is not None:
            self.late += 1
        return o

    def statement(self, e):
        """The operation of `e` standing as a statement of its own (None: print it as an expression)."""
        hit = self.statements.get(id(e))
        if hit is not None and hit[0] is e:
            return hit[1]
        o = self.top(e)
        if o is not None:
            self.late += 1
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
        cls = s.__class__
        if s is None:
            return
        if cls is ast.Block:
            for x in s.body:
                self.stmt(x)
        elif cls is ast.ExprStmt:
            self.top_level(s.expr)
            self.exprs(s.expr)
        elif cls is ast.DeclStmt:
            for d in s.decls:
                if d.init is not None:
                    self.exprs(d.init)
        elif cls is ast.If:
            self.exprs(s.cond)
            self.stmt(s.then)
            self.stmt(s.other)
        elif cls is ast.For:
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
        elif cls is ast.Return:
            if s.value is not None:
                self.exprs(s.value)

    def top_level(self, e):
        """An expression statement (a comma's items are statements each, as the writer prints them)."""
        if isinstance(e, ast.Comma):
            for item in e.items:
                self.top_level(item)
            return
        self.statements[id(e)] = (e, self.top(e))

    def exprs(self, e):
        """Decide every node under `e`; a node without an operation is kept too (with None), so the
        writer's op() finds it instead of deciding it again."""
        stack = [e]
        ops_ = self.ops
        expression = self.expression
        many, one = _MANY.get, _ONE.get
        while stack:
            e = stack.pop()
            tp = e.__class__
            if tp in _LEAVES:
                continue
            if tp in _DECIDED:
                o = expression(e)
                ops_[id(e)] = e if o is None else (e, o)
            get = many(tp)
            if get is not None:
                stack += get(e)
                continue
            if tp is ast.Call and e.method_of is None:
                stack += e.args
                continue
            get = one(tp)
            if get is not None:
                stack.append(get(e))
            else:
                stack += child_list(e)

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
        tp = type(e)
        if tp is ast.Binary:
            return self.binary(e)
        if tp is ast.Unary:
            if e.op == "!" and _vector(e.ty):
                return NOT
            return None
        if tp is ast.Ternary:
            return self.select(e) if _vector(e.cond.ty) and isinstance(e.ty, Numeric) else None
        if tp is ast.Call:
            t = e.target
            if isinstance(t, calls.Texture):
                return self.lookup(e, t)
            if isinstance(t, calls.Mul):
                return self.product(e, t)
            if isinstance(t, Intrinsic):
                return CLIP_IN_EXPRESSION if t.name == "clip" else self.builtin(e, t)
        elif tp is ast.Assign:
            if isinstance(e.target, ast.Member) and e.target.matrix_swizzle and len(e.target.matrix_swizzle) > 1:
                return ops.Refused(f"assignment through matrix swizzle '.{e.target.name}' inside an expression "
                                   "(write it as a statement of its own)")
            if e.op != "=":
                return self.compound(e)
        return None

    def binary(self, e):
        op, t = e.op, e.ty
        if op in COMPARE:
            return COMPARE_VECTORS if _vector(e.left.ty) or _vector(e.right.ty) else None
        if not isinstance(t, Numeric):
            return None
        if op in BITWISE and not t.is_bool and not self.target.has("integer_ops"):
            return ops.Through(BITWISE[op])
        if op in ("&&", "||"):
            return (AND if op == "&&" else OR) if t.is_vector else None
        if op in ("&", "|", "^") and t.is_bool and t.is_vector:
            # Cg's bitwise operators on bool vectors are logical, component by component (cgc: through ivecN)
            return XOR if op == "^" else (AND if op == "&" else OR)
        if op == "%":
            if t.is_float:
                return ops.Through("fmod")
            if self.c_remainder(t):
                return ops.Through("imod")
        return None

    def compound(self, e):
        """`a %= b`, `a &= b` through a helper: `a = cg_imod(a, b)`, or `cg_imod_to(a[i++], b)` where
        evaluating the target twice would repeat its side effects."""
        bop, tt = e.op[:-1], e.target.ty
        if not isinstance(tt, Numeric):
            return None
        if bop == "*" and tt.is_matrix and isinstance(e.value.ty, Numeric) and e.value.ty.is_matrix:
            # Cg's matrix * matrix is component by component: `m = matrixCompMult(m, n)` reads m twice
            return ops.Through("times", True) if has_side_effects(e.target) else None
        if bop == "%" and (tt.is_float or self.c_remainder(tt)):
            return ops.Through("fmod" if tt.is_float else "imod", has_side_effects(e.target))
        if bop in BITWISE and not tt.is_bool and not self.target.has("integer_ops"):
            return ops.Through(BITWISE[bop], has_side_effects(e.target))
        if bop in ("&", "|", "^") and tt.is_bool:
            # `b |= c` on bools is logical (GLSL has no |= for bool): `b = b || c`, the target read twice
            if has_side_effects(e.target):
                return ops.Refused(f"'{e.op}' on a bool target with side effects (write the target to a "
                                   "variable first)")
            value = ast.Binary(e.span, bop, e.target, e.value, ty=tt)
            o = self.binary(value)
            self.ops[id(value)] = value if o is None else (value, o)
            return ops.Expand(value)
        return None

    def c_remainder(self, t) -> bool:
        """Integer '%' through cg_imod (C's a - b * (a / b), truncating; each operand evaluated once,
        `i++ % 3`): GLSL 1.x has no '%', and GLSL's is undefined for negative operands (Mesa gives
        -7 % 3 = 0, Cg -1: tests/render/test_int_remainder.py). Unsigned '%' is defined: native."""
        return not self.target.integer_ops or t.base != "uint"

    def select(self, e):
        """`c ? a : b` with a vector condition: component by component."""
        if self.target.has("mix_bvec" if e.ty.is_float else "mix_bvec_int"):
            return MIX
        # before GLSL 4.50 / ES 3.10: a float mix with the condition as 0/1, else (int and bool values)
        # a helper that selects component by component and evaluates each operand once
        return MIX_CAST if e.ty.is_float else SELECT

    def builtin(self, e, row):
        """The template a table built-in is printed with (tables/intrinsics.py): Cg's meaning where GLSL's
        function is undefined for some inputs (`clamp` with bounds not known to be in order is
        `max(a, min(b, x))`), else the first form whose feature the target has."""
        if row.name in ("any", "all"):
            return None
        template = row.emit
        lo, hi = row.bounds
        if row.unordered is not None and not constants_in_order(e.args[lo], e.args[hi], row.name == "smoothstep"):
            template = row.unordered
        if isinstance(template, dict):
            # "*" is the form for the targets that have none of the features
            wanted = [k for k in template if k != "*"]
            template = next((v for k, v in template.items() if k == "*" or self.target.has(k)), None)
            if template is None:
                return ops.Refused(f"{row.name}() needs {needs(wanted[0], self.target.es)}")
        o = self.templates.get(template)
        if o is None:
            o = self.templates[template] = ops.Builtin(template)
        return o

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
        c = e.args[1] if len(e.args) > 1 else None
        pieces = coordinate_pieces(c, TEXTURE_DIMS[kind]) if form in ("lod", "bias") else ()
        # textureLod(s, c.xy, c.w), texelFetch(s, c.xy, c.w): a coordinate with side effects goes in once
        twice = (form in ("lod", "bias") and not pieces) or (form == "fetch" and kind != "RECT" and c.ty.size == 4)
        return ops.Lookup(kind, form, n, shadow, "", pieces, twice and has_side_effects(c))

    def product(self, e, t: calls.Mul) -> ops.Product:
        form = t.form
        rows = not self.target.non_square_matrices and form in (("vector", "matrix"), ("matrix", "vector")) \
            and rows_operands(e, form) is not None
        return ops.Product(form, rows)


def coordinate_pieces(c, dims) -> tuple:
    """`tex2Dlod(s, float4(uv, 0, lod))`, the idiom: ((uv,), lod), the constructor's arguments that make
    the first `dims` components and its last one (w); () for any other coordinate."""
    if not (isinstance(c, ast.Construct) and isinstance(c.ty, Numeric)):
        return ()
    pieces, at = [], 0
    for a in c.args:
        pieces.append((at, a.ty.components, a))
        at += a.ty.components
    head = tuple(a for start, n, a in pieces if start + n <= dims)
    if sum(a.ty.components for a in head) == dims and pieces[-1][0] == 3 and pieces[-1][1] == 1:
        return head, pieces[-1][2]
    return ()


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


def has_side_effects(e) -> bool:
    """An assignment, ++/-- or a call of a user function anywhere inside e."""
    if isinstance(e, ast.Assign) or (isinstance(e, ast.Unary) and e.op[:2] in ("++", "--")):
        return True
    if isinstance(e, ast.Call) and isinstance(e.target, FuncSym):
        return True
    for name in fields(e) if is_record(e) else ():
        v = getattr(e, name)
        for x in v if isinstance(v, list) else (v,):
            if isinstance(x, ast.Expr) and has_side_effects(x):
                return True
    return False


def _vector(t) -> bool:
    return isinstance(t, Numeric) and t.is_vector
