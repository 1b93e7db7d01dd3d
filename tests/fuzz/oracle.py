"""One fuzz case -> a verdict, under a time budget.

Verdicts:
    ok           every target translated and passed glslangValidator
    unsupported  some target failed with only "unsupported" diagnostics (a clean refusal)
    rejected     the compiler reported ordinary errors (fine for mutated input; a finding for generated programs)
    internal     an "internal compiler error" diagnostic, GLSL that glslangValidator rejects (code "internal")
                 or makes it crash or hang (code "validator"), or a line in the output a GLSL loader acts on
    crash        an exception escaped the compiler (a traceback)
    hang         the compiler used more than its budget of CPU time on the case (CPU, not wall-clock
                 time: a busy machine must not turn slow cases into "hangs"); validation is not counted

`run_case` does one case from start to end; the long run (run.py) calls `translate` per case and
`validate_all` once for the GLSL of many cases, then `classify`.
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


def translate(text: str, entry: str = "main", stage: str | None = None, *, path: str = "fuzz.cg",
              targets=TARGETS, budget: float = 10.0):
    """The compiler on one case under a budget of CPU time: (results, None, seconds), or (None, a crash or
    hang Verdict, seconds) when an exception escaped it (a traceback) or the budget ran out."""
    t0 = time.perf_counter()
    old = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, budget)
    try:
        results = Source(text, path).translate_targets(entry, list(targets), stage=stage, last=True)
    except _Hang:
        return None, Verdict("hang", time.perf_counter() - t0, [f"no result within {budget:g} s of CPU time"]), 0.0
    except BaseException as e:  # noqa: BLE001 - a fuzzer reports everything
        if isinstance(e, KeyboardInterrupt):
            raise
        return None, Verdict("crash", time.perf_counter() - t0, ["".join(traceback.format_exception(e))]), 0.0
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)
    return results, None, time.perf_counter() - t0


def to_validate(results) -> list:
    """The translations glslangValidator must accept."""
    return [r for r in results if r.ok]


def validate_all(items: list[tuple[str, str]]) -> list:
    """glslangValidator on many (stage, GLSL) pairs in one process; where the tool itself failed (a crash or
    a timeout takes the whole batch down), each of them again on its own, so the failure names its shader."""
    from cg2glsl.tools import glslang
    if not items:
        return []
    vals = glslang.validate_many(items)
    if len(items) > 1 and any(v.failure for v in vals):
        vals = [glslang.validate_many([it])[0] for it in items]
    return vals


def classify(results, validations, seconds: float, path: str = "fuzz.cg") -> Verdict:
    """The verdict on a translated case, given glslangValidator's word on each of to_validate(results)."""
    for r, v in zip(to_validate(results), validations):
        attach_validation(r, v)
    msgs = []
    kind = "ok"
    for r in results:
        if r.ok and r.glsl and _loader_lines(r.glsl):
            kind = "internal"
            msgs.append(f"[{r.target}] a GLSL loader would act on: {_loader_lines(r.glsl)[:3]}")
        for d in r.diagnostics:
            if d.is_error:
                msgs.append(f"[{r.target}] " + render(d, r.line_map, default_file=path))
        # "validator": glslangValidator crashed or hung on our output (it reads any GLSL)
        if any(d.code in ("internal", "validator") for d in r.diagnostics):
            kind = "internal"
        elif not r.ok and kind != "internal":
            only_unsupported = all(d.code == "unsupported" for d in r.diagnostics if d.is_error)
            if only_unsupported and any(d.is_error for d in r.diagnostics):
                kind = "unsupported" if kind == "ok" else kind
            else:
                kind = "rejected"
    return Verdict(kind, seconds, msgs)


def run_case(text: str, entry: str = "main", stage: str | None = None, *, path: str = "fuzz.cg",
             targets=TARGETS, budget: float = 10.0, validate: bool = True) -> Verdict:
    """One case from start to end: translated, its GLSL validated (one glslangValidator process), judged."""
    results, bad, seconds = translate(text, entry, stage, path=path, targets=targets, budget=budget)
    if bad:
        return bad
    vals = validate_all([(r.stage, r.glsl) for r in to_validate(results)]) if validate else []
    return classify(results, vals, seconds, path)
