"""GLSL helper functions for Cg built-ins whose meaning GLSL lacks.

Each helper is generated for the GLSL type a program uses it with and
emitted once, before the user's functions. Names start with `cg_`, a prefix
the namer keeps free of user identifiers.
"""
from __future__ import annotations

from ..sema.types import Numeric
from . import bitwise


def glsl_vec(n: int, kind: str = "float") -> str:
    prefix = {"float": "", "int": "i", "bool": "b", "uint": "u"}[kind]
    if n <= 1:
        return {"float": "float", "int": "int", "bool": "bool", "uint": "uint"}[kind]
    return f"{prefix}vec{n}"


def _not_zero(t: str, n: int, x: str) -> str:
    """float mask (1.0 where x != 0) of type t."""
    if n <= 1:
        return f"float({x} != 0.0)"
    return f"{t}(notEqual({x}, {t}(0.0)))"


def helper_source(name: str, t: Numeric, target) -> str:
    n = t.size if not t.is_matrix else t.rows
    T = glsl_vec(n) if not t.is_matrix else None
    B = glsl_vec(n, "bool") if not t.is_matrix else None
    if name == "fmod":
        return (f"{T} cg_fmod({T} x, {T} y)\n{{\n"
                "    // Cg's fmod keeps the sign of x; GLSL's mod() takes the sign of y\n"
                "    return sign(x) * fract(abs(x / y)) * abs(y);\n}")
    if name in ("smoothstep", "smoothstep_s"):
        edge = "float" if name == "smoothstep_s" else T
        zero, one = ("0.0", "1.0") if n <= 1 else (f"{T}(0.0)", f"{T}(1.0)")
        return (f"{T} cg_smoothstep({edge} a, {edge} b, {T} x)\n{{\n"
                "    // Cg's smoothstep (its reference implementation, as cgc emits it): GLSL's is\n"
                "    // undefined for a >= b\n"
                f"    {T} t = max({zero}, min({one}, (x - a) / (b - a)));\n"
                "    return t * t * (3.0 - 2.0 * t);\n}")
    if name in ("imod", "select", "and", "or"):
        return _componentwise(name, t)
    if name.endswith("_to"):
        V = _glsl_type(t)
        fn = name[:-3]
        op = {v: k for k, v in bitwise.BINARY.items()}.get(fn, "%")
        return (f"{V} cg_{fn}_to(inout {V} x, {V} y)\n{{\n"
                f"    // x {op}= y with x evaluated once\n    x = cg_{fn}(x, y);\n    return x;\n}}")
    if name in bitwise.BINARY.values():
        return bitwise.helper(name, t)
    if name == "trunc":
        return f"{T} cg_trunc({T} x)\n{{\n    return sign(x) * floor(abs(x));\n}}"
    if name == "lit":
        return ("vec4 cg_lit(float NdotL, float NdotH, float m)\n{\n"
                "    // as cgc computes it: no specular unless the light faces the surface\n"
                "    float specular = NdotL > 0.0 ? pow(max(NdotH, 0.0), m) : 0.0;\n"
                "    return vec4(1.0, max(NdotL, 0.0), specular, 1.0);\n}")
    if name == "sincos":
        return f"void cg_sincos({T} a, out {T} s, out {T} c)\n{{\n    s = sin(a);\n    c = cos(a);\n}}"
    if name == "modf":
        trunc = "trunc(x)" if target.builtin_round else "sign(x) * floor(abs(x))"
        return f"{T} cg_modf({T} x, out {T} ip)\n{{\n    ip = {trunc};\n    return x - ip;\n}}"
    if name == "frexp":
        nz = _not_zero(T, n, "x")
        return (f"{T} cg_frexp({T} x, out {T} e)\n{{\n"
                f"    // mantissa in [0.5, 1) and exponent; both 0 for x == 0, as in C\n"
                f"    {T} nonzero = {nz};\n"
                f"    e = nonzero * (floor(log2(max(abs(x), {T}(1.0e-37)))) + 1.0);\n"
                f"    {T} m = x * exp2(-e);\n"
                f"    // log2 may round an exact power of two down: renormalise\n"
                f"    {T} big = {('float(abs(m) >= 1.0)' if n <= 1 else f'{T}(greaterThanEqual(abs(m), {T}(1.0)))')};\n"
                f"    e += big;\n"
                f"    return nonzero * m * exp2(-big);\n}}")
    if name == "frexpi":
        I = glsl_vec(n, "int")
        nz = _not_zero(T, n, "x")
        return (f"{T} cg_frexpi({T} x, out {I} e)\n{{\n"
                f"    // cgc's frexp: e = floor(log2(|x|)) + 1 (0 for x == 0), mantissa x / 2^e\n"
                f"    {T} ef = {nz} * (floor(log2(max(abs(x), {T}(1.0e-37)))) + 1.0);\n"
                f"    e = {I}(ef);\n"
                f"    return x / exp2(ef);\n}}")
    if name == "isnan":
        body = "x != x" if n <= 1 else "notEqual(x, x)"
        return f"{B} cg_isnan({T} x)\n{{\n    return {body};\n}}"
    if name == "isinf":
        if n <= 1:
            body = "x == x && x != 0.0 && x * 2.0 == x"
        else:
            body = f"{B}({T}(equal(x, x)) * {T}(notEqual(x, {T}(0.0))) * {T}(equal(x * 2.0, x)))"
        return f"{B} cg_isinf({T} x)\n{{\n    // x == 2x only for 0 and infinities\n    return {body};\n}}"
    if name == "isfinite":
        if n <= 1:
            body = "x == x && (x == 0.0 || x * 2.0 != x)"
        else:
            body = (f"{B}({T}(equal(x, x)) * max({T}(equal(x, {T}(0.0))), "
                    f"{T}(notEqual(x * 2.0, x))))")
        return f"{B} cg_isfinite({T} x)\n{{\n    return {body};\n}}"
    if name == "sinh":
        return f"{T} cg_sinh({T} x)\n{{\n    return (exp(x) - exp(-x)) * 0.5;\n}}"
    if name == "cosh":
        return f"{T} cg_cosh({T} x)\n{{\n    return (exp(x) + exp(-x)) * 0.5;\n}}"
    if name == "tanh":
        return f"{T} cg_tanh({T} x)\n{{\n    {T} e = exp(2.0 * x);\n    return (e - 1.0) / (e + 1.0);\n}}"
    if name == "determinant":
        return _determinant(t.rows)
    if name == "transpose":
        return _transpose(t)
    if name == "inverse":
        return _inverse(t.rows)
    raise KeyError(name)


