"""Sampler aliases, resolved statically: Cg lets a program assign samplers, GLSL does not.

Real Cg code keeps samplers in variables: a global `sampler2D s0_global;` set from a uniform
in main and read by helper functions (crt-lottes), a local `const sampler2D texture =
ORIG.texture;` (crt-royale), a local copy of a uniform struct that holds a sampler. cgc inlines
everything and so sees which uniform each lookup reads; cg2glsl does the same without inlining.
It follows the program from its entry as it runs (callees at each call, both arms of a branch,
a loop body twice) and keeps, for every sampler-holding variable, the uniform expression it
holds (`PASSPREV.texture`). Then every use of such a variable is replaced by that expression,
the assignments and sampler locals go away, and the GLSL is left with uniforms and parameters.

Refused, with the reason: a sampler chosen at run time (assigned in a branch or loop on a
condition not known statically, `k > 0.5 ? a : b`), one read before anything is assigned to it,
one use that names different uniforms on different calls, and a local struct holding a sampler
whose other members are written (cgc keeps such a struct in its GLSL, which GLSL rejects).
"""
from __future__ import annotations

from ..syntax import ast
from . import types as T
from .alias_params import parameterize
from .split_structs import split_locals
from .symbols import FuncSym, VarSym
from .types import Array, StructType
from .walk import EXPR_FIELDS, children, stmt_exprs, stmts


class Conflict:
    """A sampler whose value depends on run-time control flow."""
    __slots__ = ("span",)

    def __init__(self, span):
        self.span = span


class _Refused(Exception):
    pass


class _Retry(Exception):
    def __init__(self, sym, span, message):
        super().__init__(message)
        self.sym, self.span, self.message = sym, span, message


def resolve_sampler_aliases(checker, entry, functions) -> bool:
    """Rewrite the checked bodies of `functions` (entry last); False after reporting errors."""
    roots = set(checker.sampler_writes) | set(checker.sampler_locals)
    if not roots:
        return True
    while True:
        r = _Resolver(checker, roots, functions)
        try:
            r.run_function(entry, {})
            for f in functions:          # reached only from code cgc drops: aliases as they start
                if f in r.relevant and f not in r.ran:
                    r.genv = {}
                    r.run_function(f, {})
        except _Retry as again:      # a global naming two samplers: a parameter, and once more
            if not parameterize(checker, again.sym, functions, entry):
                checker.error(again.span, again.message)
                return False
            continue
        except _Refused:
            return False
        break
    if r.failed:
        return False
    r.apply()
    return not r.failed


def _path(e):
    """(root VarSym, steps) of a Name/Member/Index chain with constant indices, else None."""
    steps = []
    while True:
        if isinstance(e, ast.Name):
            return (e.symbol, tuple(reversed(steps))) if isinstance(e.symbol, VarSym) else None
        if isinstance(e, ast.Member) and isinstance(e.base.ty, StructType):
            steps.append(e.name)
            e = e.base
        elif isinstance(e, ast.Index) and isinstance(e.base.ty, Array):
            i = e.index.operand if isinstance(e.index, ast.Convert) else e.index
            if not isinstance(i, ast.Literal):
                return None
            steps.append(int(i.value))
            e = e.base
        else:
            return None


def _root(e):
    while isinstance(e, (ast.Member, ast.Index)):
        e = e.base
    return e.symbol if isinstance(e, ast.Name) else None


def _key(v) -> str:
    """A structural name for a value expression, to compare two values."""
    if isinstance(v, ast.Name):
        return f"{v.name}#{id(v.symbol)}"
    if isinstance(v, ast.Member):
        return f"{_key(v.base)}.{v.name}"
    return f"{_key(v.base)}[{v.index.value}]"


def _extend(base, steps, span):
    """A fresh copy of value `base` with `steps` appended, at `span`."""
    e = _clone(base, span)
    for s in steps:
        t = e.ty
        if isinstance(s, str):
            e = ast.Member(span, e, s, span, ty=t.field(s).type)
        else:
            e = ast.Index(span, e, ast.Literal(span, "int", s, str(s), ty=T.INT), ty=t.elem)
    return e


def _clone(v, span):
    if isinstance(v, ast.Name):
        return ast.Name(span, v.name, ty=v.ty, symbol=v.symbol)
    if isinstance(v, ast.Member):
        return ast.Member(span, _clone(v.base, span), v.name, span, ty=v.ty)
    return ast.Index(span, _clone(v.base, span), ast.Literal(span, "int", v.index.value, v.index.text, ty=T.INT),
                     ty=v.ty)


