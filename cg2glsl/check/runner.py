"""Checking files: one Job (a file and its settings) -> one FileReport.

`check_file` never raises: a read error, a compiler bug or a failing tool
becomes an Issue of that file and the others go on. `run_jobs` spreads Jobs
over worker processes (fork where available) and gives each file a time
limit: a file that exceeds it is reported as timed out and its worker is
replaced, so one hostile input cannot stall a CI run. Results come back in
the order of the Jobs whatever the number of workers.
"""
from __future__ import annotations

import dataclasses
import gc
import multiprocessing
import os
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field

from ..gcpause import gc_paused
from ..preprocess import MAX_SOURCE_BYTES


@dataclass
class Job:
    path: str
    targets: list[str]
    entries: list[str] | None = None              # None: discover
    stages: dict[str, str] = field(default_factory=dict)
    defines: dict[str, str] = field(default_factory=dict)
    include_dirs: list[str] = field(default_factory=list)
    include_root: str | None = None
    link_pairs: list[tuple[str, str]] | None = None  # None: pair one vertex with one fragment entry
    validate: bool = True
    link: bool = False
    render: bool = False
    max_errors: int = 20
    uniform_defaults: str = "const"               # translate's --uniform-defaults
    keep_glsl: bool = False                       # --out-dir: bring the GLSL back in FileReport.glsl
    # Validation left to run_jobs, which validates the GLSL of many files in one
    # glslangValidator process (starting one per file costs more than the check itself).
    defer_validation: bool = False


@dataclass
class Issue:
    severity: str            # "error" | "warning" | "note"
    message: str
    file: str
    line: int | None = None
    column: int | None = None
    code: str = ""
    rendered: str = ""       # the compiler's own formatting: file:line:col, source line, caret, notes
    notes: list[str] = field(default_factory=list)
    end_column: int | None = None
    includes: list[dict] = field(default_factory=list)   # "In file included from": [{"file", "line"}], innermost first

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    @property
    def internal(self) -> bool:
        return self.code == "internal"


@dataclass
class Case:
    """One entry for one target ("translate"), one linked pair ("link") or one smoke frame ("render")."""
    kind: str
    entry: str
    target: str
    stage: str | None = None
    ok: bool = False
    issues: list[Issue] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def name(self) -> str:
        stage = f"{self.stage}, " if self.stage else ""
        what = {"translate": "", "link": "link ", "render": "render "}[self.kind]
        return f"{what}{self.entry} ({stage}GLSL {self.target})"


@dataclass
class FileReport:
    path: str
    cases: list[Case] = field(default_factory=list)
    issues: list[Issue] = field(default_factory=list)   # about the file itself (unreadable, no entry, timed out)
    entries: list[tuple[str, str | None]] = field(default_factory=list)
    geometry: list[str] = field(default_factory=list)    # geometry programs seen (not checked)
    seconds: float = 0.0
    unvalidated: list = field(default_factory=list, repr=False)   # (case index, Result) awaiting glslang
    glsl: dict = field(default_factory=dict, repr=False)          # (entry, target) -> (stage, GLSL), Job.keep_glsl

    @property
    def ok(self) -> bool:
        return not any(i.is_error for i in self.issues) and all(c.ok for c in self.cases)

    def all_issues(self):
        yield from self.issues
        for c in self.cases:
            yield from c.issues


# ----------------------------------------------------------------------------- one file

def _issue(d, line_map, path) -> Issue:
    from ..diagformat import record
    r = record(d, line_map, default_file=path)
    return Issue(r["severity"], r["message"], r["file"], r["line"], r["column"], d.code, r["rendered"],
                 r["notes"], r["end_column"], r["includes"])


def _plain(path, message, severity="error", code="check", notes=()) -> Issue:
    text = f"{path}: {severity}: {message}" + "".join(f"\n{path}: note: {n}" for n in notes)
    return Issue(severity, message, path, code=code, rendered=text, notes=list(notes))


def read_source(path: str) -> str:
    size = os.path.getsize(path)
    if size > MAX_SOURCE_BYTES:
        raise _Refused(f"file is larger than {MAX_SOURCE_BYTES} bytes ({size} bytes); not checked", "limit")
    with open(path, "rb") as fh:
        data = fh.read()
    from ..preprocess import read_text
    return read_text(data)


class _Refused(Exception):
    def __init__(self, message, code):
        super().__init__(message)
        self.code = code


