"""Integer bitwise operators for targets without them (GLSL 1.10 / ES 1.00): arithmetic helpers.

cgc writes `&`, `|`, `^`, `<<`, `>>` and `~` as they are and enables
GL_EXT_gpu_shader4, which GLES2/WebGL1 and most 1.x drivers lack. Here each
operator is a helper that works bit by bit with division and multiplication,
exact for 32-bit two's complement integers (the sign bit is handled apart, so
negative operands are right too); `~x` is `-x - 1`, needing no helper.
`>>` of a negative value shifts in ones (floor division), as cgc's signed
`>>` does. Vector operands go component by component through the scalar helper.
"""
from __future__ import annotations

from ..sema.types import Numeric

# Cg operator -> helper name (the GLSL function is cg_<name>)
BINARY = {"&": "bitand", "|": "bitor", "^": "bitxor", "<<": "shl", ">>": "shr"}

# how one bit of the result follows from the bits x and y (each 0 or 1)
_BIT = {"bitand": "x * y", "bitor": "x + y - x * y", "bitxor": "x + y - 2 * x * y"}
# the sign bit of the result from the signs sa, sb
_SIGN = {"bitand": "sa && sb", "bitor": "sa || sb", "bitxor": "sa != sb"}


def _scalar(name: str) -> str:
    if name in _BIT:
        return (f"int cg_{name}(int a, int b)\n{{\n"
                "    // two's complement bit by bit (GLSL 1.x has no bitwise operators): the sign bit apart,\n"
                "    // the low 31 bits one at a time, lowest first\n"
                "    bool sa = a < 0;\n"
                "    bool sb = b < 0;\n"
                "    if (sa) a = a + 2147483647 + 1;\n"
                "    if (sb) b = b + 2147483647 + 1;\n"
                "    int r = 0;\n"
                "    int bit = 1;\n"
                "    for (int i = 0; i < 31; i++) {\n"
                "        int x = a - 2 * (a / 2);\n"
                "        int y = b - 2 * (b / 2);\n"
                f"        r += bit * ({_BIT[name]});\n"
                "        a /= 2;\n"
                "        b /= 2;\n"
                "        if (a == 0 && b == 0) break;\n"
                "        bit *= 2;\n"
                "    }\n"
                f"    if ({_SIGN[name]}) r = r - 2147483647 - 1;\n"
                "    return r;\n}")
    if name == "shl":
        return ("int cg_shl(int a, int n)\n{\n"
                "    // a * 2^n (GLSL 1.x has no '<<')\n"
                "    for (int i = 0; i < 31; i++) {\n"
                "        if (i >= n) break;\n"
                "        a *= 2;\n"
                "    }\n"
                "    return a;\n}")
    if name == "shr":
        return ("int cg_shr(int a, int n)\n{\n"
                "    // floor(a / 2^n): an arithmetic shift, ones shifted in below zero (GLSL 1.x has no '>>')\n"
                "    for (int i = 0; i < 31; i++) {\n"
                "        if (i >= n) break;\n"
                "        int h = a / 2;\n"
                "        a = h * 2 > a ? h - 1 : h;     // a / 2 truncates: one less below zero\n"
                "    }\n"
                "    return a;\n}")
    raise KeyError(name)


def helper(name: str, t: Numeric) -> str:
    """cg_<name> for int type t (a vector goes component by component through the scalar form)."""
    n = t.size
    if n <= 1:
        return _scalar(name)
    V = f"ivec{n}"
    comps = ", ".join(f"cg_{name}(a.{c}, b.{c})" for c in "xyzw"[:n])
    return f"{V} cg_{name}({V} a, {V} b)\n{{\n    return {V}({comps});\n}}"
