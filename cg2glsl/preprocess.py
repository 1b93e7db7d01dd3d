"""The C preprocessor step: Cg source -> (preprocessed text, LineMap, pragmas).

cgc runs a standard C preprocessor over Cg; so do we, with pcpp (a maintained
pure-Python C99 preprocessor) rather than one of our own. pcpp writes
`#line N "file"` markers; we strip them into a LineMap so every later
diagnostic points at the user's file and line, not at the expanded text.

Limits guard against hostile input: include depth (cycles), includes outside
the source's folder and -I dirs, and the size of the expanded text.
"""
from __future__ import annotations

import io
import os
import re
import time
from .records import dataclass, field

from .diagnostics import Diagnostic, Severity
from .source import LineMap

MAX_INCLUDE_DEPTH = 32
MAX_EXPANDED_CHARS = 2_000_000        # a macro bomb stops here, not in swap
MAX_EXPANSION_TOKENS = 200_000        # tokens pcpp may push through macro expansion, beyond the source's own
MAX_PREPROCESS_SECONDS = 10.0
MAX_SOURCE_BYTES = 4_000_000

_LINE_MARKER = re.compile(r'^\s*#\s*line\s+(\d+)(?:\s+"((?:\\.|[^"\\])*)")?\s*$')
_PRAGMA = re.compile(r"^\s*#\s*pragma\b(.*)$")


def parse_defines(values) -> dict[str, str]:
    """`-D NAME[=VALUE]` options as a dict (`-D NAME` means 1, as in cc). ValueError names a bad one."""
    out = {}
    for v in values:
        name, eq, value = str(v).partition("=")
        if not name or not name.replace("_", "a").isalnum() or name[0].isdigit():
            raise ValueError(f"'{v}' is not NAME or NAME=VALUE")
        out[name] = value if eq else "1"
    return out


@dataclass
class Preprocessed:
    text: str
    line_map: LineMap
    pragmas: list[tuple[str, int, str]] = field(default_factory=list)   # (file, line, text)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    includes: list[str] = field(default_factory=list)
    # Comments of the original files, at the preprocessed offset of their line, and whether
    # code precedes them on it (comments in directives and inactive #if branches drop out).
    comments: list[tuple[int, str, bool]] = field(default_factory=list)
    # The file's opening comment block (a licence, a description), when a blank line
    # separates it from what follows: it heads the GLSL output rather than the first function.
    header_comments: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)