def _frame_local(sym) -> bool:
    """Locals and a helper's parameters live in one call; uniforms (entry parameters too) in all."""
    return sym.kind in ("local", "param")


class _Frame:
    __slots__ = ("fn", "env", "args")

    def __init__(self, fn, args):
        self.fn = fn
        self.env: dict = {}          # (local or parameter VarSym, steps) -> value
        self.args = args             # parameter VarSym -> its argument's value, rooted at uniforms


class _Resolver:
    def __init__(self, checker, roots, functions):
        self.c = checker
        self.roots = roots
        self.genv: dict = {}         # (global VarSym, steps) -> value rooted at uniforms
        self.uses: dict = {}         # id(node) -> (node, value, fn)
        self.writes: dict = {}       # id(ExprStmt / VarDecl) assigning a sampler holder -> its root
        self.top: set = set()        # id(Assign) that is a whole statement
        self.samplers_only: set = set()  # id(ExprStmt) assigning a sampler (no struct): always dropped
        self.failed = False
        self.dead_arms: list = []    # (If, "then" | "other") ruled out statically, and unresolved
        self.quiet = 0               # > 0 in such an arm: a failure drops it, no error
        self.mixed = _mixed(functions, roots)   # holder VarSym -> where a member not a sampler is written
        # local structs so written keep their other members, in a struct without the samplers
        self.split = {v for v in self.mixed if v in checker.sampler_locals and isinstance(v.type, StructType)}
        self.split_values: list = []  # (node, field) whose value is given to a split local whole
        self.functions = functions
        self.active = set()
        self.ran = set()
        self.relevant = self._relevant(functions)

    # ---- which functions need following: they hold, read or write an alias
    def _relevant(self, functions):
        out = set()
        for f in functions:                        # callees come first
            if any(T.holds_sampler(p.type) for p in f.params) or \
                    any(_names(f.decl.body, self.roots)) or \
                    any(callee in out for callee, _ in self.c.calls.get(f, [])):
                out.add(f)
        return out

    def error(self, span, msg, notes=None):
        if self.quiet:
            raise _Refused()
        self.c.error(span, msg, notes)
        self.failed = True

    # ---- values
    def value(self, e, frame):
        """What a sampler-holding expression `e` refers to: a uniform expression, a parameter of
        `frame.fn`, or a Conflict."""
        p = _path(e)
        if p is None:
            if isinstance(e, ast.Ternary):
                return Conflict(e.span)
            self.error(e.span, "a sampler here must be a variable, a member or a constant index: GLSL "
                       "cannot choose a sampler at run time")
            raise _Refused()
        sym, steps = p
        env = frame.env if _frame_local(sym) else self.genv
        for k in range(len(steps), -1, -1):
            v = env.get((sym, steps[:k]))
            if v is not None:
                return v if isinstance(v, Conflict) else _extend(v, steps[k:], e.span)
        if sym.kind == "local":
            self.error(e.span, f"sampler '{sym.name}' is read before anything is assigned to it")
            raise _Refused()
        return _extend(ast.Name(e.span, sym.name, ty=sym.type, symbol=sym), steps, e.span)

    def globalize(self, v, frame):
        """`v` as seen from outside `frame`: a parameter root becomes the caller's argument."""
        if isinstance(v, Conflict):
            return v
        root, steps = _path(v)
        if root in frame.fn.params and frame.fn is not self.c.entry:
            a = frame.args.get(root)
            return a if a is None or isinstance(a, Conflict) else _extend(a, steps, v.span)
        return v

    def assign(self, target, v, frame, span):
        p = _path(target)
        if p is None:
            self.error(target.span, "a sampler assigned here must be a variable, a member or a constant "
                       "index: GLSL has no sampler variables")
            raise _Refused()
        sym, steps = p
        local = _frame_local(sym)
        env = frame.env if local else self.genv
        if not local:
            v = self.globalize(v, frame)
            if v is None:
                self.error(span, f"'{sym.name}' is given a sampler that is not a uniform")
                raise _Refused()
        for k in [k for k in env if k[0] is sym and k[1][:len(steps)] == steps]:
            del env[k]
        env[(sym, steps)] = v

    # ---- following the program
    def run_function(self, fn, args):
        if fn in self.active:
            return
        self.active.add(fn)
        self.ran.add(fn)
        frame = _Frame(fn, args)
        try:
            self.block(fn.decl.body.body, frame)
        finally:
            self.active.discard(fn)

    def block(self, items, frame):
        for s in items:
            self.stmt(s, frame)

    def stmt(self, s, frame):
        if isinstance(s, ast.Block):
            self.block(s.body, frame)
        elif isinstance(s, ast.DeclStmt):
            for d in s.decls:
                if d.init is not None:
                    self.expr(d.init, frame, whole=d.symbol in self.split)
                    if d.symbol in self.split:
                        self.split_values.append((d, "init"))
                    if T.holds_sampler(d.symbol.type):
                        self.init(ast.Name(d.name_span, d.name, ty=d.symbol.type, symbol=d.symbol), d.init,
                                  frame, d.span)
                if T.holds_sampler(d.symbol.type):
                    self.writes[id(d)] = d.symbol
        elif isinstance(s, ast.ExprStmt):
            if isinstance(s.expr, ast.Assign) and T.holds_sampler(s.expr.target.ty):
                self.writes[id(s)] = _root(s.expr.target)
                if _only_samplers(s.expr.target.ty):
                    self.samplers_only.add(id(s))     # every read after it names what it assigns
                self.top.add(id(s.expr))
            self.expr(s.expr, frame)
        elif isinstance(s, ast.If):
            self.expr(s.cond, frame)
            truth = self.c.static_truth(s.cond)
            arms = [a for a, live in ((s.then, truth is not False), (s.other, truth is not True))
                    if live and a is not None]
            if truth is None and s.other is None:
                arms.append(None)
            if arms:
                self.branches(arms, frame, s.span)
            for name, live in (("then", truth is not False), ("other", truth is not True)):
                if not live and getattr(s, name) is not None:
                    self.dead_arm(s, name, frame)
        elif isinstance(s, (ast.For, ast.While, ast.DoWhile)):
            if isinstance(s, ast.For) and s.init is not None:
                self.stmt(s.init, frame)
            for _ in range(2):                   # twice: what one pass assigns, the next reads
                self.branches([None, s], frame, s.span, loop=True)
        elif isinstance(s, ast.Return) and s.value is not None:
            self.expr(s.value, frame)

    def init(self, target, value, frame, span):
        """`= value`, or `= {a, b}` element by element for an array of samplers."""
        if not isinstance(value, ast.InitList):
            self.assign(target, self.value(value, frame), frame, span)
        elif isinstance(target.ty, Array):
            for i, item in enumerate(value.items):
                lit = ast.Literal(item.span, "int", i, str(i), ty=T.INT)
                self.init(ast.Index(item.span, target, lit, ty=target.ty.elem), item, frame, span)
        else:
            self.error(value.span, "a struct holding a sampler given by an initializer list: cg2glsl "
                       "resolves its samplers only from a variable or member")
            raise _Refused()

    def dead_arm(self, s, name, frame):
        """An arm a static condition rules out: its uses are resolved as it would run, and what it
        assigns is forgotten; one that cannot be resolved is dropped, as cgc drops it."""
        start = (dict(frame.env), dict(self.genv))
        self.quiet += 1
        try:
            self.stmt(getattr(s, name), frame)
        except _Refused:
            self.dead_arms.append((s, name))
        finally:
            self.quiet -= 1
            frame.env, self.genv = start

    def loop_body(self, s, frame):
        if isinstance(s, ast.DoWhile):
            self.stmt(s.body, frame)
            self.expr(s.cond, frame)
            return
        if s.cond is not None:
            self.expr(s.cond, frame)
        self.stmt(s.body, frame)
        if isinstance(s, ast.For) and s.step is not None:
            self.expr(s.step, frame)

    def branches(self, arms, frame, span, loop=False):
        """Run each arm from the same state; where they end differently, the value is a Conflict.
        An arm that always returns ends nothing that follows."""
        start = (dict(frame.env), dict(self.genv))
        ends, returned = [], []
        for a in arms:
            frame.env, self.genv = dict(start[0]), dict(start[1])
            if a is not None:
                self.loop_body(a, frame) if loop else self.stmt(a, frame)
            (returned if a is not None and not loop and self.c.always_returns(a) else ends).append(
                (frame.env, self.genv))
        ends = ends or returned
        if len(ends) == 1:
            frame.env, self.genv = ends[0]
            return
        frame.env, self.genv = _join([e[0] for e in ends], span), _join([e[1] for e in ends], span)

    def expr(self, e, frame, whole=False):
        """`whole`: `e` may be a split local as a whole (the base of a member, or its value
        given to another)."""
        if e is None or isinstance(e, (ast.Literal,)):
            return
        if isinstance(e, ast.Assign) and T.holds_sampler(e.target.ty):
            if id(e) not in self.top:
                self.error(e.span, "a sampler assigned inside an expression: cg2glsl resolves sampler "
                           "assignments only as statements of their own")
                raise _Refused()
            split = _root(e.target) in self.split
            self.expr(e.value, frame, whole=split)
            self.assign(e.target, self.value(e.value, frame), frame, e.span)
            if split:
                self.split_values.append((e, "value"))
                self.expr(e.target, frame, whole=True)
            return
        if isinstance(e, (ast.Name, ast.Member, ast.Index)) and T.holds_sampler(e.ty):
            p = _path(e)
            if p is not None and p[0] in self.roots:
                if p[0] in self.split and not _only_samplers(e.ty):
                    if not whole:
                        self.error(e.span, f"'{p[0].name}' holds a sampler and has other members written, so "
                                   "it cannot be used as a whole here (GLSL allows samplers only in uniforms "
                                   "and parameters)")
                        raise _Refused()
                    for child in children(e):
                        self.expr(child, frame, whole=True)
                    return
                self.use(e, frame)
                return
        if isinstance(e, (ast.Member, ast.Index)):
            self.expr(e.base, frame, whole=True)
            if isinstance(e, ast.Index):
                self.expr(e.index, frame)
            return
        if isinstance(e, ast.Call) and isinstance(e.target, FuncSym):
            for a in e.args:
                self.expr(a, frame)
            callee = e.target
            if callee in self.relevant:
                args = {}
                for p, a in zip(callee.params, e.args):
                    if T.holds_sampler(p.type):
                        args[p] = self.globalize(self.value(a, frame), frame)
                self.run_function(callee, args)
            return
        for child in children(e):
            self.expr(child, frame)

    def use(self, e, frame):
        v = self.value(e, frame)
        p = _path(e)
        if isinstance(v, Conflict):
            self.error(e.span, f"sampler '{p[0].name}' is chosen at run time here (it is assigned in a branch "
                       "or loop whose condition is not a compile-time constant): GLSL cannot choose a sampler "
                       "at run time; sample each texture and choose between the results instead")
            raise _Refused()
        if p[0] in self.mixed and p[0] not in self.split:
            self.error(self.mixed[p[0]], f"'{p[0].name}' holds a sampler and has other parts written: GLSL "
                       "allows samplers only in uniforms and parameters, and cg2glsl cannot split it yet")
            raise _Refused()
        old = self.uses.get(id(e))
        if old is not None and _key(old[1]) != _key(v):
            message = (f"sampler '{p[0].name}' names '{_key(old[1]).split('#')[0]}' on one call of "
                       f"'{frame.fn.name}' and '{_key(v).split('#')[0]}' on another, and is assigned there: "
                       "cg2glsl gives each use one sampler")
            if not _frame_local(p[0]) and not self.quiet:
                raise _Retry(p[0], e.span, message)
            self.error(e.span, f"sampler '{p[0].name}' names '{_key(old[1]).split('#')[0]}' on one call of "
                       f"'{frame.fn.name}' and '{_key(v).split('#')[0]}' on another: cg2glsl gives each "
                       "use one sampler")
            raise _Refused()
        self.uses[id(e)] = (e, v, frame.fn)

    # ---- rewriting
    def apply(self):
        for s, name in self.dead_arms:
            setattr(s, name, ast.Block(getattr(s, name).span, []))
        subst = {k: _clone(v, node.span) for k, (node, v, _) in self.uses.items()}
        for v_node, v, _ in self.uses.values():
            if _path(v_node)[0] in self.c.shadow_samplers:
                self.c.shadow_samplers.add(_path(v)[0])
        for f in self.functions:
            _substitute(f.decl.body, subst)
        still = set()           # what still names an alias, besides the assignments to it
        for f in self.functions:
            still.update(_names(f.decl.body, self.roots, skip=self.writes))
        for f in self.functions:
            _drop_writes(f.decl.body, {k: v for k, v in self.writes.items()
                                       if v not in still or k in self.samplers_only})
        for sym in self.roots:
            if sym not in still and sym.kind in ("uniform", "global"):
                sym.used = False            # every use now names its uniform: no uniform of its own
        if self.split and not split_locals(self.c, self.split, self.functions, self.split_values):
            self.failed = True
        for sym in (still & self.c.sampler_locals) - self.split:
            self.error(sym.span, f"local variable '{sym.name}' holds a sampler in a way cg2glsl cannot "
                       "resolve: GLSL allows samplers only in uniforms and parameters")


