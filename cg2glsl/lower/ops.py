"""The operations the lowering pass hands the writer: what to print, decided for one target.

Each record is a decision the writer used to take while printing (which texture
function, whether a product is spelled out by rows, what a statement-only
built-in becomes); the writer prints them and decides nothing. `Refused` is a
construct the target cannot express, reported where the writer reaches it, so
diagnostics keep their order.
"""
from __future__ import annotations

from ..records import dataclass


@dataclass(frozen=True, slots=True)
class Lookup:
    """A texture lookup (sema.calls.Texture) as this target does it."""
    kind: str           # the Cg sampler kind
    form: str           # "plain" | "proj" | "lod" | "bias" | "grad" | "size" | "fetch"
    n: int              # coordinate components
    shadow: bool        # a depth comparison: a shadow sampler, the result in all four lanes
    via: str = ""       # "": the target's own function; "1d_as_2d": ES has no 1D textures (a helper
    #                     over a 2D texture one texel high); "cube_proj": GLSL has no projective cube lookup
    pieces: tuple = ()  # lod / bias with a float4(coords..., w) coordinate: (the coordinate's pieces, w),
    #                     printed as they are rather than the constructor swizzled twice
    once: bool = False  # the lookup reads its coordinate twice (`c.xy`, `c.w`) and the coordinate has side
    #                     effects (a call, an assignment): a helper takes it once, as its argument


@dataclass(frozen=True, slots=True)
class Product:
    """mul(a, b) (sema.calls.Mul)."""
    form: tuple         # intrinsics.MUL_FORMS key
    rows: bool = False  # a non-square matrix built right there from its rows, on a target without
    #                     non-square matrices: `w.x * a + w.y * b + ...` or a vector of dot products


@dataclass(frozen=True, slots=True)
class Emit:
    """emitVertex(...): each argument into the output of its semantic, then EmitVertex()."""
    semantics: tuple    # the canonical semantic of each argument


@dataclass(frozen=True, slots=True)
class EndPrimitive:
    """restartStrip()."""


@dataclass(frozen=True, slots=True)
class Discard:
    """clip(x) as a statement: `if (x < 0) discard;` (any component of a vector)."""
    value: object       # the operand (ast.Expr)
    vector: bool


@dataclass(frozen=True, slots=True)
class SwizzleStore:
    """`M._m30_m31 = v` as a statement: GLSL has no matrix swizzles, so v goes into a
    temporary and then element by element into the matrix."""
    elements: tuple     # ((row, column), ...) of Cg's matrix, in swizzle order
    temp: str = "cg_swizzle"


@dataclass(frozen=True, slots=True)
class ZeroReturn:
    """A function that may end without `return` (Cg leaves the value undefined; GLSL
    compilers reject or warn): that path returns zeros of the result type."""
    type: object


@dataclass(frozen=True, slots=True)
class Refused:
    """A construct this target or context cannot express; the writer reports it."""
    message: str


@dataclass(frozen=True, slots=True)
class Through:
    """An operator the target lacks, or defines otherwise than Cg, as a helper call (glsl/helpers.py,
    bitwise.py): `a % b` is cg_fmod / cg_imod, `a & b` on GLSL 1.x cg_bitand; each operand is a
    call argument, evaluated once (`i++ % 3`)."""
    helper: str         # "fmod" | "imod" | "bitand" | "bitor" | "bitxor" | "shl" | "shr"; "times":
    #                     `m *= n` of matrices (matrixCompMult) with a target that has side effects
    inout: bool = False  # a compound assignment whose target has side effects (`a[i++] %= 3`): the
    #                     target is evaluated once too, as the inout argument of cg_<helper>_to


@dataclass(frozen=True, slots=True)
class VectorLogic:
    """Logic on vectors, whose GLSL operators take scalars."""
    how: str            # "not": not(v); "compare": lessThan(a, b) and the rest (printer.COMPARE_FUNCS);
    #                     "and" / "or": the cg_and / cg_or helper (&&, ||, and & | of bool vectors);
    #                     "xor": notEqual (^ of bool vectors); ?: with a vector condition: "mix"
    #                     (mix(b, a, c), GLSL 4.50 / ES 3.10), "mix_cast" (the condition as a float
    #                     vector), "select" (the cg_select helper: int and bool values before those)


@dataclass(frozen=True, slots=True)
class Expand:
    """A compound assignment written out, `a = a || b` for `a |= b` on bools (GLSL has no |= for bool)."""
    value: object       # the ast.Binary assigned (its own operation is in the plan)


@dataclass(frozen=True, slots=True)
class Builtin:
    """A table built-in (tables/intrinsics.py) with the template chosen for this call on this target."""
    template: str
