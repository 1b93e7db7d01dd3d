"""The pipeline: Cg source -> GLSL for one entry and target.

    preprocess -> parse -> sema.analyze -> lower.lower -> glsl.Writer -> (glslangValidator)

once per target from `lower` on: the lowering pass decides what the target does (lower/ops.py),
the writer prints it.

Each stage reports into one Sink and the pipeline stops after a stage that
reported an error. Nothing here prints or writes files: the CLI does.
Any unexpected exception becomes an "internal error" diagnostic naming the
input, never a traceback.
"""
from __future__ import annotations

import os
import sys
from array import array
from itertools import accumulate
from .records import dataclass, field

from .diagnostics import Diagnostic, Severity, Sink, TooManyErrors
from .gcpause import gc_paused, many_files
from .preprocess import MAX_SOURCE_BYTES, Preprocessed, preprocess
from .source import LineMap

STAGES = ("vertex", "fragment", "geometry", "tess_control", "tess_eval")


@dataclass
class Result:
    path: str
    entry: str
    target: str
    stage: str | None = None
    glsl: str | None = None
    reflection: dict | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    line_map: LineMap | None = None
    line_spans: list = field(default_factory=list)
    validated: bool = False

    @property
    def ok(self) -> bool:
        return self.glsl is not None and not any(d.is_error for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.is_error]


