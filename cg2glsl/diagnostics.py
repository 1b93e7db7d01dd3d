"""Compiler diagnostics: what went wrong, where, and how it prints.

Stages report into a `Sink` and never print. `render()` formats a diagnostic
the way C compilers do::

    shades.cg:42:12: error: no matching overload for 'lerp(float3, float4, float)'
       42 |     c = lerp(dark, light, t);
          |         ^~~~
"""
from __future__ import annotations

import enum
from .records import dataclass, field

from .source import LineMap, Span


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(slots=True)
class Diagnostic:
    severity: Severity
    message: str
    span: Span | None = None
    notes: list[str] = field(default_factory=list)
    code: str = ""                       # stable id for tests and filters, e.g. "syntax", "type"
    # Set for diagnostics that have no span in the preprocessed text
    # (preprocessor errors, glslang messages mapped to a line).
    file: str | None = None
    line: int | None = None
    # For those: the #include directives ((file, line), ... outermost first) that brought `file` in.
    # A diagnostic with a span gets them from the LineMap.
    included_from: tuple = ()

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR


class TooManyErrors(Exception):
    """Raised by a Sink once its error cap is reached; stages stop there."""


class Sink:
    """Collects diagnostics for one compilation."""

    def __init__(self, max_errors: int = 20):
        self.items: list[Diagnostic] = []
        self.max_errors = max_errors
        self.error_count = 0

    def add(self, diag: Diagnostic) -> None:
        # The same message at the same place once is enough (recovery can revisit).
        for d in self.items:
            if d.message == diag.message and d.span == diag.span and d.line == diag.line:
                return
        self.items.append(diag)
        if diag.is_error:
            self.error_count += 1
            if self.error_count >= self.max_errors:
                raise TooManyErrors()

    def error(self, span: Span | None, message: str, *, code: str = "error", notes: list[str] | None = None) -> None:
        self.add(Diagnostic(Severity.ERROR, message, span, notes or [], code))

    def warning(self, span: Span | None, message: str, *, code: str = "warning", notes: list[str] | None = None) -> None:
        self.add(Diagnostic(Severity.WARNING, message, span, notes or [], code))

    @property
    def has_errors(self) -> bool:
        return self.error_count > 0


def render(diag: Diagnostic, line_map: LineMap | None, *, default_file: str = "<input>") -> str:
    """Format one diagnostic with its source line and a caret underline."""
    chain = diag.included_from
    if diag.span is not None and line_map is not None:
        chain = line_map.included_from(diag.span.start)
    lines = _include_lines(chain)
    notes = list(diag.notes)
    if diag.span is not None and line_map is not None:
        loc = line_map.locate(diag.span.start)
        head = f"{loc.file}:{loc.line}:{loc.column}: {diag.severity.value}: {diag.message}"
        text = loc.text
        if not text.strip():
            text = line_map.preprocessed_line(diag.span.start)
        # binary input: never echo control characters to a terminal (keep columns)
        text = "".join(c if c == "\t" or c.isprintable() else "?" for c in text)
        # The caret width follows the span on this line only (or the macro name it came from).
        width = max(1, loc.width or min(diag.span.end - diag.span.start, len(text) - loc.column + 1))
        gutter = f"{loc.line:5d} | "
        pad = " " * (len(gutter) - 2) + "| "
        caret_col = min(loc.column - 1, len(text))
        prefix = "".join(c if c == "\t" else " " for c in text[:caret_col])
        lines += [head, gutter + text.rstrip("\n"), pad + prefix + "^" + "~" * (width - 1)]
        where = f"{loc.file}:{loc.line}:{loc.column}"
        if loc.macro:
            notes.insert(0, f"in expansion of macro '{loc.macro}'")
    elif diag.line is not None:
        where = f"{diag.file or default_file}:{diag.line}"
        head = f"{where}: {diag.severity.value}: {diag.message}"
        lines.append(head)
        if line_map is not None:
            text = line_map.source_line(diag.file or default_file, diag.line)
            if text.strip():
                lines.append(f"{diag.line:5d} | {text}")
    else:
        where = diag.file or default_file
        lines.append(f"{where}: {diag.severity.value}: {diag.message}")
    for note in notes:
        lines.append(f"{where}: note: {note}")
    return "\n".join(lines)


def _include_lines(chain) -> list[str]:
    """`In file included from b.cgh:3,` / `                 from a.cg:12:`, innermost first, as C compilers print."""
    out = []
    for k, (file, line) in enumerate(reversed(chain)):
        lead = "In file included from " if k == 0 else " " * len("In file included ") + "from "
        out.append(f"{lead}{file}:{line}" + ("," if k < len(chain) - 1 else ":"))
    return out
