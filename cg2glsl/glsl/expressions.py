"""Expressions: operators with minimal parentheses, conversions, calls and built-ins."""
from __future__ import annotations

import re

from ..lower import ops
from ..lower.constants import constant_components
from ..lower.lower import has_side_effects, rows_operands
from ..sema import calls, types as T
from ..sema.check import FuncSym, VarSym
from ..sema.types import Array, Numeric, StructType
from ..syntax import ast
from ..tables import intrinsics as itab
from .features import needs
from . import bitwise
from .helpers import glsl_vec
from .printer import COMPARE_FUNCS, PREC, fmt_float

DERIVATIVES = ("ddx", "ddy", "fwidth", "dFdx", "dFdy")   # GLSL ES 1.00: GL_OES_standard_derivatives


class ExpressionWriter:
    def expr(self, e, min_prec: int = 0) -> str:
        if e.__class__ is _NAME and not self.rows_matrices and min_prec <= _PRIMARY:
            sym = e.symbol              # x_Name where no matrix is lowered: the name, which binds tightest
            return self.local_name(sym) if sym.glsl is None else sym.glsl
        m = _X.get(e.__class__)
        text, prec = m(self, e) if m is not None else self._x_method(e)(e)
        if prec < min_prec:
            return f"({text})"
        return text

    def expr_p(self, e) -> tuple[str, int]:
        m = _X.get(e.__class__)
        return m(self, e) if m is not None else self._x_method(e)(e)

    def _x_method(self, e):
        """The x_ method that writes `e`'s class (remembered in _X: one dict lookup a node after)."""
        m = getattr(self, "x_" + type(e).__name__)
        _X[e.__class__] = getattr(type(self), m.__name__)
        return m

    def x_Literal(self, e):
        t = e.ty
        if e.kind == "bool" or (isinstance(t, Numeric) and t.is_bool):
            return ("true" if e.value else "false"), PREC["primary"]
        if isinstance(t, Numeric) and t.is_float:
            v = float(e.value)
            found = _FLOAT_TEXT.get(v) if v else None    # 0.0 and -0.0 are one key: never remembered
            if found is None:
                text = fmt_float(v)
                found = text, _PRIMARY if not text.startswith(("-", "(")) else _UNARY
                if v and v == v:
                    if len(_FLOAT_TEXT) >= 4096:
                        _FLOAT_TEXT.clear()
                    _FLOAT_TEXT[v] = found
            return found
        v = int(e.value)
        if isinstance(t, Numeric) and t.base == "uint" and self.target.integer_ops:
            return f"{v}u", PREC["primary"]
        if e.kind == "int" and e.text[:2].lower() == "0x" and v >= 0:
            return e.text.rstrip("uU"), PREC["primary"]
        return str(v), PREC["primary"] if v >= 0 else PREC["unary"]

    def x_Name(self, e):
        sym = e.symbol
        if self.rows_matrices and (self.lowers(e.ty) or isinstance(sym, VarSym) and isinstance(sym.type, T.Array)
                                   and self.row_uniform(sym)):
            whole = self.matrix_name(e)
            if whole is not None:
                return whole
        return self.local_name(sym) if sym.glsl is None else sym.glsl, _PRIMARY

    def x_Comma(self, e):
        return ", ".join(self.expr(i, PREC["="]) for i in e.items), PREC[","]

    def x_Member(self, e):
        base = e.base
        bt = base.ty
        if isinstance(bt, StructType):
            return f"{self.expr(base, PREC['postfix'])}.{self.field_names[(bt, e.name)]}", PREC["postfix"]
        if e.matrix_swizzle is not None:
            parts = [self.element(base, r, c) for r, c in e.matrix_swizzle]
            if len(parts) == 1:
                return parts[0], PREC["postfix"]
            return f"{self.type_name(e.ty, False)}({', '.join(parts)})", PREC["primary"]
        if bt.is_scalar:
            # GLSL before 4.20 has no swizzles on scalars: smear instead
            b = self.expr(base, PREC["="])
            n = len(e.swizzle)
            return (b if n == 1 else f"{self.type_name(e.ty, False)}({b})"), PREC["primary"] if n > 1 else self.expr_p(base)[1]
        return f"{self.expr(base, PREC['postfix'])}.{e.name}", PREC["postfix"]

    def x_Index(self, e):
        flat = self.flat_index(e) or self.matrix_index(e)
        if flat is not None:
            return flat
        return f"{self.expr(e.base, PREC['postfix'])}[{self.expr(e.index)}]", PREC["postfix"]

    def x_Convert(self, e):
        return self.conversion(e.operand, e.operand.ty, e.ty)

    def conversion(self, x, s, t) -> tuple[str, int]:
        if not (isinstance(s, Numeric) and isinstance(t, Numeric)):
            return self.expr_p(x)
        lowered = self.matrix_conversion(x, s, t) if self.rows_matrices else None
        if lowered is not None:
            return lowered
        gs, gt = self.type_name(s, False), self.type_name(t, False)
        if gs == gt:
            return self.expr_p(x)
        if s.is_scalar:
            if t.is_matrix:
                if isinstance(x, ast.Literal) and x.kind != "bool" and x.value == 0:
                    return f"{gt}(0.0)", PREC["primary"]    # a diagonal of zeros: all zeros
                col = glsl_vec(t.cols)
                v = self.expr(x, PREC["="])
                if isinstance(x, ast.Literal) and x.kind != "bool":
                    inner = fmt_float(float(x.value))
                else:
                    inner = self.conversion(x, s, Numeric("float"))[0] if not s.is_float else v
                def filled(v):
                    return f"{gt}({', '.join([f'{col}({v})'] * t.rows)})"
                if has_side_effects(x):
                    # the value is written once per row: a helper evaluates it once
                    self.raw_helpers[f"fill {gt}"] = (f"{gt} cg_fill_{gt}(float v)\n{{\n"
                                                      f"    // every element v, as Cg's scalar-to-matrix cast\n"
                                                      f"    return {filled('v')};\n}}")
                    return f"cg_fill_{gt}({inner})", PREC["primary"]
                return filled(inner), PREC["primary"]
            if isinstance(x, ast.Literal) and not t.is_bool:
                lit = ast.Literal(x.span, x.kind, x.value, x.text, ty=t.scalar().with_base("float" if t.is_float else t.base))
                return f"{gt}({self.expr(lit, PREC['='])})", PREC["primary"]
            return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]
        if s.is_vector and (t.is_vector or t.is_scalar) and t.size < s.size:
            sw = "xyzw"[:t.size]
            if s.base == t.base or (s.is_float and t.is_float):
                return f"{self.expr(x, PREC['postfix'])}.{sw}", PREC["postfix"]
            return f"{gt}({self.expr(x, PREC['postfix'])}.{sw})", PREC["primary"]
        if s.is_matrix and t.is_matrix:
            if not self.target.matrix_from_matrix:
                # GLSL 1.10 cannot build a matrix from a matrix: take its rows one by one
                side_effects = has_side_effects(x)
                m = "m" if side_effects else self.expr(x, PREC["postfix"])
                sw = "xyzw"[:t.cols]
                rows = f"{gt}({', '.join(f'{m}[{i}].{sw}' if t.cols < s.cols else f'{m}[{i}]' for i in range(t.rows))})"
                if side_effects:
                    # m[i] is read once per row: a helper evaluates the matrix once
                    self.raw_helpers[f"to {gs} {gt}"] = (f"{gt} cg_to_{gt}({gs} m)\n{{\n"
                                                         f"    // the upper-left {t.rows}x{t.cols}, as Cg's cast\n"
                                                         f"    return {rows};\n}}")
                    return f"cg_to_{gt}({self.expr(x, PREC['='])})", PREC["primary"]
                return rows, PREC["primary"]
            return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]
        return f"{gt}({self.expr(x, PREC['='])})", PREC["primary"]

    def x_Unary(self, e):
        op = e.op
        t = e.ty
        if op[:2] in ("++", "--") and self.lowers(t):
            self.unsupported(e.span, f"'{op[:2]}' on a non-square matrix needs {needs('non_square_matrices', self.target.es)}")
        if op in ("++pre", "--pre"):
            return f"{op[:2]}{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        if op in ("++post", "--post"):
            return f"{self.expr(e.operand, PREC['postfix'])}{op[:2]}", PREC["postfix"]
        if op == "!":
            if self.plan.op(e) is not None:          # VectorLogic("not")
                return f"not({self.expr(e.operand)})", PREC["primary"]
            return f"!{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        if op == "~":
            if not self.target.has("integer_ops"):
                # two's complement: ~x == -x - 1 (GLSL 1.x has no '~')
                x = self.expr(e.operand, PREC['unary'])
                return f"-{f'({x})' if x.startswith('-') else x} - 1", PREC["-"]
            return f"~{self.expr(e.operand, PREC['unary'])}", PREC["unary"]
        if op == "-" and self.lowers(t):
            return self.matrix_negate(e)
        inner = self.expr(e.operand, PREC["unary"])
        if op == "+":
            return inner, self.expr_p(e.operand)[1]
        if inner.startswith("-"):
            inner = f"({inner})"
        return f"-{inner}", PREC["unary"]

    def x_Binary(self, e):
        op = e.op
        lt, rt, t = e.left.ty, e.right.ty, e.ty
        if self.rows_matrices and (self.lowers(t) or self.lowers(lt) or self.lowers(rt)):
            return self.matrix_binary(e)
        how = self.plan.op(e)          # VectorLogic or Through (lower/lower.py), else the operator itself
        if how is None and op in _ARITHMETIC:
            # the commonest case first (what the chain below gives `+ - * /` without an operation)
            if op == "*" and lt.is_matrix and rt.is_matrix:
                return f"matrixCompMult({self.expr(e.left)}, {self.expr(e.right)})", _PRIMARY
            p = PREC[op]
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        if op in COMPARE_FUNCS:
            if how is not None:
                return f"{COMPARE_FUNCS[op]}({self.expr(e.left)}, {self.expr(e.right)})", PREC["primary"]
            p = PREC[op]
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        if type(how) is ops.Through and how.helper not in ("fmod", "imod"):
            return self.bitwise_call(how.helper, e.left, e.right, t), PREC["primary"]
        if type(how) is ops.VectorLogic:
            # GLSL's && and || take scalars: a helper, component by component (Cg's & and | on bool
            # vectors are these too, its ^ is notEqual)
            if how.how == "xor":
                return f"notEqual({self.expr(e.left, PREC['='])}, {self.expr(e.right, PREC['='])})", PREC["primary"]
            self.need_helper(how.how, t, keep_base=True)
            return f"cg_{how.how}({self.expr(e.left, PREC['='])}, {self.expr(e.right, PREC['='])})", PREC["primary"]
        if op in ("||", "|", "^"):
            # keep the parentheses a reader expects around && in ||, & in | and ^
            p = PREC[op]
            mixed = {"||": ("&&",), "|": ("&", "^"), "^": ("&",)}[op]
            if not t.is_vector and not (op in ("|", "^") and t.is_bool):
                parts = []
                for side, need in ((e.left, p), (e.right, p + 1)):
                    txt, sp = self.expr_p(side)
                    if sp < need or (isinstance(side, ast.Binary) and side.op in mixed):
                        txt = f"({txt})"
                    parts.append(txt)
                if op in ("|", "^"):
                    self.require("integer_ops", e.op_span or e.span, f"operator '{op}'")
                return f"{parts[0]} {op} {parts[1]}", p
        if op in ("&&", "||"):
            p = PREC[op]
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        if op in ("&", "|", "^") and t.is_bool and not t.is_vector:
            # bool & bool: logical in effect
            lop = {"&": "&&", "|": "||", "^": "^^"}[op]
            p = PREC[lop]
            return f"{self.expr(e.left, p)} {lop} {self.expr(e.right, p + 1)}", p
        if op in ("&", "|", "^", "<<", ">>"):
            self.require("integer_ops", e.op_span or e.span, f"operator '{op}'")
        if op == "%" and how is not None:
            a, b = self.splat(e.left, t), self.splat(e.right, t)    # the helpers take one type
            self.need_helper(how.helper, t, keep_base=how.helper == "imod")
            return f"cg_{how.helper}({a}, {b})", PREC["primary"]
        if op == "*" and lt.is_matrix and rt.is_matrix:
            return f"matrixCompMult({self.expr(e.left)}, {self.expr(e.right)})", PREC["primary"]
        if op == "/" and t.is_int and not self.target.integer_ops:
            pass  # GLSL 1.10 int division truncates as Cg's does
        p = PREC[op]
        return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p

    def x_Assign(self, e):
        op = e.op
        if type(e.target) is ast.Member and e.target.matrix_swizzle:
            refused = self.plan.op(e)       # a store through a matrix swizzle (a statement of its own: SwizzleStore)
            if type(refused) is ops.Refused:
                self.unsupported(e.span, refused.message)
        lowered = self.matrix_assign(e) if self.rows_matrices else None      # (None where nothing is lowered)
        if lowered is not None:
            return lowered
        target = self.expr(e.target, PREC["unary"])
        tt = e.target.ty
        if op == "=":
            return f"{target} = {self.expr(e.value, PREC['='])}", PREC["="]
        bop = op[:-1]
        how = self.plan.op(e)          # Through: the operator as a helper; Expand: `a = a op b` (lower/lower.py)
        if type(how) is ops.Through and how.helper == "times":
            # `m[i++] *= n`: matrixCompMult through a helper whose inout argument is the target, read once
            mt = self.type_name(tt, False)
            self.raw_helpers[f"cg_times_to/{mt}"] = (f"{mt} cg_times_to(inout {mt} m, {mt} n)\n{{\n"
                                                     "    // m *= n, component by component, with m evaluated once\n"
                                                     "    m = matrixCompMult(m, n);\n    return m;\n}")
            return f"cg_times_to({target}, {self.expr(e.value, PREC['='])})", PREC["primary"]
        if bop == "*" and isinstance(tt, Numeric) and tt.is_matrix and e.value.ty.is_matrix:
            return f"{target} = matrixCompMult({target}, {self.expr(e.value)})", PREC["="]
        if type(how) is ops.Refused:
            self.unsupported(e.span, how.message)
        if type(how) is ops.Expand:
            return f"{target} = {self.expr(how.value, PREC['='])}", PREC["="]
        if type(how) is ops.Through and how.helper in ("fmod", "imod"):
            fn = how.helper
            if how.inout:
                # `a[i++] %= 3`: the target is evaluated once, as an inout argument
                self.need_helper(fn, tt, keep_base=True)
                self.need_helper(fn + "_to", tt, keep_base=True)
                return f"cg_{fn}_to({target}, {self.splat(e.value, tt)})", PREC["primary"]
            a, b = self.splat(e.target, tt), self.splat(e.value, tt)
            self.need_helper(fn, tt, keep_base=fn == "imod")
            return f"{target} = cg_{fn}({a}, {b})", PREC["="]
        if type(how) is ops.Through:
            fn = how.helper
            if how.inout:
                # `a[i++] &= 3`: the target is evaluated once, as an inout argument
                self.bitwise_call(fn, e.target, e.value, tt)
                self.need_helper(fn + "_to", tt, keep_base=True)
                return f"cg_{fn}_to({target}, {self.expr(e.value, PREC['='])})", PREC["primary"]
            return f"{target} = {self.bitwise_call(fn, e.target, e.value, tt)}", PREC["="]
        if bop in ("&", "|", "^", "<<", ">>"):
            self.require("integer_ops", e.span, f"operator '{op}'")
        return f"{target} {op} {self.expr(e.value, PREC['='])}", PREC["="]

    def x_Ternary(self, e):
        ct = e.cond.ty
        how = self.plan.op(e)            # VectorLogic: a vector condition selects component by component
        if how is not None:
            t = e.ty
            if how.how == "mix":
                return f"mix({self.expr(e.other)}, {self.expr(e.then)}, {self.expr(e.cond)})", PREC["primary"]
            if how.how == "mix_cast":
                return (f"mix({self.expr(e.other)}, {self.expr(e.then)}, {glsl_vec(ct.size)}({self.expr(e.cond)}))",
                        PREC["primary"])
            # int and bool vectors before GLSL 4.50 / ES 3.10: a helper selects component by component, and
            # evaluates each operand once
            self.need_helper("select", t, keep_base=True)
            c, a, b = (self.expr(x, PREC["="]) for x in (e.cond, e.then, e.other))
            return f"cg_select({c}, {a}, {b})", PREC["primary"]
        p = PREC["?:"]
        return (f"{self.expr(e.cond, p + 1)} ? {self.expr(e.then, PREC['='])} : {self.expr(e.other, p)}", p)

    def x_Construct(self, e):
        t = e.ty
        if self.rows_matrices and self.lowers(t):
            return self.matrix_construct(e)
        args = ", ".join([self.expr(a, _ASSIGN) for a in e.args])
        if isinstance(t, StructType):
            return f"{self.struct_names[t]}({args})", PREC["primary"]
        return f"{self.type_name(t, False)}({args})", PREC["primary"]

    def x_InitList(self, e):
        if e.ctor and isinstance(e.ty, Array) and not self.target.array_constructors and \
                self.hoisted is not None and not has_side_effects(e):
            # `float[](a, b)[i]` on GLSL 1.10 / ES 1.00: a temporary, filled just before the statement
            name = f"cg_array{self.hoist_count}"
            self.hoist_count += 1
            self.hoisted.append(f"{self.decl(e.ty, name)};")
            lines = self.array_assignments(name, e, e.ty)
            self.hoisted += lines
            return name, PREC["primary"]
        return self.init_expr(e, e.ty), PREC["primary"]

    def x_Call(self, e):
        tgt = e.target
        if isinstance(tgt, FuncSym):
            args = ", ".join([self.expr(a, _ASSIGN) for a in e.args])
            return f"{tgt.glsl}({args})", PREC["primary"]
        if isinstance(tgt, calls.Mul):
            return self.mul(e, self.plan.op(e))
        if isinstance(tgt, calls.Texture):
            return self.texture(e, self.plan.op(e))
        if isinstance(tgt, itab.Intrinsic):
            return self.intrinsic(e, tgt)
        raise AssertionError(f"unresolved call {e.name}")

    def c_remainder(self, t) -> bool:
        """Integer '%' through cg_imod (C's a - b * (a / b), truncating; each operand evaluated once,
        `i++ % 3`): GLSL 1.x has no '%', and GLSL's is undefined for negative operands (Mesa gives
        -7 % 3 = 0, Cg -1: tests/render/test_int_remainder.py). Unsigned '%' is defined: native."""
        return not self.target.integer_ops or t.base != "uint"

    def splat(self, operand, t) -> str:
        """`operand` as type t's shape: a scalar operand of a vector operation becomes a vector."""
        code = self.expr(operand, PREC["="])
        ot = operand.ty
        if isinstance(t, Numeric) and t.is_vector and isinstance(ot, Numeric) and not ot.is_vector:
            return f"{self.type_name(t, False)}({code})"
        return code

    def bitwise_call(self, fn, left, right, t) -> str:
        """`cg_bitand(a, b)` (bitwise.py): the operator as arithmetic, each operand evaluated once."""
        t = t.with_base("int")
        self.need_helper(fn, t, keep_base=True)
        if t.size > 1:
            self.need_helper(fn, t.scalar(), keep_base=True)     # the vector form calls the scalar one
        b = self.expr(right, PREC["="])
        if t.size > 1 and right.ty.is_scalar:
            b = f"{glsl_vec(t.size, 'int')}({b})"                 # `v << 2`: the count in each component
        return f"cg_{fn}({self.expr(left, PREC['='])}, {b})"

    def need_helper(self, name, t, keep_base=False):
        """Emit helper `name` for type t (its float form unless keep_base: one helper serves
        float, half and fixed)."""
        if isinstance(t, Numeric) and not keep_base:
            t = t.with_base("float")
        elif isinstance(t, Numeric) and t.base not in ("int", "uint", "bool"):
            t = t.with_base("float" if t.is_float else "int")
        if isinstance(t, Numeric) and t.base == "uint" and not self.target.integer_ops:
            t = t.with_base("int")       # uint is written int there: one helper for both
        self.helpers_needed.setdefault(name, set()).add(t)

    def intrinsic(self, e, row: itab.Intrinsic):
        if row.name in ("any", "all"):
            x = e.args[0]
            t = x.ty
            if t.is_scalar:
                if t.is_bool:
                    return self.expr_p(x)
                zero = "0.0" if t.is_float else "0"
                return f"{self.expr(x, PREC['!='] + 1)} != {zero}", PREC["!="]
            inner = self.expr(x) if t.is_bool else f"{glsl_vec(t.size, 'bool')}({self.expr(x)})"
            return f"{row.name}({inner})", PREC["primary"]
        if row.name == "clip":
            self.unsupported(e.span, self.plan.op(e).message)     # a statement of its own is a Discard
        lowered = self.matrix_transpose(e) if row.name == "transpose" else None
        if lowered is not None:
            return lowered
        if self.rows_matrices and any(self.lowers(a.ty) for a in e.args):
            self.unsupported(e.span, f"{row.name}() of a non-square matrix needs {needs('non_square_matrices', self.target.es)}")
        form = self.plan.op(e)          # the template (lower/lower.py: Cg's meaning, the target's form)
        if type(form) is ops.Refused:
            self.unsupported(e.span, form.message)
        template = form.template
        if row.helper and "cg_" in template:
            ht = e.args[row.helper_arg].ty
            # smoothstep(float, float, float): the scalar-edge helper is the plain one
            self.need_helper("smoothstep" if row.helper == "smoothstep_s" and ht.is_scalar else row.helper, ht)
        if row.name in DERIVATIVES and "derivatives" in self.target.extensions:
            self.extensions.add(self.target.extensions["derivatives"])
        if row.name in DERIVATIVES and self.prog.stage != "fragment":
            self.unsupported(e.span, f"{row.name}() is only available in fragment programs")
        text = template
        if "{T" in template or self.rows_matrices:      # (type_name may declare a matrix struct there)
            t0 = e.args[0].ty if e.args else None
            fmt = {
                "T": self.type_name(e.ty, False) if isinstance(e.ty, Numeric) else "",
                "T0f": self.type_name(t0.with_base("float"), False) if isinstance(t0, Numeric) else "",
            }
            for k, v in fmt.items():
                text = text.replace("{" + k + "}", v)
        return self.fill_template(text, e.args), _PRIMARY

    def fill_template(self, text: str, args) -> str:
        """A template with its {0}, {1}... written as the arguments, left to right (with the
        parentheses _pieces gives each; a template is split once)."""
        expr = self.expr
        return "".join([piece if piece.__class__ is str else expr(args[piece[0]], piece[1])
                        for piece in _pieces(text)])

    def constant_components(self, e, matrices: bool = False) -> list[float] | None:
        return constant_components(e, matrices)      # lower/constants.py (interface.py reads defaults with it)


    def mul(self, e, op):
        # The forms are a table (intrinsics.MUL_FORMS): GLSL sees the transpose of every
        # Cg matrix (its columns are Cg's rows), so each Cg product swaps its operands.
        form = op.form
        if op.rows:
            return self.mul_rows(e, form)
        lowered = self.matrix_mul(e, form)
        if lowered is not None:
            return lowered
        template = itab.MUL_FORMS[form]
        if template.startswith("dot"):
            return self.fill_template(template, e.args), PREC["primary"]
        # `{1} * {0}`: the left operand binds as * does, the right one tighter
        first, second = (int(x) for x in re.findall(r"\{(\d)\}", template))
        return (f"{self.expr(e.args[first], PREC['*'])} * {self.expr(e.args[second], PREC['*'] + 1)}",
                PREC["*"])


    def mul_rows(self, e, form):
        """`mul(w, float4x3(a, b, c, d))` without non-square matrices (GLSL 1.10, ES 1.00), as the lowering
        pass decided it (Product.rows): the matrix is built from its rows right there, so the product is
        `w.x * a + w.y * b + ...` (or, matrix first, a vector of dot products)."""
        m, v = rows_operands(e, form)
        t = m.ty
        if form == ("vector", "matrix"):
            vt = self.expr(v, PREC["postfix"])
            terms = [f"{vt}.{'xyzw'[i]} * {self.expr(r, PREC['*'] + 1)}" for i, r in enumerate(m.args)]
            return " + ".join(terms), PREC["+"]
        vt = self.expr(v, PREC["="])
        dots = [f"dot({self.expr(r, PREC['='])}, {vt})" for r in m.args]
        return f"{glsl_vec(t.rows)}({', '.join(dots)})", PREC["primary"]


