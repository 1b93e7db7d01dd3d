"""Generated programs for the size and depth benchmarks (ordinary code, only more of it)."""
from __future__ import annotations

_FUNC = """
float3 shade{i}(float3 n, float3 l, float k)
{{
    float d = max(dot(n, l), 0.0);   // helper {i}
    return n * d * k + float3(0.{d}, 0.5, 1.0);
}}
"""


def sized(kb: int) -> str:
    """A fragment program of about `kb` KiB: helper functions, all called from main."""
    head = "float4 main(float3 n : TEXCOORD0, float3 l : TEXCOORD1) : COLOR\n{\n    float3 c = float3(0, 0, 0);\n"
    parts, calls, i, size = [], [], 0, len(head) + 40
    while size < kb * 1024:
        f = _FUNC.format(i=i, d=i % 10)
        call = f"    c += shade{i}(n, l, {1 + i % 7}.0);\n"
        parts.append(f)
        calls.append(call)
        size += len(f) + len(call)
        i += 1
    return "".join(parts) + head + "".join(calls) + "    return float4(c, 1.0);\n}\n"


def chain(terms: int) -> str:
    """`return a + b - c + ...` with `terms` operands: one flat sum (a left-deep tree `terms` deep)."""
    expr = " ".join(f"{'abc'[i % 3]} {'+-'[i % 2]}" for i in range(terms - 1)) + " a"
    return ("float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1, float4 c : TEXCOORD2) : COLOR\n{\n"
            f"    return {expr};\n}}\n")


def parens(depth: int) -> str:
    """`(a + (b * (a - ...)))`: `depth` nested parentheses, each holding an operation."""
    expr = "b"
    for i in range(depth):
        expr = f"({'ab'[i % 2]} {'+*-'[i % 3]} {expr})"
    return ("float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR\n{\n"
            f"    return {expr};\n}}\n")


def blocks(depth: int) -> str:
    """`depth` nested `{ ... }` blocks, each with a statement, the innermost returning."""
    body = "    return a;\n"
    for i in range(depth):
        body = f"{{ a = a * 0.5 + b;\n{body}}}\n" if i % 2 else f"if (a.x > {i}.0) {{\n{body}}}\n"
    return ("float4 main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR\n{\n" + body + "    return b;\n}\n")
