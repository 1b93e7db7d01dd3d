"""Source text and positions.

A `Span` is a half-open offset range into the *preprocessed* text the parser
sees. `LineMap` turns an offset back into the original ``file:line:col``
(1-based) only when a diagnostic is printed, so spans stay cheap.
"""
from __future__ import annotations

import bisect
import re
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
    width: int = 0           # when set: the caret's width in `text` (a macro's name)
    macro: str | None = None  # the offset lies in the expansion of this macro


class OwnLines:
    """The origins of a text that is its own source: line i is (path, i + 1), made when asked for
    (as a list of pairs, a 1 MiB program's 40,000 lines would hold ~4 MiB until it is written).
    A read-only sequence that compares equal to the list it stands for."""
    __slots__ = ("path", "n")

    def __init__(self, path: str, n: int):
        self.path = path
        self.n = n

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [(self.path, j + 1) for j in range(*i.indices(self.n))]
        if i < 0:
            i += self.n
        if not 0 <= i < self.n:
            raise IndexError("line index out of range")
        return (self.path, i + 1)

    def __iter__(self):
        path = self.path
        return ((path, i) for i in range(1, self.n + 1))

    def __eq__(self, other):
        if isinstance(other, OwnLines):
            return (self.path, self.n) == (other.path, other.n)
        if isinstance(other, (list, tuple)):
            return len(other) == self.n and all(a == b for a, b in zip(self, other))
        return NotImplemented

    __hash__ = None

    def __repr__(self):
        return repr(list(self))


class LineMap:
    """Offsets of the preprocessed text -> original file, line and column.

    `origins[i]` is the (file, line) that preprocessed line i came from;
    `sources` holds each original file's text so diagnostics can show the
    user's own line, not the macro-expanded one. `chains[i]` is the chain of
    `#include` directives, ((file, line), ...) outermost first, that brought
    line i's file in (empty for the main file).
    """

    def __init__(self, text: str, origins: list[tuple[str, int]], sources: dict[str, str],
                 chains: list[tuple] | None = None, macros: frozenset[str] = frozenset()):
        self.text = text
        self.origins = origins
        self.sources = sources
        self.chains = chains
        self.macros = macros      # every macro name defined: to tell which one an expansion came from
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
        return cls(text, OwnLines(path, n), {path: text})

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
        text = self.source_line(file, line)
        pp = self.preprocessed_line(offset)
        if pp != text and text.strip():
            col, width, macro = _align(text, pp, column - 1, self.macros)
            return Location(file, line, col + 1, text, width, macro)
        return Location(file, line, column, text)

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


_TOKEN = re.compile(r"[A-Za-z_]\w*|\d[\w.]*|\"(?:\\.|[^\"\\])*\"|\S")
_LINE_COMMENT = re.compile(r"//.*|/\*.*?(\*/|$)")
_DEPTH = {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}


def _closing(a, k: int) -> int:
    """The index of the token that closes the bracket a[k] opens (the last token where none does)."""
    depth = 0
    for close in range(k, len(a)):
        depth += _DEPTH.get(a[close][1], 0)
        if depth == 0:
            return close
    return len(a) - 1


def _invocation_start(a, first: int, macros) -> int:
    """`first`, or the index of a macro name before it whose parenthesised arguments reach it (a macro
    expanding to nothing right after the left-out text: `1)E() + x` where pcpp left `1)` blank)."""
    k = 0
    while k < first:
        if a[k][1] in macros and k + 1 < len(a) and a[k + 1][1] == "(":
            close = _closing(a, k + 1)
            if close >= first:
                return k
            k = close
        k += 1
    return first


def _align(src: str, pp: str, col: int, macros) -> tuple[int, int, str | None]:
    """Map column `col` of the preprocessed line `pp` back onto the source line `src`.

    The source line is literal tokens and macro invocations (a name, with its
    parenthesised arguments when they follow). Literals match the expansion one
    for one; an invocation's expansion runs up to where the next literals match
    again, at bracket depth 0. A column inside an expansion maps to the macro's
    name. -> (column, caret width or 0, macro name or None).
    """
    src_code = _LINE_COMMENT.sub(lambda m: " " * len(m.group()), src)
    a = [(m.start(), m.group()) for m in _TOKEN.finditer(src_code)]
    b = [(m.start(), m.group()) for m in _TOKEN.finditer(pp)]
    if b:
        # the source's text before the preprocessed line's first token is not in it: the end of a comment
        # or macro invocation begun on an earlier line (pcpp_fast.Fast.keep_lines leaves its width blank),
        # or a macro that expands to nothing
        first = next((k for k, t in enumerate(a) if t[0] + len(t[1]) > b[0][0]), len(a))
        a = a[_invocation_start(a, first, macros):]
    j = next((k for k, (start, t) in enumerate(b) if start + len(t) > col), None)
    if j is None:
        return min(col, len(src)), 0, None
    items = []                          # ("lit", start, text) | ("mac", start, name)
    k = 0
    while k < len(a):
        start, tok = a[k]
        if tok in macros:
            items.append(("mac", start, tok))
            if k + 1 < len(a) and a[k + 1][1] == "(":
                k = _closing(a, k + 1)
        else:
            items.append(("lit", start, tok))
        k += 1
    pi = 0
    for n, (kind, start, tok) in enumerate(items):
        if kind == "lit":
            if pi >= len(b) or b[pi][1] != tok:
                break                                   # not this line's text: leave the column alone
            if pi == j:
                return start + (col - b[pi][0]), 0, None
            pi += 1
            continue
        run = []                                        # the literals up to the next invocation
        for kind2, _s, t2 in items[n + 1:]:
            if kind2 != "lit":
                break
            run.append(t2)
        end = len(b) if n + 1 == len(items) else None
        depth = 0
        q = pi
        while end is None and q <= len(b):
            if run and depth == 0 and [t for _s, t in b[q:q + len(run)]] == run:
                end = q
            elif not run and depth == 0 and q > pi:
                end = q                                 # adjacent invocations: the first takes one token
            elif q < len(b):
                depth += _DEPTH.get(b[q][1], 0)
            q += 1
        if end is None:
            break
        if pi <= j < end:
            return start, len(tok), tok
        pi = end
    return min(col, len(src)), 0, None
