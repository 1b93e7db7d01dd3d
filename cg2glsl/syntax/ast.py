"""The Cg abstract syntax tree.

Every node carries a `span` (offsets into the preprocessed text). Expression
nodes also have a `ty` slot that semantic analysis fills with the node's Cg
type; sema also wraps children in `Convert` nodes wherever Cg converts
implicitly, so the GLSL writer only prints what it is given.
"""
from __future__ import annotations

from ..records import dataclass, field
from ..source import Span

TYPE_CHECKING = False       # typing costs ~2 ms to import; `Any` is only ever a (string) annotation
if TYPE_CHECKING:
    from typing import Any


# The fields semantic analysis fills in ("*": of every class that has them); the parser leaves them at
# their defaults, and syntax/tree_copy.py copies every other field.
ANALYSIS_FIELDS = {"*": ("ty", "symbol", "swizzle", "matrix_swizzle"), "Call": ("target",), "InitList": ("ctor",)}


# ---- types as written -----------------------------------------------------

@dataclass(slots=True)
class TypeRef:
    """A type as written: a name (`float4`, `Light`) or an inline struct."""
    name: str
    span: Span
    struct: "StructDef | None" = None


@dataclass(slots=True)
class Semantic:
    name: str                   # POSITION, TEXCOORD0, register, C0, TEXUNIT0 ...
    span: Span
    argument: str | None = None  # register(c0) -> "c0"; ATTR[3] -> "3"


@dataclass(slots=True)
class Annotation:
    items: list[tuple[str, str, Any]]   # (type, name, value)
    span: Span


# ---- expressions ----------------------------------------------------------

@dataclass(slots=True)
class Expr:
    span: Span


@dataclass(slots=True)
class Name(Expr):
    name: str
    ty: Any = None
    symbol: Any = None          # sema: the Symbol this name refers to


@dataclass(slots=True)
class Literal(Expr):
    kind: str                   # "float" | "int" | "bool"
    value: Any
    text: str
    ty: Any = None


@dataclass(slots=True)
class Binary(Expr):
    op: str
    left: Expr
    right: Expr
    ty: Any = None
    op_span: Span | None = None      # the operator token, for diagnostics


@dataclass(slots=True)
class Unary(Expr):
    op: str                     # "-", "+", "!", "~", "++pre", "--pre", "++post", "--post"
    operand: Expr
    ty: Any = None


@dataclass(slots=True)
class Assign(Expr):
    op: str                     # "=", "+=", ...
    target: Expr
    value: Expr
    ty: Any = None


@dataclass(slots=True)
class Ternary(Expr):
    cond: Expr
    then: Expr
    other: Expr
    ty: Any = None


@dataclass(slots=True)
class Call(Expr):
    name: str
    args: list[Expr]
    name_span: Span
    ty: Any = None
    target: Any = None          # sema: a FunctionSymbol (user) or an Intrinsic overload
    method_of: Expr | None = None  # `obj.method(args)` (rare in Cg: sampler objects)


@dataclass(slots=True)
class Bound(Expr):
    """`expr : SEMANTIC`, an argument of a geometry program's emitVertex()."""
    expr: Expr
    semantic: Semantic
    ty: Any = None


@dataclass(slots=True)
class Construct(Expr):
    type: TypeRef
    args: list[Expr]
    ty: Any = None
    dims: list = field(default_factory=list)   # `float[3](...)`: a GLSL-style array constructor


@dataclass(slots=True)
class Cast(Expr):
    type: TypeRef
    dims: list[Expr | None]
    operand: Expr
    ty: Any = None


@dataclass(slots=True)
class Index(Expr):
    base: Expr
    index: Expr
    ty: Any = None


@dataclass(slots=True)
class Member(Expr):
    base: Expr
    name: str
    name_span: Span
    ty: Any = None
    swizzle: tuple[int, ...] | None = None           # sema: vector swizzle components
    matrix_swizzle: tuple[tuple[int, int], ...] | None = None  # sema: ._m01_m10


@dataclass(slots=True)
class Comma(Expr):
    items: list[Expr]
    ty: Any = None


@dataclass(slots=True)
class InitList(Expr):
    items: list[Expr]
    ty: Any = None
    ctor: bool = False           # sema: from an array constructor `float[](...)`, usable as a value


@dataclass(slots=True)
class Convert(Expr):
    """Inserted by sema: an implicit Cg conversion made explicit."""
    operand: Expr
    ty: Any = None


