"""The values of constant expressions, as far as the lowering pass (and reflection's defaults) need them."""
from __future__ import annotations

from ..sema.symbols import VarSym
from ..sema.types import Numeric
from ..syntax import ast


def constant_components(e, matrices: bool = False) -> list[float] | None:
    """The values of a constant scalar or vector (literals, constructors, negation, consts);
    with `matrices`, of matrices and initializer lists too, in Cg order (row by row)."""
    if isinstance(e, ast.Literal):
        if e.kind == "bool" or (isinstance(e.ty, Numeric) and e.ty.is_bool):
            return [1.0 if e.value else 0.0] if matrices else None
        return [float(e.value)]
    if isinstance(e, ast.Convert):
        v = constant_components(e.operand, matrices)
        t = e.ty
        if v is not None and matrices and len(v) == 1 and isinstance(t, Numeric) and t.size > 1:
            v = v * t.size                  # a scalar smeared to a vector or matrix
        return v
    if isinstance(e, ast.Unary) and e.op in ("-", "+"):
        v = constant_components(e.operand, matrices)
        return v if v is None or e.op == "+" else [-x for x in v]
    parts = None
    if isinstance(e, ast.Construct) and isinstance(e.ty, Numeric) and (matrices or not e.ty.is_matrix):
        parts = e.args
    elif isinstance(e, ast.InitList) and matrices:
        parts = e.items
    if parts is not None:
        out = []
        for a in parts:
            v = constant_components(a, matrices)
            if v is None:
                return None
            out += v
        return out
    if isinstance(e, ast.Name):
        s = e.symbol
        if isinstance(s, VarSym) and s.kind == "const" and s.decl is not None and s.decl.init is not None:
            return constant_components(s.decl.init, matrices)
    return None

def constants_in_order(lo, hi, strict: bool) -> bool:
    """lo <= hi (lo < hi when strict) in every component, both known constants."""
    a, b = constant_components(lo), constant_components(hi)
    if not a or not b or (len(a) != len(b) and 1 not in (len(a), len(b))):
        return False
    n = max(len(a), len(b))
    a, b = a * n if len(a) == 1 else a, b * n if len(b) == 1 else b
    return all(x < y if strict else x <= y for x, y in zip(a, b))
