"""Struct parameters that hold a sampler, split into one parameter per member (RetroArch passes).

A Cg pass often hands its frame struct to a helper whole:

    fixed simple_blur(input IN, fixed4 c) { ... tex2D(IN.texture, uv) ... IN.texture_size ... }
    ... simple_blur(IN, out_color) ...

RetroArch sets no struct uniform (it sets `Texture`, `TextureSize`...), and GLSL can build no
local struct that holds a sampler, so the struct cannot be rebuilt at the call. Instead the
helper takes the members it reads as parameters of their own, named after the struct
parameter (`sampler2D IN_texture, vec2 IN_texture_size`), and each call passes those members
(`simple_blur(IN.texture, IN.texture_size, out_color)`), which the naming profile then maps to
RetroArch's uniforms like any other member read. A parameter read whole in any other way
(assigned, returned, passed to a function whose own parameter cannot be split) stays as it is.
"""
from __future__ import annotations

import copy

from ..sema.symbols import FuncSym, VarSym
from ..sema.types import Array, Numeric, Sampler, StructType
from ..syntax import ast
from .retroarch_walk import Holder, children, replace, rewrite


def _holds_sampler(t) -> bool:
    return isinstance(t, StructType) and any(isinstance(f.type, Sampler) for f in t.fields)


def _splittable(t) -> bool:
    """A member that can be a parameter of its own: a sampler, a numeric value or an array of them."""
    while isinstance(t, Array):
        t = t.elem
        if isinstance(t, Sampler):
            return False                  # GLSL ES 1.00 parameters: no sampler arrays
    return isinstance(t, (Sampler, Numeric))


def split_sampler_struct_params(prog, bodies) -> None:
    """Split every `in` struct parameter (of a function other than the entry) that holds a sampler.

    `bodies`: the function bodies and global initializers to rewrite (retroarch.roots)."""
    funcs = [f for f in prog.functions if f is not prog.entry and f.decl is not None and f.decl.body is not None]
    cand = {id(p): p for f in funcs for p in f.params if p.direction == "in" and _holds_sampler(p.type)}
    if not cand:
        return
    fields: dict[int, set[str]] = {pid: set() for pid in cand}
    passes: dict[int, list[int]] = {pid: [] for pid in cand}       # handed whole to these parameters
    whole: set[int] = set()                                        # read whole otherwise: kept

    def scan(node):
        for name, v in children(node):
            for x in (v if isinstance(v, list) else [v]):
                if isinstance(x, ast.Name) and id(x.symbol) in cand:
                    pid = id(x.symbol)
                    if isinstance(node, ast.Member) and name == "base":
                        fields[pid].add(node.name)
                    elif isinstance(node, ast.Call) and name == "args" and isinstance(node.target, FuncSym):
                        i = next(k for k, a in enumerate(node.args) if a is x)
                        q = node.target.params[i] if i < len(node.target.params) else None
                        if q is not None and id(q) in cand:
                            passes[pid].append(id(q))
                        else:
                            whole.add(pid)
                    else:
                        whole.add(pid)
                if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                    scan(x)

    for root in bodies:
        scan(root)
    for pid, p in cand.items():
        if any(not _splittable(f.type) for f in p.type.fields if f.name in fields[pid]):
            whole.add(pid)
    changed = True
    while changed:               # a parameter handed on whole reads what its receiver reads
        changed = False
        for pid in cand:
            for q in passes[pid]:
                if q in whole and pid not in whole:
                    whole.add(pid)
                    changed = True
                if not fields[q] <= fields[pid]:
                    fields[pid] |= fields[q]
                    changed = True
    split = {pid: p for pid, p in cand.items() if pid not in whole}
    if not split:
        return
    taken = {s.name for s in prog.globals} | {f.name for f in prog.functions}
    original = {id(f): list(f.params) for f in funcs}
    new: dict[int, list[tuple[str, VarSym]]] = {}
    for f in funcs:
        names = taken | {p.name for p in f.params} | _local_names(f.decl.body)
        params = []
        for p in f.params:
            if id(p) not in split:
                params.append(p)
                continue
            row = []
            for fl in p.type.fields:
                if fl.name not in fields[id(p)]:
                    continue
                name = base = f"{p.name}_{fl.name}"
                n = 1
                while name in names:
                    name, n = f"{base}_{n}", n + 1
                names.add(name)
                s = VarSym(name, fl.type, "param", span=p.span, direction="in", used=True, order=p.order)
                row.append((fl.name, s))
                params.append(s)
            new[id(p)] = row
        f.params = params

    def member_of(base, fname, fty, span):
        if isinstance(base, ast.Name) and id(base.symbol) in new:
            s = dict(new[id(base.symbol)])[fname]
            return ast.Name(span, s.name, ty=s.type, symbol=s)
        return ast.Member(span, copy.copy(base), fname, span, ty=fty)

    def fn(e):
        if isinstance(e, ast.Member) and isinstance(e.base, ast.Name) and id(e.base.symbol) in new:
            return member_of(e.base, e.name, e.ty, e.span)
        if isinstance(e, ast.Call) and isinstance(e.target, FuncSym) and id(e.target) in original:
            old = original[id(e.target)]
            if not any(id(q) in new for q in old):
                return e
            args = []
            for a, q in zip(e.args, old):
                if id(q) in new:
                    args += [member_of(a, fname, s.type, a.span) for fname, s in new[id(q)]]
                else:
                    args.append(a)
            return replace(e, args=args)
        return e

    for root in bodies:
        rewrite(root, fn)


def _local_names(body) -> set[str]:
    out: set[str] = set()

    def walk(node):
        for _name, v in children(node):
            for x in (v if isinstance(v, list) else [v]):
                if isinstance(x, ast.VarDecl):
                    out.add(x.name)
                if isinstance(x, (ast.Expr, ast.Stmt, ast.VarDecl)):
                    walk(x)
    walk(Holder(body))
    return out
