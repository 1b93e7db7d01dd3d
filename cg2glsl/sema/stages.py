"""Geometry and tessellation programs: what the profile modifiers say.

A gp4/gp5 entry carries its pipeline facts as words before the return type
(`TRIANGLE LINE_OUT void gs(...)`, `gp5tep QUADS PATCH_16 SPACE_FRACTIONAL_ODD
ORDER_CCW void te(...)`); cgc also takes them as profile options (`-po
TRIANGLE_OUT`, `-po Vertices=6`). They become one StageInfo, read by sema (the
size of every `AttribArray<T>`, `.length`) and by the GLSL writer (layout
declarations). emitVertex() calls are checked here too: each argument is bound
to an output semantic, explicitly (`p : POSITION`) or by the variable it reads.
"""
from __future__ import annotations

from ..records import dataclass, field, fields
from ..syntax import ast
from ..tables import semantics as S
from . import types as T
from .builtins import Fail
from .calls import EmitVertex, RestartStrip
from .symbols import FuncSym
from .types import Numeric

STAGES = ("vertex", "fragment", "geometry", "tess_control", "tess_eval")

# gp4gp input primitive -> (GLSL layout, vertices per primitive, default output primitive)
INPUT_PRIMITIVES = {
    "POINT": ("points", 1, "POINT_OUT"),
    "LINE": ("lines", 2, "LINE_OUT"),
    "LINE_ADJ": ("lines_adjacency", 4, "LINE_OUT"),
    "TRIANGLE": ("triangles", 3, "TRIANGLE_OUT"),
    "TRIANGLE_ADJ": ("triangles_adjacency", 6, "TRIANGLE_OUT"),
}
OUTPUT_PRIMITIVES = {"POINT_OUT": "points", "LINE_OUT": "line_strip", "TRIANGLE_OUT": "triangle_strip"}
DOMAINS = {"TRIANGLES": "triangles", "QUADS": "quads", "ISOLINES": "isolines"}
SPACINGS = {"SPACE_EQUAL": "equal_spacing", "SPACE_FRACTIONAL_EVEN": "fractional_even_spacing",
            "SPACE_FRACTIONAL_ODD": "fractional_odd_spacing"}
ORDERS = {"ORDER_CW": "cw", "ORDER_CCW": "ccw"}
PROFILE_STAGES = {"gp4gp": "geometry", "gp5gp": "geometry", "gp5tcp": "tess_control", "gp5tep": "tess_eval"}
# outer / inner tessellation level counts per domain
TESS_LEVELS = {"triangles": (3, 1), "quads": (4, 2), "isolines": (2, 0)}


@dataclass
class StageInfo:
    stage: str
    input_primitive: str | None = None      # POINT ... TRIANGLE_ADJ (geometry)
    output_primitive: str | None = None     # POINT_OUT | LINE_OUT | TRIANGLE_OUT (geometry)
    max_vertices: int | None = None         # geometry: layout(max_vertices = N)
    max_vertices_from: str = ""             # where it came from: option | annotation | counted
    patch: int | None = None                # PATCH_n (tessellation)
    domain: str | None = None               # triangles | quads | isolines (tess_eval)
    spacing: str = "equal_spacing"
    order: str = "cw"                       # Cg's default winding
    point_mode: bool = False
    emitted: dict = field(default_factory=dict)   # canonical semantic -> (written, widest Cg type)

    @property
    def array_size(self) -> int | None:
        """Length of every AttribArray of this program."""
        if self.stage == "geometry":
            return INPUT_PRIMITIVES[self.input_primitive][1] if self.input_primitive else None
        return self.patch


def qualifier_stage(qualifiers) -> str | None:
    """The stage a function's profile modifiers name, if any."""
    q = set(qualifiers)
    for word, stage in PROFILE_STAGES.items():
        if word in q:
            return stage
    if q & set(INPUT_PRIMITIVES) or q & set(OUTPUT_PRIMITIVES):
        return "geometry"
    if q & set(DOMAINS):
        return "tess_eval"
    return None


def parse_options(options) -> dict:
    """cgc-style profile options (`TRIANGLE_OUT`, `Vertices=6`, `PATCH_4`) -> {word: value}."""
    out = {}
    for o in options or ():
        k, _, v = str(o).partition("=")
        out[k.strip()] = v.strip() or True
    return out