class Source:
    """One Cg file, preprocessed once and translated for any number of entries and targets."""

    def __init__(self, text: str, path: str = "<input>", *, defines=None, include_dirs=(), include_root=None):
        self.path = path
        self.text = text
        self.pre: Preprocessed | None = None
        self.pre_diags: list[Diagnostic] = []
        self._tree = None             # (module, diagnostics) of the one parse; sema only sees copies of it
        self._shared = False          # the tree shares nodes with other Sources' (syntax/decl_memo.py): never in place
        self._bracket_depth: int | None = None  # _nesting(pre.text), worked out once for all the translations
        self._layout = None           # the writer's glsl.printer.CommentLayout, the same for every translation
        if len(text) > MAX_SOURCE_BYTES:
            self.pre_diags.append(Diagnostic(Severity.ERROR, f"source is larger than {MAX_SOURCE_BYTES} bytes",
                                             code="limit", file=path))
            return
        with gc_paused():       # see _GC_NOTE: pcpp's tokens all stay alive until it ends too
            try:
                self.pre = preprocess(text, path, defines=defines, include_dirs=include_dirs,
                                      include_root=include_root)
                self.pre_diags = list(self.pre.diagnostics)
            except Exception as e:  # pragma: no cover - defensive
                self.pre_diags.append(_internal(e, path))

    def nesting(self) -> int:
        """The deepest bracket nesting of the preprocessed text (a scan of it: once a Source)."""
        if self._bracket_depth is None:
            self._bracket_depth = _nesting(self.pre.text)
        return self._bracket_depth

    @property
    def line_map(self) -> LineMap | None:
        return self.pre.line_map if self.pre else None

    def parse(self, sink: Sink):
        """The syntax tree of the preprocessed text (None where it does not parse), for finding entry points.

        Parsed once: every translation checks its own working copy of this tree (syntax/tree_copy.py: the
        top level at once, a function body when sema reaches it), so the tree returned here stays as
        parsed, and callers must leave it so. A tree with syntax errors is not kept (it is None)."""
        if self.pre is None or not self.pre.ok:
            return None
        return self._parse(sink)

    def _parse(self, sink: Sink):
        if self._tree is not None:
            module, diags = self._tree
            for d in diags:
                sink.add(d)
            return module
        start = len(sink.items)
        memo = _decl_memo()
        if memo is not None:
            module, self._shared = memo.parse_shared(self.pre.text, sink)
        else:
            from .syntax.parser import parse
            module = parse(self.pre.text, sink)
        if module is not None and not any(d.is_error for d in sink.items[start:]):
            self._tree = (module, list(sink.items[start:]))
        return module

    def translate(self, entry: str, *, stage: str | None = None, target: str = "330",
                  max_errors: int = 20, naming=None, options=None, uniform_defaults: str = "const",
                  last: bool = False) -> Result:
        return self.translate_targets(entry, [target], stage=stage, max_errors=max_errors, naming=naming,
                                      options=options, uniform_defaults=uniform_defaults, last=last)[0]

    def translate_targets(self, entry: str, targets: list[str], *, stage: str | None = None,
                          max_errors: int = 20, naming=None, options=None,
                          uniform_defaults: str = "const", last: bool = False) -> list[Result]:
        """Parse and check once, then write each target.

        The Source parses once for all its translations, and each checks a copy of that tree
        (syntax/tree_copy.py). `last=True` says no translation of this Source follows: this one
        checks the parsed tree itself and the Source lets it go (no copy, no second tree alive; a
        later translation would parse again); a tree from the declaration memo, which shares nodes
        with other files' trees, is checked through a copy then too.

        `naming`: an interface naming profile (glsl.retroarch.RetroArchNaming) that renames the
        entry point's interface for a host; it lowers the checked program once, before writing.
        `options`: cgc-style profile options of geometry and tessellation programs (`TRIANGLE_OUT`,
        `Vertices=6`; sema/stages.py).
        `uniform_defaults`: "const" or "uniform", what a global uniform with a default becomes on a
        target without uniform initializers (interface.Interface.global_uniforms).

        Checking and writing recurse over the syntax tree. A program nested deeper than
        Python's default recursion allows (a flat sum of thousands of terms, a thousand
        nested blocks) is translated again in a thread with a large stack and recursion
        limit (see deep_call), so only nesting beyond sema's MAX_DEPTH is an error."""
        with gc_paused():       # see _GC_NOTE
            try:
                if self.pre is not None and self.nesting() > DIRECT_DEEP_NESTING:
                    # surely too deep for the default limit: no first attempt that fails half-way
                    return deep_call(self._translate_targets, entry, targets, stage, max_errors, naming, deep=True,
                                     options=options, uniform_defaults=uniform_defaults, last=last)
                return self._translate_targets(entry, targets, stage, max_errors, naming, deep=False,
                                               options=options, uniform_defaults=uniform_defaults, last=last)
            except _TooDeepForDefaults:
                return deep_call(self._translate_targets, entry, targets, stage, max_errors, naming, deep=True,
                                 options=options, uniform_defaults=uniform_defaults, last=last)

    def _translate_targets(self, entry, targets, stage, max_errors, naming, deep: bool, options=None,
                           uniform_defaults: str = "const", last: bool = False) -> list[Result]:
        results = [Result(self.path, entry, t, line_map=self.line_map) for t in targets]
        if self.pre is None or any(d.is_error for d in self.pre_diags):
            for r in results:
                r.diagnostics = list(self.pre_diags)
            return results
        from .glsl import targets as tg
        for r in results:
            if r.target not in tg.TARGETS and not (naming is not None and r.target == naming.target.name):
                r.diagnostics = [Diagnostic(Severity.ERROR, f"unknown target '{r.target}' "
                                            f"(choose from {', '.join(tg.TARGETS)})", code="usage")]
        sink = Sink(max_errors)
        sink.items.extend(d for d in self.pre_diags)
        prog = None
        try:
            from .sema.check import analyze
            module = self._parse(sink)
            if module is not None and not sink.has_errors:
                if last and not self._shared:
                    self._tree = None     # sema's to annotate; a retry in deep_call parses again
                    prog = analyze(module, entry, stage, sink, options)
                else:
                    if last:              # a tree sharing nodes with the memo's other hand-outs: read-only
                        self._tree = None
                    from .syntax.tree_copy import WorkingCopy
                    work = WorkingCopy(module)
                    prog = analyze(work.module, entry, stage, sink, options, work=work)
            if prog is not None and naming is not None and not sink.has_errors:
                naming.lower(prog, lambda span, msg: sink.warning(span, msg, code="host"),
                             lambda span, msg: sink.error(span, msg, code="host"))
        except TooManyErrors:
            sink.items.append(Diagnostic(Severity.ERROR, f"too many errors ({max_errors}); stopping",
                                         code="limit", file=self.path))
        except RecursionError:
            if not deep:
                raise _TooDeepForDefaults()
            sink.items.append(Diagnostic(Severity.ERROR, "program nested too deeply to analyse", code="limit",
                                         file=self.path))
        except Exception as e:
            sink.items.append(_internal(e, self.path))
        front = list(sink.items)
        for r in results:
            if r.diagnostics:
                continue
            r.diagnostics = list(front)
            if prog is None or any(d.is_error for d in front):
                continue
            r.stage = prog.stage
            self._write(prog, r, max_errors, naming, deep, uniform_defaults)
        if prog is not None:
            prog.release()      # see _GC_NOTE
            if last:
                # the tree goes with the Source (freeing half a million nodes costs ~0.07 s a MiB):
                # a one-shot `translate FILE` exits first (quick.py), a batch drops each Source in turn
                self._spent = prog
        return results

    def _write(self, prog, r: Result, max_errors: int, naming=None, deep: bool = True,
               uniform_defaults: str = "const"):
        from .glsl import targets as tg
        from .glsl.printer import CommentLayout
        from .glsl.writer import Unsupported, Writer
        from .lower.lower import lower
        sink = Sink(max_errors)
        w = None
        try:
            target = naming.target if naming is not None and r.target == naming.target.name else tg.get(r.target)
            plan = lower(prog, target)
            if self._layout is None:      # the items' spans are the parsed tree's in every translation
                self._layout = CommentLayout(prog.module.items, self.pre.comments, self.pre.header_comments,
                                             self.pre.line_map)
            w = Writer(prog, target, sink, self.pre.comments, self.pre.header_comments,
                       self.pre.line_map, naming=naming, parameters=self.pre.parameters,
                       uniform_defaults=uniform_defaults, plan=plan, layout=self._layout)
            out = w.write()
        except (Unsupported, TooManyErrors):
            out = None
        except RecursionError:
            if not deep:
                raise _TooDeepForDefaults()
            sink.error(None, "program nested too deeply to write", code="limit")
            out = None
        except Exception as e:
            sink.items.append(_internal(e, self.path))
            out = None
        if w is not None:
            w.iface = None      # the writer and its interface refer to each other: a cycle (_GC_NOTE)
        r.diagnostics += sink.items
        if out is not None and not sink.has_errors:
            r.glsl = out.text
            r.reflection = out.reflection
            r.line_spans = out.line_spans