def preprocess(text: str, path: str, *, defines: dict[str, str] | None = None,
               include_dirs: list[str] | tuple[str, ...] = ()) -> Preprocessed:
    defines = dict(defines or {})
    # Fast path: nothing for a preprocessor to do (no directive, no macro to expand).
    if "#" not in text and not defines:
        lm = LineMap.identity(text, path)
        return Preprocessed(text, lm, comments=_comments(lm), header_comments=_header(text))
    try:
        from pcpp import Preprocessor, OutputDirective, Action
    except ImportError as e:  # pragma: no cover - a dependency of the package
        lm = LineMap.identity(text, path)
        return Preprocessed(text, lm, diagnostics=[Diagnostic(Severity.ERROR, f"preprocessor unavailable: {e}")])

    diags: list[Diagnostic] = []
    sources: dict[str, str] = {path: text}
    includes: list[str] = []
    base_dir = os.path.dirname(os.path.abspath(path)) if path and not path.startswith("<") else os.getcwd()
    allowed = [os.path.realpath(base_dir)] + [os.path.realpath(d) for d in include_dirs]

    def shown(file):
        """pcpp names files relative to the working directory; show the user's spelling."""
        if not file:
            return path
        real = os.path.realpath(file)
        for p in sources:
            if os.path.realpath(p) == real:
                return p
        return file

    class _Cpp(Preprocessor):
        def on_error(self, file, line, msg):
            m = re.match(r"Could not evaluate expression due to (\w+)\((.*)\) \(passed to evaluator: '(.*)'\)$", msg)
            if m:
                msg = f"malformed #if expression '{m.group(3).strip()}'"
            elif msg.startswith("Unterminated "):
                msg = f"unterminated {msg[len('Unterminated '):].strip()} (missing #endif)"
            diags.append(Diagnostic(Severity.ERROR, msg, code="preprocess", file=shown(file), line=line or None))
            self.return_code += 1

        def on_file_open(self, is_system_include, includepath):
            real = os.path.realpath(includepath)
            if not any(real == d or real.startswith(d + os.sep) for d in allowed):
                raise IOError(f"outside the include path: {includepath}")
            if self.include_depth >= MAX_INCLUDE_DEPTH:
                self._too_deep = True
                raise IOError("include nested too deeply")
            if os.path.isfile(real) and os.path.getsize(real) > MAX_SOURCE_BYTES:
                raise IOError("file too large")
            fh = super().on_file_open(is_system_include, includepath)
            data = fh.read()
            fh.close()
            sources[includepath] = data
            includes.append(includepath)
            return io.StringIO(data)

        def on_include_not_found(self, is_malformed, is_system_include, curdir, includepath):
            d = self.lastdirective
            where = dict(file=shown(d.source), line=d.lineno) if d is not None else {}
            if getattr(self, "_too_deep", False):
                msg = (f"#include \"{includepath}\" nested more than {MAX_INCLUDE_DEPTH} levels deep "
                       "(an include cycle?)")
            elif is_malformed:
                msg = f"malformed #include {includepath}"
            else:
                msg = (f"cannot open include file \"{includepath}\" (searched the source's folder"
                       + (" and -I dirs" if include_dirs else "") + ")")
            diags.append(Diagnostic(Severity.ERROR, msg, code="include", **where))
            self.return_code += 1
            raise OutputDirective(Action.IgnoreAndRemove)

        expanded_tokens = 0

        def expand_macros(self, tokens, expanding_from=[]):
            # pcpp builds each expansion in memory before anything is written, so an
            # exponential macro (#define A1 A0 A0 ... 30 levels) must be stopped here
            self.expanded_tokens += len(tokens)
            if self.expanded_tokens > self.token_budget or time.monotonic() > self.deadline:
                raise _TooLarge()
            return super().expand_macros(tokens, expanding_from)

        def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
            words = "".join(t.value for t in toks).strip()
            if directive.value == "error":
                diags.append(Diagnostic(Severity.ERROR, f"#error {words}", code="preprocess",
                                        file=shown(directive.source), line=directive.lineno))
                return True
            if directive.value == "warning":
                diags.append(Diagnostic(Severity.WARNING, f"#warning {words}", code="preprocess",
                                        file=shown(directive.source), line=directive.lineno))
                return True
            return None   # #pragma, #line, anything else: pass through

    cpp = _Cpp()
    # every line's tokens pass through expand_macros once: the budget is the source's share plus a margin
    cpp.token_budget = MAX_EXPANSION_TOKENS + 2 * len(text)
    cpp.deadline = time.monotonic() + MAX_PREPROCESS_SECONDS
    cpp.line_directive = "#line"
    cpp.compress = 0
    for d in include_dirs:
        cpp.add_path(d)
    cpp.add_path(base_dir)
    for name, value in defines.items():
        cpp.define(f"{name} {value}")
    out = _BudgetedOutput()
    try:
        cpp.parse(text, source=path)
        cpp.write(out)
    except _TooLarge:
        diags.append(Diagnostic(Severity.ERROR, f"macro expansion exceeds {MAX_EXPANDED_CHARS} characters "
                                f"or {cpp.token_budget} tokens or {MAX_PREPROCESS_SECONDS:g} s (a recursive or exponential macro?)",
                                code="limit", file=path))
    except RecursionError:
        diags.append(Diagnostic(Severity.ERROR, "macro expansion nested too deeply", code="limit", file=path))
    except Exception as e:  # pcpp raises plain exceptions on some malformed input
        diags.append(Diagnostic(Severity.ERROR, f"preprocessor failed: {e}", code="preprocess", file=path))
    # pcpp names files in its markers by a path relative to the working
    # directory; show them the way the user named them.
    names = {os.path.realpath(p): p for p in sources}
    expanded, origins, pragmas = _strip_markers(out.getvalue(), path, names)
    lm = LineMap(expanded, origins, sources)
    return Preprocessed(expanded, lm, pragmas, diags, includes, _comments(lm), _header(text))


