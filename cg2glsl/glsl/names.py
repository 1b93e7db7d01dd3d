"""GLSL names for Cg symbols.

Users' names are kept; a name GLSL reserves (`input`, `texture`, `sample`,
`main`, a built-in function name...) gets a trailing underscore, then a
number if that is taken too. Renaming is deterministic: the same source
always gives the same output.
"""
from __future__ import annotations

from ..tables.glsl_reserved import is_reserved


class Namer:
    def __init__(self, taken: set[str] | None = None):
        self.taken: set[str] = set(taken or ())
        self.renamed: dict[str, str] = {}       # Cg name -> GLSL name, for the report

    def safe(self, name: str) -> str:
        """The GLSL spelling of a Cg identifier (no uniqueness check)."""
        if not is_reserved(name):
            return name
        if name in self.renamed:
            return self.renamed[name]
        candidate = name.rstrip("_") + "_" if not name.startswith("gl_") else "cg" + name[2:]
        candidate = candidate.replace("__", "_")
        if candidate.startswith("cg_"):
            candidate = "u" + candidate       # cg_ is ours (helpers, varyings)
        n = 1
        base = candidate
        while is_reserved(candidate) or candidate in self.taken:
            candidate = f"{base}{n}"
            n += 1
        self.renamed[name] = candidate
        self.taken.add(candidate)
        return candidate
