"""The writer's base: GLSL lines with their Cg spans, carried-over comments, errors.

Shared by the writer's parts (declarations in writer.py, statements.py,
expressions.py, textures.py): the output buffer and its indentation, the
comments of the Cg source placed before or after the code they annotate,
and `unsupported()`, which reports a construct the target cannot express.
"""
from __future__ import annotations

import re
from bisect import bisect_left, bisect_right
from operator import itemgetter

from ..diagnostics import Sink
from ..lower.lower import lower
from ..records import dataclass, field
from ..sema.check import Program
from ..source import Span
from ..syntax import ast
from ..tables.charset import ascii_text, utf8_text
from .features import needs
from .names import Namer
from .targets import Target


class Unsupported(Exception):
    """The target cannot express a construct; already reported."""


@dataclass
class Output:
    text: str
    line_spans: list[Span | None]
    reflection: dict
    renamed: dict = field(default_factory=dict)


# GLSL (= C) operator precedence, higher binds tighter.
PREC = {
    ",": 1, "=": 2, "?:": 3, "||": 4, "^^": 5, "&&": 6, "|": 7, "^": 8, "&": 9,
    "==": 10, "!=": 10, "<": 11, ">": 11, "<=": 11, ">=": 11, "<<": 12, ">>": 12,
    "+": 13, "-": 13, "*": 14, "/": 14, "%": 14, "unary": 15, "postfix": 16, "primary": 17,
}
# sampler kinds not every target has -> the feature that brings them
SAMPLER_FEATURES = {"RECT": "texture_rect", "1DARRAY": "texture_array", "2DARRAY": "texture_array",
                    "CUBEARRAY": "texture_cube_array", "BUF": "texture_buffer", "3D": "texture_3d"}
COMPARE_FUNCS = {"<": "lessThan", ">": "greaterThan", "<=": "lessThanEqual", ">=": "greaterThanEqual",
                 "==": "equal", "!=": "notEqual"}


_INFINITIES = (float("inf"), float("-inf"))
_POSITION = itemgetter(0)         # a comment's (position, text, ...) -> its position


def fmt_float(v: float) -> str:
    if v != v:
        return "(0.0 / 0.0)"
    if v in _INFINITIES:
        return "(1.0 / 0.0)" if v > 0 else "(-1.0 / 0.0)"
    r = repr(float(v))
    if "e" in r or "E" in r:
        mant, exp = r.split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}e{exp}"
    return r



class CommentLayout:
    """Where the source's comments stand among its top-level items: the same for every translation of
    one Source (its comments, line map and items' spans), so a Source works it out once
    (compiler.Source._write) and each Printer only adds its own record of the comments written."""

    __slots__ = ("header_comments", "comments", "comment_pos", "trailing_at", "line_starts", "item_ends",
                 "opening_end")

    def __init__(self, items, comments, header_comments, line_map):
        header = list(header_comments or [])
        self.header_comments = header
        # the header block is printed once, at the top: drop it from the positioned comments
        kept = sorted(comments or [], key=_POSITION)
        if header:
            remaining = list(header)
            every, kept = kept, []
            for c in every:
                if remaining and c[1] == remaining[0]:
                    remaining.pop(0)
                    continue
                kept.append(c)
        self.comments = kept
        self.comment_pos = list(map(_POSITION, kept))     # sorted: bisect, never a scan from the start
        # one-line comments that trail code, by the index of their line (each stands at its line's
        # start: trailing_comment); emit() finds its line with one bisect of the line starts
        trailing: dict[int, list[int]] = {}
        self.trailing_at = trailing
        self.line_starts = starts = line_map._line_starts if line_map is not None else None
        if line_map is not None:
            n_starts = len(starts)
            for i, c in enumerate(kept):
                if len(c) > 2 and c[2] and "\n" not in c[1]:
                    pos = c[0]
                    line = bisect_right(starts, pos) - 1          # line_map.line_of, line_start inline
                    if (starts[line] if line < n_starts else len(line_map.text)) == pos:
                        trailing.setdefault(line, []).append(i)
        # where each top-level item of the source ends, written or not: a comment goes with the code
        # after it only up to the item before, so one of a dropped function or a header stays out
        ends, last = [], -1
        function, shifted = ast.Function, ast.Shifted
        for item in items or ():
            span = item.span
            if span is not None and span.end > last:
                last = span.end
            # a Function's span is its head; its body and a TypeRef's or GlobalDecl's struct have their own
            part = item.body if item.__class__ is function else getattr(item, "struct", None)
            if part is not None:
                if part.__class__ is shifted:       # a body the memo handed out: its end moved, no Span made
                    end = part.end
                    if end > last:
                        last = end
                else:
                    span = part.span
                    if span is not None and span.end > last:
                        last = span.end
            ends.append(last)
        self.item_ends = ends
        # the comments before the program's first item open it (a file's description) where that item
        # is the main file's: they go with the first code written, even where that item is not written
        first = getattr(items[0], "span", None) if items else None
        self.opening_end = -1
        if first is not None and line_map is not None and line_map.sources:
            if line_map.origins[line_map.line_of(first.start)][0] == next(iter(line_map.sources)):
                self.opening_end = first.start


