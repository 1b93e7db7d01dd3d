"""Local structs that hold a sampler and have other members written: the samplers split off.

`orig copy = ORIG; copy.texture_size *= 2.0; tex2D(copy.texture, ...)`: GLSL has no local of a
struct with a sampler. sema/aliases.py has already made every sampler member of such a local
name its uniform (`ORIG.texture`); here the local gets a struct of the other members only
(`orig_data`, declared after `orig`), and a whole value given to it from a uniform struct is built
from that value's members (`copy = orig_data(ORIG.texture_size)`). cgc writes such a local with its
sampler member, which GLSL rejects.
"""
from __future__ import annotations

from ..syntax import ast
from . import types as T
from .types import Array, StructType
from .walk import children, stmt_exprs, stmts


def _samplers_only(t) -> bool:
    while isinstance(t, Array):
        t = t.elem
    return isinstance(t, T.Sampler)


class Splitter:
    def __init__(self, checker):
        self.c = checker
        self.derived: dict[StructType, StructType] = {}

    def data_type(self, t):
        """`t` without its samplers (a struct holding one gets a struct of its own)."""
        if isinstance(t, Array):
            return Array(self.data_type(t.elem), t.size)
        if not (isinstance(t, StructType) and T.holds_sampler(t)):
            return t
        d = self.derived.get(t)
        if d is None:
            fields = tuple(T.Field(f.name, self.data_type(f.type), f.semantic) for f in t.fields
                           if not _samplers_only(f.type))
            self.c._struct_uid += 1
            d = self.derived[t] = StructType(f"{t.name}_data", fields, self.c._struct_uid)
            order = self.c.struct_order
            order.insert(order.index(t) + 1 if t in order else len(order), d)
            self.c.struct_uses.update((t, d))     # the original first, where its members need it
        return d

    def value(self, v, error):
        """A whole struct value for a split local: a uniform's is built from its members."""
        t = v.ty
        if not (isinstance(t, StructType) and t in self.derived):
            return v
        if not isinstance(v, (ast.Name, ast.Member, ast.Index)):
            error(v.span)
            return v
        dt = self.derived[t]
        args = []
        for f in dt.fields:
            m = ast.Member(v.span, _copy(v), f.name, v.span, ty=t.field(f.name).type)
            if isinstance(m.ty, Array) and T.holds_sampler(m.ty):
                error(v.span)
            args.append(self.value(m, error))
        return ast.Construct(v.span, ast.TypeRef(dt.name, v.span), args, ty=dt)

    def retype(self, e, syms):
        """Names of the split locals, and the members read through them, take the new types."""
        if e is None:
            return
        stack, order = [e], []
        while stack:
            x = stack.pop()
            order.append(x)
            stack.extend(c for c in children(x) if c is not None)
        derived = set(self.derived.values())
        for x in reversed(order):           # children first
            if isinstance(x, ast.Name) and x.symbol in syms:
                x.ty = x.symbol.type
            elif isinstance(x, ast.Member) and x.base.ty in derived:
                x.ty = x.base.ty.field(x.name).type
            elif isinstance(x, ast.Index) and isinstance(x.base.ty, Array) and x.base.ty.elem in derived:
                x.ty = x.base.ty.elem


def _copy(v):
    if isinstance(v, ast.Name):
        return ast.Name(v.span, v.name, ty=v.ty, symbol=v.symbol)
    if isinstance(v, ast.Member):
        return ast.Member(v.span, _copy(v.base), v.name, v.name_span, ty=v.ty, swizzle=v.swizzle)
    return ast.Index(v.span, _copy(v.base), v.index, ty=v.ty)


def split_locals(checker, syms, functions, values) -> bool:
    """Give each local of `syms` its sampler-free struct; `values`: (node, field) holding a whole
    value given to one. False after reporting a value that cannot be rebuilt."""
    sp = Splitter(checker)
    failed = []

    def error(span):
        checker.error(span, "a struct holding a sampler given whole to a local whose other members are "
                      "written: only a variable or member can be split (GLSL allows samplers only in "
                      "uniforms and parameters)")
        failed.append(span)
    originals = {}
    for sym in syms:
        originals[sym] = sym.type
        sym.type = sp.data_type(sym.type)
    for f in functions:
        for s in stmts(f.decl.body):
            for e in stmt_exprs(s):
                sp.retype(e, syms)
    for node, field in values:
        setattr(node, field, sp.value(getattr(node, field), error))
    return not failed
