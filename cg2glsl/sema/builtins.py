"""Calls of the Cg standard library: overload resolution against the table.

`tables/intrinsics.py` lists the overloads as shape patterns (gF, F3, Mq...);
this module matches a call's argument types against them (the cheapest
conversion wins, as sema's `conversion_cost` ranks them), inserts the
implicit conversions, and types `mul` and the texture functions, which have
rules of their own. Mixed into sema.check's checker.
"""
from __future__ import annotations

from operator import attrgetter

from ..syntax import ast
from ..tables import intrinsics as itab
from . import types as T
from .calls import Mul, Texture
from .types import Numeric, Sampler


class Fail(Exception):
    """An expression could not be typed; already reported."""


_Fail = Fail
_TY = attrgetter("ty")

# (name, argument types...) -> best_row's answer: types are immutable, the table is fixed
_BEST: dict = {}


class BuiltinCalls:
    # -- built-ins from the table
    def call_intrinsic(self, e, rows):
        best = self.best_row(e.name, rows, e.args)
        if best is None:
            self.no_overload(e, [self.describe_row(r) for r in rows])
        _cost, row, param_types, result = best
        if "f" == row.stages and self.stage != "fragment":
            self.error(e.name_span, f"'{e.name}' is only available in fragment programs")
            raise _Fail()
        for i, (a, pt, pat) in enumerate(zip(e.args, param_types, row.params)):
            if pat.startswith("&"):
                self.require_lvalue(a, f"argument {i + 1} of '{e.name}' (out parameter)")
                if a.ty.with_base("float") != pt.with_base("float") if isinstance(a.ty, Numeric) else True:
                    self.error(a.span, f"argument {i + 1} of '{e.name}' must be a {pt} variable, not {a.ty}")
                    raise _Fail()
            else:
                e.args[i] = self.coerce(a, pt, a.span, explicit=False)
        e.target = row
        e.ty = result
        return e

    def best_row(self, name, rows, args):
        """(cost, row, parameter types, result type) of the cheapest row of `rows` (the table's for
        `name`) that takes `args`, or None. It depends on the argument types only: remembered."""
        try:
            key = (name, *map(_TY, args))
            return _BEST[key]
        except KeyError:
            pass
        except TypeError:          # an unhashable type: nothing to remember
            key = None
        best = None
        for row in rows:
            m = self.match_row(row, args)
            if m is not None and (best is None or m[0] < best[0]):
                best = (m[0], row, m[1], m[2])
        if key is not None:
            if len(_BEST) >= 4096:
                _BEST.clear()
            _BEST[key] = best
        return best

    def describe_row(self, row):
        names = {"gF": "genF", "gI": "genI", "gB": "genB", "gN": "genType", "F": "float", "I": "int",
                 "F2": "float2", "F3": "float3", "F4": "float4", "Mq": "floatNxN", "M": "floatRxC"}
        ps = ", ".join(("out " if p.startswith("&") else "") + names.get(p.lstrip("&"), p) for p in row.params)
        return f"{row.name}({ps})"

    def match_row(self, row, args):
        """(cost, parameter types, result type) if `args` fit `row`, else None."""
        if len(args) != len(row.params):
            return None
        best = None
        sizes = [0, 2, 3, 4] if any(p.lstrip("&")[:1] == "g" for p in row.params) else [None]
        msizes = [2, 3, 4] if any(p == "Mq" for p in row.params) else [None]
        gbase = self.generic_base(row, args)
        for n in sizes:
            for q in msizes:
                ptypes = []
                cost = 0
                ok = True
                for a, pat in zip(args, row.params):
                    pt = self.pattern_type(pat.lstrip("&"), n, q, a.ty, gbase)
                    if pt is None:
                        ok = False
                        break
                    c = self.conversion_cost(a.ty, pt)
                    if c is None or (pat.startswith("&") and c > 1):
                        ok = False
                        break
                    ptypes.append(pt)
                    cost += c
                if ok and (best is None or cost < best[0]):
                    result = self.pattern_type(row.result, n, q, ptypes[0] if ptypes else None, gbase)
                    best = (cost, ptypes, result)
        return best

    @staticmethod
    def generic_base(row, args):
        """half/fixed arguments keep their precision in the result (half4 lerp(half4, ...))."""
        bases = {a.ty.base for a, p in zip(args, row.params)
                 if p.lstrip("&") == "gF" and isinstance(a.ty, Numeric) and a.ty.is_float}
        if len(bases) == 1:
            return bases.pop()
        return "float"

    def pattern_type(self, pat, n, q, actual, gbase):
        if pat in ("gF", "gI", "gB", "gN"):
            if pat == "gN":
                if not isinstance(actual, Numeric) or actual.is_matrix:
                    return None
                base = actual.base
            else:
                base = {"gF": gbase, "gI": "int", "gB": "bool"}[pat]
            return Numeric(base, n or 0)
        if pat == "F":
            return Numeric(gbase)
        if pat == "I":
            return T.INT
        if pat == "B":
            return T.BOOL
        if pat == "V":
            return T.VOID
        if pat in ("F2", "F3", "F4"):
            return Numeric(gbase, int(pat[1]))
        if pat in ("B2", "B3", "B4"):
            return Numeric("bool", int(pat[1]))
        if pat == "Mq":
            return Numeric("float", q, q)
        if pat == "M":
            if isinstance(actual, Numeric) and actual.is_matrix:
                return actual.with_base("float")
            return None
        if pat == "Mt":
            if isinstance(actual, Numeric) and actual.is_matrix:
                return Numeric(actual.base, actual.cols, actual.rows)
            return None
        return None

    # -- mul
    def call_mul(self, e):
        if len(e.args) != 2:
            self.error(e.name_span, f"'mul' takes 2 arguments, got {len(e.args)}")
            raise _Fail()
        a, b = e.args
        at, bt = a.ty, b.ty
        if not (isinstance(at, Numeric) and isinstance(bt, Numeric)):
            self.no_overload(e, ["mul(matrix, vector)", "mul(vector, matrix)", "mul(matrix, matrix)"])
        base = self.common_base(at.base, bt.base)
        if base == "bool":
            base = "float"
        if at.is_matrix and bt.is_matrix:
            if at.cols != bt.rows:
                self.error(e.span, f"mul({at}, {bt}): inner dimensions differ ({at.cols} vs {bt.rows})")
                raise _Fail()
            e.ty = Numeric(base, at.rows, bt.cols)
            form = ("matrix", "matrix")
        elif at.is_matrix and not bt.is_matrix:
            self.fit_mul_vector(e, 1, at.cols, at, bt)       # M's rows dotted with v: |v| = columns
            e.ty = Numeric(base, at.rows)
            form = ("matrix", "vector")
        elif bt.is_matrix and not at.is_matrix:
            self.fit_mul_vector(e, 0, bt.rows, at, bt)       # v as a row: |v| = rows
            e.ty = Numeric(base, bt.cols)
            form = ("vector", "matrix")
        elif at.is_vector and bt.is_vector:
            if at.rows != bt.rows:
                self.error(e.span, f"mul({at}, {bt}): vectors of different sizes")
                raise _Fail()
            e.ty = Numeric(base)
            form = ("vector", "vector")
        else:
            # a scalar operand: component-wise scaling
            e.ty = Numeric(base, max(at.rows, bt.rows), max(at.cols, bt.cols))
            form = ("scalar", "any")
        # GLSL needs matching float types on both sides
        for i, x in enumerate(e.args):
            if isinstance(x.ty, Numeric) and not x.ty.is_float:
                e.args[i] = self.convert(x, x.ty.with_base("float"))
        e.target = Mul(form)
        return e

    def fit_mul_vector(self, e, i, need, at, bt):
        """mul()'s vector operand must have `need` components; a longer one is truncated, as cgc does."""
        v = e.args[i]
        vt = v.ty
        if vt.is_vector and vt.rows == need:
            return
        if vt.is_vector and vt.rows > need:
            self.warn(v.span, f"mul({at}, {bt}): vector truncated to {need} components")
            e.args[i] = self.convert(v, Numeric(vt.base, need))
            return
        m = at if i == 1 else bt
        self.error(e.span, f"mul({at}, {bt}): a {m.rows}x{m.cols} matrix needs a {need}-vector")
        raise _Fail()

    # -- textures
    def call_texture(self, e):
        kind, form = itab.TEXTURE_FUNCS[e.name]
        args = e.args
        if not args or not isinstance(args[0].ty, Sampler):
            self.error(e.name_span, f"first argument of '{e.name}' must be a sampler{kind}")
            raise _Fail()
        st = args[0].ty
        if st.kind not in (kind, ""):
            self.error(args[0].span, f"'{e.name}' needs a sampler{kind}, not {st}")
            raise _Fail()
        if st.kind == "":
            self.generic_samplers.lookup(args[0], kind, e.span)
        dims = itab.TEXTURE_DIMS[kind]
        coords = args[1:]
        if not coords:
            self.error(e.name_span, f"'{e.name}' needs texture coordinates")
            raise _Fail()
        c0 = coords[0]
        ct = c0.ty
        if not isinstance(ct, Numeric) or ct.is_matrix:
            self.error(c0.span, f"texture coordinates of '{e.name}' must be a vector, not {ct}")
            raise _Fail()
        n = ct.size
        shadow = False
        if form == "plain":
            if len(coords) == 3:
                form = "grad"
            elif len(coords) != 1:
                self.error(e.name_span, f"'{e.name}' takes 2 or 4 arguments")
                raise _Fail()
            if n == dims + 1 and kind in ("1D", "2D", "RECT"):
                shadow = True
            elif n != dims:
                if n > dims:
                    self.warn(c0.span, f"'{e.name}' uses {dims} coordinate{'s' if dims > 1 else ''}; "
                              f"the rest of {ct} is ignored")
                else:
                    self.error(c0.span, f"'{e.name}' needs a float{dims if dims > 1 else ''} coordinate, got {ct}")
                    raise _Fail()
                n = dims
        elif form == "proj":
            if kind == "CUBE":
                if n != 4:
                    self.error(c0.span, f"'{e.name}' needs a float4 coordinate (xyz / w), got {ct}")
                    raise _Fail()
            elif n not in (dims + 1, dims + 2) and not (kind == "1D" and n in (2, 4)):
                self.error(c0.span, f"'{e.name}' needs a float{dims + 1} (or float{dims + 2} with a "
                           f"comparison value), got {ct}")
                raise _Fail()
            if kind == "CUBE":
                pass
            elif n == 4 and kind in ("2D", "RECT"):
                shadow = False    # see docs: projective lookup, not a depth comparison
            elif n == dims + 2:
                shadow = True
        elif form in ("lod", "bias"):
            if n != 4:
                self.error(c0.span, f"'{e.name}' needs a float4 coordinate (w holds the "
                           f"{'level' if form == 'lod' else 'bias'}), got {ct}")
                raise _Fail()
            if form == "bias" and self.stage != "fragment":
                self.error(e.name_span, f"'{e.name}' is only available in fragment programs")
                raise _Fail()
        elif form == "size":
            e.ty = Numeric("int", 3)
            for i, x in enumerate(coords):
                coords[i] = self.coerce(x, T.INT, x.span)
            e.args = [args[0]] + coords
            e.target = Texture(kind, form, False, n)
            return e
        elif form == "fetch":
            e.ty = Numeric("float", 4)
            e.args[1] = self.convert(c0, Numeric("int", n))
            e.target = Texture(kind, form, False, n)
            return e
        if shadow:
            root = args[0]
            if isinstance(root, ast.Name):
                self.shadow_samplers.add(root.symbol)
        # coordinates as float vectors
        e.args[1] = self.convert(c0, Numeric("float", ct.size)) if not ct.is_float else c0
        for i in range(2, len(e.args)):
            x = e.args[i]
            if isinstance(x.ty, Numeric):
                e.args[i] = self.convert(x, Numeric("float", x.ty.rows))
        e.ty = Numeric("float", 4)
        e.target = Texture(kind, form, shadow, n)
        return e