def _only_samplers(t) -> bool:
    while isinstance(t, Array):
        t = t.elem
    return isinstance(t, T.Sampler)


_INCDEC = ("++pre", "--pre", "++post", "--post")


def _mixed(functions, roots) -> dict:
    """Sampler holders with a part that is no sampler written: VarSym -> the first such write."""
    out: dict = {}
    for f in functions:
        for s in stmts(f.decl.body):
            stack = [e for e in stmt_exprs(s) if e is not None]
            while stack:
                e = stack.pop()
                stack.extend(c for c in children(e) if c is not None)
                written = [e.target] if isinstance(e, ast.Assign) else \
                    [e.operand] if isinstance(e, ast.Unary) and e.op in _INCDEC else []
                if isinstance(e, ast.Call) and isinstance(e.target, FuncSym):
                    written += [a for p, a in zip(e.target.params, e.args) if p.direction != "in"]
                for w in written:
                    if not T.holds_sampler(w.ty) and _root(w) in roots:
                        out.setdefault(_root(w), e.span)
    return out


def _join(envs, span):
    out = {}
    for k in set().union(*envs):
        vals = [e.get(k) for e in envs]
        if all(v is not None and not isinstance(v, Conflict) for v in vals) and \
                len({_key(v) for v in vals}) == 1:
            out[k] = vals[0]
        else:
            c = next((v for v in vals if isinstance(v, Conflict)), None)
            out[k] = c or Conflict(span)
    return out


