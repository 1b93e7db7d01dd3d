"""Semantic analysis: ast.Module -> Program (typed AST plus facts for the back end).

Every expression gets its Cg type in `.ty`; every implicit Cg conversion is
made explicit as an `ast.Convert` node, so the GLSL writer never re-derives a
type. Only the entry function and what it reaches are checked and emitted:
files that hold several entries (vertex, geometry and fragment programs of
one effect) translate one entry at a time, as cgc does.

Errors are reported into the Sink and analysis goes on, so one run lists
them all; the caller stops before emission if any were reported.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..diagnostics import Sink
from ..source import Span
from ..syntax import ast
from ..tables import intrinsics as itab
from . import types as T
from .builtins import BuiltinCalls, Fail as _Fail
from .types import Array, Numeric, Sampler, StructType, Type

SWIZZLE_SETS = ("xyzw", "rgba", "stpq")


@dataclass(eq=False)
class VarSym:
    name: str
    type: Type
    kind: str                       # uniform | global | const | local | param
    span: Span | None = None
    direction: str = "in"           # in | out | inout (parameters)
    semantic: ast.Semantic | None = None
    is_const: bool = False
    used: bool = False
    decl: object = None             # ast.VarDecl | ast.Param
    const_value: object = None      # folded value of a const scalar, for array sizes
    glsl: str | None = None         # name in the output, set by the namer
    order: int = 0


@dataclass(eq=False)
class FuncSym:
    name: str
    params: list[VarSym]
    ret: Type
    decl: ast.Function
    semantic: ast.Semantic | None = None
    glsl: str | None = None
    checked: bool = False
    order: int = 0
    falls_off: bool = False         # non-void, and some path ends without `return`


@dataclass
class Program:
    """What sema hands to the back end."""
    module: ast.Module
    entry: FuncSym
    stage: str                                     # vertex | fragment
    functions: list[FuncSym]                       # reachable, callees before callers (entry last)
    structs: list[StructType]                      # in declaration order, all that are used
    globals: list[VarSym]                          # used globals (uniform, static, const), in order
    shadow_samplers: set = field(default_factory=set)   # VarSym ids used with shadow lookups
    member_reads: set = field(default_factory=set)  # (StructType, field name) the code reads


class _Scope:
    __slots__ = ("names", "parent")

    def __init__(self, parent=None):
        self.names: dict[str, VarSym] = {}
        self.parent = parent

    def lookup(self, name):
        s = self
        while s is not None:
            v = s.names.get(name)
            if v is not None:
                return v
            s = s.parent
        return None


class TooDeep(_Fail):
    """Nesting beyond MAX_DEPTH: reported once, and the whole function is abandoned."""


ERROR = T.Numeric("float")    # stand-in type after an error, to keep going


def analyze(module: ast.Module, entry_name: str, stage: str | None, sink: Sink) -> Program | None:
    return _Checker(module, sink).run(entry_name, stage)


class _Checker(BuiltinCalls):
    MAX_DEPTH = 200

    def __init__(self, module: ast.Module, sink: Sink):
        self.module = module
        self.sink = sink
        self.structs: dict[str, StructType] = {}
        self.struct_order: list[StructType] = []
        self.typedefs: dict[str, Type] = {}
        self.globals = _Scope()
        self.global_list: list[VarSym] = []
        self.functions: dict[str, list[FuncSym]] = {}
        self.current: FuncSym | None = None
        self.stage = "fragment"
        self.shadow_samplers: set = set()
        self.worklist: list[FuncSym] = []
        self.loop_depth = 0
        self.depth = 0          # expression nesting
        self.stmt_depth = 0     # statement nesting
        self._order = 0
        self._struct_uid = 0
        self.struct_uses: set = set()        # types named inside checked function bodies
        self.calls: dict = {}                 # FuncSym -> [(callee, call span)]
        self.member_reads: set = set()        # (StructType, field) accessed in checked code

    # ---- diagnostics
    def error(self, span, msg, notes=None):
        self.sink.error(span, msg, code="type", notes=notes)

    def warn(self, span, msg):
        self.sink.warning(span, msg, code="type")

    # ---- driver
    def run(self, entry_name: str, stage: str | None) -> Program | None:
        for item in self.module.items:
            try:
                self.declare_top(item)
            except _Fail:
                pass
        cands = self.functions.get(entry_name, [])
        defined = [f for f in cands if f.decl.body is not None]
        if not defined:
            names = sorted(n for n, fs in self.functions.items() if any(f.decl.body for f in fs))
            hint = f"; functions defined: {', '.join(names)}" if names else ""
            self.sink.error(None, f"entry function '{entry_name}' not found{hint}", code="entry")
            return None
        if len(defined) > 1:
            self.error(defined[1].decl.name_span, f"entry function '{entry_name}' is overloaded; "
                       "cannot choose an entry")
            return None
        entry = defined[0]
        self.stage = stage or self.infer_stage(entry)
        self.entry = entry
        self.check_entry_signature(entry)
        self.worklist.append(entry)
        while self.worklist:
            f = self.worklist.pop()
            if not f.checked:
                f.checked = True
                self.check_function(f)
        if self.sink.has_errors:
            return None
        used_funcs = self.call_order(entry)
        if used_funcs is None:
            return None
        used_globals = [g for g in self.global_list if g.used]
        used_structs = self.used_structs(used_funcs, used_globals)
        return Program(self.module, entry, self.stage, used_funcs, used_structs, used_globals,
                       self.shadow_samplers,
                       self.member_reads)

    def call_order(self, entry: FuncSym):
        """Callees before callers (GLSL needs a function declared before its use), else source
        order; None after reporting recursion, which neither Cg profiles nor GLSL allow."""
        order: list[FuncSym] = []
        state: dict = {}

        def visit(f, path):
            state[f] = "active"
            for callee, span in sorted(self.calls.get(f, []), key=lambda c: c[0].order):
                st = state.get(callee)
                if st == "active":
                    chain = " -> ".join(x.name for x in path + [callee])
                    self.error(span, f"recursive call of '{callee.name}' ({chain}): Cg and GLSL have no recursion")
                    return False
                if st is None and not visit(callee, path + [callee]):
                    return False
            state[f] = "done"
            order.append(f)
            return True

        if not visit(entry, [entry]):
            return None
        return order

    def infer_stage(self, entry: FuncSym) -> str:
        """vertex if the entry outputs POSITION; fragment if COLOR/DEPTH (or nothing)."""
        from ..tables.semantics import canonical
        sems = []
        if entry.semantic is not None:
            sems.append(canonical(entry.semantic.name))
        for p in entry.params:
            if p.direction in ("out", "inout"):
                sems += [canonical(s) for s in self.semantics_in(p.type, p.semantic)]
        if isinstance(entry.ret, StructType):
            sems += [canonical(s) for s in self.semantics_in(entry.ret, None)]
        if "POSITION" in sems:
            return "vertex"
        return "fragment"

    def semantics_in(self, t, sem):
        if sem is not None:
            return [sem.name]
        out = []
        if isinstance(t, StructType):
            for f in t.fields:
                if f.semantic:
                    out.append(f.semantic)
                else:
                    out += self.semantics_in(f.type, None)
        return out

    def used_structs(self, funcs, globals_):
        """Structs the output needs, each after the structs its members use."""
        roots = set(self.struct_uses)
        for g in globals_:
            roots.add(g.type)
        for f in funcs:
            roots.add(f.ret)
            roots.update(p.type for p in f.params)
        seen: list[StructType] = []

        def visit(t):
            if isinstance(t, Array):
                visit(t.elem)
            elif isinstance(t, StructType) and t not in seen:
                for fl in t.fields:
                    visit(fl.type)
                seen.append(t)
        for t in self.struct_order:
            if t in roots:
                visit(t)
        for t in roots:
            visit(t)
        return seen

    # ---- declarations
    def next_order(self):
        self._order += 1
        return self._order

    def declare_top(self, item):
        if isinstance(item, ast.TypeRef):          # `struct X {...};`
            self.resolve_type(item, [])
        elif isinstance(item, ast.Typedef):
            t = self.resolve_type(item.type, item.dims)
            if isinstance(t, StructType) and item.type.struct is not None and item.type.struct.name is None:
                # `typedef struct { ... } Layer;`: the struct is called Layer
                named = StructType(item.name, t.fields, t.uid)
                self.struct_order[self.struct_order.index(t)] = named
                item.type.struct.symbol = named
                t = named
            self.typedefs[item.name] = t
        elif isinstance(item, ast.GlobalDecl):
            for d in item.decls:
                self.declare_global(d)
        elif isinstance(item, ast.Function):
            self.declare_function(item)

    def declare_global(self, d: ast.VarDecl):
        t = self.resolve_type(d.type, d.dims)
        q = set(d.qualifiers)
        if "static" in q:
            kind = "const" if "const" in q else "global"
        elif "const" in q and d.init is not None and "uniform" not in q:
            kind = "const"
        else:
            kind = "uniform"       # Cg: a non-static global is a uniform parameter
        if isinstance(t, Sampler):
            kind = "uniform"
        sym = VarSym(d.name, t, kind, d.name_span, semantic=d.semantic, is_const=kind in ("const", "uniform"),
                     decl=d, order=self.next_order())
        if d.init is not None:
            if kind == "uniform" and isinstance(t, Sampler):
                self.warn(d.init.span, f"initializer of sampler '{d.name}' ignored (a sampler state block: "
                          "the application sets texture state)")
                d.init = None
            else:
                scope = _Scope(self.globals)
                try:
                    d.init = self.check_init(d.init, t, scope)
                    if isinstance(t, Array) and t.size is None and isinstance(d.init.ty, Array):
                        sym.type = t = d.init.ty        # `float2 offsets[] = {...}`
                    if kind == "const" and isinstance(t, Numeric) and t.is_scalar:
                        sym.const_value = self.fold(d.init)
                except _Fail:
                    d.init = None
        d.symbol = sym
        if d.name in self.globals.names:
            self.error(d.name_span, f"redefinition of '{d.name}'")
        self.globals.names[d.name] = sym
        self.global_list.append(sym)

    def declare_function(self, fn: ast.Function):
        ret = self.resolve_type(fn.ret, [])
        params = []
        for p in fn.params:
            pt = self.resolve_type(p.type, p.dims)
            q = set(p.qualifiers)
            direction = "inout" if "inout" in q else "out" if "out" in q else "in"
            kind = "uniform" if "uniform" in q else "param"
            v = VarSym(p.name, pt, kind, p.span, direction, p.semantic, decl=p)
            p.symbol = v
            params.append(v)
        sym = FuncSym(fn.name, params, ret, fn, fn.semantic, order=self.next_order())
        fn.symbol = sym
        overloads = self.functions.setdefault(fn.name, [])
        for other in overloads:
            if [p.type for p in other.params] == [p.type for p in params]:
                if other.decl.body is None and fn.body is not None:
                    overloads.remove(other)          # a prototype, now defined
                    sym.order = other.order
                    break
                if fn.body is None:
                    return                            # a later prototype of a defined function
                if other.decl.body is not None:
                    self.error(fn.name_span, f"redefinition of function '{fn.name}'")
                    return
        overloads.append(sym)

    def resolve_type(self, tref: ast.TypeRef, dims) -> Type:
        if tref.struct is not None:
            t = self.declare_struct(tref.struct)
        else:
            name = tref.name
            t = T.builtin_type(name)
            if t is None:
                t = self.structs.get(name) or self.typedefs.get(name)
            if t is None:
                if name.startswith("AttribArray<"):
                    t = T.Array(T.builtin_type(name[12:-1]) or ERROR, None)
                else:
                    self.error(tref.span, f"unknown type '{name}'")
                    raise _Fail()
        if self.current is not None:
            self.struct_uses.add(t.elem if isinstance(t, Array) else t)
        for d in reversed(dims):
            size = None
            if d is not None:
                size = self.const_int(d)
            t = Array(t, size)
        return t

    def declare_struct(self, sd: ast.StructDef) -> StructType:
        fields = []
        names = set()
        for f in sd.fields:
            ft = self.resolve_type(f.type, f.dims)
            if f.name in names:
                self.error(f.span, f"duplicate member '{f.name}' in struct '{sd.name}'")
            names.add(f.name)
            fields.append(T.Field(f.name, ft, f.semantic.name if f.semantic else None))
        self._struct_uid += 1
        st = StructType(sd.name or f"anon_struct{self._struct_uid}", tuple(fields), self._struct_uid)
        if sd.name:
            self.structs[sd.name] = st
        self.struct_order.append(st)
        sd.symbol = st
        return st

    def const_int(self, e) -> int | None:
        try:
            e2 = self.check_expr(e, _Scope(self.globals))
        except _Fail:
            return None
        v = self.fold(e2)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and int(v) == v and v > 0:
            return int(v)
        self.error(e.span, "array size must be a positive integer constant")
        return None

    def fold(self, e):
        """Value of a constant scalar expression, or None."""
        if isinstance(e, ast.Literal):
            return e.value
        if isinstance(e, ast.Convert):
            v = self.fold(e.operand)
            if v is None:
                return None
            if isinstance(e.ty, Numeric) and e.ty.is_scalar:
                return float(v) if e.ty.is_float else int(v) if e.ty.is_int else bool(v)
            return None
        if isinstance(e, ast.Name) and isinstance(e.symbol, VarSym) and e.symbol.kind == "const":
            return e.symbol.const_value
        if isinstance(e, ast.Unary) and e.op in "-+":
            v = self.fold(e.operand)
            return None if v is None else (-v if e.op == "-" else v)
        if isinstance(e, ast.Binary) and e.op in ("+", "-", "*", "/"):
            a, b = self.fold(e.left), self.fold(e.right)
            if a is None or b is None:
                return None
            try:
                if e.op == "+":
                    return a + b
                if e.op == "-":
                    return a - b
                if e.op == "*":
                    return a * b
                if isinstance(a, int) and isinstance(b, int):
                    return int(a / b)
                return a / b
            except ZeroDivisionError:
                return None
        return None

    # ---- entry interface checks (binding semantics themselves are lowered later)
    def check_entry_signature(self, f: FuncSym):
        for p in f.params:
            if p.kind == "uniform":
                continue
            if isinstance(p.type, Sampler):
                p.kind = "uniform"     # a sampler parameter is uniform by nature
                continue
            if p.semantic is None and not self.all_fields_bound(p.type):
                self.error(p.span, f"varying parameter '{p.name}' of entry '{f.name}' has no binding "
                           "semantic (add e.g. ': TEXCOORD0', or declare it 'uniform')")

    def all_fields_bound(self, t) -> bool:
        if isinstance(t, StructType):
            return all(fl.semantic or self.all_fields_bound(fl.type) for fl in t.fields)
        return False

    # ---- function bodies
    def check_function(self, f: FuncSym):
        self.current = f
        scope = _Scope(self.globals)
        for p in f.params:
            if p.name in scope.names:
                self.error(p.span, f"duplicate parameter '{p.name}'")
            scope.names[p.name] = p
            if p.decl.default is not None:
                try:
                    p.decl.default = self.coerce(self.check_expr(p.decl.default, scope), p.type, p.decl.default.span)
                except _Fail:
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
            except _Fail:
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
            self.check_block_items(s.body, _Scope(scope))
        elif isinstance(s, ast.DeclStmt):
            if s.struct is not None and s.struct.symbol is None:
                self.declare_struct(s.struct)
            for d in s.decls:
                self.declare_local(d, scope)
        elif isinstance(s, ast.ExprStmt):
            s.expr = self.check_expr(s.expr, scope, statement=True)
        elif isinstance(s, ast.If):
            s.cond = self.condition(self.check_expr(s.cond, scope))
            s.then = self.check_stmt(s.then, _Scope(scope))
            if s.other is not None:
                s.other = self.check_stmt(s.other, _Scope(scope))
        elif isinstance(s, ast.For):
            inner = _Scope(scope)
            if s.init is not None:
                s.init = self.check_stmt(s.init, inner)
            if s.cond is not None:
                s.cond = self.condition(self.check_expr(s.cond, inner))
            if s.step is not None:
                s.step = self.check_expr(s.step, inner, statement=True)
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, _Scope(inner))
            self.loop_depth -= 1
        elif isinstance(s, ast.While):
            s.cond = self.condition(self.check_expr(s.cond, scope))
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, _Scope(scope))
            self.loop_depth -= 1
        elif isinstance(s, ast.DoWhile):
            self.loop_depth += 1
            s.body = self.check_stmt(s.body, _Scope(scope))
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

    def declare_local(self, d: ast.VarDecl, scope: _Scope):
        t = self.resolve_type(d.type, d.dims)
        q = set(d.qualifiers)
        if "uniform" in q:
            self.error(d.name_span, f"local variable '{d.name}' cannot be uniform")
        for bad in ("in", "out", "inout"):
            if bad in q:
                self.error(d.name_span, f"'{bad}' is only valid on parameters, not on local variable '{d.name}'")
        if d.semantic is not None:
            self.warn(d.semantic.span, f"semantic '{d.semantic.name}' on local variable '{d.name}' is ignored")
        is_const = "const" in q
        if d.init is not None:
            try:
                d.init = self.check_init(d.init, t, scope)
                if isinstance(t, Array) and t.size is None and isinstance(d.init.ty, Array):
                    t = d.init.ty
            except _Fail:
                d.init = None      # reported; still declare the name so later uses don't cascade
        elif is_const:
            self.error(d.name_span, f"const variable '{d.name}' needs an initializer")
        if isinstance(t, Array) and t.size is None:
            self.error(d.name_span, f"array '{d.name}' needs a size")
        if d.name in scope.names:
            self.error(d.name_span, f"redefinition of '{d.name}'")
        kind = "local"
        sym = VarSym(d.name, t, kind, d.name_span, is_const=is_const, decl=d, order=self.next_order())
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
                raise _Fail()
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
        raise _Fail()

    def condition(self, e):
        """`if (x)`: Cg converts any scalar to bool."""
        t = e.ty
        if isinstance(t, Numeric) and t.is_scalar:
            return e if t.is_bool else self.convert(e, T.BOOL)
        if isinstance(t, Numeric) and t.is_vector:
            self.error(e.span, f"condition has vector type {t}; use any() or all()")
            raise _Fail()
        self.error(e.span, f"condition has type {t}, not a scalar")
        raise _Fail()

    # ---- conversions
    def convert(self, e, t):
        if e.ty == t:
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
        if s == t:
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
            raise _Fail()
        if isinstance(s, Sampler) and isinstance(t, Sampler):
            if s.kind == t.kind or t.kind == "" or s.kind == "":
                return e
        if isinstance(s, Array) and isinstance(t, Array):
            if s.elem == t.elem and (t.size is None or s.size == t.size):
                return e
        if isinstance(s, StructType) and isinstance(t, StructType) and s.name == t.name and s.fields == t.fields:
            return e
        self.error(span, f"cannot convert {s} to {t}")
        raise _Fail()

    # ---- expressions
    def check_expr(self, e, scope, statement=False):
        self.depth += 1
        try:
            if self.depth > self.MAX_DEPTH:
                self.sink.error(e.span, f"expression nested more than {self.MAX_DEPTH} deep", code="limit")
                raise _Fail()
            method = getattr(self, "expr_" + type(e).__name__)
            out = method(e, scope)
            if out.ty is None:
                out.ty = ERROR
            return out
        finally:
            self.depth -= 1

    def expr_Literal(self, e, scope):
        e.ty = {"float": T.FLOAT, "int": T.INT, "bool": T.BOOL}[e.kind]
        if e.kind == "float" and e.text[-1:] in "hH":
            e.ty = T.HALF
        elif e.kind == "float" and e.text[-1:] in "xX":
            e.ty = Numeric("fixed")
        return e

    def expr_Name(self, e, scope):
        sym = scope.lookup(e.name)
        if sym is None:
            if e.name in self.functions or e.name in itab.ALL_NAMES:
                self.error(e.span, f"'{e.name}' is a function; call it with (...)")
            else:
                self.error(e.span, f"undeclared identifier '{e.name}'")
            raise _Fail()
        sym.used = True
        e.symbol = sym
        e.ty = sym.type
        return e

    def expr_Convert(self, e, scope):
        return e

    def expr_InitList(self, e, scope):
        self.error(e.span, "an initializer list is only allowed in a declaration")
        raise _Fail()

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
                raise _Fail()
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
        self.error(e.name_span, f"type {bt} has no member '{e.name}'")
        raise _Fail()

    def parse_swizzle(self, name, size, span, bt):
        if len(name) > 4:
            self.error(span, f"invalid swizzle '.{name}': at most 4 components")
            raise _Fail()
        for letters in SWIZZLE_SETS:
            if all(c in letters for c in name):
                comps = tuple(letters.index(c) for c in name)
                bad = [name[i] for i, c in enumerate(comps) if c >= size]
                if bad:
                    self.error(span, f"invalid swizzle '.{name}' of {bt}: component '{bad[0]}' "
                               f"is beyond its {size} component{'s' if size > 1 else ''}")
                    raise _Fail()
                return comps
        self.error(span, f"invalid swizzle '.{name}' of {bt} (components are xyzw or rgba, not mixed)")
        raise _Fail()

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
            raise _Fail()
        if len(pairs) > 4:
            self.error(span, f"matrix swizzle '.{name}' selects more than 4 elements")
            raise _Fail()
        for r, c in pairs:
            if r >= mt.rows or c >= mt.cols:
                self.error(span, f"matrix swizzle '.{name}' is outside {mt}")
                raise _Fail()
        return tuple(pairs)

    def expr_Index(self, e, scope):
        e.base = self.check_expr(e.base, scope)
        idx = self.check_expr(e.index, scope)
        it = idx.ty
        if not (isinstance(it, Numeric) and it.is_scalar and not it.is_bool):
            self.error(e.index.span, f"array index must be a scalar number, not {it}")
            raise _Fail()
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
            raise _Fail()
        return e

    def expr_Unary(self, e, scope):
        e.operand = self.check_expr(e.operand, scope)
        t = e.operand.ty
        if not isinstance(t, Numeric):
            self.error(e.span, f"operator '{e.op[:2] if e.op[0] in '+-' and len(e.op) > 1 else e.op}' "
                       f"cannot be applied to {t}")
            raise _Fail()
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
                raise _Fail()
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
        raise _Fail()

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
            raise _Fail()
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
                raise _Fail()
            e.left = self.coerce(e.left, ct, e.left.span, explicit=True)
            e.right = self.coerce(e.right, ct, e.right.span, explicit=True)
            e.ty = ct.with_base("bool")
            return e
        if op in ("&", "|", "^", "<<", ">>"):
            if not (a.is_int or a.is_bool) or not (b.is_int or b.is_bool):
                self.error(e.span, f"operands of '{op}' must be integers, not {a} and {b}")
                raise _Fail()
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
            raise _Fail()
        e.left = self.coerce(e.left, Numeric(rt.base, e.left.ty.rows, e.left.ty.cols) if e.left.ty.is_scalar
                             else rt, e.left.span, explicit=True)
        e.right = self.coerce(e.right, Numeric(rt.base, e.right.ty.rows, e.right.ty.cols) if e.right.ty.is_scalar
                              else rt, e.right.span, explicit=True)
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
                raise _Fail()
            vt = v.ty
            if vt.is_scalar:
                e.value = self.convert(v, Numeric(tt.base))
            else:
                e.value = self.coerce(v, tt, e.value.span)
        e.ty = tt
        return e

    def require_lvalue(self, e, what):
        root = e
        while isinstance(root, (ast.Member, ast.Index)):
            if isinstance(root, ast.Member) and root.swizzle is not None and len(set(root.swizzle)) != len(root.swizzle):
                self.error(root.name_span, f"{what}: swizzle '.{root.name}' repeats a component")
                raise _Fail()
            if isinstance(root, ast.Member) and root.matrix_swizzle is not None and \
                    len(set(root.matrix_swizzle)) != len(root.matrix_swizzle):
                self.error(root.name_span, f"{what}: matrix swizzle '.{root.name}' repeats an element")
                raise _Fail()
            root = root.base
        if isinstance(root, ast.Name) and isinstance(root.symbol, VarSym):
            sym = root.symbol
            if sym.kind == "uniform":
                self.error(e.span, f"{what}: cannot assign to uniform '{sym.name}'")
                raise _Fail()
            if sym.is_const or sym.kind == "const":
                self.error(e.span, f"{what}: cannot assign to const '{sym.name}'")
                raise _Fail()
            if sym.kind == "param" and sym.direction == "in":
                sym.written = True   # GLSL allows writing in-parameters too
            return
        self.error(e.span, f"{what} is not assignable")
        raise _Fail()

    def expr_Ternary(self, e, scope):
        c = self.check_expr(e.cond, scope)
        a = self.check_expr(e.then, scope)
        b = self.check_expr(e.other, scope)
        ct = c.ty
        if not isinstance(ct, Numeric) or ct.is_matrix:
            self.error(e.cond.span, f"condition of '?:' has type {ct}")
            raise _Fail()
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
        raise _Fail()

    def expr_Cast(self, e, scope):
        t = self.resolve_type(e.type, e.dims)
        v = self.check_expr(e.operand, scope)
        if isinstance(t, Numeric) and isinstance(v.ty, Numeric):
            s = v.ty
            if t.is_vector and s.is_vector and t.rows > s.rows:
                self.error(e.span, f"cannot cast {s} to {t}")
                raise _Fail()
            out = self.coerce(v, t, e.span, explicit=True)
            if out is v:
                return v
            return out
        return self.coerce(v, t, e.span, explicit=True)

    def expr_Construct(self, e, scope):
        t = self.resolve_type(e.type, [])
        e.args = [self.check_expr(a, scope) for a in e.args]
        if isinstance(t, StructType):
            if len(e.args) != len(t.fields):
                self.error(e.span, f"constructor of '{t.name}' takes {len(t.fields)} arguments")
                raise _Fail()
            e.args = [self.coerce(a, f.type, a.span) for a, f in zip(e.args, t.fields)]
            e.ty = t
            return e
        if not isinstance(t, Numeric):
            self.error(e.span, f"cannot construct a value of type {t}")
            raise _Fail()
        return self.finish_construct(e, t)

    def finish_construct(self, e, t: Numeric):
        total = 0
        for a in e.args:
            at = a.ty
            if not isinstance(at, Numeric):
                self.error(a.span, f"constructor argument of type {at} for {t}")
                raise _Fail()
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
            raise _Fail()
        # Constructors convert component bases themselves (GLSL does too), but
        # literals print better as the target base.
        e.args = [self.convert(a, a.ty.with_base(t.base)) if isinstance(a, ast.Literal) else a for a in e.args]
        e.ty = t
        return e

    # ---- calls
    def expr_Call(self, e, scope):
        if e.method_of is not None:
            self.error(e.name_span, f"method call '.{e.name}()' is not supported (Cg interfaces are not translated)")
            raise _Fail()
        e.args = [self.check_expr(a, scope) for a in e.args]
        user = self.functions.get(e.name)
        if user:
            best = self.resolve_user(e, user)
            if best is not None:
                return best
        if e.name == "mul":
            return self.call_mul(e)
        if e.name in itab.TEXTURE_FUNCS:
            return self.call_texture(e)
        rows = itab.INTRINSICS_BY_NAME.get(e.name)
        if rows:
            return self.call_intrinsic(e, rows)
        if user:
            self.no_overload(e, [self.describe_user(f) for f in user])
        self.error(e.name_span, f"undeclared function '{e.name}'")
        raise _Fail()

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
            raise _Fail()
        self.error(e.name_span, f"no matching overload for '{e.name}({self.arg_list(e)})'",
                   notes=[f"candidates: {', '.join(candidates)}"] if candidates else None)
        raise _Fail()

    def conversion_cost(self, s: Type, t: Type) -> int | None:
        """How far Cg must stretch to pass an `s` where a `t` is expected (None: it can't)."""
        if s == t:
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
        scored.sort(key=lambda x: x[0])
        if len(scored) > 1 and scored[0][0] == scored[1][0]:
            self.error(e.name_span, f"ambiguous call to overloaded function '{e.name}({self.arg_list(e)})'",
                       notes=[f"candidates: {self.describe_user(scored[0][1])}, {self.describe_user(scored[1][1])}"])
            raise _Fail()
        f = scored[0][1]
        for i, (a, p) in enumerate(zip(e.args, f.params)):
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