def stage_info(fn: ast.Function, stage: str, options: dict, sink) -> StageInfo:
    """The StageInfo of entry `fn` (modifiers, then profile options, which win)."""
    words = list(fn.qualifiers) + [k for k, v in options.items() if v is True]
    info = StageInfo(stage)
    for w in words:
        if w in INPUT_PRIMITIVES:
            info.input_primitive = w
        elif w in OUTPUT_PRIMITIVES:
            info.output_primitive = w
        elif w in DOMAINS:
            info.domain = DOMAINS[w]
        elif w in SPACINGS:
            info.spacing = SPACINGS[w]
        elif w in ORDERS:
            info.order = ORDERS[w]
        elif w == "POINT_MODE":
            info.point_mode = True
        elif w.startswith("PATCH_") and w[6:].isdigit():
            info.patch = int(w[6:])
    for k, v in options.items():
        if k.lower() in ("vertices", "max_vertices", "maxvertices") and v is not True:
            try:
                info.max_vertices, info.max_vertices_from = int(v), "option"
            except ValueError:
                sink.error(None, f"profile option {k}={v}: expected a number", code="usage")
    if stage == "geometry":
        if info.input_primitive is None:
            sink.error(fn.name_span, f"geometry program '{fn.name}' names no input primitive (put POINT, LINE, "
                       "LINE_ADJ, TRIANGLE or TRIANGLE_ADJ before its return type)", code="semantic")
        elif info.output_primitive is None:
            info.output_primitive = INPUT_PRIMITIVES[info.input_primitive][2]
    elif stage in ("tess_control", "tess_eval"):
        if info.patch is None:
            sink.error(fn.name_span, f"tessellation program '{fn.name}' names no patch size (put PATCH_1 ... "
                       "PATCH_32 before its return type)", code="semantic")
        if stage == "tess_eval" and info.domain is None:
            sink.error(fn.name_span, f"tessellation evaluation program '{fn.name}' names no domain (put "
                       "TRIANGLES, QUADS or ISOLINES before its return type)", code="semantic")
    return info


# ---- counting emitted vertices, for layout(max_vertices = N)

class Unbounded(Exception):
    pass


def count_emits(body: ast.Block, callees) -> int:
    """Most emitVertex() calls one invocation can make (Unbounded where a loop's trip count is unknown).
    `callees(call)` gives the body of a called user function, or None."""
    return _count(body, callees, 0)


def _count(s, callees, depth) -> int:
    if depth > 60 or s is None:
        return 0 if s is None else _raise()
    if isinstance(s, ast.Block):
        return sum(_count(x, callees, depth + 1) for x in s.body)
    if isinstance(s, (ast.If,)):
        return max(_count(s.then, callees, depth + 1), _count(s.other, callees, depth + 1))
    if isinstance(s, ast.For):
        inner = _count(s.body, callees, depth + 1) + _expr_count(s.step, callees, depth) + \
            _expr_count(s.cond, callees, depth)
        if inner == 0:
            return _expr_count(s.init, callees, depth) if not isinstance(s.init, ast.Stmt) else 0
        trips = _trip_count(s)
        if trips is None:
            raise Unbounded()
        return inner * trips
    if isinstance(s, (ast.While, ast.DoWhile)):
        if _count(s.body, callees, depth + 1) + _expr_count(s.cond, callees, depth):
            raise Unbounded()
        return 0
    if isinstance(s, ast.ExprStmt):
        return _expr_count(s.expr, callees, depth)
    if isinstance(s, ast.VarDecl):
        return _expr_count(s.init, callees, depth)
    if isinstance(s, ast.Return):
        return _expr_count(s.value, callees, depth)
    if isinstance(s, ast.DeclStmt):
        return sum(_count(d, callees, depth + 1) for d in s.decls)
    return 0


def _raise():
    raise Unbounded()


def _expr_count(e, callees, depth) -> int:
    if e is None or not isinstance(e, ast.Expr):
        return 0
    n = 0
    if isinstance(e, ast.Call):
        if e.name == "emitVertex":
            n += 1
        else:
            body = callees(e)
            if body is not None:
                n += _count(body, callees, depth + 1)
    for child in _children(e):
        n += _expr_count(child, callees, depth + 1)
    return n


def _children(e):
    for name in fields(e):
        v = getattr(e, name, None)
        if isinstance(v, ast.Expr):
            yield v
        elif isinstance(v, list):
            yield from (x for x in v if isinstance(x, ast.Expr))


