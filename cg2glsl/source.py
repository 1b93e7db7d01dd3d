"""Source text and positions.

A `Span` is a half-open offset range into the *preprocessed* text the parser
sees. `LineMap` turns an offset back into the original ``file:line:col``
(1-based) only when a diagnostic is printed, so spans stay cheap.
"""
from __future__ import annotations

import bisect
from .records import dataclass


@dataclass(frozen=True, slots=True)
class Span:
    start: int
    end: int

    def to(self, other: "Span | None") -> "Span":
        if other is None:
            return self
        return Span(min(self.start, other.start), max(self.end, other.end))


@dataclass(frozen=True, slots=True)
class Location:
    file: str
    line: int      # 1-based, in `file`
    column: int    # 1-based
    text: str      # the whole source line, for the caret display


class LineMap:
    """Offsets of the preprocessed text -> original file, line and column.

    `origins[i]` is the (file, line) that preprocessed line i came from;
    `sources` holds each original file's text so diagnostics can show the
    user's own line, not the macro-expanded one. `chains[i]` is the chain of
    `#include` directives, ((file, line), ...) outermost first, that brought
    line i's file in (empty for the main file).
    """

    def __init__(self, text: str, origins: list[tuple[str, int]], sources: dict[str, str],
                 chains: list[tuple] | None = None):
        self.text = text
        self.origins = origins
        self.sources = sources
        self.chains = chains
        starts = [0]
        find = text.find
        i = find("\n")
        while i >= 0:                  # str.find, not a Python loop over every character
            starts.append(i + 1)
            i = find("\n", i + 1)
        self._line_starts = starts
        self._source_lines: dict[str, list[str]] = {}

    @classmethod
    def identity(cls, text: str, path: str) -> "LineMap":
        n = text.count("\n") + 1
        return cls(text, [(path, i + 1) for i in range(n)], {path: text})

    def line_of(self, offset: int) -> int:
        """0-based line index of `offset` in the preprocessed text."""
        return bisect.bisect_right(self._line_starts, offset) - 1

    def line_start(self, idx: int) -> int:
        return self._line_starts[idx] if idx < len(self._line_starts) else len(self.text)

    def locate(self, offset: int) -> Location:
        offset = max(0, min(offset, len(self.text)))
        idx = self.line_of(offset)
        column = offset - self._line_starts[idx] + 1
        file, line = self.origins[idx] if idx < len(self.origins) else self.origins[-1]
        return Location(file, line, column, self.source_line(file, line))

    def included_from(self, offset: int) -> tuple:
        """The #include directives ((file, line), ... outermost first) that brought `offset`'s line in."""
        if not self.chains:
            return ()
        idx = self.line_of(max(0, min(offset, len(self.text))))
        return self.chains[idx] if idx < len(self.chains) else ()

    def source_line(self, file: str, line: int) -> str:
        lines = self._source_lines.get(file)
        if lines is None:
            lines = self.sources.get(file, "").split("\n")
            self._source_lines[file] = lines
        return lines[line - 1] if 0 < line <= len(lines) else ""

    def preprocessed_line(self, offset: int) -> str:
        idx = self.line_of(offset)
        end = self._line_starts[idx + 1] - 1 if idx + 1 < len(self._line_starts) else len(self.text)
        return self.text[self._line_starts[idx]:end]