class _TooLarge(Exception):
    pass


class _BudgetedOutput(io.StringIO):
    """pcpp's write() target that stops a runaway expansion."""

    def write(self, s):
        if self.tell() + len(s) > MAX_EXPANDED_CHARS:
            raise _TooLarge()
        return super().write(s)


def _strip_markers(text: str, path: str, names: dict[str, str]):
    """Remove #line markers and #pragma lines; return (text, origins, pragmas)."""
    origins: list[tuple[str, int]] = []
    pragmas: list[tuple[str, int, str]] = []
    lines_out: list[str] = []
    file, line = path, 1
    for raw in text.split("\n"):
        stripped = raw.lstrip()
        if stripped.startswith("#"):
            m = _LINE_MARKER.match(raw)
            if m:
                line = int(m.group(1))
                if m.group(2) is not None:
                    marker = m.group(2).replace("\\\\", "\\")
                    file = names.get(os.path.realpath(marker), marker)
                continue
            pm = _PRAGMA.match(raw)
            if pm:
                pragmas.append((file, line, pm.group(1).strip()))
                lines_out.append("")
                origins.append((file, line))
                line += 1
                continue
        lines_out.append(raw)
        origins.append((file, line))
        line += 1
    return "\n".join(lines_out), origins, pragmas


_COMMENT_SCAN = re.compile(r'"(?:\\.|[^"\\\n])*"|//[^\n]*|/\*(?:[^*]|\*(?!/))*\*/')


def _comments(lm: LineMap) -> list[tuple[int, str, bool]]:
    """Comments of every source file: (offset of their line's start in the output, text, trailing?)."""
    import bisect
    where: dict[tuple[str, int], int] = {}
    per_file: dict[str, list[int]] = {}
    for idx, origin in enumerate(lm.origins):
        if origin not in where:
            where[origin] = idx
            per_file.setdefault(origin[0], []).append(origin[1])
    out = []
    for file, text in lm.sources.items():
        lines = text.split("\n")
        mapped = sorted(per_file.get(file, []))
        line = 1
        last = 0
        for m in _COMMENT_SCAN.finditer(text):
            line += text.count("\n", last, m.start())
            last = m.start()
            tok = m.group()
            if tok.startswith('"'):
                continue
            idx = where.get((file, line))
            line_start = text.rfind("\n", 0, m.start()) + 1
            # a comment after code on its line stays at the end of that line in the output
            trailing = idx is not None and text[line_start:m.start()].strip() != ""
            if idx is None:
                # a comment-only line the preprocessor dropped: it belongs to the
                # next line that survived (not to a directive, which takes its comment along)
                if lines[line - 1].lstrip().startswith("#"):
                    continue
                k = bisect.bisect_right(mapped, line)
                if k == len(mapped):
                    continue
                idx = where[(file, mapped[k])]
            out.append((lm.line_start(idx), tok, trailing))
    out.sort(key=lambda c: c[0])
    return out


def _header(text: str) -> list[str]:
    """Comments that open the file and are followed by a blank line."""
    out = []
    pos = 0
    n = len(text)
    while True:
        ws = pos
        while pos < n and text[pos] in " \t\r\n":
            pos += 1
        gap = text[ws:pos]
        if out and gap.count("\n") >= 2:
            return out          # a blank line after the block: it is the file's header
        if text.startswith("//", pos):
            end = text.find("\n", pos)
            end = n if end < 0 else end
        elif text.startswith("/*", pos):
            end = text.find("*/", pos)
            if end < 0:
                return []
            end += 2
        else:
            return out if out and gap.count("\n") >= 2 else []
        out.append(text[pos:end])
        pos = end
