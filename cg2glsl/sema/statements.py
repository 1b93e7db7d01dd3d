"""Function bodies: statements, local declarations, initializer lists, conditions."""
from __future__ import annotations

from ..syntax import ast
from . import types as T
from .builtins import Fail
from .symbols import Scope, TooDeep, Unresolved, VarSym
from .types import Array, Numeric, StructType, Type


_NONE = frozenset()


class StatementChecker:
    # ---- function bodies
    def check_function(self, f: FuncSym):
        self.own_body(f.decl)        # a working copy's own body: the parsed one stays untouched (syntax/tree_copy.py)
        self.current = f
        scope = Scope(self.globals)
        for p in f.params:
            if p.name in scope.names:
                self.error(p.span, f"duplicate parameter '{p.name}'")
            scope.names[p.name] = p
            if p.decl.default is not None:
                try:
                    p.decl.default = self.coerce(self.check_expr(p.decl.default, scope), p.type, p.decl.default.span)
                except Fail:
                    pass
        body = f.decl.body
        try:
            # parameters and the body's outer block share one scope, as in C:
            # `float4 p` in the body redefines the parameter p
            self.check_block_items(body.body, scope)
        except TooDeep:
            self.current = None
            return
        if f.ret != T.VOID and not self.always_returns(body):
            f.falls_off = True
            self.warn(f.decl.name_span, f"function '{f.name}' may end without returning a value "
                      "(the GLSL returns zeros there)")
        self.current = None

    def always_returns(self, s, depth=0) -> bool:
        if depth > self.MAX_DEPTH:        # checked code is never deeper; stay bounded anyway
            return True
        cls = s.__class__
        if cls is ast.Return:
            return True
        if cls is ast.Jump and s.kind == "discard":
            return True
        if cls is ast.Block:
            depth += 1
            for x in s.body:
                if self.always_returns(x, depth):
                    return True
            return False
        if cls is ast.If:
            return s.other is not None and self.always_returns(s.then, depth + 1) and \
                self.always_returns(s.other, depth + 1)
        return False

    def check_block_items(self, items, scope):
        for i, s in enumerate(items):
            try:
                items[i] = self.check_stmt(s, scope)
            except TooDeep:
                raise
            except Fail:
                pass

    def check_stmt(self, s, scope):
        self.stmt_depth += 1
        try:
            if self.stmt_depth > self.MAX_DEPTH:
                self.sink.error(s.span, f"statements nested more than {self.MAX_DEPTH} deep", code="limit")
                raise TooDeep()
            return self._check_stmt(s, scope)
        finally:
            self.stmt_depth -= 1

    def _check_stmt(self, s, scope):
        cls = s.__class__
        if cls is ast.Block:
            self.check_block_items(s.body, Scope(scope))
        elif cls is ast.DeclStmt:
            if s.struct is not None and s.struct.symbol is None:
                self.declare_struct(s.struct)
            for d in s.decls:
                self.declare_local(d, scope)
        elif cls is ast.ExprStmt:
            s.expr = self.check_expr(s.expr, scope, statement=True)
        elif cls is ast.If:
            s.cond = self.condition(self.check_expr(s.cond, scope))
            live = self.static_truth(s.cond)
            s.then = self.check_arm(s.then, scope, dead=live is False)
            if s.other is not None:
                s.other = self.check_arm(s.other, scope, dead=live is True)
        elif cls is ast.For:
            inner = Scope(scope)
            if s.init is not None:
                s.init = self.check_stmt(s.init, inner)
            if s.cond is not None:
                s.cond = self.condition(self.check_expr(s.cond, inner))
            if s.step is not None:
                s.step = self.check_expr(s.step, inner, statement=True)
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, Scope(inner))
            self.loop_depth -= 1
        elif cls is ast.While:
            s.cond = self.condition(self.check_expr(s.cond, scope))
            self.loop_depth += 1
            s.body = self.check_arm(s.body, scope, dead=self.static_truth(s.cond) is False)
            self.loop_depth -= 1
        elif cls is ast.DoWhile:
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, Scope(scope))
            self.loop_depth -= 1
            s.cond = self.condition(self.check_expr(s.cond, scope))
        elif cls is ast.Jump:
            if s.kind in ("break", "continue") and self.loop_depth == 0:
                self.error(s.span, f"'{s.kind}' outside a loop")
            if s.kind == "discard":
                if self.stage != "fragment":
                    self.error(s.span, "'discard' is only allowed in fragment programs")
        elif cls is ast.Return:
            ret = self.current.ret
            if s.value is None:
                if ret != T.VOID:
                    self.error(s.span, f"function '{self.current.name}' must return a value of type {ret}")
            else:
                v = self.check_expr(s.value, scope)
                if ret == T.VOID:
                    self.error(s.value.span, f"void function '{self.current.name}' cannot return a value")
                else:
                    s.value = self.coerce(v, ret, s.value.span)
        return s

    def check_arm(self, s, scope, dead: bool):
        """A branch (or loop body) in its own scope. cgc removes one that a static condition
        rules out before it resolves names there: undeclared names in it are no error (crt-royale's
        `static const bool sample_orig_luts = true; if (sample_orig_luts) ... else MASK_RESIZE...`).
        Such a branch is dropped; one that resolves stays as written. Type errors still count."""
        if not dead:
            return self.check_stmt(s, Scope(scope))
        before = self.unresolved
        self.dead += 1
        try:
            s = self.check_stmt(s, Scope(scope))
        except Unresolved:
            pass
        finally:
            self.dead -= 1
        return ast.Block(s.span, []) if self.unresolved != before else s

    def declare_local(self, d: ast.VarDecl, scope: Scope):
        t = self.resolve_type(d.type, d.dims, scope)
        q = set(d.qualifiers) if d.qualifiers else _NONE
        if q:
            if "uniform" in q:
                self.error(d.name_span, f"local variable '{d.name}' cannot be uniform")
            for bad in ("in", "out", "inout"):
                if bad in q:
                    self.error(d.name_span, f"'{bad}' is only valid on parameters, not on local variable '{d.name}'")
        if d.semantic is not None and self.stage != "geometry":
            self.warn(d.semantic.span, f"semantic '{d.semantic.name}' on local variable '{d.name}' is ignored")
        is_const = "const" in q
        if d.init is not None:
            try:
                d.init = self.check_init(d.init, t, scope)
                if isinstance(t, Array) and t.size is None and isinstance(d.init.ty, Array):
                    t = d.init.ty
            except Fail:
                d.init = None      # reported; still declare the name so later uses don't cascade
        elif is_const:
            self.error(d.name_span, f"const variable '{d.name}' needs an initializer")
        if isinstance(t, Array) and t.size is None:
            self.error(d.name_span, f"array '{d.name}' needs a size")
        if d.name in scope.names:
            self.error(d.name_span, f"redefinition of '{d.name}'")
        kind = "local"
        sym = VarSym(d.name, t, kind, d.name_span, is_const=is_const, decl=d, order=self.next_order())
        if self.stage == "geometry":
            sym.semantic = d.semantic     # `float2 uv : TEXCOORD0;` names what emitVertex(uv) writes
        if "static" in q:
            sym.kind = "local"   # function-static: GLSL has none; a local keeps the value per call
        if is_const and "static" in q and isinstance(t, Numeric) and t.is_scalar and d.init is not None:
            sym.const_value = self.fold(d.init)   # cgc folds a local `static const`, not a plain `const`
        d.symbol = sym
        self.symbols.append(sym)
        scope.names[d.name] = sym
        if T.holds_sampler(t):
            self.sampler_locals.add(sym)

    def check_init(self, e, t: Type, scope):
        if isinstance(e, ast.InitList):
            return self.check_init_list(e, t, scope)
        if isinstance(t, (StructType, Array)) and _is_zero(e):
            return self.zero_value(t, e.span)      # `out_vertex o = 0;`: every member zero
        v = self.check_expr(e, scope)
        return self.coerce(v, t, e.span)

    def zero_value(self, t: Type, span):
        """The zero of a type, as `(T)0` and `T x = 0` give it: numbers 0, bools false, each member
        and element zero (an initializer list, so every target writes it as it writes `{ ... }`)."""
        if isinstance(t, Numeric):
            return self.convert(ast.Literal(span, "int", 0, "0", ty=T.INT), t)
        if isinstance(t, StructType):
            return ast.InitList(span, [self.zero_value(f.type, span) for f in t.fields], ty=t)
        if isinstance(t, Array) and t.size is not None:
            return ast.InitList(span, [self.zero_value(t.elem, span) for _ in range(t.size)], ty=t, ctor=True)
        self.error(span, f"no zero value for {t}" + (" (it holds a sampler)" if T.holds_sampler(t) else ""))
        raise Fail()

    def flat_array_init(self, e: ast.InitList, t: Array, scope):
        """`float2 a[2] = {1, 2, 3, 4}`: cgc also takes an array of vectors or matrices initialized by
        all its scalars, in order, without inner braces (not a mix, and not for structs: cgc refuses
        those). The regrouped elements, or None where the list is not of that form."""
        per = _scalar_count(t.elem)
        if t.size is None or len(e.items) == t.size or any(isinstance(i, ast.InitList) for i in e.items) or \
                not isinstance(per, int) or per < 2 or len(e.items) != t.size * per:
            if t.size is not None and isinstance(per, str) and len(e.items) == t.size * _scalar_total(t.elem):
                self.error(e.span, f"a flat initializer list for an array of {per}: brace each element "
                           "(cgc refuses it too)")
                raise Fail()
            return None
        values = [self.check_expr(i, scope) for i in e.items]
        if not all(isinstance(v.ty, Numeric) and v.ty.is_scalar for v in values):
            return values
        return self.regroup(values, t, e.span)

    def regroup(self, values: list, t: Type, span):
        if isinstance(t, Numeric):
            return self.finish_construct(ast.Construct(span, ast.TypeRef(t.cg(), span), values), t)
        per = _scalar_count(t.elem)
        items = [self.regroup(values[i * per:(i + 1) * per], t.elem, span) for i in range(t.size)]
        return ast.InitList(span, items, ty=t)

    def check_init_list(self, e: ast.InitList, t: Type, scope):
        """`{ ... }` initializers: arrays, structs, and vectors/matrices by components."""
        if isinstance(t, Array):
            flat = self.flat_array_init(e, t, scope)
            if isinstance(flat, ast.InitList):
                return flat
            if flat is not None:     # checked already: not all scalars, so one item an element
                items = [self.coerce(v, t.elem, v.span) for v in flat]
            else:
                items = [self.check_init(i, t.elem, scope) for i in e.items]
            size = t.size if t.size is not None else len(items)
            if len(items) != size:
                self.error(e.span, f"{len(items)} initializers for an array of {size}")
            e.items = items
            e.ty = Array(t.elem, size)
            return e
        if isinstance(t, StructType):
            if len(e.items) != len(t.fields):
                self.error(e.span, f"{len(e.items)} initializers for struct '{t.name}' of {len(t.fields)} members")
                raise Fail()
            e.items = [self.check_init(i, f.type, scope) for i, f in zip(e.items, t.fields)]
            e.ty = t
            return e
        if isinstance(t, Numeric):
            # {1, 2, 3} for a float3; {{..},{..}} for a matrix: flatten to a constructor
            flat = []
            for i in e.items:
                if isinstance(i, ast.InitList):
                    flat += i.items
                else:
                    flat.append(i)
            args = [self.check_expr(a, scope) for a in flat]
            node = ast.Construct(e.span, ast.TypeRef(t.cg(), e.span), args)
            return self.finish_construct(node, t)
        self.error(e.span, f"initializer list for a value of type {t}")
        raise Fail()

    def condition(self, e):
        """`if (x)`: Cg converts any scalar to bool."""
        t = e.ty
        if isinstance(t, Numeric) and t.is_scalar:
            return e if t.is_bool else self.convert(e, T.BOOL)
        if isinstance(t, Numeric) and t.is_vector:
            self.error(e.span, f"condition has vector type {t}; use any() or all()")
            raise Fail()
        self.error(e.span, f"condition has type {t}, not a scalar")
        raise Fail()



def _is_zero(e) -> bool:
    """The literal 0 (or 0.0) that `(T)0` and `T x = 0` fill a struct or array with."""
    return isinstance(e, ast.Literal) and e.kind in ("int", "float") and e.value == 0


def _scalar_count(t):
    """Scalars in a vector, matrix or array of them (int); a struct's name where one is inside (str)."""
    if isinstance(t, Numeric):
        return t.components
    if isinstance(t, Array) and t.size is not None:
        inner = _scalar_count(t.elem)
        return inner * t.size if isinstance(inner, int) else inner
    if isinstance(t, StructType):
        return f"struct '{t.name}'"
    return None


def _scalar_total(t) -> int:
    """Scalars in any value (structs counted member by member); 0 for what has none."""
    if isinstance(t, Numeric):
        return t.components
    if isinstance(t, Array) and t.size is not None:
        return t.size * _scalar_total(t.elem)
    if isinstance(t, StructType):
        return sum(_scalar_total(f.type) for f in t.fields)
    return 0
