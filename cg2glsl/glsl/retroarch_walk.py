"""Walking and rewriting the typed AST of one program (the RetroArch naming passes)."""
from __future__ import annotations

import copy

from ..records import fields as record_fields
from ..syntax import ast


class Holder:
    """A parent for a function body, so the walkers see the body itself."""
    __record_fields__ = ("body",)

    def __init__(self, body):
        self.body = body


def roots(prog):
    for f in prog.functions:
        if f.decl is not None and getattr(f.decl, "body", None) is not None:
            yield f.decl.body
    for g in prog.globals:
        d = g.decl
        if d is not None and getattr(d, "init", None) is not None:
            yield d


def replace(node, **changes):
    new = copy.copy(node)
    for k, v in changes.items():
        setattr(new, k, v)
    return new


def children(node):
    for name in record_fields(node):
        if name in ("ty", "symbol", "target", "span", "name_span", "op_span", "type"):
            continue
        yield name, getattr(node, name)


def rewrite(node, fn):
    """Rewrite every expression below `node` bottom-up with fn (which returns the node or a replacement)."""
    for name, v in children(node):
        if isinstance(v, (ast.Expr, ast.Stmt, ast.VarDecl)):
            rewrite(v, fn)
            if isinstance(v, ast.Expr):
                setattr(node, name, fn(v))
        elif isinstance(v, list):
            for i, x in enumerate(v):
                if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                    rewrite(x, fn)
                    if isinstance(x, ast.Expr):
                        v[i] = fn(x)


def count(node, counts):
    for _name, v in children(node):
        items = v if isinstance(v, list) else [v]
        for x in items:
            if isinstance(x, ast.Name):
                counts[id(x.symbol)] = counts.get(id(x.symbol), 0) + 1
            if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                count(x, counts)
