"""A translation's own copy of a parsed tree, so one parse serves every entry of a Source.

Sema annotates the tree it checks (`.ty`, `.symbol`, a call's `.target`, swizzles) and rewrites it
(children wrapped in `ast.Convert`, struct splitting, sampler aliases), so a tree can be checked
once. `WorkingCopy(module)` gives a translation a tree indistinguishable from a fresh parse while
the parsed one stays untouched: the top level (structs, typedefs) is copied at once, a function's head
when sema declares it, its body only when sema checks the function (`own_body`): most functions of a
big header are never reached by an entry; a global declaration when sema annotates it (`own_decl`:
not the plain `static const float x = 0.5;` that no entry reads). (A Source's last translation checks
the parsed tree itself: compiler.Source.translate_targets' `last`.)

Each AST class gets a generated copier (built at import, compiled once: records.compiled) that
copies the syntax fields and leaves the analysis fields (ast.ANALYSIS_FIELDS) at their defaults.
Spans, strings and the tuples of annotations are immutable and shared. The parser shares a few nodes
between parents (the TypeRef and qualifier list of `float a, b;`, a declaration's StructDef, the
sizes of `float[3] a, b;`); the copy shares them the same way (one memo a copy session). Copying
recurses one frame a level: it runs where sema does, so a tree too deep for the default recursion
limit is retried in compiler.deep_call.
"""
from __future__ import annotations

from ..records import compiled, fields
from . import ast

# Fields whose nodes the parser may hand to more than one parent: copied once per session (memo).
_SHARED_CLASSES = (ast.TypeRef, ast.StructDef)
_SHARED_LISTS = frozenset(("qualifiers", "dims"))      # qualifier lists and array sizes of `float[3] a, b;`
_ATOM_LISTS = frozenset(("qualifiers", "comments", "items@Annotation"))
_ATOMS = frozenset(("span", "name", "name_span", "op", "op_span", "kind", "value@Literal", "text", "argument",
                    "end", "block"))
_LAZY = "body@Function"


def _kind(cls, name: str) -> str:
    """How a field is copied: 'sema' (left at its default), 'atom' (shared), 'atoms' (a list of atoms),
    'node', 'nodes' (a list of nodes or None), 'lazy' (a function's body)."""
    key = f"{name}@{cls.__name__}"
    if name in ast.ANALYSIS_FIELDS.get(cls.__name__, ()) or name in ast.ANALYSIS_FIELDS["*"]:
        return "sema"
    if key == _LAZY:
        return "lazy"
    if name in _ATOMS or key in _ATOMS:
        return "atom"
    if name in _ATOM_LISTS or key in _ATOM_LISTS:
        return "atoms"
    if name in ("args", "items", "decls", "fields", "params", "dims") or key == "body@Block":
        return "nodes"
    return "node"


def _copied_fields(cls) -> list[tuple[int, str, str]]:
    """(position, name, kind) of a class's fields up to its last one that is not sema's (the copy passes
    them positionally; the rest keep their defaults)."""
    names = fields(cls)
    kinds = [_kind(cls, n) for n in names]
    last = max((i for i, k in enumerate(kinds) if k != "sema"), default=-1)
    return [(i, names[i], kinds[i]) for i in range(last + 1)]


def _source(cls) -> str:
    """`def copy_X(n, memo): return X(...)` for one class."""
    defaults = cls.__record_defaults__
    args = []
    for i, n, k in _copied_fields(cls):
        v = f"n.{n}"
        if k == "sema":
            d = defaults[n]
            assert d is None or d is False or d is True, (cls, n)
            args.append(repr(d))
        elif k == "atom":
            args.append(v)
        elif k == "atoms":
            args.append(f"_list_memo({v}, memo)" if n in _SHARED_LISTS else f"list({v})")
        elif k == "lazy":
            args.append(v)                      # the parsed body until own_body copies it
        elif k == "nodes":
            one = "_memo(x, memo)" if n in _SHARED_LISTS else "K[x.__class__](x, memo)"
            args.append(f"[None if x is None else {one} for x in {v}]")
        else:
            args.append(f"(None if (v{i} := {v}) is None else K[v{i}.__class__](v{i}, memo))")
    body = f"    return {cls.__name__}({', '.join(args)})"
    if issubclass(cls, _SHARED_CLASSES):      # the parser shares these: one copy each a session
        body = (f"    c = memo.get(id(n))\n    if c is None:\n        c = memo[id(n)] = {cls.__name__}("
                f"{', '.join(args)})\n    return c")
    return f"def copy_{cls.__name__}(n, memo):\n{body}\n"


