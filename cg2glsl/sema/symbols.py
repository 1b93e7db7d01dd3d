"""What sema produces: symbols for variables and functions, scopes, the Program."""
from __future__ import annotations

from ..records import dataclass, field

from ..source import Span
from ..syntax import ast
from . import types as T
from .builtins import Fail
from .types import StructType, Type

SWIZZLE_SETS = ("xyzw", "rgba", "stpq")


@dataclass(eq=False)
class VarSym:
    name: str
    type: Type
    kind: str                       # uniform | global | const | local | param
    span: Span | None = None
    direction: str = "in"           # in | out | inout (parameters)
    semantic: ast.Semantic | None = None
    is_const: bool = False
    used: bool = False
    decl: object = None             # ast.VarDecl | ast.Param
    const_value: object = None      # folded value of a const scalar, for array sizes
    glsl: str | None = None         # name in the output, set by the namer
    order: int = 0
    reads: list | None = None       # a global's: the globals its initializer names (used if it is)


@dataclass(eq=False)
class FuncSym:
    name: str
    params: list[VarSym]
    ret: Type
    decl: ast.Function
    semantic: ast.Semantic | None = None
    glsl: str | None = None
    checked: bool = False
    order: int = 0
    falls_off: bool = False         # non-void, and some path ends without `return`


@dataclass
class Program:
    """What sema hands to the back end."""
    module: ast.Module
    entry: FuncSym
    stage: str                                     # vertex | fragment | geometry | tess_control | tess_eval
    functions: list[FuncSym]                       # reachable, callees before callers (entry last)
    structs: list[StructType]                      # in declaration order, all that are used
    globals: list[VarSym]                          # used globals (uniform, static, const), in order
    shadow_samplers: set = field(default_factory=set)   # VarSym ids used with shadow lookups
    member_reads: set = field(default_factory=set)  # (StructType, field name) the code reads
    stage_info: "StageInfo | None" = None           # geometry and tessellation facts (sema/stages.py)
    # every symbol sema made with a `decl`: each is a cycle with its declaration (`decl.symbol`), which
    # would keep the whole checked tree alive until a full collection; release() breaks them
    symbols: list = field(default_factory=list)

    def release(self) -> None:
        """Break the symbols' cycles with their declarations once nothing reads the program any more
        (compiler.Source._translate_targets, after the last target is written): the tree is then freed
        as its last reference goes, not by the cyclic collector, which would walk all of it first."""
        release_symbols(self.symbols)


def release_symbols(symbols: list) -> None:
    """Program.release for the symbols of an analysis that gave no program."""
    for s in symbols:
        s.decl = None
    symbols.clear()


class Scope:
    __slots__ = ("names", "parent")

    def __init__(self, parent=None):
        self.names: dict[str, VarSym] = {}
        self.parent = parent

    def lookup(self, name):
        s = self
        while s is not None:
            v = s.names.get(name)
            if v is not None:
                return v
            s = s.parent
        return None


class Unresolved(Fail):
    """A name left undeclared in a branch that a static condition rules out: cgc reports no
    error there (it never resolves names in code it removes); the branch is dropped."""


class TooDeep(Fail):
    """Nesting beyond MAX_DEPTH: reported once, and the whole function is abandoned."""


ERROR = T.Numeric("float")    # stand-in type after an error, to keep going

