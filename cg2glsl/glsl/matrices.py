"""Non-square matrices on targets without them (GLSL 1.10, ES 1.00): rows of vectors.

cgc's GLSL 1.10 keeps a `float4x3` as four vec3 rows and multiplies with
`dot` products and sums of rows; here the same, readable:
- a value (local, parameter, return value, struct member, constant) is a
  struct of its Cg rows, `struct cg_float4x3 { vec3 row0; ...; vec3 row3; };`,
  so it can be assigned, passed, returned and built (`cg_float4x3(a, b, c, d)`);
  `m[1]` is `m.row1`, a computed `m[i]` is `cg_row(m, i)`;
- a uniform is laid out as cgc lays it out: `uniform vec3 M[4]` (one vector a
  Cg row), an array `float3x4 bones[N]` is `uniform vec4 bones[3 * N]` (matrix
  after matrix), so a host uploads the same floats, in the same order, as it
  would for `mat4x3` on GLSL 1.20 (see README, "Non-square matrices on 1.x");
- `mul`, `transpose`, arithmetic and casts are helpers over rows (`cg_mul`,
  `cg_transpose`, `cg_add`, `cg_to_float4x3`), each operand evaluated once.
Square matrices stay GLSL matrices (whose columns hold Cg's rows).
"""
from __future__ import annotations

from ..sema.check import VarSym
from ..sema.types import Array, Numeric
from ..syntax import ast
from ..lower.lower import has_side_effects, pure
from .printer import PREC

XYZW = "xyzw"
_OPS = {"+": "add", "-": "sub", "*": "times", "/": "div"}


def struct_name(rows: int, cols: int) -> str:
    return f"cg_float{rows}x{cols}"


def _vec(n: int) -> str:
    return "float" if n <= 1 else f"vec{n}"