# ---- statements -----------------------------------------------------------

@dataclass(slots=True)
class Stmt:
    span: Span


@dataclass(slots=True)
class VarDecl(Stmt):
    qualifiers: list[str]
    type: TypeRef
    name: str
    name_span: Span
    dims: list[Expr | None]
    semantic: Semantic | None = None
    annotation: Annotation | None = None
    init: Expr | None = None
    symbol: Any = None          # sema


@dataclass(slots=True)
class DeclStmt(Stmt):
    decls: list[VarDecl]
    struct: "StructDef | None" = None


@dataclass(slots=True)
class ExprStmt(Stmt):
    expr: Expr


@dataclass(slots=True)
class Block(Stmt):
    body: list[Stmt]


@dataclass(slots=True)
class If(Stmt):
    cond: Expr
    then: Stmt
    other: Stmt | None


@dataclass(slots=True)
class For(Stmt):
    init: Stmt | None
    cond: Expr | None
    step: Expr | None
    body: Stmt


@dataclass(slots=True)
class While(Stmt):
    cond: Expr
    body: Stmt


@dataclass(slots=True)
class DoWhile(Stmt):
    body: Stmt
    cond: Expr


@dataclass(slots=True)
class Jump(Stmt):
    kind: str                   # "break" | "continue" | "discard"


@dataclass(slots=True)
class Return(Stmt):
    value: Expr | None


@dataclass(slots=True)
class Empty(Stmt):
    pass


# ---- top level ------------------------------------------------------------

@dataclass(slots=True)
class Field:
    type: TypeRef
    name: str
    span: Span
    dims: list[Expr | None]
    semantic: Semantic | None


@dataclass(slots=True)
class StructDef:
    name: str | None
    fields: list[Field]
    span: Span
    symbol: Any = None
    end: int = 0                 # offset just past the closing brace
    block: bool = False          # a Cg 3.x named uniform buffer's type (`uniform B { ... } b;`)


@dataclass(slots=True)
class Typedef:
    type: TypeRef
    name: str
    dims: list[Expr | None]
    span: Span


@dataclass(slots=True)
class Param:
    qualifiers: list[str]
    type: TypeRef
    name: str
    span: Span
    dims: list[Expr | None]
    semantic: Semantic | None
    default: Expr | None
    symbol: Any = None


@dataclass(slots=True)
class Function:
    qualifiers: list[str]
    ret: TypeRef
    name: str
    name_span: Span
    params: list[Param]
    semantic: Semantic | None
    body: Block | None           # None for a prototype
    span: Span
    symbol: Any = None


@dataclass(slots=True)
class GlobalDecl:
    decls: list[VarDecl]
    span: Span
    struct: StructDef | None = None


@dataclass(slots=True)
class Module:
    items: list[Any] = field(default_factory=list)   # StructDef | Typedef | Function | GlobalDecl
    comments: list[tuple[int, str]] = field(default_factory=list)


class Shifted:
    """A function body the declaration memo (syntax/decl_memo.py) handed out unread: the block it stored,
    parsed at another offset and never handed out itself, and how far its offsets are to move. Whoever
    checks the body first puts a moved copy in its place (tree_copy.WorkingCopy.own_body: a tree with one
    is always checked through a working copy): most bodies of a big shared header are never reached.
    Of a Block's fields it has only `span` (moved as it is read: the writer reads where every item ends,
    glsl/printer.py), on purpose: a reader of its statements that skipped that step fails instead of
    seeing offsets that were not moved (check/discover.py walks `block`, reading no offsets)."""
    __slots__ = ("block", "shift")
    copy = None             # (self, memo) -> the moved Block; set by decl_memo, which alone makes these

    def __init__(self, block: Block, shift: int):
        self.block = block
        self.shift = shift

    @property
    def span(self) -> Span:
        s, d = self.block.span, self.shift
        return Span(s.start + d, s.end + d)

    @property
    def end(self) -> int:
        """span.end without making the Span (the writer reads every item's end)."""
        return self.block.span.end + self.shift

    def __eq__(self, other):        # compares as the body it stands for (the memo's tests compare trees)
        if other.__class__ is Shifted:
            other = other.copy({})
        return self.copy({}) == other

    __hash__ = None

    def __repr__(self):
        return f"Shifted(<{len(self.block.body)} statements>, {self.shift:+d})"
