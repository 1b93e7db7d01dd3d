"""Expressions: conversions, operators, swizzles, constructors and calls of user functions."""
from __future__ import annotations

from ..syntax import ast
from ..tables import intrinsics as itab
from . import types as T
from .builtins import Fail
from .symbols import ERROR, SWIZZLE_SETS, FuncSym, Unresolved, VarSym
from .types import Array, Numeric, Sampler, StructType, Type


_CHECK: dict = {}          # node class -> ExpressionChecker.expr_<class>
_NAME, _LITERAL = ast.Name, ast.Literal
_SWIZZLES: dict = {}       # (swizzle, vector size) -> its components, for the valid ones (a few hundred at most)


def _cost(scored):
    return scored[0]
_LITERAL_TYPES = {"float": T.FLOAT, "int": T.INT, "bool": T.BOOL}


def literal_type(e: ast.Literal) -> Type:
    """The Cg type of a literal (`0.5h` is a half, `0.5x` a fixed)."""
    if e.kind == "float" and e.text[-1:] in "hH":
        return T.HALF
    if e.kind == "float" and e.text[-1:] in "xX":
        return Numeric("fixed")
    return _LITERAL_TYPES[e.kind]


class ExpressionChecker:
    # ---- conversions
    def convert(self, e, t):
        if e.ty is t or e.ty == t:
            return e
        if isinstance(e, ast.Ternary) and isinstance(t, Numeric) and isinstance(e.ty, Numeric) \
                and e.cond.ty.is_scalar and (e.ty.rows, e.ty.cols) == (t.rows, t.cols):
            # `c ? 1 : 0` used as a float: convert the branches, not the result
            e.then = self.convert(e.then, t)
            e.other = self.convert(e.other, t)
            e.ty = t
            return e
        if isinstance(e, ast.Literal) and isinstance(t, Numeric) and t.is_scalar:
            # fold literal conversions: 1 -> 1.0 in a float context
            if t.is_float:
                return ast.Literal(e.span, "float", float(e.value), e.text, ty=t)
            if t.is_int:
                return ast.Literal(e.span, "int", int(e.value), e.text, ty=t)
            if t.is_bool:
                return ast.Literal(e.span, "bool", bool(e.value), e.text, ty=t)
        c = ast.Convert(e.span, e, ty=t)
        return c

    def coerce(self, e, t: Type, span, explicit=False):
        """Make expression `e` a value of type `t` as Cg would implicitly (or by cast)."""
        s = e.ty
        if s is t or s == t:
            return e
        if isinstance(s, Numeric) and isinstance(t, Numeric):
            if s.is_float and t.is_float and (s.rows, s.cols) == (t.rows, t.cols):
                return self.convert(e, t)      # float/half/fixed: same GLSL type
            if s.is_scalar:
                return self.convert(e, t)      # promotion (smear) and base change
            if s.is_vector and t.is_vector:
                if t.rows < s.rows:
                    if not explicit:
                        self.warn(span, f"implicit truncation from {s} to {t}")
                    return self.convert(e, t)
                if t.rows == s.rows:
                    return self.convert(e, t)
            if s.is_vector and t.is_scalar:
                if not explicit:
                    self.warn(span, f"implicit truncation from {s} to {t}")
                return self.convert(e, t)
            if s.is_matrix and t.is_matrix and t.rows <= s.rows and t.cols <= s.cols:
                if (t.rows, t.cols) != (s.rows, s.cols) and not explicit:
                    self.warn(span, f"implicit truncation from {s} to {t}")
                return self.convert(e, t)
            if explicit and s.is_matrix and t.is_vector and t.rows <= s.components:
                pass
            self.error(span, f"cannot convert {s} to {t}")
            raise Fail()
        if isinstance(s, Sampler) and isinstance(t, Sampler):
            if s.kind == t.kind or t.kind == "" or s.kind == "":
                return e
        if isinstance(s, Array) and isinstance(t, Array):
            if s.elem == t.elem and (t.size is None or s.size == t.size):
                return e
        if isinstance(s, StructType) and isinstance(t, StructType) and s.name == t.name and s.fields == t.fields:
            return e
        self.error(span, f"cannot convert {s} to {t}")
        raise Fail()

    # ---- expressions
    def check_expr(self, e, scope, statement=False):
        cls = e.__class__
        if (cls is _NAME or cls is _LITERAL) and self.depth < self.MAX_DEPTH:
            # a leaf, not at the depth limit: what the general path below does, without its bookkeeping
            out = self.expr_Name(e, scope) if cls is _NAME else self.expr_Literal(e, scope)
            if out.ty is None:
                out.ty = ERROR
            return out
        self.depth += 1
        try:
            if self.depth > self.MAX_DEPTH:
                self.sink.error(e.span, f"expression nested more than {self.MAX_DEPTH} deep", code="limit")
                raise Fail()
            method = _CHECK.get(e.__class__)
            out = method(self, e, scope) if method is not None else self._check_method(e)(e, scope)
            if out.ty is None:
                out.ty = ERROR
            return out
        finally:
            self.depth -= 1

    def _check_method(self, e):
        """The expr_ method that checks `e`'s class (remembered in _CHECK: one dict lookup a node after)."""
        m = getattr(self, "expr_" + type(e).__name__)
        _CHECK[e.__class__] = getattr(type(self), m.__name__)
        return m

    def expr_Literal(self, e, scope):
        e.ty = literal_type(e)
        return e

    def expr_Name(self, e, scope):
        name = e.name
        while scope is not None:            # Scope.lookup, inline: names are most of the nodes
            sym = scope.names.get(name)
            if sym is not None:
                break
            scope = scope.parent
        else:
            sym = None
        if sym is None:
            if self.dead:
                self.unresolved += 1
                raise Unresolved()
            if self.has_function(e.name) or e.name in itab.ALL_NAMES:
                self.error(e.span, f"'{e.name}' is a function; call it with (...)")
            else:
                self.error(e.span, f"undeclared identifier '{e.name}'")
            raise Fail()
        reader = self.initializing
        if reader is None:
            sym.used = True
        elif reader.reads is None:
            reader.reads = [sym]       # used once the global whose initializer this is is (Checker.reached_globals)
        else:
            reader.reads.append(sym)
        e.symbol = sym
        e.ty = sym.type
        return e

    def expr_Convert(self, e, scope):
        return e

    def expr_InitList(self, e, scope):
        self.error(e.span, "an initializer list is only allowed in a declaration")
        raise Fail()

    def expr_Comma(self, e, scope):
        e.items = [self.check_expr(i, scope, statement=True) for i in e.items]
        e.ty = e.items[-1].ty
        return e

    def expr_Paren(self, e, scope):  # pragma: no cover - parens are dropped by the parser
        return self.check_expr(e.expr, scope)

    def expr_Member(self, e, scope):
        e.base = self.check_expr(e.base, scope)
        bt = e.base.ty
        if isinstance(bt, StructType):
            self.member_reads.add((bt, e.name))
            f = bt.field(e.name)
            if f is None:
                names = ", ".join(x.name for x in bt.fields)
                self.error(e.name_span, f"struct '{bt.name}' has no member '{e.name}'",
                           notes=[f"members of '{bt.name}': {names}"])
                raise Fail()
            e.ty = f.type
            return e
        if isinstance(bt, Numeric) and not bt.is_matrix:
            comps = self.parse_swizzle(e.name, bt.size, e.name_span, bt)
            e.swizzle = comps
            e.ty = Numeric(bt.base, len(comps) if len(comps) > 1 else 0)
            return e
        if isinstance(bt, Numeric) and bt.is_matrix:
            elems = self.parse_matrix_swizzle(e.name, bt, e.name_span)
            e.matrix_swizzle = elems
            e.ty = Numeric(bt.base, len(elems) if len(elems) > 1 else 0)
            return e
        if isinstance(bt, Array) and e.name == "length" and bt.size is not None:
            return ast.Literal(e.span, "int", bt.size, str(bt.size), ty=T.INT)   # AttribArray<T>.length
        self.error(e.name_span, f"type {bt} has no member '{e.name}'")
        raise Fail()

    def expr_Bound(self, e, scope):
        self.error(e.semantic.span, f"a binding semantic (': {e.semantic.name}') on an expression is only "
                   "allowed on emitVertex() arguments")
        raise Fail()

    def parse_swizzle(self, name, size, span, bt):
        found = _SWIZZLES.get((name, size))      # a valid swizzle's components depend on these alone
        if found is not None:
            return found
        comps = self._parse_swizzle(name, size, span, bt)
        _SWIZZLES[(name, size)] = comps
        return comps

    def _parse_swizzle(self, name, size, span, bt):
        if len(name) > 4:
            self.error(span, f"invalid swizzle '.{name}': at most 4 components")
            raise Fail()
        for letters in SWIZZLE_SETS:
            if all(c in letters for c in name):
                comps = tuple(letters.index(c) for c in name)
                bad = [name[i] for i, c in enumerate(comps) if c >= size]
                if bad:
                    self.error(span, f"invalid swizzle '.{name}' of {bt}: component '{bad[0]}' "
                               f"is beyond its {size} component{'s' if size > 1 else ''}")
                    raise Fail()
                return comps
        self.error(span, f"invalid swizzle '.{name}' of {bt} (components are xyzw or rgba, not mixed)")
        raise Fail()

    def parse_matrix_swizzle(self, name, mt, span):
        import re
        m0 = re.fullmatch(r"(_m[0-3][0-3])+", name)
        m1 = re.fullmatch(r"(_[1-4][1-4])+", name)
        if m0:
            pairs = [(int(name[i + 2]), int(name[i + 3])) for i in range(0, len(name), 4)]
        elif m1:
            pairs = [(int(name[i + 1]) - 1, int(name[i + 2]) - 1) for i in range(0, len(name), 3)]
        else:
            self.error(span, f"invalid matrix swizzle '.{name}' of {mt} (use ._m00 or ._11 forms)")
            raise Fail()
        if len(pairs) > 4:
            self.error(span, f"matrix swizzle '.{name}' selects more than 4 elements")
            raise Fail()
        for r, c in pairs:
            if r >= mt.rows or c >= mt.cols:
                self.error(span, f"matrix swizzle '.{name}' is outside {mt}")
                raise Fail()
        return tuple(pairs)

    def expr_Index(self, e, scope):
        e.base = self.check_expr(e.base, scope)
        idx = self.check_expr(e.index, scope)
        it = idx.ty
        if not (isinstance(it, Numeric) and it.is_scalar and not it.is_bool):
            self.error(e.index.span, f"array index must be a scalar number, not {it}")
            raise Fail()
        e.index = idx if it.is_int else self.convert(idx, T.INT)
        bt = e.base.ty
        if isinstance(bt, Array):
            e.ty = bt.elem
            v = self.fold(e.index)
            if isinstance(v, int) and bt.size is not None and not 0 <= v < bt.size:
                self.error(e.index.span, f"index {v} is out of range for {bt}")
        elif isinstance(bt, Numeric) and bt.is_matrix:
            e.ty = bt.row()
        elif isinstance(bt, Numeric) and bt.is_vector:
            e.ty = bt.scalar()
        else:
            self.error(e.span, f"type {bt} cannot be indexed")
            raise Fail()
        return e

    def expr_Unary(self, e, scope):
        e.operand = self.check_expr(e.operand, scope)
        t = e.operand.ty
        if not isinstance(t, Numeric):
            self.error(e.span, f"operator '{e.op[:2] if e.op[0] in '+-' and len(e.op) > 1 else e.op}' "
                       f"cannot be applied to {t}")
            raise Fail()
        if e.op in ("++pre", "--pre", "++post", "--post"):
            self.require_lvalue(e.operand, f"operand of '{e.op[:2]}'")
            e.ty = t
        elif e.op == "!":
            bt = t.with_base("bool")
            e.operand = self.convert(e.operand, bt)
            e.ty = bt
        elif e.op == "~":
            if not t.is_int:
                self.error(e.span, f"operator '~' needs an integer operand, not {t}")
                raise Fail()
            e.ty = t
        else:
            if t.is_bool:
                t = t.with_base("float")
                e.operand = self.convert(e.operand, t)
            e.ty = t
            if isinstance(e.operand, ast.Literal) and e.operand.kind != "bool":
                # -1 is a literal, so that conversions fold it (-1 -> -1.0, not float(-1))
                lit = e.operand
                value = -lit.value if e.op == "-" else lit.value
                return ast.Literal(e.span, lit.kind, value, ("-" if e.op == "-" else "") + lit.text, ty=lit.ty)
        return e

    def common_numeric(self, a: Numeric, b: Numeric, span, what):
        """Result type of a component-wise binary operation (Cg's rules)."""
        base = self.common_base(a.base, b.base)
        if a.is_scalar:
            return Numeric(base, b.rows, b.cols)
        if b.is_scalar:
            return Numeric(base, a.rows, a.cols)
        if a.is_vector and b.is_vector:
            if a.rows != b.rows:
                n = min(a.rows, b.rows)
                self.warn(span, f"{what} of {a} and {b}: the longer operand is truncated to {n} components")
                return Numeric(base, n)
            return Numeric(base, a.rows)
        if a.is_matrix and b.is_matrix and (a.rows, a.cols) == (b.rows, b.cols):
            return Numeric(base, a.rows, a.cols)
        self.error(span, f"incompatible operands {a} and {b} for {what}")
        raise Fail()

    @staticmethod
    def common_base(x, y):
        if x == y:
            return x
        order = ["bool", "int", "uint", "fixed", "half", "float", "double"]
        if x in T.FLOAT_BASES or y in T.FLOAT_BASES:
            fx = x if x in T.FLOAT_BASES else None
            fy = y if y in T.FLOAT_BASES else None
            if fx and fy:
                return "float" if "float" in (fx, fy) or "double" in (fx, fy) else max(fx, fy, key=order.index)
            return fx or fy
        return max(x, y, key=order.index)

    def expr_Binary(self, e, scope):
        e.left = self.check_expr(e.left, scope)
        e.right = self.check_expr(e.right, scope)
        a, b = e.left.ty, e.right.ty
        op = e.op
        if not (isinstance(a, Numeric) and isinstance(b, Numeric)):
            bad = a if not isinstance(a, Numeric) else b
            self.error(e.span, f"operator '{op}' cannot be applied to {a} and {b}"
                       if isinstance(bad, (StructType, Sampler, Array)) else f"invalid operands to '{op}'")
            raise Fail()
        if op in ("&&", "||"):
            rt = self.common_numeric(a.with_base("bool"), b.with_base("bool"), e.span, f"'{op}'")
            e.left = self.coerce(e.left, rt, e.left.span, explicit=True)
            e.right = self.coerce(e.right, rt, e.right.span, explicit=True)
            e.ty = rt
            return e
        if op in ("<", ">", "<=", ">=", "==", "!="):
            ct = self.common_numeric(a, b, e.span, f"comparison '{op}'")
            if ct.is_matrix:
                self.error(e.span, f"comparison '{op}' of matrices")
                raise Fail()
            e.left = self.coerce(e.left, ct, e.left.span, explicit=True)
            e.right = self.coerce(e.right, ct, e.right.span, explicit=True)
            e.ty = ct.with_base("bool")
            return e
        if op in ("&", "|", "^", "<<", ">>"):
            if not (a.is_int or a.is_bool) or not (b.is_int or b.is_bool):
                self.error(e.span, f"operands of '{op}' must be integers, not {a} and {b}")
                raise Fail()
            rt = self.common_numeric(a, b, e.span, f"'{op}'")
            e.left = self.coerce(e.left, rt, e.left.span, explicit=True)
            e.right = self.coerce(e.right, rt, e.right.span, explicit=True)
            e.ty = rt
            return e
        # arithmetic + - * / %
        if a.is_bool:
            a = a.with_base("float")
        if b.is_bool:
            b = b.with_base("float")
        rt = self.common_numeric(a, b, e.span, f"'{op}'")
        if op == "%" and not (rt.is_float or rt.is_int):
            self.error(e.span, f"operands of '%' must be numbers, not {a} and {b}")
            raise Fail()
        # each operand as rt, but a scalar stays a scalar (of rt's base): an operand already so is kept
        lt = e.left.ty
        want = (lt if lt.base == rt.base else Numeric(rt.base, lt.rows, lt.cols)) if lt.is_scalar else rt
        if want is not lt:
            e.left = self.coerce(e.left, want, e.left.span, explicit=True)
        lt = e.right.ty
        want = (lt if lt.base == rt.base else Numeric(rt.base, lt.rows, lt.cols)) if lt.is_scalar else rt
        if want is not lt:
            e.right = self.coerce(e.right, want, e.right.span, explicit=True)
        e.ty = rt
        return e

    def expr_Assign(self, e, scope):
        e.target = self.check_expr(e.target, scope)
        self.require_lvalue(e.target, "left side of assignment")
        v = self.check_expr(e.value, scope)
        tt = e.target.ty
        if e.op == "=":
            e.value = self.coerce(v, tt, e.value.span)
        else:
            if not isinstance(tt, Numeric) or not isinstance(v.ty, Numeric):
                self.error(e.span, f"operator '{e.op}' cannot be applied to {tt} and {v.ty}")
                raise Fail()
            vt = v.ty
            if vt.is_scalar:
                e.value = self.convert(v, Numeric(tt.base))
            else:
                e.value = self.coerce(v, tt, e.value.span)
        e.ty = tt
        return e

    def check_arm_expr(self, e, scope, dead: bool):
        """One arm of `?:`; None when it is dead and names something undeclared."""
        if not dead:
            return self.check_expr(e, scope)
        self.dead += 1
        try:
            return self.check_expr(e, scope)
        except Unresolved:
            return None
        finally:
            self.dead -= 1

    def require_lvalue(self, e, what):
        root = e
        while isinstance(root, (ast.Member, ast.Index)):
            if isinstance(root, ast.Member) and root.swizzle is not None and len(set(root.swizzle)) != len(root.swizzle):
                self.error(root.name_span, f"{what}: swizzle '.{root.name}' repeats a component")
                raise Fail()
            if isinstance(root, ast.Member) and root.matrix_swizzle is not None and \
                    len(set(root.matrix_swizzle)) != len(root.matrix_swizzle):
                self.error(root.name_span, f"{what}: matrix swizzle '.{root.name}' repeats an element")
                raise Fail()
            root = root.base
        if isinstance(root, ast.Name) and isinstance(root.symbol, VarSym):
            sym = root.symbol
            if T.holds_sampler(e.ty) and sym.kind in ("uniform", "local", "param") and \
                    "const" not in getattr(sym.decl, "qualifiers", ()):
                # a sampler (or a struct holding one) assigned: an alias, which sema/aliases.py
                # resolves statically (GLSL has no sampler assignment), as cgc does
                self.sampler_writes.add(sym)
                return
            if sym.kind == "uniform" and "const" not in getattr(sym.decl, "qualifiers", ()):
                # Cg: the program works on its own copy of a uniform (cgc keeps the
                # writes in temporaries); the writer declares that copy
                if T.holds_sampler(sym.type):
                    self.error(e.span, f"{what}: cannot assign to uniform '{sym.name}', which holds a sampler")
                    raise Fail()
                sym.written = True
                return
            if sym.is_const or sym.kind in ("const", "uniform"):
                self.error(e.span, f"{what}: cannot assign to const '{sym.name}'")
                raise Fail()
            if sym.kind == "param" and sym.direction == "in":
                sym.written = True   # GLSL allows writing in-parameters too
            return
        self.error(e.span, f"{what} is not assignable")
        raise Fail()

    def expr_Ternary(self, e, scope):
        c = self.check_expr(e.cond, scope)
        live = self.static_truth(c) if isinstance(c.ty, Numeric) and c.ty.is_scalar else None
        a = self.check_arm_expr(e.then, scope, dead=live is False)
        b = self.check_arm_expr(e.other, scope, dead=live is True)
        if a is None or b is None:
            return b if a is None else a     # the dead arm named what cgc never resolves
        ct = c.ty
        if not isinstance(ct, Numeric) or ct.is_matrix:
            self.error(e.cond.span, f"condition of '?:' has type {ct}")
            raise Fail()
        if isinstance(a.ty, Numeric) and isinstance(b.ty, Numeric):
            rt = self.common_numeric(a.ty, b.ty, e.span, "'?:'")
            if ct.is_vector:
                # component-wise select: the branches take the condition's size
                rt = Numeric(rt.base, ct.rows) if not rt.is_scalar or True else rt
                if rt.rows != ct.rows:
                    rt = Numeric(rt.base, ct.rows)
                e.cond = self.convert(c, ct.with_base("bool"))
            else:
                e.cond = self.condition(c)
            e.then = self.coerce(a, rt, a.span, explicit=True)
            e.other = self.coerce(b, rt, b.span, explicit=True)
            e.ty = rt
            return e
        if a.ty == b.ty and ct.is_scalar:
            e.cond = self.condition(c)
            e.then, e.other, e.ty = a, b, a.ty
            return e
        self.error(e.span, f"branches of '?:' have incompatible types {a.ty} and {b.ty}")
        raise Fail()

    def expr_Cast(self, e, scope):
        t = self.resolve_type(e.type, e.dims)
        if isinstance(t, (StructType, Array)) and isinstance(e.operand, ast.Literal) and \
                e.operand.kind in ("int", "float") and e.operand.value == 0:
            return self.zero_value(t, e.span)          # `(out_vertex)0`: every member zero
        v = self.check_expr(e.operand, scope)
        if isinstance(t, Numeric) and isinstance(v.ty, Numeric):
            s = v.ty
            if t.is_vector and s.is_vector and t.rows > s.rows:
                self.error(e.span, f"cannot cast {s} to {t}")
                raise Fail()
            out = self.coerce(v, t, e.span, explicit=True)
            if out is v:
                return v
            return out
        return self.coerce(v, t, e.span, explicit=True)

    def expr_Construct(self, e, scope):
        t = self.resolve_type(e.type, e.dims)
        e.args = [self.check_expr(a, scope) for a in e.args]
        if isinstance(t, Array):
            return self.array_construct(e, t)
        if isinstance(t, StructType):
            if len(e.args) != len(t.fields):
                self.error(e.span, f"constructor of '{t.name}' takes {len(t.fields)} arguments")
                raise Fail()
            e.args = [self.coerce(a, f.type, a.span) for a, f in zip(e.args, t.fields)]
            e.ty = t
            return e
        if not isinstance(t, Numeric):
            self.error(e.span, f"cannot construct a value of type {t}")
            raise Fail()
        return self.finish_construct(e, t)

    def array_construct(self, e, t: Array):
        """`float[](a, b)`, `float2[3](...)`: one argument per element, as GLSL and cgc have it
        (a base may convert, a shape may not: cgc refuses `float2[](1, uv)` and `float[](uv)`).
        It is an array value, as an initializer list is: the writer prints a constructor or, where
        the target has none, one assignment per element."""
        size = len(e.args) if t.size is None else t.size
        if len(e.args) != size:
            self.error(e.span, f"array constructor {t} has {len(e.args)} element{'s' if len(e.args) != 1 else ''}, "
                       f"needs {size}")
            raise Fail()
        items = []
        for i, a in enumerate(e.args):
            s, want = a.ty, t.elem
            same_shape = isinstance(s, Numeric) and isinstance(want, Numeric) and (s.rows, s.cols) == (want.rows, want.cols)
            if not same_shape and self.conversion_cost(s, want) != 0:
                self.error(a.span, f"element {i + 1} of array constructor {t} has type {s}, not {want}")
                raise Fail()
            items.append(self.coerce(a, want, a.span))
        return ast.InitList(e.span, items, ty=Array(t.elem, size), ctor=True)

    def finish_construct(self, e, t: Numeric):
        total = 0
        for a in e.args:
            at = a.ty
            if not isinstance(at, Numeric):
                self.error(a.span, f"constructor argument of type {at} for {t}")
                raise Fail()
            total += at.components
        need = t.components
        if len(e.args) == 1 and e.args[0].ty.is_scalar:
            out = self.convert(e.args[0], t) if not (t.is_scalar and e.args[0].ty == t) else e.args[0]
            if isinstance(out, ast.Convert):
                out.span = e.span
            return out
        if len(e.args) == 1 and isinstance(e.args[0].ty, Numeric) and e.args[0].ty.is_matrix and t.is_matrix:
            return self.coerce(e.args[0], t, e.span, explicit=True)
        if len(e.args) == 1 and not t.is_matrix and total > need and not e.args[0].ty.is_matrix:
            return self.coerce(e.args[0], t, e.span, explicit=True)    # float3(v4): cgc truncates too
        if total != need:
            self.error(e.span, f"{t} constructor needs {need} components, got {total}")
            raise Fail()
        # Constructors convert component bases themselves (GLSL does too), but
        # literals print better as the target base.
        e.args = [self.convert(a, a.ty.with_base(t.base)) if isinstance(a, ast.Literal) else a for a in e.args]
        e.ty = t
        return e

    # ---- calls
    def expr_Call(self, e, scope):
        if e.method_of is not None:
            self.error(e.name_span, f"method call '.{e.name}()' is not supported (Cg interfaces are not translated)")
            raise Fail()
        if e.name in ("emitVertex", "restartStrip") and not self.has_function(e.name):
            from .stages import check_emit
            return check_emit(self, e, scope)
        e.args = [self.check_expr(a, scope) for a in e.args]
        user = self.lookup_functions(e.name)
        if user:
            best = self.resolve_user(e, user)
            if best is not None:
                return best
        if e.name == "mul":
            return self.call_mul(e)
        if e.name in itab.TEXTURE_FUNCS:
            return self.call_texture(e)
        if e.name in itab.PRECISION_LOOKUPS:
            # `h3tex2D(s, uv)`: the lookup, then its first components in that base
            plain, base, n = itab.PRECISION_LOOKUPS[e.name]
            e.name = plain
            v = self.call_texture(e)
            return self.coerce(v, Numeric(base, n if n > 1 else 0), e.span, explicit=True)
        rows = itab.INTRINSICS_BY_NAME.get(e.name)
        if rows:
            return self.call_intrinsic(e, rows)
        if user:
            self.no_overload(e, [self.describe_user(f) for f in user])
        if self.dead:
            self.unresolved += 1
            raise Unresolved()
        self.error(e.name_span, f"undeclared function '{e.name}'")
        raise Fail()

    def describe_user(self, f: FuncSym):
        ps = ", ".join(("" if p.direction == "in" else p.direction + " ") + p.type.cg() for p in f.params)
        return f"{f.name}({ps})"

    def arg_list(self, e):
        return ", ".join(str(a.ty) for a in e.args)

    def no_overload(self, e, candidates):
        arities = {c.count(",") + 1 if "()" not in c else 0 for c in candidates}
        if candidates and len(e.args) not in arities:
            want = " or ".join(str(a) for a in sorted(arities))
            self.error(e.name_span, f"'{e.name}' takes {want} argument{'s' if arities != {1} else ''}, "
                       f"got {len(e.args)}", notes=[f"candidates: {', '.join(candidates)}"])
            raise Fail()
        self.error(e.name_span, f"no matching overload for '{e.name}({self.arg_list(e)})'",
                   notes=[f"candidates: {', '.join(candidates)}"] if candidates else None)
        raise Fail()

    def conversion_cost(self, s: Type, t: Type) -> int | None:
        """How far Cg must stretch to pass an `s` where a `t` is expected (None: it can't)."""
        if s is t or s == t:
            return 0
        if isinstance(s, Numeric) and isinstance(t, Numeric):
            if (s.rows, s.cols) == (t.rows, t.cols):
                if s.is_float and t.is_float:
                    return 1
                return 2
            if s.is_scalar:
                return 3 + (0 if s.base == t.base or (s.is_float and t.is_float) else 1)
            if s.is_vector and t.is_vector and t.rows < s.rows:
                return 6
            if s.is_vector and t.is_scalar:
                return 8
            return None
        if isinstance(s, Sampler) and isinstance(t, Sampler):
            return 0 if s.kind == t.kind else (1 if "" in (s.kind, t.kind) else None)
        if isinstance(s, Array) and isinstance(t, Array):
            return 0 if s.elem == t.elem and (t.size is None or s.size == t.size) else None
        if isinstance(s, StructType) and isinstance(t, StructType):
            return 0 if s.name == t.name and s.fields == t.fields else None
        return None

    def resolve_user(self, e, overloads):
        scored = []
        for f in overloads:
            if len(f.params) != len(e.args):
                continue
            cost = 0
            for a, p in zip(e.args, f.params):
                c = self.conversion_cost(a.ty, p.type)
                if c is None or (p.direction != "in" and c > 1):
                    cost = None
                    break
                cost += c
            if cost is not None:
                scored.append((cost, f))
        if not scored:
            return None
        if len(scored) > 1:
            scored.sort(key=_cost)
        if len(scored) > 1 and scored[0][0] == scored[1][0]:
            self.error(e.name_span, f"ambiguous call to overloaded function '{e.name}({self.arg_list(e)})'",
                       notes=[f"candidates: {self.describe_user(scored[0][1])}, {self.describe_user(scored[1][1])}"])
            raise Fail()
        f = scored[0][1]
        if f.decl.body is None:         # a prototype no definition followed (cgc: C3002)
            self.error(e.name_span, f"call to undefined function '{f.ret.cg()} {self.describe_user(f)}' "
                       "(declared, never defined)")
            raise Fail()
        for i, (a, p) in enumerate(zip(e.args, f.params)):
            if p.type.__class__ is not Numeric:     # (a number parameter takes no sampler: passed() ignores it)
                self.generic_samplers.passed(a, p)
            if p.direction != "in":
                self.require_lvalue(a, f"argument {i + 1} of '{e.name}' ('{p.direction}' parameter)")
            else:
                e.args[i] = self.coerce(a, p.type, a.span)
        e.target = f
        e.ty = f.ret
        self.calls.setdefault(self.current, []).append((f, e.name_span))
        if not f.checked:
            self.worklist.append(f)
        return e
