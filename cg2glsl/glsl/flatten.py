"""Arrays of arrays on targets without them (below GLSL 4.30 / ES 3.10): one flat array, as cgc does.

Cg's `float2 crd[4][4]` becomes `vec2 crd[16]` and `crd[i][j]` becomes
`crd[4 * i + j]` (cgc writes `_crd[(4*i + j)]`); constant indices fold to
one number. The elements keep Cg's order (the last index varies fastest), so
a uniform `float4 u[2][3]` is `uniform vec4 u[6]` that a host sets with the
same six vectors in the same order. Initializer lists are flattened the same
way. A partial index (`crd[i]`, a whole row used as a value) has no flat
spelling and is refused with the feature it needs.
"""
from __future__ import annotations

from ..sema.types import Array
from ..syntax import ast
from .printer import PREC


def nested(t) -> bool:
    return isinstance(t, Array) and isinstance(t.elem, Array)


def flat_type(t):
    """Array(Array(e, m), n) -> Array(e, n * m) (None size where any is unsized)."""
    size = 1
    while isinstance(t, Array):
        size = None if size is None or t.size is None else size * t.size
        t = t.elem
    return Array(t, size)


def flat_items(e) -> list:
    """The leaves of nested initializer lists, in order."""
    if isinstance(e, ast.InitList):
        return [x for i in e.items for x in flat_items(i)]
    return [e]


class ArrayFlattening:
    def flattens(self, t) -> bool:
        """t is an array of arrays and the target has none: it is written flat."""
        return nested(t) and not self.target.has("arrays_of_arrays")

    def flat_init(self, e, t):
        """An initializer list of an array of arrays, as one flat list (its type the flat array)."""
        ft = flat_type(t)
        return ast.InitList(e.span, flat_items(e), ty=ft, ctor=e.ctor), ft

    def flat_index(self, e) -> tuple[str, int] | None:
        """`a[i][j]` of an array of arrays written flat: `a[4 * i + j]`; None when e is no such index."""
        chain = []
        base = e
        while isinstance(base, ast.Index) and isinstance(base.base.ty, Array):
            chain.append(base.index)
            base = base.base
        if len(chain) < 2 or not self.flattens(base.ty):
            return None
        chain.reverse()
        strides, t = [], base.ty
        while isinstance(t, Array):
            t = t.elem
            n = 1
            u = t
            while isinstance(u, Array):
                n *= u.size or 0
                u = u.elem
            strides.append(n)
        if len(chain) < len(strides):
            self.unsupported(e.span, "a partial index of an array of arrays used as a value needs "
                             "GLSL 4.30 or GLSL ES 3.10 (arrays of arrays are flattened below that)")
        const = 0
        terms = []
        for idx, stride in zip(chain, strides):
            if isinstance(idx, ast.Literal) and idx.kind == "int":
                const += int(idx.value) * stride
            elif stride == 1:
                terms.append(self.expr(idx, PREC["+"] + 1))
            else:
                terms.append(f"{stride} * {self.expr(idx, PREC['*'] + 1)}")
        if const or not terms:
            terms.append(str(const))
        return f"{self.expr(base, PREC['postfix'])}[{' + '.join(terms)}]", PREC["postfix"]
