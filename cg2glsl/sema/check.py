"""Semantic analysis: ast.Module -> Program (typed AST plus facts for the back end).

Every expression gets its Cg type in `.ty`; every implicit Cg conversion is
made explicit as an `ast.Convert` node, so the GLSL writer never re-derives a
type. Only the entry function and what it reaches are checked and emitted:
files that hold several entries (vertex, geometry and fragment programs of
one effect) translate one entry at a time, as cgc does.

Errors are reported into the Sink and analysis goes on, so one run lists
them all; the caller stops before emission if any were reported.

This module declares and drives; function bodies are checked by the mixed-in
statements.py, expressions.py and builtins.py; symbols.py holds what sema hands on.
"""
from __future__ import annotations

from ..diagnostics import Sink
from ..syntax import ast
from . import stages as ST
from . import types as T
from .aliases import resolve_sampler_aliases
from .builtins import BuiltinCalls, Fail
from .dead_uniforms import unread_uniforms_to_globals
from .expressions import ExpressionChecker, literal_type
from .samplers import GenericSamplers
from .statements import StatementChecker
from .symbols import ERROR, FuncSym, Program, Scope, VarSym, release_symbols
from .types import Array, Numeric, Sampler, StructType, Type

__all__ = ["FuncSym", "Program", "VarSym", "analyze"]
_BUILTIN = T._BUILTIN_CACHE

_FOLD_OPS = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b,
             "<": lambda a, b: a < b, ">": lambda a, b: a > b, "<=": lambda a, b: a <= b,
             ">=": lambda a, b: a >= b, "==": lambda a, b: a == b, "!=": lambda a, b: a != b,
             "&&": lambda a, b: bool(a) and bool(b), "||": lambda a, b: bool(a) or bool(b)}


def analyze(module: ast.Module, entry_name: str, stage: str | None, sink: Sink,
            options=None, work=None) -> Program | None:
    """`options`: cgc-style profile options for geometry and tessellation entries (sema/stages.py).
    `work`: the syntax/tree_copy.WorkingCopy whose `module` this is: sema has it copy a function's head
    as it declares the function (`own_function`) and its body before checking it (`own_body`), so the
    parsed tree stays untouched. None: `module` is sema's to annotate (_InPlace)."""
    checker = _Checker(module, sink, ST.parse_options(options), work or _InPlace)
    prog = None
    try:
        prog = checker.run(entry_name, stage)
        return prog
    finally:
        if prog is None:
            release_symbols(checker.symbols)     # no program: nothing reads them (Program.release)