class MatrixLowering:
    # ---- which types and names are lowered
    def lowers(self, t) -> bool:
        """t is a non-square matrix the target lacks: written as rows."""
        return t.__class__ is Numeric and t.cols > 0 and t.rows != t.cols and \
            not self.target.has("non_square_matrices")

    def matrix_struct(self, t) -> str:
        self.matrix_structs.add((t.rows, t.cols))
        return struct_name(t.rows, t.cols)

    def matrix_struct_lines(self) -> list:
        lines = []
        for r, c in sorted(self.matrix_structs):
            lines.append((f"struct {struct_name(r, c)}  // Cg's float{r}x{c}: {r} rows of {c}", None))
            lines.append(("{", None))
            lines += [(f"    {_vec(c)} row{i};", None) for i in range(r)]
            lines.append(("};", None))
            lines.append(("", None))
        return lines

    def row_uniform(self, sym) -> bool:
        """A uniform (or uniform array) of a lowered type, declared as cgc does: vectors, one a row."""
        if not self.rows_matrices or not isinstance(sym, VarSym) or sym not in self.iface.uniforms:
            return False
        t = sym.type.elem if isinstance(sym.type, Array) and not isinstance(sym.type.elem, Array) else sym.type
        return self.lowers(t)

    def uniform_decl(self, t, name: str, sym) -> str:
        """A uniform's declaration: rows of vectors for a lowered matrix (array), else as any variable."""
        if self.row_uniform(sym):
            return f"{_vec(self._matrix(t).cols)} {name}[{self._row_count(t)}]"
        return self.decl(t, name, sym)

    def uniform_glsl_type(self, t, sym=None) -> str:
        """The reflected GLSL type of a uniform leaf (sym: the uniform, where the leaf is all of it):
        `vec3[4]` for a lowered float4x3."""
        if sym is not None and self.row_uniform(sym):
            m = self._matrix(t)
            return f"{_vec(m.cols)}[{self._row_count(t)}]"
        return self.type_name(t, False) + self.dims(t)

    def member_rows(self, t, gpath: str) -> list | None:
        """The GLSL rows a host sets for a lowered non-square matrix (array) inside a struct uniform,
        in Cg order (`L.xf.row0`, ..., `L.m[1].row2`); None for any other leaf (--reflect "rows")."""
        m = self._matrix(t)
        if m is None or not self.lowers(m) or (isinstance(t, Array) and not t.size):
            return None
        if isinstance(t, Array):
            return [f"{gpath}[{k}].row{i}" for k in range(t.size) for i in range(m.rows)]
        return [f"{gpath}.row{i}" for i in range(m.rows)]

    def uniform_value(self, u) -> str:
        """A written uniform's value for its copy."""
        if not self.row_uniform(u):
            return u.uniform_glsl
        if isinstance(u.type, Array):
            self.unsupported(u.span, f"a program that writes the uniform array '{u.name}' of non-square matrices "
                             f"needs {self._needs()}")
        return self._rows_value(u.uniform_glsl, u.type, None)

    def _matrix(self, t):
        t = t.elem if isinstance(t, Array) else t
        return t if isinstance(t, Numeric) and t.is_matrix else None

    @staticmethod
    def _row_count(t) -> int:
        if isinstance(t, Array):
            return t.elem.rows * (t.size or 0)
        return t.rows

    def _needs(self) -> str:
        from .features import needs
        return needs("non_square_matrices", self.target.es)

    # ---- reading rows
    def _uniform_ref(self, e):
        """(GLSL name, matrix index expression or None) where e reads a row uniform, else None."""
        if isinstance(e, ast.Name) and self.row_uniform(e.symbol) and getattr(e.symbol, "uniform_glsl", None) is None:
            return (e.symbol.glsl, None) if not isinstance(e.symbol.type, Array) else None
        if isinstance(e, ast.Index) and isinstance(e.base, ast.Name) and isinstance(e.base.symbol.type, Array) \
                and self.row_uniform(e.base.symbol) and getattr(e.base.symbol, "uniform_glsl", None) is None:
            return e.base.symbol.glsl, e.index
        return None

    def _uniform_row(self, name: str, t, k, i) -> str:
        """Row i (an int or GLSL text) of the matrix at index k (an expression or None) of a row uniform."""
        if k is None:
            return f"{name}[{i}]"
        if isinstance(k, ast.Literal) and k.kind == "int" and isinstance(i, int):
            return f"{name}[{int(k.value) * t.rows + i}]"
        kt = self.expr(k, PREC["*"] + 1)
        off = f" + {i}" if i != 0 else ""
        return f"{name}[{t.rows} * {kt}{off}]"

    def _rows_value(self, name: str, t, k) -> str:
        return f"{struct_name(t.rows, t.cols)}({', '.join(self._uniform_row(name, t, k, i) for i in range(t.rows))})"

    def matrix_name(self, e):
        """x_Name of a row uniform used whole: built from its rows."""
        ref = self._uniform_ref(e)
        if ref is None:
            if self.row_uniform(e.symbol) and getattr(e.symbol, "uniform_glsl", None) is None:
                self.unsupported(e.span, f"the uniform array '{e.symbol.name}' of non-square matrices used whole "
                                 f"needs {self._needs()}")
            return None
        self.matrix_structs.add((e.ty.rows, e.ty.cols))
        return self._rows_value(ref[0], e.ty, None), PREC["primary"]

    def matrix_index(self, e):
        """x_Index on a lowered matrix (a row) or on a row-uniform array (a whole matrix); None otherwise."""
        ref = self._uniform_ref(e)
        if ref is not None and self.lowers(e.ty):
            k = ref[1]
            if has_side_effects(k):
                self.unsupported(e.index.span, f"a computed index with side effects into the uniform array "
                                 f"'{e.base.symbol.name}' of non-square matrices needs {self._needs()}")
            self.matrix_structs.add((e.ty.rows, e.ty.cols))
            return self._rows_value(ref[0], e.ty, k), PREC["primary"]
        if not self.lowers(e.base.ty):
            return None
        return self.row(e.base, e.index), PREC["postfix"]

    def row(self, m, i) -> str:
        """Row i (an index expression or an int) of the lowered matrix expression m."""
        const = i if isinstance(i, int) else (int(i.value) if isinstance(i, ast.Literal) and i.kind == "int" else None)
        ref = self._uniform_ref(m)
        if ref is not None:
            return self._uniform_row(ref[0], m.ty, ref[1], const if const is not None else self.expr(i, PREC["+"] + 1))
        if const is not None:
            return f"{self.expr(m, PREC['postfix'])}.row{const}"
        self._row_helper(m.ty)
        return f"cg_row({self.expr(m, PREC['='])}, {self.expr(i, PREC['='])})"

    def matrix_assign(self, e):
        """Stores GLSL cannot write as they are: `m[i] = v` with a computed i (a helper stores the row),
        `M += N` (the operator's helper). None for every other assignment."""
        tgt, tt, bop = e.target, e.target.ty, e.op[:-1]
        if self.lowers(tt) and bop:
            if bop not in _OPS or has_side_effects(tgt):
                self.unsupported(e.span, f"'{e.op}' on a non-square matrix needs {self._needs()}")
            value = ast.Binary(e.span, bop, tgt, e.value, ty=tt)
            return f"{self.expr(tgt, PREC['unary'])} = {self.matrix_binary(value)[0]}", PREC["="]
        # the innermost computed row index of a lowered matrix on the target's path
        node = tgt
        while isinstance(node, (ast.Member, ast.Index)):
            base = node.base
            if isinstance(node, ast.Index) and self.lowers(base.ty) and not \
                    (isinstance(node.index, ast.Literal) and node.index.kind == "int"):
                break
            node = base
        else:
            return None
        if node is not tgt or has_side_effects(node.base) or has_side_effects(node.index):
            self.unsupported(e.span, "a store into part of a row picked by a computed index, or with side effects, "
                             f"of a non-square matrix needs {self._needs()}")
        t = node.base.ty
        S, V = struct_name(t.rows, t.cols), _vec(t.cols)
        body = "".join(f"    {'else ' if k else ''}if (i == {k}) m.row{k} = v;\n" for k in range(t.rows - 1))
        self.raw_helpers[f"mat {S} set row"] = (f"{V} cg_set_row(inout {S} m, int i, {V} v)\n{{\n"
                                                f"    // m[i] = v with a computed i\n{body}"
                                                f"    else m.row{t.rows - 1} = v;\n    return v;\n}}")
        value = self.expr(e.value, PREC["="]) if not bop else \
            self.expr(ast.Binary(e.span, bop, tgt, e.value, ty=tgt.ty), PREC["="])
        return f"cg_set_row({self.expr(node.base, PREC['='])}, {self.expr(node.index, PREC['='])}, {value})", \
            PREC["primary"]

    def element(self, m, r: int, c: int) -> str:
        """`M._m12` on any matrix: a GLSL matrix's `m[1][2]`, a lowered one's `m.row1.z`."""
        if self.lowers(m.ty):
            return f"{self.row(m, r)}.{XYZW[c]}"
        return f"{self.expr(m, PREC['postfix'])}[{r}][{c}]"

    def _row_helper(self, t):
        R, C = t.rows, t.cols
        s, v = struct_name(R, C), _vec(C)
        self.matrix_structs.add((R, C))
        body = "".join(f"    if (i == {k}) return m.row{k};\n" for k in range(R - 1))
        self.raw_helpers[f"mat {s} row"] = (f"{v} cg_row({s} m, int i)\n{{\n    // m[i] with a computed i\n"
                                            f"{body}    return m.row{R - 1};\n}}")

    # ---- helpers over rows (the operands are parameters: evaluated once)
    def _rows_of(self, t, var: str) -> list[str]:
        """GLSL text of each Cg row of a parameter `var` of matrix type t."""
        if self.lowers(t):
            return [f"{var}.row{i}" for i in range(t.rows)]
        return [f"{var}[{i}]" for i in range(t.rows)]    # a GLSL matrix: its columns are Cg's rows

    def _type(self, t) -> str:
        return self.type_name(t.with_base("float"), False)

    def _make(self, t, rows: list[str]) -> str:
        return f"{self._type(t)}({', '.join(rows)})"

    def matrix_mul(self, e, form):
        """mul() where an operand or the result is lowered: a cg_mul overload; None when nothing is."""
        a, b = e.args
        if not any(self.lowers(x) for x in (a.ty, b.ty, e.ty)):
            return None
        ta, tb = a.ty.with_base("float"), b.ty.with_base("float")
        if form in (("matrix", "vector"), ("vector", "matrix")):
            m, v = (a, b) if form[0] == "matrix" else (b, a)
            ref = self._uniform_ref(m)
            if ref is not None and pure(v) and (ref[1] is None or not has_side_effects(ref[1])):
                # a uniform's rows straight from the array, as cgc writes it: dot products or a weighted sum
                rows = [self._uniform_row(ref[0], m.ty, ref[1], i) for i in range(m.ty.rows)]
                if form[0] == "matrix":
                    vt = self.expr(v, PREC["="])
                    return f"{_vec(m.ty.rows)}({', '.join(f'dot({r}, {vt})' for r in rows)})", PREC["primary"]
                vt = self.expr(v, PREC["postfix"])
                return " + ".join(f"{vt}.{XYZW[i]} * {r}" for i, r in enumerate(rows)), PREC["+"]
        A, B, Rt = self._type(ta), self._type(tb), self._type(e.ty)
        if form == ("matrix", "vector"):
            body = f"{_vec(ta.rows)}({', '.join(f'dot({r}, v)' for r in self._rows_of(ta, 'm'))})"
            sig = f"{Rt} cg_mul({A} m, {B} v)"
            note = "mul(M, v): each row of M dotted with v"
        elif form == ("vector", "matrix"):
            body = " + ".join(f"v.{XYZW[i]} * {r}" for i, r in enumerate(self._rows_of(tb, "m")))
            sig = f"{Rt} cg_mul({A} v, {B} m)"
            note = "mul(v, M): the rows of M weighted by v"
        else:
            rows_a, rows_b = self._rows_of(ta, "a"), self._rows_of(tb, "b")
            out = [" + ".join(f"{ra}.{XYZW[k]} * {rows_b[k]}" for k in range(ta.cols)) for ra in rows_a]
            body = self._make(e.ty, out)
            sig = f"{Rt} cg_mul({A} a, {B} b)"
            note = "mul(A, B): row i of the product is row i of A weighting the rows of B"
        self.raw_helpers[f"mat mul {A} {B}"] = f"{sig}\n{{\n    // {note}\n    return {body};\n}}"
        return f"cg_mul({self.expr(a, PREC['='])}, {self.expr(b, PREC['='])})", PREC["primary"]

    def matrix_transpose(self, e):
        m = e.args[0].ty.with_base("float")
        if not (self.lowers(m) or self.lowers(e.ty)):
            return None
        rows = self._rows_of(m, "m")
        cols = [f"{_vec(m.rows)}({', '.join(f'{r}.{XYZW[j]}' for r in rows)})" for j in range(m.cols)]
        A = self._type(m)
        self.raw_helpers[f"mat transpose {A}"] = (f"{self._type(e.ty)} cg_transpose({A} m)\n{{\n"
                                                  f"    return {self._make(e.ty, cols)};\n}}")
        return f"cg_transpose({self.expr(e.args[0], PREC['='])})", PREC["primary"]

    def matrix_binary(self, e):
        """+, -, *, / of lowered matrices, component by component (sema made both operands matrices)."""
        t = e.ty
        if not self.lowers(t) or e.op not in _OPS:
            if self.lowers(t) or self.lowers(e.left.ty) or self.lowers(e.right.ty):
                self.unsupported(e.op_span or e.span, f"operator '{e.op}' on a non-square matrix needs {self._needs()}")
            return None
        S = self._type(t)
        fn = _OPS[e.op]
        # either operand may be a scalar (`m * 2.0`): it applies to every row
        ta, tb = (S if self.lowers(x.ty) else "float" for x in (e.left, e.right))
        ra, rb = ((f"{v}.row{{i}}" if T == S else v) for v, T in (("a", ta), ("b", tb)))
        rows = [f"{ra.format(i=i)} {e.op} {rb.format(i=i)}" for i in range(t.rows)]
        self.raw_helpers[f"mat {fn} {ta} {tb}"] = (f"{S} cg_{fn}({ta} a, {tb} b)\n{{\n    // a {e.op} b, row by row\n"
                                                   f"    return {S}({', '.join(rows)});\n}}")
        return f"cg_{fn}({self.expr(e.left, PREC['='])}, {self.expr(e.right, PREC['='])})", PREC["primary"]

    def matrix_negate(self, e):
        t = e.ty
        S = self._type(t)
        self.raw_helpers[f"mat neg {S}"] = (f"{S} cg_neg({S} a)\n{{\n"
                                            f"    return {S}({', '.join(f'-a.row{i}' for i in range(t.rows))});\n}}")
        return f"cg_neg({self.expr(e.operand, PREC['='])})", PREC["primary"]

    def matrix_conversion(self, x, s, t):
        """A cast between matrix types, or a scalar smeared, where either side is lowered; None otherwise."""
        if not (self.lowers(s) or self.lowers(t)):
            return None
        if isinstance(s, Numeric) and s.is_scalar:
            v = self.expr(x, PREC["="])
            self.matrix_structs.add((t.rows, t.cols))
            if has_side_effects(x):
                # the value is written once per row: a helper evaluates it once
                Tn = self._type(t)
                name = f"cg_fill_{Tn[3:] if Tn.startswith('cg_') else Tn}"
                row = "v" if t.cols <= 1 else f"{_vec(t.cols)}(v)"
                self.raw_helpers[f"mat fill {Tn}"] = (f"{Tn} {name}(float v)\n{{\n    // every element v, as Cg's "
                                                      f"scalar-to-matrix cast\n    return {self._make(t, [row] * t.rows)};\n}}")
                return f"{name}({v if s.is_float else f'float({v})'})", PREC["primary"]
            row = v if t.cols <= 1 else f"{_vec(t.cols)}({v})"
            return self._make(t, [row] * t.rows), PREC["primary"]
        if not (isinstance(s, Numeric) and s.is_matrix and t.is_matrix):
            self.unsupported(x.span, f"a cast from {s.cg()} to {t.cg()} needs {self._needs()}")
        if (s.rows, s.cols) == (t.rows, t.cols):
            return self.expr_p(x)
        sf = s.with_base("float")
        A, Tn = self._type(sf), self._type(t)
        sw = "." + XYZW[:t.cols] if t.cols < s.cols else ""
        rows = [r + sw for r in self._rows_of(sf, "m")[:t.rows]]
        name = f"cg_to_{Tn[3:] if Tn.startswith('cg_') else Tn}"
        self.raw_helpers[f"mat cast {A} {Tn}"] = (f"{Tn} {name}({A} m)\n{{\n    // the upper-left {t.rows}x{t.cols}, "
                                                  f"as Cg's cast\n    return {self._make(t, rows)};\n}}")
        return f"{name}({self.expr(x, PREC['='])})", PREC["primary"]

    def matrix_construct(self, e):
        """`float4x3(a, b, c, d)` and `float2x4(1, 1, -1, ...)`: rows from the arguments' components."""
        t = e.ty
        C = t.cols
        rows, cur, used = [], [], 0        # per row: (argument, first component, count, its size)
        for a in e.args:
            at = a.ty
            n = at.components if isinstance(at, Numeric) else 0
            if isinstance(at, Numeric) and at.is_matrix:
                self.unsupported(a.span, f"a matrix argument of a non-square matrix constructor needs {self._needs()}")
            start = 0
            while start < n:
                take = min(n - start, C - used)
                cur.append((a, start, take, n))
                start += take
                used += take
                if used == C:
                    rows.append(cur)
                    cur, used = [], 0
        out = []
        for parts in rows:
            texts = []
            for a, start, take, n in parts:
                if take == n:
                    texts.append(self.expr(a, PREC["="]))
                    continue
                if not pure(a):
                    self.unsupported(a.span, "an argument with side effects that spans two rows of a non-square "
                                     f"matrix constructor needs {self._needs()}")
                texts.append(f"{self.expr(a, PREC['postfix'])}.{XYZW[start:start + take]}")
            if len(parts) == 1 and parts[0][2] == C and parts[0][3] == C and \
                    self.type_name(parts[0][0].ty, False) == _vec(C):
                out.append(texts[0])
            else:
                out.append(f"{_vec(C)}({', '.join(texts)})")
        return f"{self.matrix_struct(t)}({', '.join(out)})", PREC["primary"]

    def matrix_zero(self, t) -> str:
        return f"{self.matrix_struct(t)}({', '.join([f'{_vec(t.cols)}(0.0)'] * t.rows)})"
