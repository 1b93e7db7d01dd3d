"""A global sampler alias that names different samplers on different calls: passed as a parameter.

`sampler2D g; float4 f(float2 uv) { return tex2D(g, uv); }` with `g = a; f(uv); g = b; f(uv);`:
cgc inlines f at each call, so each call reads what g holds there. cg2glsl keeps f, and gives it
(and every function between it and the entry) a parameter `g` that each call passes: the entry's
calls pass the sampler g holds at that point (sema/aliases.py resolves them as any other use).
"""
from __future__ import annotations

from ..syntax import ast
from .symbols import FuncSym, VarSym
from .walk import children, stmt_exprs, stmts


def _exprs(body):
    for s in stmts(body):
        stack = [e for e in stmt_exprs(s) if e is not None]
        while stack:
            e = stack.pop()
            yield e
            stack.extend(c for c in children(e) if c is not None)


def _writes(body, g) -> bool:
    for e in _exprs(body):
        if isinstance(e, ast.Assign):
            t = e.target
            while isinstance(t, (ast.Member, ast.Index)):
                t = t.base
            if isinstance(t, ast.Name) and t.symbol is g:
                return True
    return False


def parameterize(checker, g: VarSym, functions, entry) -> bool:
    """Make global `g` a parameter of the functions that read it; False where one also assigns it."""
    reach: set = set()
    for f in functions:                      # callees first
        if f is entry:
            continue
        if any(isinstance(e, ast.Name) and e.symbol is g for e in _exprs(f.decl.body)) or \
                any(c in reach for c, _ in checker.calls.get(f, [])):
            reach.add(f)
    if not reach or any(_writes(f.decl.body, g) for f in reach):
        return False
    params = {}
    for f in reach:
        decl = ast.Param([], ast.TypeRef(g.type.cg(), g.span), g.name, g.span, [], None, None)
        p = decl.symbol = VarSym(g.name, g.type, "param", g.span, "in", decl=decl, used=True)
        checker.symbols.append(p)
        f.params.append(p)
        params[f] = p
    for f in functions:
        for e in list(_exprs(f.decl.body)):
            if isinstance(e, ast.Call) and isinstance(e.target, FuncSym) and e.target in reach:
                e.args.append(ast.Name(e.span, g.name, ty=g.type, symbol=g))
    for f in reach:
        for e in _exprs(f.decl.body):
            if isinstance(e, ast.Name) and e.symbol is g:
                e.symbol = params[f]
    return True
