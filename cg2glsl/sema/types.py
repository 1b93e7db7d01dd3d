"""Cg types.

`Numeric(base, rows, cols)` covers scalars (0, 0), vectors (n, 0) and
matrices (r, c): Cg's float, float3 and float4x3 all share one shape
algebra. Matrices are r rows of c columns, as Cg writes them.
"""
from __future__ import annotations

import re
from ..records import dataclass

from ..tables import cg_type_names
from ..tables.glsl_spellings import GLSL_TYPE_ALIASES

# Scalar bases. half/fixed are floats with a precision hint (ES precision
# qualifiers); int/uint/bool keep their own meaning.
FLOAT_BASES = ("float", "half", "fixed", "double")
BASES = FLOAT_BASES + ("int", "uint", "bool")
_NUMERICS: dict = {}      # (base, rows, cols) -> its one Numeric


@dataclass(frozen=True, slots=True)
class Type:
    def cg(self) -> str:
        raise NotImplementedError

    def __str__(self):
        return self.cg()


@dataclass(frozen=True, slots=True)
class Void(Type):
    def cg(self):
        return "void"


class Numeric(Type):
    """`Numeric(base, rows=0, cols=0)`: a frozen record of those three fields, as the other types are
    (eq, hash and repr of the fields, FrozenInstanceError on assignment), written by hand because
    every expression makes and compares them: each (base, rows, cols) is made once (interned: `a is b`
    wherever `a == b`, so comparisons may try identity first) with its properties computed then, as
    plain attributes."""
    __slots__ = ("base", "rows", "cols", "is_scalar", "is_vector", "is_matrix", "size", "components",
                 "is_float", "is_bool", "is_int", "_hash")
    __record_fields__ = ("base", "rows", "cols")      # records.fields / is_record see a record
    __record_defaults__ = {"rows": 0, "cols": 0}
    __record_factories__: dict = {}
    __match_args__ = ("base", "rows", "cols")

    # base: one of BASES; rows: 0 = scalar, a vector's size, or a matrix's rows; cols: 0 unless a matrix
    def __new__(cls, base: str, rows: int = 0, cols: int = 0):
        key = (base, rows, cols)
        t = _NUMERICS.get(key)
        if t is not None and t.rows.__class__ is rows.__class__ and t.cols.__class__ is cols.__class__:
            return t
        t = object.__new__(cls)
        put = object.__setattr__
        put(t, "base", base)
        put(t, "rows", rows)
        put(t, "cols", cols)
        put(t, "is_scalar", rows == 0)
        put(t, "is_vector", rows > 0 and cols == 0)
        put(t, "is_matrix", cols > 0)
        put(t, "size", 1 if rows == 0 else rows)          # component count of a vector (1 for a scalar)
        put(t, "components", rows * cols if cols > 0 else (1 if rows == 0 else rows))
        put(t, "is_float", base in FLOAT_BASES)
        put(t, "is_bool", base == "bool")
        put(t, "is_int", base in ("int", "uint"))
        put(t, "_hash", hash(key))
        if rows.__class__ is int and cols.__class__ is int and key not in _NUMERICS:
            _NUMERICS[key] = t
        return t

    def __init__(self, base: str, rows: int = 0, cols: int = 0):
        pass                                    # made in __new__

    def __eq__(self, other):
        if other is self:
            return True
        if other.__class__ is self.__class__:
            return self.base == other.base and self.rows == other.rows and self.cols == other.cols
        return NotImplemented

    def __hash__(self):
        return self._hash

    def __repr__(self):
        return f"Numeric(base={self.base!r}, rows={self.rows!r}, cols={self.cols!r})"

    def __reduce__(self):
        return (Numeric, (self.base, self.rows, self.cols))

    def with_base(self, base: str) -> "Numeric":
        return Numeric(base, self.rows, self.cols)

    def scalar(self) -> "Numeric":
        return Numeric(self.base)

    def row(self) -> "Numeric":
        """The type of M[i]: a Cg matrix row."""
        return Numeric(self.base, self.cols) if self.is_matrix else Numeric(self.base)

    def cg(self):
        if self.is_matrix:
            return f"{self.base}{self.rows}x{self.cols}"
        if self.is_vector:
            return f"{self.base}{self.rows}"
        return self.base


