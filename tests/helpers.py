"""Small helpers shared by the tests."""
from __future__ import annotations

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render


def translate(src: str, entry: str = "main", target: str = "330", stage: str | None = None, path="t.cg"):
    return Source(src, path).translate(entry, stage=stage, target=target)


def errors_of(result) -> str:
    return "\n".join(render(d, result.line_map, default_file=result.path) for d in result.diagnostics)


def body_of(glsl: str, function: str) -> str:
    """The text of one function's body in generated GLSL (for one-line expectations)."""
    lines = glsl.split("\n")
    for i, l in enumerate(lines):
        if l.split("(")[0].split()[-1:] == [function] and i + 1 < len(lines) and lines[i + 1] == "{":
            out = []
            for l2 in lines[i + 2:]:
                if l2 == "}":
                    break
                out.append(l2.strip())
            return "\n".join(out)
    raise AssertionError(f"no function {function} in\n{glsl}")