class Printer:
    def __init__(self, prog: Program, target: Target, sink: Sink, comments: list | None = None,
                 header_comments: list | None = None, line_map=None, naming=None, parameters=(),
                 uniform_defaults: str = "const", plan=None, layout: "CommentLayout | None" = None):
        self.prog = prog
        # the lowering pass's decisions for this target (lower/lower.py): the writer prints them
        self.plan = plan if plan is not None else lower(prog, target)
        self.uniform_defaults = uniform_defaults   # "const" | "uniform" (Interface.global_uniforms)
        self.default_constants: set = set()         # uniforms with a default written as globals
        self.parameters = list(parameters)   # #pragma parameter lines (preprocess.Parameter), kept in the output
        self.naming = naming          # an interface naming profile for a host (glsl/retroarch.py), or None
        self.target = target
        # non-square matrices are written as rows of vectors here (matrices.py): where not, no type is
        # lowered, and the writer's hot paths skip asking (MatrixLowering.lowers is False for every type)
        self.rows_matrices = not target.has("non_square_matrices")
        self.sink = sink
        self.helpers_needed: dict[str, set] = {}
        self.extensions: set[str] = set()
        self.missing_features: set[str] = set()   # reported by require()
        self.precision_samplers: set[str] = set()
        self.lines: list[tuple[str, Span | None]] = []
        self.indent = 0
        if layout is None:
            layout = CommentLayout(getattr(getattr(prog, "module", None), "items", None), comments,
                                   header_comments, line_map)
        self.header_comments = layout.header_comments
        self.comments = layout.comments
        self.line_map = line_map
        self.comment_done = [False] * len(self.comments)
        self.comment_pos = layout.comment_pos
        self.n_comments = len(self.comments)
        self.first_undone = 0                                # comments before it are all written
        self.scan_from: dict[int, int] = {}                  # comments_before: its starts, their first not written
        self.quiet_lo = self.quiet_hi = -1                   # comments_before has none to write in (lo, hi]
        self.trailing_at = layout.trailing_at
        self.line_starts = layout.line_starts
        self.item_ends = layout.item_ends
        self.opening_end = layout.opening_end
        self.namer = Namer()
        self.cur_span: Span | None = None     # the construct being written, for errors without a span
        self.raw_helpers: dict[str, str] = {}  # helpers written out whole (ES 1D lookups, texCUBEproj)
        # lines a statement's expression needs first (an array constructor used as a value where the
        # target has none: a temporary filled element by element); None where nothing may go first
        self.hoisted: list[str] | None = None
        self.hoist_count = 0
        self.numeric_names: dict = {}         # id(Numeric) -> (it, its GLSL name) (Writer.type_name)
        self.struct_defs: dict | None = None  # id(StructType) -> its StructDef (Writer.write_struct)
        self.numeric_names_plain: dict = {}   # the same without precision qualifiers
        self.matrix_structs: set[tuple] = set()  # (rows, cols) of non-square matrices written as rows

    # ---- output helpers
    def emit(self, text: str, span: Span | None = None):
        if self.hoisted:
            pending, self.hoisted = self.hoisted, []
            for t in pending:
                self.lines.append(("    " * self.indent + t, span))
        if text:
            line = "    " * self.indent + text
            if span is not None and self.trailing_at:
                found = self.trailing_at.get(bisect_right(self.line_starts, span.start) - 1)
                if found:
                    line += self._trailing(found)
        else:
            line = ""
        self.lines.append((line, span))

    def line_start(self, offset: int) -> int:
        lm = self.line_map
        return lm.line_start(lm.line_of(offset)) if lm is not None else -1

    def trailing_comment(self, offset: int) -> str:
        """`  // ...` for a one-line comment that followed this statement's code in the source."""
        if not self.trailing_at:
            return ""
        found = self.trailing_at.get(bisect_right(self.line_starts, offset) - 1)
        return self._trailing(found) if found else ""

    def _trailing(self, found: list) -> str:
        done = self.comment_done
        for i in found:
            if not done[i]:
                done[i] = True
                return "  " + comment_lines(self.comments[i][1], self.target.has("utf8_comments"))[0]
        return ""

    def recovering(self) -> "_Recovering":
        """`with w.recovering():` goes on after an unsupported construct (already reported) with the
        next one, so a program hears of every construct its target lacks at once; nothing is written."""
        return _Recovering(self)

    def require(self, feature: str, span, construct: str) -> None:
        """`construct` needs `feature`: the target has it, an extension brings it (its line is
        recorded), or it is reported at `span` (see features.py)."""
        tg = self.target
        if tg.has(feature):
            return
        ext = tg.extension(feature)
        if ext is not None:
            self.extensions.add(ext)
            return
        if feature in self.missing_features:
            raise Unsupported()       # reported once, at its first construct
        self.missing_features.add(feature)
        self.unsupported(span, f"{construct} needs {needs(feature, tg.es)}")

    def unsupported(self, span, message):
        self.sink.error(span or self.cur_span, f"{message} (target {self.target.name})", code="unsupported")
        raise Unsupported()

    # ---- comments carried over from the Cg source
    def _first_undone(self) -> int:
        """The index of the first comment not yet written (len when all are), moved past those written since."""
        done = self.comment_done
        first = self.first_undone
        n = len(done)
        while first < n and done[first]:
            first += 1
        self.first_undone = first
        return first

    def comments_before(self, offset: int, lo: int = -1):
        """Write the comments not yet written between the top-level item before `offset` (or `lo`)
        and `offset`: those directly before or inside code that is written, never a dropped one's."""
        quiet = lo == -1
        if quiet and self.quiet_lo < offset <= self.quiet_hi:
            return                    # none to write there (set below)
        first = self._first_undone()
        if first == self.n_comments or self.comment_pos[first] > offset:
            # every comment up to `offset` is written (positions are sorted); the opening ones too, which
            # lie before the first item (the opening_end step below would write nothing)
            return
        k = bisect_left(self.item_ends, offset)
        if k:
            if self.opening_end >= 0:
                opening, self.opening_end = self.opening_end, -1
                self.comments_before(opening, lo)
            lo = max(lo, self.item_ends[k - 1])
        first = self._first_undone()
        if first == self.n_comments or self.comment_pos[first] > offset:
            return                    # every comment up to `offset` is written (positions are sorted)
        comments = self.comments
        done = self.comment_done
        n = len(comments)
        # past the comments written already from where this scan starts (only ever more are: the scans of
        # one item's statements, each further on, would each walk again all that the item wrote before)
        start = max(first, bisect_right(self.comment_pos, lo))
        i = self.scan_from.get(start, start)
        while i < n and done[i]:
            i += 1
        self.scan_from[start] = i
        if i == n or comments[i][0] > offset:
            # nor will there be any up to the next comment not written, for an offset of this item (this
            # `lo`, the scan's start, or a later one): only ever more are written
            if quiet:
                ends = self.item_ends
                item_end = ends[k] if k < len(ends) else offset
                self.quiet_lo = lo
                self.quiet_hi = min(item_end, comments[i][0] - 1) if i < n else item_end
            return
        own_line = self.line_start(offset)
        utf8 = None
        emit = self.emit
        for i in range(i, n):
            c = comments[i]
            pos, text = c[0], c[1]
            if pos > offset:
                break
            if pos == own_line and len(c) > 2 and c[2] and "\n" not in text:
                continue              # it trails the code about to be written on this line
            if pos > lo and not done[i]:
                done[i] = True
                if utf8 is None:
                    utf8 = self.target.has("utf8_comments")
                for line in _comment_lines_of(text, utf8):
                    emit(line)