@dataclass(frozen=True, slots=True)
class Sampler(Type):
    kind: str          # "", "1D", "2D", "3D", "CUBE", "RECT", "2DARRAY", ...

    def cg(self):
        return f"sampler{self.kind}"


class StructType(Type):
    """`StructType(name, fields, uid=0)`: a frozen record of those fields (eq, hash and repr of them,
    FrozenInstanceError on assignment), written by hand to keep its hash: sets and dicts of types and
    of (struct, member) pairs hash it at every member access, and a record's hash walked every field's
    type each time."""
    __slots__ = ("name", "fields", "uid", "_hash")
    __record_fields__ = ("name", "fields", "uid")
    __record_defaults__ = {"uid": 0}
    __record_factories__: dict = {}
    __match_args__ = ("name", "fields", "uid")

    # name; fields: tuple[Field, ...]; uid: two structs of one name (local redefinition) stay distinct
    def __init__(self, name: str, fields: tuple, uid: int = 0):
        put = object.__setattr__
        put(self, "name", name)
        put(self, "fields", fields)
        put(self, "uid", uid)
        put(self, "_hash", None)

    def __eq__(self, other):
        if other is self:
            return True
        if other.__class__ is self.__class__:
            return (self.name, self.fields, self.uid) == (other.name, other.fields, other.uid)
        return NotImplemented

    def __hash__(self):
        h = self._hash
        if h is None:
            h = hash((self.name, self.fields, self.uid))
            object.__setattr__(self, "_hash", h)
        return h

    def __repr__(self):
        return f"StructType(name={self.name!r}, fields={self.fields!r}, uid={self.uid!r})"

    def __reduce__(self):
        return (StructType, (self.name, self.fields, self.uid))

    def field(self, name: str):
        for f in self.fields:
            if f.name == name:
                return f
        return None

    def cg(self):
        return self.name


@dataclass(frozen=True, slots=True)
class Field:
    name: str
    type: Type
    semantic: str | None = None


@dataclass(frozen=True, slots=True)
class Array(Type):
    elem: Type
    size: int | None          # None: unsized (`float4 a[]`)

    def cg(self):
        inner, dims = self.elem, [self.size]
        while isinstance(inner, Array):
            dims.append(inner.size)
            inner = inner.elem
        return inner.cg() + "".join(f"[{'' if d is None else d}]" for d in dims)


@dataclass(frozen=True, slots=True)
class StringType(Type):
    def cg(self):
        return "string"


VOID = Void()
FLOAT = Numeric("float")
HALF = Numeric("half")
INT = Numeric("int")
BOOL = Numeric("bool")

_SAMPLER_NAME = re.compile(r"^sampler(|1D|2D|3D|CUBE|RECT|1DARRAY|2DARRAY|CUBEARRAY|BUF)$")


_BUILTIN_CACHE: dict = {}


def builtin_type(name: str) -> Type | None:
    """The Cg type a built-in type name denotes, or None (types are immutable: cached)."""
    try:
        return _BUILTIN_CACHE[name]
    except KeyError:
        t = _BUILTIN_CACHE[name] = _builtin_type(name)
        return t


def _builtin_type(name: str) -> Type | None:
    name = GLSL_TYPE_ALIASES.get(name, name)
    n = cg_type_names.parse(name, source=True)
    if n is not None:
        rows = 0 if n.cols == 0 and n.rows == 1 else n.rows   # float1 behaves as float (GLSL has no 1-vectors)
        return Numeric(n.base, rows, n.cols)
    m = _SAMPLER_NAME.match(name)
    if m:
        return Sampler(m.group(1))
    if name == "void":
        return VOID
    if name == "string":
        return StringType()
    if name == "unsigned":
        return Numeric("uint")
    return None


def is_numeric(t) -> bool:
    return isinstance(t, Numeric)


def holds_sampler(t) -> bool:
    """A sampler, or an array or struct with one inside: only ever a uniform."""
    while isinstance(t, Array):
        t = t.elem
    if isinstance(t, StructType):
        return any(holds_sampler(f.type) for f in t.fields)
    return isinstance(t, Sampler)