class _Checker(StatementChecker, ExpressionChecker, BuiltinCalls):
    # Expressions and statements nested deeper than this are an error ("nested more than N deep").
    # Ordinary code (a sum of 10,000 terms, 1,000 nested blocks) stays well below it; deeper than
    # Python's default recursion allows is translated in a deep thread (compiler.deep_call).
    MAX_DEPTH = 20_000

    def __init__(self, module: ast.Module, sink: Sink, options: dict | None = None, work=None):
        self.module = module
        work = work or _InPlace
        self.own_body = work.own_body
        self.own_function = work.own_function
        self.own_decl = work.own_decl
        self.options = options or {}
        self.stage_info: ST.StageInfo | None = None
        self.attrib_size: int | None = None   # length of AttribArray<T> (the entry's primitive or patch)
        self.sink = sink
        self.structs: dict[str, StructType] = {}
        self.struct_order: list[StructType] = []
        self.top_structs: dict[str, StructType] = {}
        self.typedefs: dict[str, Type] = {}
        self.globals = Scope()
        self.global_list: list[VarSym] = []
        self.literal_globals: list = []     # (symbol, parsed GlobalDecl, index): _declare_literals
        self.functions: dict[str, list[FuncSym]] = {}   # declared; see lookup_functions
        # name -> [(parsed function, return type, parameter types, order)]: functions whose declaration
        # waits until a call or the entry names them (_defer)
        self.deferred: dict[str, list] = {}
        self.entry_name = ""
        self.current: FuncSym | None = None
        self.stage = "fragment"
        self.shadow_samplers: set = set()
        self.generic_samplers = GenericSamplers()   # `sampler` resolved from its lookups
        self.worklist: list[FuncSym] = []
        self.loop_depth = 0
        self.depth = 0          # expression nesting
        self.stmt_depth = 0     # statement nesting
        self._order = 0
        self._struct_uid = 0
        self.struct_uses: set = set()        # types named inside checked function bodies
        self.calls: dict = {}                 # FuncSym -> [(callee, call span)]
        self.member_reads: set = set()        # (StructType, field) accessed in checked code
        self.sampler_writes: set = set()      # VarSyms whose sampler-typed parts are assigned
        self.sampler_locals: set = set()      # locals holding samplers (sema/aliases.py)
        self.dead = 0                         # > 0 inside a branch a static condition rules out
        self.unresolved = 0                   # names left unresolved there (not errors: cgc's rule)
        self.symbols: list = []               # every symbol with a `decl` (Program.symbols)

    # ---- diagnostics
    def error(self, span, msg, notes=None):
        self.sink.error(span, msg, code="type", notes=notes)

    def warn(self, span, msg):
        self.sink.warning(span, msg, code="type")

    # ---- driver
    def run(self, entry_name: str, stage: str | None) -> Program | None:
        self.entry_name = entry_name
        fn = self.prescan_entry(entry_name, stage)
        if fn is not None:
            stage = stage or ST.qualifier_stage(fn.qualifiers)
            if stage in ST.STAGES[2:]:
                self.stage_info = ST.stage_info(fn, stage, self.options, self.sink)
                self.attrib_size = self.stage_info.array_size
        function, defer = ast.Function, self._defer
        for item in self.module.items:      # (own_function replaces the item it is at: the walk goes on)
            try:
                if item.__class__ is function:      # declare_top's most frequent case, without its call
                    if not defer(item):
                        self.declare_function(self.own_function(item))
                else:
                    self.declare_top(item)
            except Fail:
                pass
        cands = self.lookup_functions(entry_name) or []
        defined = [f for f in cands if f.decl.body is not None]
        if not defined:
            for name in list(self.deferred):
                self.lookup_functions(name)
            names = sorted(n for n, fs in self.functions.items() if any(f.decl.body for f in fs))
            hint = f"; functions defined: {', '.join(names)}" if names else ""
            self.sink.error(None, f"entry function '{entry_name}' not found{hint}", code="entry")
            return None
        if len(defined) > 1 and fn is not None:
            # `gp5tcp ... main` and `gp5tep ... main` in one effect: the stage picks one
            defined = [f for f in defined if f.decl is fn]
        if len(defined) > 1:
            self.error(defined[1].decl.name_span, f"entry function '{entry_name}' is overloaded; "
                       "cannot choose an entry")
            return None
        entry = defined[0]
        self.stage = stage or self.infer_stage(entry)
        if self.stage in ST.STAGES[2:] and self.stage_info is None:
            self.stage_info = ST.stage_info(entry.decl, self.stage, self.options, self.sink)
        self.entry = entry
        self.check_entry_signature(entry)
        self.worklist.append(entry)
        while self.worklist:
            f = self.worklist.pop()
            if not f.checked:
                f.checked = True
                self.check_function(f)
        self.reached_globals()
        self.own_literal_globals()
        self.generic_samplers.resolve(self.error)
        if self.sink.has_errors:
            return None
        used_funcs = self.call_order(entry)
        if used_funcs is None:
            return None
        if not resolve_sampler_aliases(self, entry, used_funcs):
            return None
        unread_uniforms_to_globals(self, entry, used_funcs)
        used_globals = [g for g in self.global_list if g.used]
        used_structs = self.used_structs(used_funcs, used_globals)
        if self.stage == "geometry" and not ST.max_vertices(self, entry):
            return None
        return Program(self.module, entry, self.stage, used_funcs, used_structs, used_globals,
                       self.shadow_samplers,
                       self.member_reads, self.stage_info, self.symbols)

    def prescan_entry(self, name: str, stage: str | None):
        """The entry's declaration before anything is declared, for its profile modifiers (which size
        every AttribArray); with several definitions, the one whose modifiers name `stage`."""
        function = ast.Function
        fns = [self.own_function(it) for it in self.module.items if it.__class__ is function
               and it.name == name and it.body is not None]
        if len(fns) > 1:
            fns = [f for f in fns if ST.qualifier_stage(f.qualifiers) == stage] if stage else []
        return fns[0] if len(fns) == 1 else None

    def call_order(self, entry: FuncSym):
        """Callees before callers (GLSL needs a function declared before its use), else source
        order; None after reporting recursion, which neither Cg profiles nor GLSL allow."""
        order: list[FuncSym] = []
        if not self._visit_calls(entry, [entry], {}, order):
            return None
        return order

    def _visit_calls(self, f, path, state, order) -> bool:
        """call_order's depth-first walk (a method, not a closure: a recursive closure is a cycle that
        would keep the checker and its tree alive until the collector runs, see Program.symbols)."""
        state[f] = "active"
        for callee, span in sorted(self.calls.get(f, []), key=lambda c: c[0].order):
            st = state.get(callee)
            if st == "active":
                chain = " -> ".join(x.name for x in path + [callee])
                self.error(span, f"recursive call of '{callee.name}' ({chain}): Cg and GLSL have no recursion")
                return False
            if st is None and not self._visit_calls(callee, path + [callee], state, order):
                return False
        state[f] = "done"
        order.append(f)
        return True

    def infer_stage(self, entry: FuncSym) -> str:
        """Its profile modifiers' stage; else vertex if the entry outputs POSITION; fragment if
        COLOR/DEPTH (or nothing)."""
        from ..tables.semantics import canonical
        named = ST.qualifier_stage(entry.decl.qualifiers)
        if named:
            return named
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
        for t in self.struct_order:
            if t in roots:
                _visit_struct(t, seen)
        for t in roots:
            _visit_struct(t, seen)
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
            if item.struct is None and self._declare_literals(item):
                return
            for d in self.own_decl(item).decls:
                self.declare_global(d)
        elif isinstance(item, ast.Function):
            if not self._defer(item):
                self.declare_function(self.own_function(item))

    # Functions are declared when first looked up (lookup_functions: a call, the entry), so never where
    # no entry reaches them (most of a big shared header's), wherever their declaration can wait: their
    # return and parameter types are names that resolve here, without array sizes (which would check
    # expressions) or inline structs, and their name is not the entry's. Such a declaration is kept as a
    # record (parsed function, return type, parameter types, order): the types as they resolve at this
    # point of the file, its place in the declaration order. Overloads, prototypes and redefinitions
    # are weighed on the records as declare_function weighs symbols, reporting the same error at the
    # same point; the records left are the overload list declare_function would have left, and
    # lookup_functions makes the symbols declare_function would have made. A function of a name that
    # cannot wait is declared at once, after the records of its name (declare_function weighs it
    # against them), and so are the later ones of that name.
    def _defer(self, fn: ast.Function) -> bool:
        name = fn.name
        if name == self.entry_name or name in self.functions:
            return False
        # _quiet_type of the return and parameter types, inline (this runs for every function of every
        # header an entry includes): a built-in name is one lookup, a struct or typedef name three
        quiet = self._quiet_type
        tref = fn.ret
        ret = _BUILTIN.get(tref.name) if tref.struct is None else None
        if ret is None:
            ret = quiet(tref)
        types = [] if ret is not None else None
        if types is not None:
            for p in fn.params:
                tref = p.type
                if p.dims or tref.struct is not None:
                    types = None
                    break
                t = _BUILTIN.get(tref.name)
                if t is None:
                    t = quiet(tref)
                    if t is None:
                        types = None
                        break
                types.append(t)
        if types is None:
            if name in self.deferred:
                self.lookup_functions(name)
            return False
        order = self._order = self._order + 1      # next_order(), inline
        records = self.deferred.get(name)
        if records is None:
            self.deferred[name] = [(fn, ret, types, order)]
            return True
        for i, other in enumerate(records):
            if other[2] == types:
                if other[0].body is None and fn.body is not None:
                    del records[i]                   # a prototype, now defined
                    order = other[3]
                    break
                if fn.body is None:
                    return True                      # a later prototype of a defined function
                if other[0].body is not None:
                    self.error(fn.name_span, f"redefinition of function '{name}'")
                    return True
        records.append((fn, ret, types, order))
        return True

    def _quiet_type(self, tref: ast.TypeRef):
        """resolve_type's type for a plain name at the top level, or None where it would report or
        declare something (an unknown name, an inline struct)."""
        if tref.struct is not None:
            return None
        name = tref.name
        t = _BUILTIN.get(name) or T.builtin_type(name)
        if t is None:
            t = self.structs.get(name) or self.typedefs.get(name)
            if t is None and name.startswith("AttribArray<"):
                t = T.Array(T.builtin_type(name[12:-1]) or ERROR, self.attrib_size)
        return t

    def lookup_functions(self, name: str) -> list[FuncSym] | None:
        """The declared functions called `name` (None: no function has that name), declaring the deferred
        ones (_defer)."""
        fs = self.functions.get(name)
        if fs is None and name in self.deferred:
            fs = self.functions[name] = []
            for parsed, ret, types, order in self.deferred.pop(name):
                fn = self.own_function(parsed)
                params = [self._param_symbol(p, t) for p, t in zip(fn.params, types)]
                sym = FuncSym(name, params, ret, fn, fn.semantic, order=order)
                fn.symbol = sym
                self.symbols += params
                self.symbols.append(sym)
                fs.append(sym)
        return fs

    def has_function(self, name: str) -> bool:
        return name in self.functions or name in self.deferred

    def declare_global(self, d: ast.VarDecl):
        t = self.resolve_type(d.type, d.dims)
        kind = _global_kind(d.qualifiers, d.init is not None)
        if isinstance(t, Sampler):
            kind = "uniform"
        sym = VarSym(d.name, t, kind, d.name_span, semantic=d.semantic, is_const=kind in ("const", "uniform"),
                     decl=d, order=self.next_order())
        if d.init is not None:
            if kind == "uniform" and isinstance(t, Sampler):
                self.warn(d.init.span, f"initializer of sampler '{d.name}' ignored (a sampler state block: "
                          "the application sets texture state)")
                d.init = None
            elif d.init.__class__ is ast.Literal and t.__class__ is Numeric and t.is_scalar:
                # `static const float x = 0.5;`, most globals of the big headers: what check_init and fold
                # do for it (a literal to a scalar: converted in place, no diagnostic), without the calls
                d.init = self.convert(self.expr_Literal(d.init, None), t)
                if kind == "const":
                    sym.const_value = self.fold(d.init)
            else:
                scope = Scope(self.globals)
                self.initializing = sym
                try:
                    d.init = self.check_init(d.init, t, scope)
                    if isinstance(t, Array) and t.size is None and isinstance(d.init.ty, Array):
                        sym.type = t = d.init.ty        # `float2 offsets[] = {...}`
                    if kind == "const" and isinstance(t, Numeric) and t.is_scalar:
                        sym.const_value = self.fold(d.init)
                except Fail:
                    d.init = None
                finally:
                    self.initializing = None
        d.symbol = sym
        self.symbols.append(sym)
        if d.name in self.globals.names:
            self.error(d.name_span, f"redefinition of '{d.name}'")
        self.globals.names[d.name] = sym
        self.global_list.append(sym)

    # Most globals of the big headers are `static const float x = 0.5;`, and most are read by no entry.
    # Such a declaration (every declarator a literal of a scalar built-in type, not a uniform) is declared
    # from the parsed item, which is left as it is: its symbols are made as declare_global makes them
    # (same order, same redefinition errors; a literal to a scalar reports nothing), the value folded from
    # the literal as declare_global folds the converted one; the item is copied and its literals converted
    # only for the symbols an entry read (own_literal_globals, after the functions are checked: nothing
    # reads a global's declaration before).
    def _declare_literals(self, item: ast.GlobalDecl) -> bool:
        found = []
        for d in item.decls:
            init = d.init
            tref = d.type
            if init.__class__ is not ast.Literal or d.dims or tref.struct is not None:
                return False
            t = _BUILTIN.get(tref.name) or T.builtin_type(tref.name)
            if t.__class__ is not Numeric or not t.is_scalar:
                return False
            kind = _global_kind(d.qualifiers, True)
            if kind == "uniform":
                return False            # a uniform (with a default)
            found.append((d, t, kind))
        for j, (d, t, kind) in enumerate(found):
            sym = VarSym(d.name, t, kind, d.name_span, semantic=d.semantic, is_const=kind == "const",
                         decl=d, order=self.next_order())
            if kind == "const":         # fold(convert(the literal, t))
                lit = d.init
                v = lit.value
                lt = literal_type(lit)
                sym.const_value = v if lt is t or lt == t else \
                    float(v) if t.is_float else int(v) if t.is_int else bool(v)
            self.symbols.append(sym)
            if d.name in self.globals.names:
                self.error(d.name_span, f"redefinition of '{d.name}'")
            self.globals.names[d.name] = sym
            self.global_list.append(sym)
            self.literal_globals.append((sym, item, j))
        return True

    initializing = None        # the global whose initializer is being checked: what it names is noted, not used

    def reached_globals(self):
        """The globals the initializers of used globals name, used too (and theirs): a global only an
        unused global's initializer names is left out, as cgc leaves both out."""
        work = [g for g in self.global_list if g.used and g.reads]
        while work:
            for r in work.pop().reads:
                if not r.used:
                    r.used = True
                    if r.reads:
                        work.append(r)

    def own_literal_globals(self):
        """_declare_literals' declarations that an entry read: copied (the working copy's own), their
        literals converted as declare_global converts them, the symbols pointed at the copies."""
        for sym, item, j in self.literal_globals:
            if sym.used:
                d = self.own_decl(item).decls[j]
                d.init = self.convert(self.expr_Literal(d.init, None), sym.type)
                d.symbol = sym
                sym.decl = d
                sym.semantic = d.semantic

    def declare_function(self, fn: ast.Function):
        ret = self.resolve_type(fn.ret, [])
        params = []
        for p in fn.params:
            params.append(self._param_symbol(p, self.resolve_type(p.type, p.dims)))
        sym = FuncSym(fn.name, params, ret, fn, fn.semantic, order=self.next_order())
        fn.symbol = sym
        self.symbols += params
        self.symbols.append(sym)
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

    @staticmethod
    def _param_symbol(p: ast.Param, pt: Type) -> VarSym:
        if p.qualifiers:
            q = set(p.qualifiers)
            direction = "inout" if "inout" in q else "out" if "out" in q else "in"
            kind = "uniform" if "uniform" in q else "param"
        else:
            direction, kind = "in", "param"
        v = VarSym(p.name, pt, kind, p.span, direction, p.semantic, decl=p)
        p.symbol = v
        return v

    def resolve_type(self, tref: ast.TypeRef, dims, scope: Scope | None = None) -> Type:
        if tref.struct is not None:
            t = self.declare_struct(tref.struct)
        else:
            name = tref.name
            t = _BUILTIN.get(name) or T.builtin_type(name)      # (a cached None: not a built-in name)
            if t is None:
                t = self.structs.get(name) or self.typedefs.get(name)
            if t is None:
                if name.startswith("AttribArray<"):
                    # one element per vertex of the entry's primitive (or patch)
                    t = T.Array(T.builtin_type(name[12:-1]) or ERROR, self.attrib_size)
                else:
                    self.error(tref.span, f"unknown type '{name}'")
                    raise Fail()
        if self.current is not None:
            self.struct_uses.add(t.elem if isinstance(t, Array) else t)
        for d in reversed(dims):
            size = None
            if d is not None:
                size = self.const_int(d, scope)
            t = Array(t, size)
        return t

    def declare_struct(self, sd: ast.StructDef) -> StructType:
        fields = []
        names = set()
        for f in sd.fields:
            if sd.name and f.type.struct is None and f.type.name == sd.name and sd.name not in self.structs:
                # (cgc crashes here) the member is left out, so later uses of the struct are checked
                self.error(f.type.span, f"struct '{sd.name}' cannot contain itself (member '{f.name}')")
                continue
            ft = self.resolve_type(f.type, f.dims)
            if f.name in names:
                self.error(f.span, f"duplicate member '{f.name}' in struct '{sd.name}'")
            names.add(f.name)
            fields.append(T.Field(f.name, ft, f.semantic.name if f.semantic else None))
        prev = self.top_structs.get(sd.name) if sd.name and self.current is None else None
        if prev is not None:
            if prev.fields == tuple(fields):
                sd.symbol = prev        # cgc: an identical redefinition is the same struct (crt-lottes)
                return prev
            self.error(sd.span, f"struct '{sd.name}' is defined again with other members")
        self._struct_uid += 1
        st = StructType(sd.name or f"anon_struct{self._struct_uid}", tuple(fields), self._struct_uid)
        if sd.name:
            self.structs[sd.name] = st
            if self.current is None:
                self.top_structs[sd.name] = st
        self.struct_order.append(st)
        sd.symbol = st
        return st

    def const_int(self, e, scope: Scope | None = None) -> int | None:
        """An array size: in a function, its local `static const` names count (cgc's rule)."""
        try:
            e2 = self.check_expr(e, scope or Scope(self.globals))
        except Fail:
            return None
        v = self.fold(e2)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and int(v) == v and v > 0:
            return int(v)
        self.error(e.span, "array size must be a positive integer constant")
        return None

    def fold(self, e, static_only: bool = False):
        """Value of a constant scalar expression, or None. `static_only`: only `static const`
        names count, as in the conditions cgc resolves statically (a plain `const` does not)."""
        if isinstance(e, ast.Literal):
            return e.value
        if isinstance(e, ast.Convert):
            v = self.fold(e.operand, static_only)
            if v is None:
                return None
            if isinstance(e.ty, Numeric) and e.ty.is_scalar:
                return float(v) if e.ty.is_float else int(v) if e.ty.is_int else bool(v)
            return None
        if isinstance(e, ast.Name) and isinstance(e.symbol, VarSym) and e.symbol.const_value is not None:
            s = e.symbol
            if s.kind == "local" or (s.kind == "const" and not (static_only and "static" not in s.decl.qualifiers)):
                return s.const_value       # a local has one only when `static const`
            return None
        if isinstance(e, ast.Unary) and e.op in ("-", "+", "!"):
            v = self.fold(e.operand, static_only)
            return None if v is None else (not v if e.op == "!" else -v if e.op == "-" else v)
        if isinstance(e, ast.Binary) and e.op in _FOLD_OPS:
            a, b = self.fold(e.left, static_only), self.fold(e.right, static_only)
            if a is None or b is None:
                return None
            if e.op == "/" and isinstance(a, int) and isinstance(b, int) and b:
                return int(a / b)
            try:
                return _FOLD_OPS[e.op](a, b)
            except ZeroDivisionError:
                return None
        return None

    def static_truth(self, cond) -> bool | None:
        """True/False when a condition is decided at compile time (literals and `static const`
        names): cgc then drops the other branch unchecked for names (sema/statements.py)."""
        v = self.fold(cond, static_only=True)
        return None if v is None else bool(v)

    # ---- entry interface checks (binding semantics themselves are lowered later)
    def check_entry_signature(self, f: FuncSym):
        """Parameters that can only be uniforms are uniforms, `uniform` or not.

        A sampler, or a struct holding one (RetroArch's `prev PASSPREV1`, `orig ORIG`),
        cannot be a varying: cgc takes it as a uniform parameter, and so does cg2glsl.
        Varyings without a binding semantic are bound later (glsl/free_slots.py).
        """
        for p in f.params:
            if p.kind != "uniform" and p.direction == "in" and T.holds_sampler(p.type):
                p.kind = "uniform"


