"""Function bodies: statements, local declarations, initializer lists, conditions."""
from __future__ import annotations

from ..syntax import ast
from . import types as T
from .builtins import Fail
from .symbols import Scope, TooDeep, VarSym
from .types import Array, Numeric, StructType, Type


class StatementChecker:
    # ---- function bodies
    def check_function(self, f: FuncSym):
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
        if isinstance(s, ast.Return):
            return True
        if isinstance(s, ast.Jump) and s.kind == "discard":
            return True
        if isinstance(s, ast.Block):
            return any(self.always_returns(x, depth + 1) for x in s.body)
        if isinstance(s, ast.If):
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
        if isinstance(s, ast.Block):
            self.check_block_items(s.body, Scope(scope))
        elif isinstance(s, ast.DeclStmt):
            if s.struct is not None and s.struct.symbol is None:
                self.declare_struct(s.struct)
            for d in s.decls:
                self.declare_local(d, scope)
        elif isinstance(s, ast.ExprStmt):
            s.expr = self.check_expr(s.expr, scope, statement=True)
        elif isinstance(s, ast.If):
            s.cond = self.condition(self.check_expr(s.cond, scope))
            s.then = self.check_stmt(s.then, Scope(scope))
            if s.other is not None:
                s.other = self.check_stmt(s.other, Scope(scope))
        elif isinstance(s, ast.For):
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
        elif isinstance(s, ast.While):
            s.cond = self.condition(self.check_expr(s.cond, scope))
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, Scope(scope))
            self.loop_depth -= 1
        elif isinstance(s, ast.DoWhile):
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, Scope(scope))
            self.loop_depth -= 1
            s.cond = self.condition(self.check_expr(s.cond, scope))
        elif isinstance(s, ast.Jump):
            if s.kind in ("break", "continue") and self.loop_depth == 0:
                self.error(s.span, f"'{s.kind}' outside a loop")
            if s.kind == "discard":
                if self.stage != "fragment":
                    self.error(s.span, "'discard' is only allowed in fragment programs")
        elif isinstance(s, ast.Return):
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

    def declare_local(self, d: ast.VarDecl, scope: Scope):
        t = self.resolve_type(d.type, d.dims)
        q = set(d.qualifiers)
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
        if is_const and isinstance(t, Numeric) and t.is_scalar and d.init is not None:
            sym.const_value = self.fold(d.init)
        d.symbol = sym
        scope.names[d.name] = sym

    def check_init(self, e, t: Type, scope):
        if isinstance(e, ast.InitList):
            return self.check_init_list(e, t, scope)
        v = self.check_expr(e, scope)
        return self.coerce(v, t, e.span)

    def check_init_list(self, e: ast.InitList, t: Type, scope):
        """`{ ... }` initializers: arrays, structs, and vectors/matrices by components."""
        if isinstance(t, Array):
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

