"""One fuzz case -> a verdict, under a time budget.

Verdicts:
    ok           every target translated and passed glslangValidator
    unsupported  some target failed with only "unsupported" diagnostics (a clean refusal)
    rejected     the compiler reported ordinary errors (fine for mutated input; a finding for generated programs)
    internal     an "internal compiler error" diagnostic, or GLSL that glslangValidator rejects (code "internal")
    crash        an exception escaped the compiler (a traceback)
    hang         the case used more than its budget of CPU time (CPU, not wall-clock time: a busy
                 machine must not turn slow cases into "hangs")
"""
from __future__ import annotations

import re
import signal
import time
import traceback
from dataclasses import dataclass, field

from cg2glsl.compiler import Source, attach_validation
from cg2glsl.diagnostics import render

TARGETS = ["110", "330", "300es"]
BAD = ("internal", "crash", "hang")


class _Hang(BaseException):
    """Not an Exception: the compiler's own `except Exception` must not swallow it."""


@dataclass
class Verdict:
    kind: str
    seconds: float
    messages: list[str] = field(default_factory=list)

    @property
    def bad(self) -> bool:
        return self.kind in BAD


def _alarm(*_):
    raise _Hang()


_DIRECTIVE = re.compile(r"^\s*#\s*(include|version|extension)\b")


def _loader_lines(glsl: str) -> list[str]:
    """Lines a directive-scanning loader acts on beyond the writer's own #version (line 1) and #extension lines."""
    lines = glsl.split("\n")
    return [l for i, l in enumerate(lines) if _DIRECTIVE.match(l)
            and not (i == 0 and l.startswith("#version ")) and not l.startswith("#extension GL_")]


def run_case(text: str, entry: str = "main", stage: str | None = None, *, path: str = "fuzz.cg",
             targets=TARGETS, budget: float = 10.0, validate: bool = True) -> Verdict:
    t0 = time.perf_counter()
    old = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, budget)
    try:
        results = Source(text, path).translate_targets(entry, list(targets), stage=stage)
        if validate:
            from cg2glsl.tools import glslang
            ok = [r for r in results if r.ok]
            if ok:
                for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
                    attach_validation(r, v)
    except _Hang:
        return Verdict("hang", time.perf_counter() - t0, [f"no result within {budget:g} s of CPU time"])
    except BaseException as e:  # noqa: BLE001 - a fuzzer reports everything
        if isinstance(e, KeyboardInterrupt):
            raise
        return Verdict("crash", time.perf_counter() - t0, ["".join(traceback.format_exception(e))])
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)
    dt = time.perf_counter() - t0
    msgs = []
    kind = "ok"
    for r in results:
        if r.ok and r.glsl and _loader_lines(r.glsl):
            kind = "internal"
            msgs.append(f"[{r.target}] a GLSL loader would act on: {_loader_lines(r.glsl)[:3]}")
        for d in r.diagnostics:
            if d.is_error:
                msgs.append(f"[{r.target}] " + render(d, r.line_map, default_file=path))
        if any(d.code == "internal" for d in r.diagnostics):
            kind = "internal"
        elif not r.ok and kind != "internal":
            only_unsupported = all(d.code == "unsupported" for d in r.diagnostics if d.is_error)
            if only_unsupported and any(d.is_error for d in r.diagnostics):
                kind = "unsupported" if kind == "ok" else kind
            else:
                kind = "rejected"
    return Verdict(kind, dt, msgs)