def _determinant(n: int) -> str:
    if n == 2:
        body = "return m[0][0] * m[1][1] - m[0][1] * m[1][0];"
        return f"float cg_determinant(mat2 m)\n{{\n    {body}\n}}"
    if n == 3:
        body = ("return dot(m[0], cross(m[1], m[2]));")
        return f"float cg_determinant(mat3 m)\n{{\n    {body}\n}}"
    return ("float cg_determinant(mat4 m)\n{\n"
            "    // cofactor expansion along the first row (a row of the Cg matrix is m[i])\n"
            "    float b00 = m[0][0] * m[1][1] - m[0][1] * m[1][0];\n"
            "    float b01 = m[0][0] * m[1][2] - m[0][2] * m[1][0];\n"
            "    float b02 = m[0][0] * m[1][3] - m[0][3] * m[1][0];\n"
            "    float b03 = m[0][1] * m[1][2] - m[0][2] * m[1][1];\n"
            "    float b04 = m[0][1] * m[1][3] - m[0][3] * m[1][1];\n"
            "    float b05 = m[0][2] * m[1][3] - m[0][3] * m[1][2];\n"
            "    float b06 = m[2][0] * m[3][1] - m[2][1] * m[3][0];\n"
            "    float b07 = m[2][0] * m[3][2] - m[2][2] * m[3][0];\n"
            "    float b08 = m[2][0] * m[3][3] - m[2][3] * m[3][0];\n"
            "    float b09 = m[2][1] * m[3][2] - m[2][2] * m[3][1];\n"
            "    float b10 = m[2][1] * m[3][3] - m[2][3] * m[3][1];\n"
            "    float b11 = m[2][2] * m[3][3] - m[2][3] * m[3][2];\n"
            "    return b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;\n}")


