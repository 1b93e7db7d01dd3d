"""The C preprocessor step: Cg source -> (preprocessed text, LineMap, pragmas).

cgc runs a standard C preprocessor over Cg; so do we, with pcpp (a maintained
pure-Python C99 preprocessor) rather than one of our own. pcpp writes
`#line N "file"` markers; we strip them into a LineMap so every later
diagnostic points at the user's file and line, not at the expanded text.

Includes resolve as cgc and C compilers resolve them: `#include "x"` relative
to the including file's folder, then the -I dirs; `#include <x>` in the -I dirs
only; `..` is fine. Confinement is opt-in (`include_root`): an include that
resolves outside that folder is refused. Limits guard against hostile input:
include depth (cycles) and the size of the expanded text.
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
_DEFINE = re.compile(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_]\w*)", re.M)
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
class Parameter:
    """`#pragma parameter NAME "label" default min max [step]`: a tunable constant RetroArch shows in its menu.
    The numbers keep their spelling (`text`) for the output's own #pragma line."""
    name: str
    label: str
    default: float
    min: float
    max: float
    step: float | None
    text: str                 # the normalised pragma text: parameter NAME "label" 0.5 0.0 1.0 0.05

    def as_json(self) -> dict:
        return {"name": self.name, "label": self.label, "default": self.default, "min": self.min,
                "max": self.max, "step": self.step}


_PARAMETER = re.compile(r'^parameter\s+([A-Za-z_]\w*)\s+"([^"]*)"\s*(.*)$')
_NUMBER = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?[fF]?$")


def parameters(pragmas, diags: list[Diagnostic]) -> list[Parameter]:
    """The `#pragma parameter` lines among `pragmas`; a name's first line wins, as in RetroArch."""
    out: dict[str, Parameter] = {}
    for file, line, text in pragmas:
        if not re.match(r"parameter\b", text):
            continue
        m = _PARAMETER.match(text)
        nums = re.sub(r"//.*|/\*.*?\*/", " ", m.group(3)).split() if m else []
        if not m or len(nums) not in (3, 4) or not all(_NUMBER.match(n) for n in nums):
            diags.append(Diagnostic(Severity.WARNING, "malformed #pragma parameter (expected NAME \"label\" "
                                    "default min max [step]); ignored", code="pragma", file=file, line=line))
            continue
        name, label = m.group(1), m.group(2)
        if name in out:
            continue
        vals = [float(n.rstrip("fF")) for n in nums]
        out[name] = Parameter(name, label, vals[0], vals[1], vals[2], vals[3] if len(vals) > 3 else None,
                              f'parameter {name} "{label}" ' + " ".join(nums))
    return list(out.values())


@dataclass
class Preprocessed:
    text: str
    line_map: LineMap
    pragmas: list[tuple[str, int, str]] = field(default_factory=list)   # (file, line, text)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    includes: list[str] = field(default_factory=list)
    # Comments of the original files, at the preprocessed offset of their line, and whether
    # code precedes them on it (comments in directives, before one, and in inactive #if branches drop out).
    comments: list[tuple[int, str, bool]] = field(default_factory=list)
    # The file's opening comment block (a licence, a description), when a blank line
    # separates it from what follows: it heads the GLSL output rather than the first function.
    header_comments: list[str] = field(default_factory=list)
    # RetroArch's `#pragma parameter NAME "label" default min max [step]` lines, in order
    parameters: list["Parameter"] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)


