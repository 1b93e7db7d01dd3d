"""What sema resolved a call of a built-in with rules of its own to (`ast.Call.target`).

A user function's call holds its FuncSym, a table built-in its `Intrinsic` row;
these records are the rest: the facts of Cg's language, the same on every
target. What a target makes of them is the lowering pass's decision (lower/).
"""
from __future__ import annotations

from ..records import dataclass


@dataclass(frozen=True, slots=True)
class Texture:
    """tex2D(s, uv) and the rest of the tex* family (tables/intrinsics.TEXTURE_FUNCS)."""
    kind: str           # the sampler kind: "1D", "2D", "3D", "CUBE", "RECT", "2DARRAY", ...
    form: str           # "plain" | "proj" | "lod" | "bias" | "grad" | "size" | "fetch"
    shadow: bool        # the coordinate carries a comparison value (tex2D(s, float3))
    n: int              # components of the coordinate as Cg reads it


@dataclass(frozen=True, slots=True)
class Mul:
    """mul(a, b): which operand is a matrix (intrinsics.MUL_FORMS)."""
    form: tuple         # ("matrix", "vector"), ("vector", "matrix"), ("matrix", "matrix"), ...


@dataclass(frozen=True, slots=True)
class EmitVertex:
    """emitVertex(v : SEMANTIC, ...) of a geometry program: the semantic each argument binds to."""
    bindings: tuple     # ((canonical semantic, as written), ...), one per argument


@dataclass(frozen=True, slots=True)
class RestartStrip:
    """restartStrip() of a geometry program."""