def _memo(x, memo):
    c = memo.get(id(x))
    if c is None:
        c = memo[id(x)] = K[x.__class__](x, memo)
    return c


def _list_memo(xs, memo):
    c = memo.get(id(xs))
    if c is None:
        c = memo[id(xs)] = list(xs)
    return c


def _classes():
    out = []
    for v in vars(ast).values():
        if isinstance(v, type) and v.__module__ == ast.__name__ and hasattr(v, "__record_fields__"):
            out.append(v)
    return out


def generate(prefix: str, source_of, env: dict, filename: str) -> dict:
    """{class: its function} for every AST class, from `source_of(cls)` (the text of `def PREFIX_Class`),
    compiled once with the names in `env` (tree_copy's copiers, decl_memo's shifting copiers)."""
    classes = _classes()
    env.update((cls.__name__, cls) for cls in classes)
    exec(compiled("\n".join(source_of(cls) for cls in classes), filename), env)
    return {cls: env[f"{prefix}_{cls.__name__}"] for cls in classes}


K: dict = {}
K.update(generate("copy", _source, {"K": K, "_memo": _memo, "_list_memo": _list_memo}, "<cg2glsl.syntax.tree_copy>"))
K[ast.Shifted] = lambda n, memo: n.copy(memo)        # a body the memo handed out: moved as it is copied


def copy_module(module: ast.Module) -> ast.Module:
    """A copy of the whole of `module`, every function body included."""
    work = WorkingCopy(module)
    for item in list(work.module.items):
        if item.__class__ is ast.Function:
            work.own_body(work.own_function(item))
        elif item.__class__ is ast.GlobalDecl:
            work.own_decl(item)
    return work.module


_LATE = (ast.Function, ast.GlobalDecl)      # items a WorkingCopy copies when sema first needs them


class WorkingCopy:
    """`module`: a copy of a parsed module whose functions are still the parsed ones until
    `own_function(function)` puts a copy of its head in their place (sema calls it as it declares a
    function: one that no entry reaches is never declared, sema/check.py's deferred functions), and
    whose bodies are the parsed ones until `own_body(function)` copies them (sema calls it before
    checking a function). Global declarations too are the parsed ones until `own_decl(item)` copies
    one (sema reads a `static const float x = 0.5;` without annotating it, and copies it only where an
    entry reads it: sema/check.py's _declare_literals). The parsed items in `module.items` meanwhile are
    read, never annotated. One memo serves the whole session, so the parser's sharing is kept across
    items copied at any time."""

    __slots__ = ("module", "_heads", "_pending", "_memo")

    def __init__(self, parsed: ast.Module):
        memo = self._memo = {}
        late = _LATE
        items = [it if it.__class__ in late else K[it.__class__](it, memo) for it in parsed.items]
        self.module = ast.Module(items, list(parsed.comments))
        self._heads = {id(it): i for i, it in enumerate(parsed.items) if it.__class__ in late}
        self._pending: dict = {}

    def _own(self, item, cls):
        """(the copy's own `item`, copied now?): a parsed top-level item of `module.items` copied once."""
        i = self._heads.get(id(item))
        if i is None:
            return item, False          # the copy's own already
        items = self.module.items
        if items[i] is not item:
            return items[i], False      # owned before
        c = items[i] = K[cls](item, self._memo)
        return c, True

    def own_decl(self, item: ast.GlobalDecl) -> ast.GlobalDecl:
        """The copy's own global declaration `item` (a parsed one of `module.items`, or one already owned),
        copied once."""
        return self._own(item, ast.GlobalDecl)[0]

    def own_function(self, fn: ast.Function) -> ast.Function:
        """The copy's own `fn` (a parsed function of `module.items`, or one already owned), its head copied
        once."""
        c, new = self._own(fn, ast.Function)
        if new and c.body is not None:
            self._pending[id(c)] = c
        return c

    def own_body(self, fn: ast.Function) -> None:
        if self._pending.pop(id(fn), None) is not None:
            body = fn.body
            fn.body = K[body.__class__](body, {})         # a Block, or the memo's ast.Shifted