def check_file(job: Job) -> FileReport:
    """Translate, validate, link and render one file as `job` says. Never raises."""
    t0 = time.perf_counter()
    rep = FileReport(job.path)
    with gc_paused():      # as compiler._GC_NOTE: all of a file's objects live until it is done (discovery's parse too)
        try:
            _check(job, rep)
        except _Refused as e:
            rep.issues.append(_plain(job.path, str(e), code=e.code))
        except OSError as e:
            rep.issues.append(_plain(job.path, f"cannot read: {e.strerror or e}", code="io"))
        except Exception as e:  # a bug in cg2glsl or in this command: say so, keep going
            tb = traceback.extract_tb(e.__traceback__)
            where = f" at {tb[-1].filename.rsplit('/', 1)[-1]}:{tb[-1].lineno}" if tb else ""
            rep.issues.append(_plain(job.path, f"internal error: {type(e).__name__}: {e}{where}", code="internal",
                                     notes=[f"this is a bug in cg2glsl; please report it with the input file {job.path}"]))
    rep.seconds = time.perf_counter() - t0
    return rep


def _check(job: Job, rep: FileReport) -> None:
    from ..compiler import Source, attach_validation
    from ..diagnostics import Sink
    from .discover import entry_points, geometry_programs

    text = read_source(job.path)
    src = Source(text, job.path, defines=job.defines, include_dirs=job.include_dirs, include_root=job.include_root)
    if src.pre is None or any(d.is_error for d in src.pre_diags):
        rep.issues.extend(_issue(d, src.line_map, job.path) for d in src.pre_diags)
        return
    if job.entries is not None:
        entries = [(e, job.stages.get(e)) for e in job.entries]
    else:
        sink = Sink(job.max_errors)
        try:
            module = src.parse(sink)          # kept for the first entry's translation
        except Exception:
            module = None     # TooManyErrors and the like: the diagnostics say why
        if module is None:
            rep.issues.extend(_issue(d, src.line_map, job.path) for d in src.pre_diags + sink.items)
            if not any(d.is_error for d in sink.items):
                rep.issues.append(_plain(job.path, "cannot parse the file to find its entry points"))
            return
        entries = [(name, job.stages.get(name, stage)) for name, stage in entry_points(module)]
        rep.geometry = geometry_programs(module)
        if not entries:
            rep.issues.append(_plain(job.path, "no entry points found (no function with binding semantics, "
                                     "none named main): nothing checked", severity="note", code="no-entry"))
            return
    rep.entries = entries

    results = []
    for i, (entry, stage) in enumerate(entries):
        t = time.perf_counter()
        rs = src.translate_targets(entry, stage_targets(job.targets, stage), stage=stage, max_errors=job.max_errors,
                                   uniform_defaults=job.uniform_defaults, last=i == len(entries) - 1)
        dt = (time.perf_counter() - t) / max(1, len(rs))
        results.extend((r, dt) for r in rs)
        if i < len(entries) - 1:
            gc.collect(0)     # paused by check_file: this entry's cycles go now (the young ones only: cheap)

    deferred = job.validate and job.defer_validation and not (job.link or job.render)
    if job.validate and not deferred:
        from ..tools import glslang
        ok = [r for r, _ in results if r.ok]
        if ok:
            for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
                attach_validation(r, v)

    for r, dt in results:
        if job.keep_glsl and r.ok:
            rep.glsl[(r.entry, r.target)] = (r.stage, r.glsl)
        if deferred and r.ok:
            rep.unvalidated.append((len(rep.cases), r))
        rep.cases.append(_case(job, r, dt))

    if job.link:
        _link(job, rep, results)
    if job.render:
        _render(job, rep, results)


def stage_targets(targets: list[str], stage: str | None) -> list[str]:
    """The targets that have `stage` (geometry: 1.50 / ES 3.2, or 1.x with GL_EXT_geometry_shader4;
    tessellation: 4.00 / ES 3.2); 450 when none of them does."""
    from ..glsl import targets as tg
    if stage not in ("geometry", "tess_control", "tess_eval"):
        return targets
    kept = [t for t in targets if t in tg.TARGETS and tg.TARGETS[t].stage_support(stage)]
    return kept or ["450"]