def for_files(n: int) -> None:
    """A process about to translate `n` files: where there is more than one, the include cache and the
    declaration memo are turned on, so the headers the files share are preprocessed and parsed once
    (for a single file recording them would only cost), and the cyclic collector runs less often
    (gcpause.many_files)."""
    if n > 1:
        many_files()
        from . import include_cache
        include_cache.enable()
        from .syntax import decl_memo
        decl_memo.enable()


def _decl_memo():
    """syntax/decl_memo.py where a process turned it on (it is imported only then: a cold start parses once)."""
    m = sys.modules.get("cg2glsl.syntax.decl_memo")
    if m is None:
        if os.environ.get("CG2GLSL_DECL_MEMO") != "1":
            return None
        from .syntax import decl_memo as m
    return m if m.enabled() else None


def attach_validation(r: Result, v) -> None:
    """Fold glslangValidator's verdict on our own output into `r`.

    A translation that succeeds must validate; when it does not, that is our
    bug, and it is reported as an internal error pointing at the Cg line
    that produced the failing GLSL line.
    """
    r.validated = True
    if v.failure:
        r.diagnostics.append(Diagnostic(Severity.ERROR, v.failure, code="validator", file=r.path))
        r.glsl = None
        return
    for m in v.messages:
        span = r.line_spans[m.line - 1] if m.line and 0 < m.line <= len(r.line_spans) else None
        glsl_line = ""
        if m.line and r.glsl:
            lines = r.glsl.split("\n")
            if 0 < m.line <= len(lines):
                glsl_line = lines[m.line - 1].strip()
        notes = [f"generated GLSL line {m.line}: {glsl_line}"] if m.line else []
        if m.severity == "error":
            notes.append("cg2glsl produced GLSL that glslangValidator rejects: this is a cg2glsl bug, "
                         "please report it with this input")
            r.diagnostics.append(Diagnostic(Severity.ERROR, f"internal error: GLSL {r.target} validation failed: "
                                            f"{m.text}", span, notes, code="internal", file=None if span else r.path))
        else:
            r.diagnostics.append(Diagnostic(Severity.WARNING, f"glslang: {m.text}", span, notes, code="validator",
                                            file=None if span else r.path))
    if not v.ok:
        r.glsl = None
        if not any(d.is_error for d in r.diagnostics):
            r.diagnostics.append(Diagnostic(Severity.ERROR, f"internal error: GLSL {r.target} validation failed",
                                            code="internal", file=r.path))


