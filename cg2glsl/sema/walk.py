"""Walking the checked syntax tree: the expressions under a node, the statements under a block."""
from __future__ import annotations

from ..syntax import ast

EXPR_FIELDS = {ast.Binary: ("left", "right"), ast.Unary: ("operand",), ast.Assign: ("target", "value"),
               ast.Ternary: ("cond", "then", "other"), ast.Member: ("base",), ast.Index: ("base", "index"),
               ast.Convert: ("operand",), ast.Cast: ("operand",), ast.Bound: ("expr",)}


def children(e):
    """The expressions directly under `e`, in source order."""
    return iter(child_list(e))


def child_list(e):
    """children(e) at once, as a sequence (for the walks that push them on a stack: no generator).
    A node's own list may be returned: read it, never change it."""
    fields = EXPR_FIELDS.get(type(e))
    if fields is not None:
        return [getattr(e, f) for f in fields]
    if isinstance(e, (ast.Call, ast.Construct)):
        if isinstance(e, ast.Call) and e.method_of is not None:
            return [*e.args, e.method_of]
        return e.args
    if isinstance(e, (ast.Comma, ast.InitList)):
        return e.items
    return ()


def stmts(s):
    """Every statement under `s`."""
    stack = [s]
    while stack:
        s = stack.pop()
        if s is None:
            continue
        yield s
        if isinstance(s, ast.Block):
            stack.extend(s.body)
        elif isinstance(s, ast.If):
            stack += [s.then, s.other]
        elif isinstance(s, ast.For):
            stack += [s.init, s.body]
        elif isinstance(s, (ast.While, ast.DoWhile)):
            stack.append(s.body)


def stmt_exprs(s):
    if isinstance(s, ast.DeclStmt):
        return [d.init for d in s.decls]
    if isinstance(s, ast.ExprStmt):
        return [s.expr]
    if isinstance(s, (ast.If, ast.While, ast.DoWhile)):
        return [s.cond]
    if isinstance(s, ast.For):
        return [s.cond, s.step]
    if isinstance(s, ast.Return):
        return [s.value]
    return []