def _case(job: Job, r, seconds: float) -> Case:
    case = Case("translate", r.entry, r.target, r.stage, r.ok, seconds=seconds)
    case.issues = [_issue(d, r.line_map, job.path) for d in r.diagnostics]
    if not r.ok and not any(i.is_error for i in case.issues):
        case.issues.append(_plain(job.path, f"{r.entry}: translation for GLSL {r.target} failed", code="internal"))
    return case


VALIDATE_BATCH = 64


def validate_deferred(jobs: list[Job], reports: list[FileReport], workers: int = 1, batch: int = 0) -> None:
    """Validate every deferred translation of `reports`, `batch` (default VALIDATE_BATCH * workers)
    shaders at a time, in up to `workers` glslangValidator processes side by side."""
    from ..compiler import attach_validation
    from ..tools import glslang
    by_path = {j.path: j for j in jobs}
    todo = [(rep, idx, r) for rep in reports for idx, r in rep.unvalidated]
    step = batch or VALIDATE_BATCH * max(1, workers)
    for start in range(0, len(todo), step):
        chunk = todo[start:start + step]
        for (rep, idx, r), v in zip(chunk, glslang.validate_many([(r.stage, r.glsl) for _, _, r in chunk],
                                                                 jobs=workers)):
            attach_validation(r, v)
            seconds = rep.cases[idx].seconds
            rep.cases[idx] = _case(by_path.get(rep.path) or Job(rep.path, []), r, seconds)
    for rep in reports:
        rep.unvalidated = []


class _EarlyValidation:
    """Validation of the files already checked, in a thread, from the moment a worker finds no
    file left to take: glslangValidator then runs on the core that worker freed, beside the
    workers still busy, instead of after all of them. run_jobs validates the files that were
    still being checked then, beside this thread if it is not done."""

    def __init__(self, jobs: list[Job], workers: int):
        self.jobs, self.workers = jobs, workers
        self.thread = None
        self.claimed: set[int] = set()      # id() of the reports the thread validates
        self.error: BaseException | None = None

    def start(self, done: list[FileReport]) -> None:
        if self.thread is not None or self.workers < 2:
            return
        todo = [rep for rep in done if rep.unvalidated]
        if not todo:
            return
        import threading

        def run():
            try:       # batches as big as the end's, in workers - 1 processes: the workers still busy have the rest
                validate_deferred(self.jobs, todo, self.workers - 1, batch=VALIDATE_BATCH * self.workers)
            except BaseException as e:    # ValidatorMissing and the like: raised again by join()
                self.error = e
        self.claimed = {id(rep) for rep in todo}
        self.thread = threading.Thread(target=run, name="cg2glsl-validate", daemon=True)
        self.thread.start()

    def join(self) -> None:
        if self.thread is not None:
            self.thread.join()
            if self.error is not None:
                raise self.error


def _pairs(job: Job, rep: FileReport, results) -> list[tuple[str, str]]:
    """Named pairs, else the file's one vertex and one fragment entry (none when a geometry program sits between)."""
    if job.link_pairs is not None:
        return list(job.link_pairs)
    if rep.geometry:
        return []
    stages: dict[str, str] = {}
    for r, _ in results:
        if r.stage:
            stages.setdefault(r.entry, r.stage)
    vs = [e for e, s in stages.items() if s == "vertex"]
    fs = [e for e, s in stages.items() if s == "fragment"]
    return [(vs[0], fs[0])] if len(vs) == 1 and len(fs) == 1 else []


def _gl_context():
    """The shared GL context and the targets it runs, or (None, reason)."""
    try:
        from ..render import harness
        ctx = harness.get_context()
        return ctx, harness.supported_targets(ctx)
    except Exception as e:
        return None, f"{type(e).__name__}: {e}"


