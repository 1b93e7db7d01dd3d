"""A global uniform that the entry assigns whole before anything reads it is no uniform.

`input IN_global; ... main(uniform input IN) { IN_global = IN; ... }` (crt-lottes): the value the
host would set is never seen, so cgc keeps no uniform for it. cg2glsl made it a uniform plus the
program's copy; a host such as RetroArch has nothing to set it from (the pass could not be
converted). It becomes a plain global the entry fills, as the source reads.
"""
from __future__ import annotations

from ..syntax import ast
from . import types as T
from .symbols import FuncSym
from .walk import children, stmt_exprs, stmts


def _reads(node_exprs, cands, reads_of):
    out = set()
    stack = [e for e in node_exprs if e is not None]
    while stack:
        e = stack.pop()
        if isinstance(e, ast.Name) and e.symbol in cands:
            out.add(e.symbol)
        elif isinstance(e, ast.Call) and isinstance(e.target, FuncSym):
            out |= reads_of.get(e.target, set())
        stack.extend(c for c in children(e) if c is not None)
    return out


def _stmt_reads(s, cands, reads_of):
    return _reads([e for x in stmts(s) for e in stmt_exprs(x)], cands, reads_of)


def unread_uniforms_to_globals(checker, entry, functions):
    cands = {g for g in checker.global_list if g.kind == "uniform" and g.used and getattr(g, "written", False)
             and not T.holds_sampler(g.type) and "uniform" not in getattr(g.decl, "qualifiers", ())}
    if not cands:
        return
    reads_of: dict = {}
    for f in functions:                       # callees first; any mention counts as a read
        reads_of[f] = _stmt_reads(f.decl.body, cands, reads_of)
    pending = set(cands)
    for s in entry.decl.body.body:
        if not pending:
            break
        e = s.expr if isinstance(s, ast.ExprStmt) else None
        if isinstance(e, ast.Assign) and e.op == "=" and isinstance(e.target, ast.Name) and e.target.symbol in pending:
            g = e.target.symbol
            seen = _reads([e.value], cands, reads_of)
            if g not in seen:
                g.kind, g.is_const, g.written = "global", False, False
            pending -= seen | {g}
            continue
        pending -= _stmt_reads(s, cands, reads_of)