_ARG = re.compile(r"\{(\d)\}")
_X: dict = {}                # node class -> ExpressionWriter.x_<class>
_NAME = ast.Name
_FLOAT_TEXT: dict = {}       # float -> (fmt_float's text, its precedence): a program's literals repeat
_PRIMARY, _UNARY, _ASSIGN = PREC["primary"], PREC["unary"], PREC["="]
_ARITHMETIC = frozenset(("+", "-", "*", "/"))
_PIECES: dict[str, tuple] = {}


def _pieces(text: str) -> tuple:
    """A template's text split at its {N}: strings, and (N, precedence) for the arguments. An argument
    at a call position (after `(` or `,`, before `)` or `,`) needs no parentheses; elsewhere it binds as
    a postfix operand. Templates are few (a table's, with type names put in): remembered."""
    found = _PIECES.get(text)
    if found is not None:
        return found
    out, last = [], 0
    for m in _ARG.finditer(text):
        if m.start() > last:
            out.append(text[last:m.start()])
        before = text[:m.start()].rstrip()
        after = text[m.end():].lstrip()
        in_call = before.endswith(("(", ",")) and after.startswith((")", ","))
        out.append((int(m.group(1)), PREC["="] if in_call else PREC["postfix"]))
        last = m.end()
    if last < len(text):
        out.append(text[last:])
    if len(_PIECES) >= 4096:
        _PIECES.clear()
    found = _PIECES[text] = tuple(out)
    return found