def _link(job: Job, rep: FileReport, results) -> None:
    from ..tools import glslang
    by = {(r.entry, r.target): r for r, _ in results}
    ctx = None
    for vname, fname in _pairs(job, rep, results):
        for target in job.targets:
            v, f = by.get((vname, target)), by.get((fname, target))
            case = Case("link", f"{vname}+{fname}", target, None)
            t = time.perf_counter()
            if v is None or f is None:
                missing = vname if v is None else fname
                case.issues.append(_plain(job.path, f"cannot link {vname} with {fname}: no entry '{missing}' checked",
                                          code="link"))
            elif not (v.ok and f.ok):
                case.issues.append(_plain(job.path, f"not linked: {vname} or {fname} failed to translate for "
                                          f"GLSL {target}", severity="note", code="link"))
                case.ok = True     # the translation failure is already counted
            elif v.stage != "vertex" or f.stage != "fragment":
                case.issues.append(_plain(job.path, f"cannot link {vname} ({v.stage}) with {fname} ({f.stage}): "
                                          "a pair is [vertex, fragment]", code="link"))
            else:
                problems = []
                if job.validate:
                    res = glslang.link(v.glsl, f.glsl)
                    if res.failure or not res.ok:
                        detail = res.failure or "; ".join(m.text for m in res.messages if m.severity == "error")
                        problems.append(f"glslangValidator -l: {detail or 'link failed'}")
                if ctx is None:
                    ctx, supported = _gl_context()
                if ctx is not None and target in supported:
                    try:
                        ctx.program(vertex_shader=v.glsl, fragment_shader=f.glsl).release()
                    except Exception as e:
                        problems.append(f"OpenGL link: {_gl_error(e)}")
                for p in problems:
                    case.issues.append(_plain(job.path, f"{vname} and {fname} (GLSL {target}) do not link: {p}",
                                              code="link"))
                case.ok = not problems
            case.seconds = time.perf_counter() - t
            rep.cases.append(case)


def _gl_error(e: Exception) -> str:
    """The driver's own error lines of a moderngl exception, once each."""
    lines = [l.strip().rstrip(".") for l in str(e).splitlines() if "error" in l.lower()]
    lines = list(dict.fromkeys(l for l in lines if l and l.lower() != "glsl linker failed"))
    return "; ".join(lines[:3]) or (str(e).strip().splitlines() or [type(e).__name__])[0]


def _render(job: Job, rep: FileReport, results) -> None:
    from ..render import harness
    ctx, supported = _gl_context()
    for r, _ in results:
        if not r.ok or r.stage != "fragment":
            continue
        case = Case("render", r.entry, r.target, r.stage)
        t = time.perf_counter()
        if ctx is None:
            case.ok = True
            case.issues.append(_plain(job.path, f"render skipped: no OpenGL context ({supported})",
                                      severity="note", code="render"))
        elif r.target not in supported:
            case.ok = True
            case.issues.append(_plain(job.path, f"render skipped: this OpenGL context does not run GLSL {r.target}",
                                      severity="note", code="render"))
        else:
            try:
                import numpy as np
                res = harness.render_fullscreen(ctx, harness.Program(r.glsl, r.reflection), size=(8, 8),
                                                allow_missing=True)
                case.ok = True
                if not np.isfinite(res.raw).all():
                    case.issues.append(_plain(job.path, f"{r.entry} (GLSL {r.target}): the smoke frame has NaN or "
                                              "infinite pixels (uniforms are zero)", severity="warning",
                                              code="render"))
            except Exception as e:
                case.issues.append(_plain(job.path, f"{r.entry} (GLSL {r.target}) does not render: {_gl_error(e)}",
                                          code="render"))
        case.seconds = time.perf_counter() - t
        rep.cases.append(case)


# ----------------------------------------------------------------------------- many files

def _worker(conn, files: int = 1) -> None:
    # SIGTERM unwinds like an exception, so temporary folders are removed and
    # a running glslangValidator is killed by subprocess on the way out.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # What the parent loaded (grammar, tables, modules) is never garbage: out of the collector's
    # sight, a collection does not walk it, nor copy its pages for writing the GC's own headers.
    gc.freeze()
    from ..compiler import for_files
    for_files(files)     # the headers the files share are preprocessed and parsed once a worker
    try:
        while True:
            item = conn.recv()
            if item is None:
                return
            idx, job = item
            conn.send((idx, check_file(job)))
    except (EOFError, KeyboardInterrupt, BrokenPipeError):
        return


class _Slot:
    def __init__(self, mp, files: int = 1):
        self.conn, child = mp.Pipe()
        self.proc = mp.Process(target=_worker, args=(child, files), daemon=True)
        self.proc.start()
        child.close()
        self.idx: int | None = None
        self.started = 0.0

    def stop(self, graceful: bool = True) -> None:
        try:
            if graceful:
                self.conn.send(None)
                self.proc.join(2)
        except OSError:
            pass
        if self.proc.is_alive():
            self.proc.terminate()
            self.proc.join(3)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join()
        self.conn.close()


