"""The generic `sampler` type, resolved from its use, as cgc resolves it.

Cg's `sampler` has no dimension; cgc gives each one the kind of the lookups it
reaches (`tex2D(s, uv)` makes it a sampler2D, `texCUBE` a samplerCUBE), through
function parameters too, and refuses one that two kinds of lookup reach ("No type
can be assigned to generic sampler"). GLSL has no generic sampler, so sema does
the same before the writer sees the program: every variable or parameter of the
generic type joins the lookups and the other samplers it is passed to, and takes
the one kind of its group. One that no lookup reaches keeps no kind: cgc leaves
an unused one out, and so does the writer.
"""
from __future__ import annotations

from ..syntax import ast
from .types import Array, Sampler


def root_symbol(e):
    """The variable a sampler expression names (`s`, `s[i]`), or None."""
    while isinstance(e, (ast.Index, ast.Convert)):
        e = e.base if isinstance(e, ast.Index) else e.operand
    return e.symbol if isinstance(e, ast.Name) else None


def _sampler_of(t):
    while isinstance(t, Array):
        t = t.elem
    return t if isinstance(t, Sampler) else None


def _with_kind(t, kind: str):
    if isinstance(t, Array):
        return Array(_with_kind(t.elem, kind), t.size)
    return Sampler(kind)


class GenericSamplers:
    """What the checker learns while it checks bodies; `resolve` gives each generic one its kind."""

    def __init__(self):
        self.kinds: list = []      # (symbol, kind, span): a lookup or a typed sampler it meets
        self.links: list = []      # (symbol, symbol): one passed where the other is expected

    def lookup(self, arg, kind: str, span):
        """`tex2D(s, ...)` with a generic `s`."""
        sym = root_symbol(arg)
        if sym is not None:
            self.kinds.append((sym, kind, span))

    def passed(self, arg, param):
        """A sampler argument for a user function's sampler parameter."""
        a, p = _sampler_of(arg.ty), _sampler_of(param.type)
        if a is None or p is None or (a.kind and p.kind):
            return
        sym = root_symbol(arg)
        if not a.kind and not p.kind:
            if sym is not None:
                self.links.append((sym, param))
        elif not a.kind:
            if sym is not None:
                self.kinds.append((sym, p.kind, arg.span))
        else:
            self.kinds.append((param, a.kind, arg.span))

    def resolve(self, error) -> None:
        parent: dict = {}

        def find(x):
            parent.setdefault(x, x)
            while parent[x] is not x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x
        for a, b in self.links:
            ra, rb = find(a), find(b)
            if ra is not rb:
                parent[ra] = rb
        groups: dict = {}
        for sym, kind, span in self.kinds:
            groups.setdefault(find(sym), {}).setdefault(kind, span)
        members: dict = {}
        for sym in list(parent) + [s for s, _, _ in self.kinds]:
            members.setdefault(find(sym), set()).add(sym)
        for root, kinds in groups.items():
            if len(kinds) > 1:
                (k1, _s1), (k2, s2) = list(kinds.items())[:2]
                group = sorted(members.get(root, {root}), key=lambda m: (m.kind == "param", m.order))
                names = " / ".join(f"'{m.name}'" for m in group)
                error(s2, f"no type can be assigned to generic sampler {names}: it is used as sampler{k1} "
                      f"and as sampler{k2} (cgc refuses it too)")
                continue
            kind = next(iter(kinds))
            for sym in members.get(root, {root}):
                if _sampler_of(sym.type) is not None and not _sampler_of(sym.type).kind:
                    sym.type = _with_kind(sym.type, kind)