# _GC_NOTE: a translation allocates hundreds of thousands of small objects that all stay
# alive until it ends (tokens, AST, types); CPython's cyclic collector would traverse them
# again and again as they accumulate, which made a 1 MiB program quadratic (38 s instead of
# 3 s). The collector is paused during a translation and resumed after it.
# What a translation leaves behind should then go by reference counting, not wait for the collector:
# the first collection after the pause walks every object the pause let accumulate (0.2 s after a
# 1 MiB program). So the cycles sema makes (a symbol and its declaration) are broken when the last
# target is written (Program.release), and so is the writer's with its interface.


class _TooDeepForDefaults(Exception):
    """Recursion ran out at Python's default limit: translate again with deep_call."""


# Brackets nested deeper than this go straight to deep_call (the default recursion limit gives
# out at about 250 nested blocks or 350 nested parentheses); shallower programs that still run out
# (a flat sum of thousands of terms is a deep tree without brackets) are retried there.
DIRECT_DEEP_NESTING = 200
# every byte but a bracket (deleted), and the brackets as steps up (1) or down (255: -1 as a signed byte)
_NOT_BRACKETS = bytes(c for c in range(256) if chr(c) not in "[](){}")
_STEPS = bytes.maketrans(b"([{)]}", b"\x01\x01\x01\xff\xff\xff")


def _nesting(text: str) -> int:
    """The deepest nesting of brackets in `text` (comments included: erring high costs only a thread).
    The brackets are picked out at C speed (UTF-8 encodes no other character with a bracket's byte)."""
    brackets = text.encode("utf-8", "surrogatepass").translate(None, _NOT_BRACKETS)
    if len(brackets) <= 2 * DIRECT_DEEP_NESTING:
        return len(brackets) // 2
    return max(accumulate(array("b", brackets.translate(_STEPS))), default=0)


DEEP_RECURSION_LIMIT = 400_000
DEEP_STACK_BYTES = 1 << 30       # reserved address space; only the pages a deep program touches are used


def deep_call(fn, *args, **kwargs):
    """fn(*args, **kwargs) in a thread with a 1 GiB stack and a recursion limit of 400,000.

    The limit is process-wide in CPython, so it is raised only for the call (and only if
    lower). Enough for sema's MAX_DEPTH (sema/check.py) of nesting in every stage."""
    import threading
    box: dict = {}

    def run():
        try:
            box["value"] = fn(*args, **kwargs)
        except BaseException as e:      # re-raised in the caller's thread
            box["error"] = e
    old_limit = sys.getrecursionlimit()
    old_stack = threading.stack_size()
    try:
        threading.stack_size(DEEP_STACK_BYTES)
        sys.setrecursionlimit(max(old_limit, DEEP_RECURSION_LIMIT))
        t = threading.Thread(target=run, name="cg2glsl-deep")
        t.start()
    finally:
        threading.stack_size(old_stack)
    try:
        t.join()
    finally:
        sys.setrecursionlimit(old_limit)
    if "error" in box:
        raise box["error"]
    return box["value"]


def preload() -> None:
    """Import every stage and load the grammar now: before worker processes are forked, so
    they share it instead of each importing sema and the writer on its first file."""
    from .glsl import targets, writer  # noqa: F401
    from .sema import check  # noqa: F401
    from .syntax.parser import get_parser
    get_parser()


def _internal(e: BaseException, path: str) -> Diagnostic:
    import traceback                 # only on this path: it costs every start otherwise
    tb = traceback.extract_tb(e.__traceback__)
    where = f" at {tb[-1].filename.rsplit('/', 1)[-1]}:{tb[-1].lineno}" if tb else ""
    return Diagnostic(Severity.ERROR, f"internal compiler error: {type(e).__name__}: {e}{where}",
                      notes=[f"this is a bug in cg2glsl; please report it with the input file {path}"],
                      code="internal", file=path)


def compile(text: str, *, path: str = "<input>", entry: str = "main", stage: str | None = None,
            target: str = "330", defines=None, include_dirs=(), include_root=None,
            validate: bool = False, options=None) -> Result:
    """Translate one Cg entry point to GLSL. `validate=True` also runs glslangValidator."""
    r = Source(text, path, defines=defines, include_dirs=include_dirs,
               include_root=include_root).translate(entry, stage=stage, target=target, options=options, last=True)
    if validate and r.ok:
        from .tools import glslang
        attach_validation(r, glslang.validate(r.stage, r.glsl))
    return r