def _global_kind(qualifiers, has_init: bool) -> str:
    """A global's kind by its qualifiers: a static one is a const or a plain global; a const with an
    initializer and not `uniform` is a const; any other is a uniform parameter (Cg: a non-static global)."""
    if "static" in qualifiers:
        return "const" if "const" in qualifiers else "global"
    if "const" in qualifiers and has_init and "uniform" not in qualifiers:
        return "const"
    return "uniform"


class _InPlace:
    """analyze's `work` where the tree is sema's own (compiler.Source's last translation of a tree parsed
    for it alone): nothing is copied. A tree the declaration memo shares with other hand-outs (its bodies
    still to move, ast.Shifted) is always checked through a tree_copy.WorkingCopy (decl_memo.parse_shared)."""

    @staticmethod
    def own_function(fn: ast.Function) -> ast.Function:
        return fn

    @staticmethod
    def own_decl(item: ast.GlobalDecl) -> ast.GlobalDecl:
        return item

    @staticmethod
    def own_body(fn: ast.Function) -> None:
        pass


def _visit_struct(t, seen: list) -> None:
    """used_structs' walk: `t`'s structs into `seen`, each after the structs its members use."""
    if isinstance(t, Array):
        _visit_struct(t.elem, seen)
    elif isinstance(t, StructType) and t not in seen:
        for fl in t.fields:
            _visit_struct(fl.type, seen)
        seen.append(t)