def _names(body, syms, skip=()):
    """The VarSyms of `syms` that `body` names (outside the statements in `skip`)."""
    for s in stmts(body):
        if id(s) in skip:
            continue
        stack = [e for e in stmt_exprs(s) if e is not None]
        while stack:
            e = stack.pop()
            if isinstance(e, ast.Name) and e.symbol in syms:
                yield e.symbol
            stack.extend(c for c in children(e) if c is not None)


def _decls(body):
    for s in stmts(body):
        if isinstance(s, ast.DeclStmt):
            yield from s.decls


def _substitute(body, subst):
    for s in stmts(body):
        if isinstance(s, ast.DeclStmt):
            for d in s.decls:
                d.init = _sub(d.init, subst)
        elif isinstance(s, ast.ExprStmt):
            s.expr = _sub(s.expr, subst)
        elif isinstance(s, (ast.If, ast.While, ast.DoWhile)):
            s.cond = _sub(s.cond, subst)
        elif isinstance(s, ast.For):
            s.cond, s.step = _sub(s.cond, subst), _sub(s.step, subst)
        elif isinstance(s, ast.Return):
            s.value = _sub(s.value, subst)


def _drop_writes(body, writes):
    """The assignments and declarations of aliases nothing names any more are gone."""
    for s in list(stmts(body)):
        if isinstance(s, ast.Block):
            s.body = [_drop(x, writes) for x in s.body]
        elif isinstance(s, ast.If):
            s.then, s.other = _drop(s.then, writes), _drop(s.other, writes)
        elif isinstance(s, (ast.For, ast.While, ast.DoWhile)):
            s.body = _drop(s.body, writes)
            if isinstance(s, ast.For):
                s.init = _drop(s.init, writes)


def _drop(s, writes):
    if s is None:
        return None
    if isinstance(s, ast.ExprStmt) and id(s) in writes:
        return ast.Empty(s.span)
    if isinstance(s, ast.DeclStmt) and any(id(d) in writes for d in s.decls):
        s.decls = [d for d in s.decls if id(d) not in writes]
        if not s.decls:
            return ast.Empty(s.span)
    return s


def _sub(e, subst):
    if e is None:
        return None
    got = subst.get(id(e))
    if got is not None:
        return got
    for f in EXPR_FIELDS.get(type(e), ()):
        setattr(e, f, _sub(getattr(e, f), subst))
    if isinstance(e, (ast.Call, ast.Construct)):
        e.args = [_sub(a, subst) for a in e.args]
    elif isinstance(e, (ast.Comma, ast.InitList)):
        e.items = [_sub(a, subst) for a in e.items]
    return e