# Loaders (moderngl-window, three.js, engines) scan GLSL text for these lines without knowing
# comments: `//#include "x.h"` carried over from Cg would make them include a file.
_LOADER_DIRECTIVE = re.compile(r"#\s*(include|version|extension)\b")


def comment_lines(text: str, utf8: bool = False) -> list[str]:
    """A Cg comment as GLSL comment lines (remembered: a Source's comments are written again for every
    target and entry, and the answer depends on the text and `utf8` alone)."""
    return list(_comment_lines_of(text, utf8))


def _comment_lines_of(text: str, utf8: bool) -> tuple:
    """comment_lines' remembered tuple (for reading it: no copy)."""
    key = (text, utf8)
    found = _COMMENT_LINES.get(key)
    if found is None:
        found = _comment_lines(text, utf8)
        if len(_COMMENT_LINES) >= 4096:
            _COMMENT_LINES.clear()
        _COMMENT_LINES[key] = found
    return found


_COMMENT_LINES: dict = {}


def _comment_lines(text: str, utf8: bool) -> tuple:
    # GLSL's character set is ASCII before 4.20 (ES 3.00), even in comments: there, spell the text in ASCII
    text = text.replace("\r\n", "\n")
    text = utf8_text(text) if utf8 else ascii_text(text)
    text = _LOADER_DIRECTIVE.sub(r"(\1)", text)
    if text.startswith("//"):
        # a `\` ending a // comment would continue it onto the next GLSL line: keep it from the end
        line = text.rstrip()
        return (line + " " if line.endswith("\\") else line,)
    # keep block comments as written, re-indented by the writer; a `*/` inside one can only come from
    # the ASCII spelling (`*÷` -> `*/`) and would end the comment early: it stays apart
    closed = text.endswith("*/") and len(text) >= 4
    inner = text[2:-2] if closed else text[2:]
    if "*/" in inner:
        text = text[:2] + inner.replace("*/", "* /") + ("*/" if closed else "")
    lines = text.split("\n")
    out = [lines[0].rstrip()]
    for l in lines[1:]:
        out.append(" " + l.strip() if l.strip().startswith("*") else l.rstrip())
    return tuple(out)


class _Recovering:
    """Writer.recovering's context (a class: contextlib costs ~0.5 ms of a cold start to import)."""
    __slots__ = ("w", "indent", "n")

    def __init__(self, w):
        self.w = w

    def __enter__(self):
        self.indent, self.n = self.w.indent, len(self.w.lines)

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is not None and issubclass(exc_type, Unsupported):
            self.w.indent = self.indent
            del self.w.lines[self.n:]
            return True
        return False