def read_text(data: bytes) -> str:
    """A source file's bytes as text: UTF-8 (a BOM dropped), else Latin-1 (any byte is a Latin-1 character)."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    return text[1:] if text.startswith("\ufeff") else text


def preprocess(text: str, path: str, *, defines: dict[str, str] | None = None,
               include_dirs: list[str] | tuple[str, ...] = (), include_root: str | None = None) -> Preprocessed:
    defines = dict(defines or {})
    text = _normalize(text)
    if not _needs_pcpp(text, defines):
        lm = LineMap.identity(text, path)
        lm.macros = frozenset(defines)
        return Preprocessed(text, lm, comments=_comments(lm), header_comments=_header(text))
    try:
        from pcpp import OutputDirective, Action
        from .pcpp_fast import LEXED, MARK, Fast, Mark, install
        install()
        from . import include_cache      # only where pcpp runs (a cold start without directives needs neither)
    except ImportError as e:  # pragma: no cover - a dependency of the package
        lm = LineMap.identity(text, path)
        return Preprocessed(text, lm, diagnostics=[Diagnostic(Severity.ERROR, f"preprocessor unavailable: {e}")])

    diags: list[Diagnostic] = []
    sources: dict[str, str] = {path: text}
    includes: list[str] = []
    # the folder a quoted include of the main file is searched in first (stdin: the working directory)
    base_dir = os.path.dirname(path) if path and not path.startswith("<") else ""
    root = os.path.realpath(include_root) if include_root else None
    # each include's file -> the name it is shown by (the including file's folder or the -I dir, joined
    # with the name as written), and the chain of (file, line) #include directives that brought it in
    reals: dict[str, str] = {}

    def real_path(file):
        """os.path.realpath, once a name a call (pcpp names a file again at each of its #includes)."""
        r = reals.get(file)
        if r is None:
            r = reals[file] = os.path.realpath(file)
        return r

    display: dict[str, str] = {real_path(path): path} if path else {}
    events: list[tuple[str, tuple]] = []          # (real path of the file opened, its include chain)

    def shown(file):
        """pcpp names files by absolute path; show the user's spelling."""
        if not file:
            return path
        return display.get(real_path(file), file)

    recorders: list[include_cache.Recorder] = []     # the headers being recorded, outermost first
    config = (tuple(include_dirs), root)

    class _Cpp(Fast):
        keep_lines = True          # each output line holds code of its source line only (see Fast)

        def on_error(self, file, line, msg):
            m = re.match(r"Could not evaluate expression due to (\w+)\((.*)\) \(passed to evaluator: '(.*)'\)$", msg)
            if m:
                msg = f"malformed #if expression '{m.group(3).strip()}'"
            elif msg.startswith("Unterminated "):
                msg = f"unterminated {msg[len('Unterminated '):].strip()} (missing #endif)"
            diags.append(Diagnostic(Severity.ERROR, msg, code="preprocess", file=shown(file), line=line or None,
                                    included_from=tuple(self.chain)))
            self.return_code += 1

        chain: list[tuple[str, int]] = []    # the #include directives being processed, outermost first
        _outside = None                        # this include resolved outside the include root

        def include(self, tokens, original_line):
            # C: a quoted include searches the including file's folder, not the folders of the
            # files that included it (pcpp searches them all): keep only the innermost one
            saved, self.temp_path = self.temp_path, self.temp_path[:1]
            first = original_line[0] if original_line else None
            self._name = tokens[0].value[1:-1] if tokens and tokens[0].type == self.t_STRING else None
            self._outside = None
            self.chain.append((shown(first.source) if first is not None else path,
                               first.lineno if first is not None else 0))
            try:
                yield from super().include(tokens, original_line)
            finally:
                self.chain.pop()
                self.temp_path = saved

        def on_file_open(self, is_system_include, includepath):
            try:
                data, real, name = self._open(is_system_include, includepath)
            except BaseException:
                self._note(include_cache.Opened(includepath, include_cache._stat(includepath)), None)
                raise
            self._note(include_cache.Opened(includepath, include_cache._stat(includepath), data, real, name),
                       tuple(self.chain))
            return io.StringIO(data)

        def _open(self, is_system_include, includepath):
            real = real_path(includepath)
            if self._outside is not None:
                raise IOError("resolves outside the include root")   # the first match decides, as in C
            if is_system_include and not include_dirs:
                raise IOError("no -I folders")                         # pcpp would look in the working dir
            if root is not None and os.path.isfile(real) and not (real == root or real.startswith(root + os.sep)):
                self._outside = real
                raise IOError("resolves outside the include root")
            if self.include_depth >= MAX_INCLUDE_DEPTH:
                self._too_deep = True
                raise IOError("include nested too deeply")
            if os.path.isfile(real) and os.path.getsize(real) > MAX_SOURCE_BYTES:
                raise IOError("file too large")
            with open(includepath, "rb") as fh:
                data = _normalize(read_text(fh.read()))
            return data, real, self._display_name(includepath)

        def _note(self, o, chain):
            """A file an #include opened (chain: its include chain) or tried to (chain None): its effects
            on what preprocess() returns, and a note for every header being recorded for the cache."""
            if chain is not None:
                display.setdefault(o.real, o.display)
                sources[o.includepath] = o.data
                includes.append(o.includepath)
                events.append((o.real, chain))
            for rec in recorders:
                rec.opened.append(include_cache.Opened(o.includepath, o.stat, o.data, o.real, o.display,
                                                       (chain or ())[rec.chain_len:]))
                if o.data is not None and include_cache.volatile(o.data):
                    rec.clean = False

        # ---- headers seen before in the same state are replayed (include_cache.py says when)
        def file_tokens(self, input, source=None, abssource=None):
            if self.include_depth == 0 or not include_cache.enabled() or include_cache.volatile(input):
                return super().file_tokens(input, source, abssource)
            return self._cached(input, source, abssource)

        def _cached(self, input, source, abssource):
            k = include_cache.key(self, input, source, abssource, shown(abssource), config)
            hit = include_cache.lookup(k, self.macros, self.include_once)
            if hit is not None and self.expanded_tokens + hit.expanded <= self.token_budget:
                mark = Mark("replay", hit.capture)
                yield mark                  # write() writes the header's text at once where it can
                if mark.used:
                    self._replay(hit)
                    return
                # not here (see pcpp_fast.Capture): processed afresh, and the entry it has is kept
            rec = include_cache.Recorder(len(self.chain))
            if not recorders:              # look-ups are noted only while some header is being recorded
                self.macros = include_cache.logged(self.macros, recorders, "macros")
                self.include_once = include_cache.logged(self.include_once, recorders, "once")
            recorders.append(rec)
            macros0, once0 = dict(self.macros), dict(self.include_once)
            n_diags, rc, exp0, counter0 = len(diags), self.return_code, self.expanded_tokens, self.countermacro
            start, finished = Mark("start"), False
            try:
                yield start                 # write() keeps the text of what follows, up to the end mark
                yield from super().file_tokens(input, source, abssource)
                yield Mark("end")
                finished = True
            finally:
                recorders.remove(rec)
                if not recorders:
                    self.macros, self.include_once = dict(self.macros), dict(self.include_once)
            cap = start.capture
            if not (finished and hit is None and cap is not None and cap.text is not None and rec.clean
                    and len(diags) == n_diags
                    and self.return_code == rc and self.countermacro == counter0):
                return
            last = self.lastdirective
            include_cache.store(k, include_cache.Entry(
                rec.macro_deps, rec.once_deps, cap,
                {n: m for n, m in self.macros.items() if dict.get(macros0, n) is not m},
                [n for n in macros0 if not dict.__contains__(self.macros, n)],
                {p: g for p, g in self.include_once.items() if not dict.__contains__(once0, p)
                 or dict.get(once0, p) != g}, rec.opened,
                self.expanded_tokens - exp0, (type(last), include_cache.pack(last)) if last is not None else None))

        def _replay(self, e):
            for rec in recorders:          # a header being recorded depends on what this one looked up
                rec.took(e)
            for n in e.removed:
                self.macros.pop(n, None)
            self.macros.update(e.defined)
            self.include_once.update(e.once)
            self.expanded_tokens += e.expanded
            here = tuple(self.chain)
            for o in e.opened:
                self._note(o, here + o.chain if o.data is not None else None)
            if e.lastdirective is not None:
                self.lastdirective = include_cache.unpack(*e.lastdirective)

        def _display_name(self, found):
            """The include as the user would spell it: the folder it was found in, joined with its name."""
            name = self._name
            if name is not None and not os.path.isabs(name):
                includer = self.chain[-1][0] if self.chain else path
                here = os.path.dirname(includer) if includer and not includer.startswith("<") else ""
                for d in [here, *include_dirs]:
                    cand = os.path.normpath(os.path.join(d, name))
                    if os.path.abspath(cand) == os.path.abspath(found):
                        return cand
            return found

        def on_include_not_found(self, is_malformed, is_system_include, curdir, includepath):
            d = self.lastdirective
            where = dict(file=shown(d.source), line=d.lineno) if d is not None else {}
            if getattr(self, "_too_deep", False):
                msg = (f"#include \"{includepath}\" nested more than {MAX_INCLUDE_DEPTH} levels deep "
                       "(an include cycle?)")
            elif is_malformed:
                msg = f"malformed #include {includepath}"
            elif self._outside is not None:
                msg = f"#include \"{includepath}\" resolves outside the include root {include_root}"
            elif is_system_include:
                msg = (f"cannot open include file <{includepath}> (searched the -I dirs)" if include_dirs else
                       f"cannot open include file <{includepath}> (an #include <...> searches only -I dirs; "
                       "none given)")
            else:
                msg = (f"cannot open include file \"{includepath}\" (searched the including file's folder"
                       + (" and the -I dirs" if include_dirs else "") + ")")
            diags.append(Diagnostic(Severity.ERROR, msg, code="include",
                                    included_from=tuple(self.chain[:-1]), **where))
            self.return_code += 1
            raise OutputDirective(Action.IgnoreAndRemove)

        expanded_tokens = 0

        def expanding(self, n):
            # pcpp builds each expansion in memory before anything is written, so an
            # exponential macro (#define A1 A0 A0 ... 30 levels) must be stopped here
            self.expanded_tokens += n
            if self.expanded_tokens > self.token_budget or time.monotonic() > self.deadline:
                raise _TooLarge()

        def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
            words = "".join(t.value for t in toks).strip()
            if directive.value == "error":
                diags.append(Diagnostic(Severity.ERROR, f"#error {words}", code="preprocess",
                                        file=shown(directive.source), line=directive.lineno,
                                        included_from=tuple(self.chain)))
                return True
            if directive.value == "warning":
                diags.append(Diagnostic(Severity.WARNING, f"#warning {words}", code="preprocess",
                                        file=shown(directive.source), line=directive.lineno,
                                        included_from=tuple(self.chain)))
                return True
            return None   # #pragma, #line, anything else: pass through

    cpp = _Cpp()
    if include_cache.enabled():
        cpp.lex_store = LEXED
    # every line's tokens pass through expand_macros once: the budget is the source's share plus a margin
    cpp.token_budget = MAX_EXPANSION_TOKENS + 2 * len(text)
    cpp.deadline = time.monotonic() + MAX_PREPROCESS_SECONDS
    cpp.line_directive = "#line"
    cpp.compress = 0
    for d in include_dirs:
        cpp.add_path(d)
    for name, value in defines.items():
        cpp.define(f"{name} {value}")
    out = _BudgetedOutput()
    try:
        cpp.parse(text, source=path, ignore={MARK})
        cpp.write(out)
    except _TooLarge:
        diags.append(Diagnostic(Severity.ERROR, f"macro expansion exceeds {MAX_EXPANDED_CHARS} characters "
                                f"or {cpp.token_budget} tokens or {MAX_PREPROCESS_SECONDS:g} s (a recursive or exponential macro?)",
                                code="limit", file=path))
    except RecursionError:
        diags.append(Diagnostic(Severity.ERROR, "macro expansion nested too deeply", code="limit", file=path))
    except Exception as e:  # pcpp raises plain exceptions on some malformed input
        diags.append(Diagnostic(Severity.ERROR, f"preprocessor failed: {e}", code="preprocess", file=path))
    expanded, origins, chains, pragmas = _strip_markers(out.getvalue(), path, shown, events, real_path)
    sources = {shown(p): t for p, t in sources.items()}
    macros = frozenset(defines).union(*(_scan(t)[2] for t in sources.values()))
    lm = LineMap(expanded, origins, sources, chains, macros)
    params = parameters(pragmas, diags)
    return Preprocessed(expanded, lm, pragmas, diags, includes, _comments(lm), _header(text), params)


def _needs_pcpp(text: str, defines) -> bool:
    """False where pcpp could only change what no later stage sees, so the text is used as it is.

    Without a directive (`#`), a line splice (`\\`), a trigraph (`??`), a predefined macro
    (`__FILE__`, `__DATE__`, `__PCPP__`...: all begin with `__`) or a -D name among its words,
    pcpp's output is the input with trailing blanks dropped and runs of blank lines replaced by
    `#line` markers: the same lines, tokens and comments, so the same GLSL and diagnostics
    (tests/unit/test_preprocess_fast_path.py compares both ways on NVIDIA's examples). pcpp
    numbers lines differently only where the text holds a line separator other than LF (form
    feed, vertical tab, U+2028...: Python's splitlines), and there the identity map is the right one."""
    if "#" in text or "\\" in text or "??" in text or "__" in text:
        return True
    return bool(defines) and any(m.group() in defines for m in _WORD.finditer(text))


_WORD = re.compile(r"[A-Za-z_]\w*")


def _normalize(text: str) -> str:
    """CRLF (and old-Mac CR) line ends as LF, a UTF-8 BOM dropped: as cgc reads them."""
    if text.startswith("\ufeff"):
        text = text[1:]
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


class _TooLarge(Exception):
    pass


class _BudgetedOutput(io.StringIO):
    """pcpp's write() target that stops a runaway expansion."""
    written = 0

    def write(self, s):
        self.written += len(s)
        if self.written > MAX_EXPANDED_CHARS:
            raise _TooLarge()
        return super().write(s)

    def room(self) -> int:
        """Characters that may still be written (pcpp_fast.Fast.write asks before a header's text)."""
        return MAX_EXPANDED_CHARS - self.written

    def writelines(self, parts):
        """A line at once (pcpp_fast.Fast.write), stopping exactly where token-by-token writes would."""
        try:
            s = "".join(parts)
        except TypeError:
            s = None
        if s is None or self.written + len(s) > MAX_EXPANDED_CHARS:
            for p in parts:
                self.write(p)
            return
        self.written += len(s)
        super().write(s)


def _strip_markers(text: str, path: str, shown, events, realpath):
    """Remove #line markers and #pragma lines; return (text, origins, include chains, pragmas).

    A marker naming another file either enters the next file opened (`events`, in order; a file
    that printed nothing has no marker) or returns to one of the files that included this one.
    `shown` and `realpath` are preprocess()'s, which look each file name up once a call.
    """
    origins: list[tuple[str, int]] = []
    chains: list[tuple] = []
    pragmas: list[tuple[str, int, str]] = []
    lines_out: list[str] = []
    file, line = path, 1
    chain: tuple = ()
    next_event = 0
    for raw in text.split("\n"):
        stripped = raw.lstrip()
        if stripped.startswith("#"):
            m = _LINE_MARKER.match(raw)
            if m:
                line = int(m.group(1))
                if m.group(2) is not None:
                    marker = m.group(2).replace("\\\\", "\\")
                    new = shown(marker)      # preprocess's shown and realpath look each file up once
                    if new != file:
                        up = [k for k, (f, _l) in enumerate(chain) if f == new]
                        if up:
                            chain = chain[:up[-1]]
                        else:
                            real = realpath(marker)
                            for k in range(next_event, len(events)):
                                if events[k][0] == real:
                                    chain, next_event = events[k][1], k + 1
                                    break
                    file = new
                continue
            pm = _PRAGMA.match(raw)
            if pm:
                pragmas.append((file, line, pm.group(1).strip()))
                lines_out.append("")
                origins.append((file, line))
                chains.append(chain)
                line += 1
                continue
        lines_out.append(raw)
        origins.append((file, line))
        chains.append(chain)
        line += 1
    return "\n".join(lines_out), origins, chains, pragmas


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
        found, directives, _names = _scan(text)
        mapped = sorted(per_file.get(file, []))
        for line, tok, code_before, last_line in found:
            idx = where.get((file, line))
            # a comment after code on its line stays at the end of that line in the output
            trailing = idx is not None and code_before
            if idx is None:
                # a comment-only line the preprocessor dropped: it belongs to the next line that survived
                k = bisect.bisect_right(mapped, line)
                if k == len(mapped):
                    continue
                # a directive between: the comment annotates it, or sits in an inactive #if branch
                d = bisect.bisect_right(directives, last_line)
                if d < len(directives) and directives[d] < mapped[k]:
                    continue
                idx = where[(file, mapped[k])]
            out.append((lm.line_start(idx), tok, trailing))
    out.sort(key=lambda c: c[0])
    return out


_SCANS: dict[str, tuple] = {}        # a text's comments, directive lines and #define names (headers repeat)
_SCANNED = [0]
MAX_SCANNED_CHARS = 8_000_000


def _scan(text: str) -> tuple:
    """What of a source file's text _comments and the macro names need, a pure function of the text:
    its comments outside directive lines as (line, text, code before it on its line?, its last line),
    the lines that are directives (outside block comments), and the names it #defines."""
    got = _SCANS.pop(text, None)
    if got is not None:
        _SCANS[text] = got           # the most recently used last: the oldest goes first
        return got
    lines = text.split("\n")
    found = []
    inside = set()      # lines a block comment continues on: a `#` there is no directive
    line = 1
    last = 0
    for m in _COMMENT_SCAN.finditer(text):
        tok = m.group()
        line += text.count("\n", last, m.start())
        last = m.start()
        if tok.startswith('"'):
            continue
        nl = tok.count("\n")
        if tok.startswith("/*") and nl:
            inside.update(range(line + 1, line + nl + 1))
        if lines[line - 1].lstrip().startswith("#"):
            continue        # a directive's comment goes with it (a #pragma kept in the output included)
        line_start = text.rfind("\n", 0, m.start()) + 1
        found.append((line, tok, text[line_start:m.start()].strip() != "", line + nl))
    directives = [i for i, ln in enumerate(lines, 1) if ln.lstrip().startswith("#") and i not in inside]
    got = (found, directives, frozenset(_defined_names(text, inside)))
    while _SCANS and _SCANNED[0] + len(text) > MAX_SCANNED_CHARS:
        oldest = next(iter(_SCANS))
        del _SCANS[oldest]
        _SCANNED[0] -= len(oldest)
    if len(text) <= MAX_SCANNED_CHARS:
        _SCANS[text] = got
        _SCANNED[0] += len(text)
    return got


def _defined_names(text: str, inside: set):
    """The names the text's #define lines name, but for lines a block comment continues on (`inside`)."""
    line, last = 1, 0
    for m in _DEFINE.finditer(text):
        line += text.count("\n", last, m.start())
        last = m.start()
        if line not in inside:
            yield m.group(1)


def _header(text: str) -> list[str]:
    """Comments that open the file and are followed by a blank line or a directive (gone from the output)."""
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
            return out if out and text.startswith("#", pos) else []
        out.append(text[pos:end])
        pos = end