def _trip_count(s) -> int | None:
    """for (i = a; i < b; i++) with constant a, b (b may be an AttribArray's .length, folded by sema)."""
    var = start = None
    init = s.init
    if isinstance(init, ast.DeclStmt) and len(init.decls) == 1:
        init = init.decls[0]
    if isinstance(init, ast.VarDecl) and isinstance(init.init, ast.Expr):
        var, start = init.name, _const(init.init)
    elif isinstance(init, ast.ExprStmt) and isinstance(init.expr, ast.Assign) and init.expr.op == "=" \
            and isinstance(init.expr.target, ast.Name):
        var, start = init.expr.target.name, _const(init.expr.value)
    elif isinstance(init, ast.Assign) and init.op == "=" and isinstance(init.target, ast.Name):
        var, start = init.target.name, _const(init.value)
    cond = s.cond
    if var is None or start is None or not isinstance(cond, ast.Binary) or \
            not (isinstance(cond.left, ast.Name) and cond.left.name == var):
        return None
    end = _const(cond.right)
    if end is None or cond.op not in ("<", "<=", "!="):
        return None
    step = s.step
    if not (isinstance(step, ast.Unary) and step.op in ("++pre", "++post") and isinstance(step.operand, ast.Name)
            and step.operand.name == var):
        return None
    n = end - start + (1 if cond.op == "<=" else 0)
    return max(0, n)


def _const(e):
    while isinstance(e, ast.Convert):
        e = e.operand
    if isinstance(e, ast.Literal) and e.kind == "int":
        return int(e.value)
    if isinstance(e, ast.Literal) and e.kind == "float" and float(e.value).is_integer():
        return int(e.value)
    return None


# ---- emitVertex argument semantics

def arg_semantic(arg):
    """(canonical, written) semantic an emitVertex argument binds to: its own (`v : COLOR`), else, as
    cgc infers it, the one semantic among the variables it reads (`position[i] / position[i].w` is
    POSITION); None when it reads none, a list of the candidates when several."""
    if isinstance(arg, ast.Bound):
        return S.canonical(arg.semantic.name), arg.semantic.name
    found = {}
    _semantics_read(arg, found, 0)
    if len(found) == 1:
        return next(iter(found.items()))
    return sorted(found.values()) if found else None


def _semantics_read(e, found, depth):
    if depth > 200:
        return
    if isinstance(e, ast.Name):
        sem = getattr(e.symbol, "semantic", None)
        if sem is not None:
            found.setdefault(S.canonical(sem.name), sem.name)
        return
    for child in _children(e):
        _semantics_read(child, found, depth + 1)


# ---- checks run by sema (check.py delegates here; `ck` is its checker)

def check_emit(ck, e, scope):
    """emitVertex(v : SEMANTIC, ...) and restartStrip() of geometry programs."""
    if ck.stage != "geometry":
        ck.error(e.name_span, f"'{e.name}()' is only allowed in geometry programs")
        raise Fail()
    e.ty = T.VOID
    if e.name == "restartStrip":
        if e.args:
            ck.error(e.name_span, "'restartStrip()' takes no arguments")
            raise Fail()
        e.target = RestartStrip()
        return e
    bound = []
    for i, a in enumerate(e.args):
        inner = ck.check_expr(a.expr if isinstance(a, ast.Bound) else a, scope)
        sem = arg_semantic(a if isinstance(a, ast.Bound) else inner)
        if sem is None or isinstance(sem, list):
            why = "reads no variable with a binding semantic" if sem is None else \
                f"reads variables of several semantics ({', '.join(sem)})"
            ck.error(inner.span, f"argument {i + 1} of emitVertex() {why}: write 'value : SEMANTIC'")
            raise Fail()
        t = inner.ty
        if not (isinstance(t, Numeric) and not t.is_matrix):
            ck.error(inner.span, f"emitVertex() argument of type {t}: only scalars and vectors can be "
                     f"bound to a semantic ({sem[1]})")
            raise Fail()
        prev = ck.stage_info.emitted.get(sem[0])
        if prev is None or prev[1].size < t.size:
            ck.stage_info.emitted[sem[0]] = (sem[1], t)
        bound.append((sem[0], sem[1], inner))
    e.args = [b[2] for b in bound]
    e.target = EmitVertex(tuple((c, w) for c, w, _ in bound))
    return e


def max_vertices(ck, entry) -> bool:
    """layout(max_vertices = N): a profile option, else counted from the program's emitVertex()
    calls; a loop of unknown trip count needs the option (reported)."""
    info = ck.stage_info
    if info.max_vertices is not None:
        return True

    def body_of(call):
        return call.target.decl.body if isinstance(call.target, FuncSym) else None
    try:
        info.max_vertices, info.max_vertices_from = count_emits(entry.decl.body, body_of), "counted"
    except Unbounded:
        ck.sink.error(entry.decl.name_span, f"geometry program '{entry.name}' emits an unbounded number "
                      "of vertices: pass --max-vertices N (cgc: -po Vertices=N)", code="semantic")
        return False
    if info.max_vertices == 0:
        ck.warn(entry.decl.name_span, f"geometry program '{entry.name}' emits no vertex")
        info.max_vertices = 1
    return True