def _context(gl: bool):
    """fork (fast, shares the loaded parser); but a process holding a GL context must not fork
    (EGL drivers deadlock in the child), so jobs that render or link start from a clean forkserver."""
    methods = multiprocessing.get_all_start_methods()
    if gl and "forkserver" in methods:
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(["cg2glsl.check.runner", "cg2glsl.compiler", "cg2glsl.syntax.parser"])
        return ctx
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def run_jobs(jobs: list[Job], *, workers: int = 1, timeout: float | None = 60.0, on_done=None) -> list[FileReport]:
    """Check every Job; `timeout` seconds per file (None or 0: no limit, and with one worker, in-process)."""
    if not jobs:
        return []
    jobs = [dataclasses.replace(j, defer_validation=True) if j.validate and not (j.link or j.render) else j
            for j in jobs]
    early = _EarlyValidation(jobs, workers)
    reports = _run_jobs(jobs, workers=workers, timeout=timeout, on_done=on_done, on_idle=early.start)
    validate_deferred(jobs, [rep for rep in reports if rep.unvalidated and id(rep) not in early.claimed], workers)
    early.join()
    return reports


def _run_jobs(jobs: list[Job], *, workers: int, timeout: float | None, on_done, on_idle=None) -> list[FileReport]:
    files = len({j.path for j in jobs})
    if workers <= 1 and not timeout:
        from ..compiler import for_files
        for_files(files)
        out = []
        for job in jobs:
            out.append(check_file(job))
            if on_done:
                on_done(out[-1])
        return out
    # Load the parser and the later stages once, so forked workers share them (not import them each).
    try:
        from ..compiler import preload
        preload()
    except Exception:
        pass
    mp = _context(any(j.render or j.link for j in jobs))
    results: list[FileReport | None] = [None] * len(jobs)
    slots = [_Slot(mp, files) for _ in range(min(workers, len(jobs)))]
    from .. import worksplit
    # each worker's own run first: files that share headers together, the costliest first
    order, runs = worksplit.plan([(j.path, j.include_dirs) for j in jobs], len(slots))
    from multiprocessing.connection import wait

    def give(i):
        slot = slots[i]
        pos = worksplit.take(runs, i)
        idx = None if pos is None else order[pos]
        if idx is not None:
            slot.idx = idx
            slot.started = time.monotonic()
            slot.conn.send((slot.idx, jobs[slot.idx]))
        else:
            slot.idx = None
            if on_idle:          # no file left for this worker: what is done can be validated now
                on_idle([r for r in results if r is not None])

    def finish(idx, rep):
        results[idx] = rep
        if on_done:
            on_done(rep)

    try:
        for i in range(len(slots)):
            give(i)
        while any(s.idx is not None for s in slots):
            busy = [s for s in slots if s.idx is not None]
            wait_for = None
            if timeout:
                wait_for = max(0.0, min(s.started + timeout for s in busy) - time.monotonic())
            ready = wait([s.conn for s in busy], timeout=wait_for)
            for i, s in enumerate(slots):
                if s.idx is None:
                    continue
                if s.conn in ready:
                    try:
                        idx, rep = s.conn.recv()
                        finish(idx, rep)
                        give(i)
                        continue
                    except (EOFError, OSError):
                        code = s.proc.exitcode
                        s.proc.join(1)
                        code = s.proc.exitcode if code is None else code
                        if code == -signal.SIGKILL:    # the system's doing (the OOM killer), not a bug
                            issue = _plain(jobs[s.idx].path, "the worker checking this file was killed (out of "
                                           "memory?)", code="killed",
                                           notes=["fewer --jobs, or more memory for the container, may let it finish"])
                        else:
                            issue = _plain(jobs[s.idx].path, "internal error: the worker checking this file died "
                                           f"(exit status {code})", code="internal",
                                           notes=[f"please report it with the input file {jobs[s.idx].path}"])
                        finish(s.idx, FileReport(jobs[s.idx].path, issues=[issue]))
                elif timeout and time.monotonic() - s.started >= timeout:
                    finish(s.idx, FileReport(jobs[s.idx].path, seconds=timeout, issues=[_plain(
                        jobs[s.idx].path, f"checking this file took longer than {timeout:g} s; stopped "
                        "(a macro that expands without end? raise --timeout if it is just large)", code="timeout")]))
                else:
                    continue
                s.stop(graceful=False)
                slots[i] = _Slot(mp, files)
                give(i)
    finally:
        for s in slots:
            s.stop()
    return [r for r in results if r is not None]