def _inverse(n: int) -> str:
    """The adjugate over the determinant, as cgc computes it (GLSL has inverse() from 1.40 / ES 3.00).
    The GLSL matrix holds the transpose of the Cg one, and inverse(M^T) = inverse(M)^T."""
    if n == 2:
        return ("mat2 cg_inverse(mat2 m)\n{\n"
                "    return mat2(m[1][1], -m[0][1], -m[1][0], m[0][0]) / (m[0][0] * m[1][1] - m[0][1] * m[1][0]);\n}")
    if n == 3:
        return ("mat3 cg_inverse(mat3 m)\n{\n"
                "    // row i of the inverse: the cross product of the other two columns, over the determinant\n"
                "    vec3 r0 = cross(m[1], m[2]);\n"
                "    vec3 r1 = cross(m[2], m[0]);\n"
                "    vec3 r2 = cross(m[0], m[1]);\n"
                "    return mat3(r0.x, r1.x, r2.x, r0.y, r1.y, r2.y, r0.z, r1.z, r2.z) / dot(m[0], r0);\n}")
    a = "\n".join(f"    float a{i}{j} = m[{i}][{j}];" for i in range(4) for j in range(4))
    return ("mat4 cg_inverse(mat4 m)\n{\n"
            "    // cofactors from the 2x2 minors of the first two and the last two columns\n"
            f"{a}\n"
            "    float b00 = a00 * a11 - a01 * a10;\n"
            "    float b01 = a00 * a12 - a02 * a10;\n"
            "    float b02 = a00 * a13 - a03 * a10;\n"
            "    float b03 = a01 * a12 - a02 * a11;\n"
            "    float b04 = a01 * a13 - a03 * a11;\n"
            "    float b05 = a02 * a13 - a03 * a12;\n"
            "    float b06 = a20 * a31 - a21 * a30;\n"
            "    float b07 = a20 * a32 - a22 * a30;\n"
            "    float b08 = a20 * a33 - a23 * a30;\n"
            "    float b09 = a21 * a32 - a22 * a31;\n"
            "    float b10 = a21 * a33 - a23 * a31;\n"
            "    float b11 = a22 * a33 - a23 * a32;\n"
            "    float det = b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;\n"
            "    return mat4(a11 * b11 - a12 * b10 + a13 * b09, a02 * b10 - a01 * b11 - a03 * b09,\n"
            "                a31 * b05 - a32 * b04 + a33 * b03, a22 * b04 - a21 * b05 - a23 * b03,\n"
            "                a12 * b08 - a10 * b11 - a13 * b07, a00 * b11 - a02 * b08 + a03 * b07,\n"
            "                a32 * b02 - a30 * b05 - a33 * b01, a20 * b05 - a22 * b02 + a23 * b01,\n"
            "                a10 * b10 - a11 * b08 + a13 * b06, a01 * b08 - a00 * b10 - a03 * b06,\n"
            "                a30 * b04 - a31 * b02 + a33 * b00, a21 * b02 - a20 * b04 - a23 * b00,\n"
            "                a11 * b07 - a10 * b09 - a12 * b06, a00 * b09 - a01 * b07 + a02 * b06,\n"
            "                a31 * b01 - a30 * b03 - a32 * b00, a20 * b03 - a21 * b01 + a22 * b00) / det;\n}")


def _transpose(t: Numeric) -> str:
    r, c = t.rows, t.cols
    if r != c:
        raise KeyError("transpose of a non-square matrix needs GLSL 1.20")
    ty = f"mat{r}"
    cols = []
    for j in range(c):
        cols.append(f"vec{r}(" + ", ".join(f"m[{i}][{j}]" for i in range(r)) + ")")
    return f"{ty} cg_transpose({ty} m)\n{{\n    return {ty}({', '.join(cols)});\n}}"


def _glsl_type(t: Numeric) -> str:
    kind = "float" if t.is_float else ("bool" if t.is_bool else "int")
    return glsl_vec(t.size, kind)


def _componentwise(name: str, t: Numeric) -> str:
    """Helpers that evaluate each operand once (where GLSL 1.x lacks the vector operation)."""
    V, n = _glsl_type(t), t.size
    B = glsl_vec(n, "bool")
    comps = "xyzw"[:n] if n > 1 else ""

    def each(fmt):
        if n <= 1:
            return fmt.format(s="")
        return f"{V}(" + ", ".join(fmt.format(s="." + c) for c in comps) + ")"
    if name == "imod":
        return (f"{V} cg_imod({V} a, {V} b)\n{{\n"
                "    // C's remainder (sign of a): GLSL's '%' is undefined for negative operands\n"
                "    return a - b * (a / b);\n}")
    if name == "select":
        return f"{V} cg_select({B} c, {V} a, {V} b)\n{{\n    return {each('c{s} ? a{s} : b{s}')};\n}}"
    op = "&&" if name == "and" else "||"
    return f"{B} cg_{name}({B} a, {B} b)\n{{\n    return {each('a{s} ' + op + ' b{s}')};\n}}"
