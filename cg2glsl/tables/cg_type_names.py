"""Cg numeric type names as text (`float3x4[2]`, `half`, `int2`), parsed by one table.

Used wherever a type arrives as a name: sema's built-in types (sema/types.py), and the
tools that read `--reflect`'s `"type"` or cgc's `//var` lines (the render driver, compare's
interface and inputs). Layout as sema's Numeric: rows 0 = scalar, else the vector size or a
matrix's rows; cols 0 unless a matrix; dims the array sizes, outermost first.
"""
from __future__ import annotations

import re

from ..records import dataclass

# spelling -> (base type, written in Cg source). The others (`unsigned int`, short, long) are
# spellings a host-side tool may meet in other compilers' reflection; sema never accepts them.
SCALARS = {
    "float": ("float", True), "half": ("half", True), "fixed": ("fixed", True),
    "double": ("double", True), "int": ("int", True), "uint": ("uint", True), "bool": ("bool", True),
    "cint": ("int", True), "cfloat": ("float", True),
    "unsigned int": ("uint", False), "short": ("int", False), "long": ("int", False),
}

_NAME = re.compile(r"^\s*(%s)(?:([1-4])(?:x([1-4]))?)?\s*((?:\[\s*\d+\s*\]\s*)*)$"
                   % "|".join(sorted((re.escape(s) for s in SCALARS), key=len, reverse=True)))


@dataclass(frozen=True)
class TypeName:
    base: str                 # float, half, fixed, double, int, uint, bool
    rows: int = 0
    cols: int = 0
    dims: tuple = ()

    @property
    def width(self) -> int:
        """Scalars in one element (`float3x4[2]` -> 12)."""
        return max(self.rows, 1) * max(self.cols, 1)

    @property
    def components(self) -> int:
        """Scalars in all (`float3x4[2]` -> 24)."""
        n = self.width
        for d in self.dims:
            n *= d
        return n


def parse(text: str | None, *, source: bool = False) -> TypeName | None:
    """The numeric Cg type `text` names, or None (samplers, structs, anything else).
    `source`: only spellings of Cg source, without array sizes (what sema accepts)."""
    m = _NAME.match(text or "")
    if not m:
        return None
    base, in_source = SCALARS[m.group(1)]
    dims = tuple(int(d) for d in re.findall(r"\d+", m.group(4)))
    if source and (not in_source or dims or text != text.strip()):
        return None
    return TypeName(base, int(m.group(2) or 0), int(m.group(3) or 0), dims)
