"""Which files to check, and which functions of a file are entry points.

An entry point is a function whose parameters or return value carry binding
semantics (`: POSITION`, `: TEXCOORD0`, or a struct whose fields do),
ignoring `uniform` parameters, and which no other function of the file calls;
or one named main, main_vertex or main_fragment; or a geometry or tessellation
program, whose profile modifiers (TRIANGLE, gp5tcp PATCH_16 ...) name its
stage. Helpers that take a semantic-carrying struct are called by an entry,
so they drop out.
"""
from __future__ import annotations

import os
from fnmatch import fnmatchcase

from ..records import fields, is_record
from ..sema.stages import qualifier_stage
from ..sema.types import builtin_type
from ..tables.glsl_spellings import GLSL_TYPE_ALIASES
from ..syntax import ast

CG_SUFFIXES = (".cg", ".cgfx")
NAMED_ENTRIES = {"main": None, "main_vertex": "vertex", "main_fragment": "fragment"}
SKIP_DIRS = {".git", ".hg", ".svn", ".venv", "venv", "node_modules", "__pycache__", "build", ".tox"}


def find_files(paths, exclude=(), root: str = ".") -> list[str]:
    """The .cg files named or found under `paths`, sorted, without duplicates.

    A file named explicitly is kept whatever its suffix; folders are walked
    (hidden folders, virtual environments and build/ are skipped).
    """
    out: dict[str, None] = {}
    for p in paths:
        if os.path.isdir(p):
            for folder, dirs, files in os.walk(p):
                dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS and not d.startswith("."))
                for f in sorted(files):
                    if f.lower().endswith(CG_SUFFIXES):
                        out.setdefault(os.path.normpath(os.path.join(folder, f)), None)
        else:
            out.setdefault(os.path.normpath(p), None)
    files = [f for f in out if not matches(f, exclude, root)]
    return sorted(files)


def matches(path: str, patterns, root: str = ".") -> bool:
    """`path` matches one of the globs, taken relative to `root` ('*' also crosses '/').

    A pattern without '/' is also tried against the file name alone.
    """
    rel = os.path.relpath(os.path.abspath(path), os.path.abspath(root)).replace(os.sep, "/")
    name = rel.rsplit("/", 1)[-1]
    for pat in patterns:
        pat = pat.replace(os.sep, "/").removeprefix("./")
        if fnmatchcase(rel, pat) or ("/" not in pat and fnmatchcase(name, pat)):
            return True
    return False


_SKIP = frozenset(("symbol", "ty", "target", "span", "name_span", "comments"))
_CHILD_FIELDS: dict = {}         # record class -> the fields that can hold nodes


def _walk(node):
    """Every AST node under `node`, iteratively (deep programs must not recurse)."""
    stack = [node]
    children = _CHILD_FIELDS
    while stack:
        n = stack.pop()
        cls = n.__class__
        if cls is list:
            stack.extend(reversed(n))
            continue
        names = children.get(cls)
        if names is None:
            if not is_record(n):
                continue
            names = children[cls] = tuple(f for f in fields(n) if f not in _SKIP)
        yield n
        for name in names:
            v = getattr(n, name, None)
            if v.__class__ is list or is_record(v):
                stack.append(v)
            elif v.__class__ is ast.Shifted:     # a body the declaration memo has not moved: no offset is read here
                stack.append(v.block)


def entry_points(module: ast.Module) -> list[tuple[str, str | None]]:
    """(name, stage or None) of each entry point of `module`, in source order."""
    index: list = []           # [structs, typedefs, called]: the whole tree is walked only when needed

    def tables():
        if not index:
            structs: dict[str, ast.StructDef] = {}
            typedefs: dict[str, str] = {}
            called: set[str] = set()
            for n in _walk(module.items):
                if isinstance(n, ast.StructDef) and n.name:
                    structs[n.name] = n
                elif isinstance(n, ast.Typedef):
                    typedefs[n.name] = n.type.name
                    if n.type.struct is not None:
                        structs.setdefault(n.name, n.type.struct)
                elif isinstance(n, ast.Call):
                    called.add(n.name)
            index.extend((structs, typedefs, called))
        return index

    functions = [item for item in module.items if isinstance(item, ast.Function) and item.body is not None]

    def has_semantics(tref: ast.TypeRef, seen=()) -> bool:
        sd = tref.struct
        name = tref.name
        if sd is None and not seen and name not in GLSL_TYPE_ALIASES and builtin_type(name) is not None:
            return False           # float4, sampler2D: a Cg type name is never a struct or a typedef
        structs, typedefs, _ = tables()
        while sd is None and name in typedefs and name not in seen:
            seen = (*seen, name)
            name = typedefs[name]
        sd = sd or structs.get(name)
        if sd is None or sd.name in seen:
            return False
        return any(f.semantic is not None or has_semantics(f.type, (*seen, sd.name)) for f in sd.fields)

    out: list[tuple[str, str | None]] = []
    seen_names: set[str] = set()
    for f in functions:
        named = qualifier_stage(f.qualifiers)
        if named:
            # `gp5tcp PATCH_16 void main(...)` beside `gp5tep ... main`: one entry per stage
            if (f.name, named) not in seen_names:
                out.append((f.name, named))
                seen_names.add((f.name, named))
            continue
        if f.name in seen_names:
            continue
        if f.name in NAMED_ENTRIES:
            out.append((f.name, NAMED_ENTRIES[f.name]))
            seen_names.add(f.name)
            continue
        binding = f.semantic is not None or has_semantics(f.ret)
        for p in f.params:
            if "uniform" in p.qualifiers:
                continue
            if p.semantic is not None or has_semantics(p.type):
                binding = True
        if binding and f.name not in tables()[2]:      # a function some other calls is a helper
            out.append((f.name, None))
            seen_names.add(f.name)
    return out


def geometry_programs(module: ast.Module) -> list[str]:
    """Names of the geometry and tessellation programs of `module` (they stop automatic --link pairing)."""
    return [f.name for f in module.items
            if isinstance(f, ast.Function) and f.body is not None and qualifier_stage(f.qualifiers)]
