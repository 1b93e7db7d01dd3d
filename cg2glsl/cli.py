"""cg2glsl command line.

    cg2glsl translate FILE.cg --entry main --target 330 -o out.frag
    cg2glsl validate out.frag shader.cg
    cg2glsl render frag.cg --entry main -o out.png
    cg2glsl diff a.png b.png --heatmap d.png

Exit codes (exits.py): 0 success, 1 the input has errors, 2 usage, 3 a tool
or the system failed. Outputs are written through outputs.py. Only this
module prints, and diagnostics always go through `diagnostics.render`
(diagformat.py for colour, JSON and SARIF); heavy imports (numpy, moderngl)
happen inside the commands that need them, so `translate` starts fast.
"""
from __future__ import annotations

import json
import os
import sys

import click

from . import __version__
from .exits import ENVIRONMENT, FAILED, TABLE, USAGE, CommandError
from .inputs import mirrored_paths, read_source as _read_source
from .sema.stages import STAGES

from .glsl.targets import TARGETS

TARGET_NAMES = tuple(TARGETS)          # every target of the table (150, 400, 320es included)
EXT = {"vertex": "vert", "fragment": "frag", "geometry": "geom", "tess_control": "tesc", "tess_eval": "tese"}
GLSL_STAGES = {".vert": "vertex", ".vs": "vertex", ".frag": "fragment", ".fs": "fragment", ".geom": "geometry",
               ".tesc": "tess_control", ".tese": "tess_eval"}


def _targets(values) -> list[str]:
    out = []
    for v in values:
        for t in v.split(","):
            t = t.strip().lower()
            if not t:
                continue
            if t not in TARGET_NAMES:
                raise click.BadParameter(f"'{t}' is not one of {', '.join(TARGET_NAMES)}", param_hint="--target")
            if t not in out:
                out.append(t)
    return out or ["330"]


def _defines(values) -> dict[str, str]:
    from .preprocess import parse_defines
    try:
        return parse_defines(values)
    except ValueError as e:
        raise click.BadParameter(str(e), param_hint="-D")


class _Diags:
    """Where a command's diagnostics go: text on stderr as they come (coloured when --color says
    so), or one JSON / SARIF document on stderr when the command ends (diagformat.py)."""

    def __init__(self, fmt: str = "text", color: str = "auto"):
        self.fmt = fmt
        self.color_choice = color
        self.color: bool | None = None        # decided at the first diagnostic: nothing to import otherwise
        self.records: list[dict] = []
        self.seen: set = set()

    def result(self, result, *, quiet_warnings=False) -> int:
        """A translation's diagnostics, each once (one Cg warning, several targets); the error count."""
        from .diagnostics import render
        n = 0
        for d in result.diagnostics:
            n += d.is_error
            if quiet_warnings and not d.is_error:
                continue
            text = render(d, result.line_map, default_file=result.path)
            if text in self.seen:
                continue
            self.seen.add(text)
            if self.fmt == "text":
                self.text(text)
            else:
                from .diagformat import record
                self.records.append(record(d, result.line_map, default_file=result.path, rendered=text))
        return n

    def plain(self, severity, message, *, file=None, line=None, code=""):
        from .diagformat import plain_record
        rec = plain_record(severity, message, file=file, line=line, code=code)
        if self.fmt == "text":
            self.text(rec["rendered"])
        else:
            self.records.append(rec)

    def text(self, text: str) -> None:
        if self.color is None:
            from .diagformat import use_color
            self.color = use_color(self.color_choice, sys.stderr)
        if self.color:
            from .diagformat import colorize
            text = colorize(text)
        click.echo(text, err=True, color=self.color or None)   # click strips colour off a non-terminal

    def summary(self, text: str) -> None:
        if self.fmt == "text":
            click.echo(text, err=True)

    def finish(self) -> None:
        if self.fmt == "json":
            from .diagformat import as_json
            click.echo(as_json(self.records), err=True, nl=False)
        elif self.fmt == "sarif":
            from .diagformat import as_sarif
            click.echo(as_sarif(self.records), err=True, nl=False)
        self.records = []


def _diag_options(f):
    f = click.option("--color", type=click.Choice(["auto", "always", "never"]), default="auto",
                     show_default=True, help="Colour diagnostics (auto: on a terminal, unless NO_COLOR is set).")(f)
    return click.option("--diagnostics-format", "diag_format", type=click.Choice(["text", "json", "sarif"]),
                        default="text", show_default=True,
                        help="Diagnostics on stderr as compiler text, one JSON document or SARIF 2.1.0.")(f)


class _Group(click.Group):
    # Commands imported only when used, so `translate` does not pay for `check`'s imports.
    LAZY = {"check": ("cg2glsl.check", "check"), "preset": ("cg2glsl.preset.command", "preset")}

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(self.LAZY))

    def get_command(self, ctx, name):
        if name in self.LAZY and name not in self.commands:
            import importlib
            module, attr = self.LAZY[name]
            self.add_command(getattr(importlib.import_module(module), attr), name)
        cmd = super().get_command(ctx, name)
        if cmd is not None and not cmd.epilog:
            cmd.epilog = EXIT_HELP        # every subcommand's --help ends with the one exit table
        return cmd

    def invoke(self, ctx):
        from .outputs import OutputError
        try:
            return super().invoke(ctx)
        except (OutputError, CommandError) as e:
            click.echo(str(e), err=True)
            ctx.exit(e.exit_code)
        except KeyboardInterrupt:       # click would say "Aborted!" and exit 1; outputs.py has cleaned up
            click.echo("interrupted", err=True)
            ctx.exit(130)

    def main(self, *args, **kwargs):
        try:
            return super().main(*args, **kwargs)
        except KeyboardInterrupt:
            click.echo("interrupted", err=True)
            sys.exit(130)
        except BrokenPipeError:  # `cg2glsl translate x.cg | head`: not an error of ours
            try:
                sys.stdout = open(os.devnull, "w")
            except OSError:
                pass
            sys.exit(1)


UNIFORM_DEFAULTS = ("const", "uniform")
UNIFORM_DEFAULTS_HELP = ("A global with an initializer is a uniform with a default in Cg. On targets without "
                         "uniform initializers (110, 300es, 320es, 100es): 'const' makes a global one a constant "
                         "(a host that never sets it still gets the default; entry parameters and #pragma "
                         "parameters stay uniforms), 'uniform' keeps it a uniform the host must set (its "
                         "default is in --reflect).")

EXIT_HELP = "\b\n" + TABLE       # \b: click prints the table as it is, unwrapped


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]}, epilog=EXIT_HELP)
@click.version_option(__version__, prog_name="cg2glsl")
def main():
    """Translate NVIDIA Cg vertex, fragment, geometry and tessellation programs to readable, validated GLSL.

    Targets: 110 (compatibility), 120, 150 (core, geometry shaders), 330 (core, the default), 400
    (tessellation shaders), 450, 300es (OpenGL ES 3.0), 320es (ES 3.2: geometry and tessellation) and 100es
    (OpenGL ES 2.0 / WebGL 1). Every output is checked with glslangValidator unless --no-validate is given.
    """


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False, allow_dash=True))
@click.option("--entry", "-e", default="main", show_default=True,
              help="Entry function; 'auto' translates every entry point found in each file (as `check` does).")
@click.option("--stage", "-s", type=click.Choice(STAGES),
              help="Program stage (inferred from the entry's profile modifiers or output semantics when omitted).")
@click.option("--target", "-t", "targets", multiple=True, metavar="TARGET",
              help="110, 120, 150, 330, 400, 450, 300es, 320es or 100es; repeat or comma-separate for several "
                   "[default: 330].")
@click.option("-o", "--output", type=click.Path(dir_okay=False, allow_dash=True),
              help="Output file ('-' for stdout; the default for one file and one target).")
@click.option("--out-dir", type=click.Path(file_okay=False),
              help="Write FILE.ENTRY.vert|frag|geom|tesc|tese per input (one folder per target when several).")
@click.option("--reflect", type=click.Path(dir_okay=False), help="Write the interface as JSON (one output).")
@click.option("--reflect-all", is_flag=True, help="With --out-dir: write a .json beside each output.")
@click.option("--root", type=click.Path(file_okay=False),
              help="With --out-dir: mirror input paths relative to DIR [default: the inputs' common folder].")
@click.option("-D", "defines", multiple=True, metavar="NAME[=VALUE]", help="Define a preprocessor macro.")
@click.option("-I", "include_dirs", multiple=True, type=click.Path(file_okay=False), help="Add an include folder.")
@click.option("--include-root", type=click.Path(file_okay=False),
              help="Refuse any #include that resolves outside this folder.")
@click.option("--no-validate", is_flag=True, help="Do not run glslangValidator.")
@click.option("--max-errors", default=20, show_default=True, type=click.IntRange(1, 1000))
@click.option("--quiet", "-q", is_flag=True, help="Print errors only, no warnings.")
@click.option("--jobs", "-j", default=1, show_default=True, type=click.IntRange(1, 256),
              help="Translate files in N processes (output order stays the input order).")
@click.option("--max-vertices", type=click.IntRange(1, 1024), metavar="N",
              help="Geometry programs: most vertices one invocation emits (when the program does not bound it).")
@click.option("--po", "--profile-option", "profile_options", multiple=True, metavar="OPTION",
              help="A cgc profile option for geometry/tessellation entries: TRIANGLE_OUT, Vertices=6, PATCH_4...")
@click.option("--uniform-defaults", type=click.Choice(UNIFORM_DEFAULTS), default="const", show_default=True,
              help=UNIFORM_DEFAULTS_HELP)
@_diag_options
def translate(files, entry, stage, targets, output, out_dir, reflect, reflect_all, root, defines, include_dirs,
              include_root, no_validate, max_errors, quiet, jobs, max_vertices, profile_options, uniform_defaults,
              diag_format, color):
    """Translate Cg FILES to GLSL.

    Every file and target is translated and its diagnostics printed; the
    outputs are written together only when all succeeded, else none is.
    """
    from .compiler import attach_validation
    from .outputs import Outputs

    tlist = _targets(targets)
    defs = _defines(defines)
    if output and out_dir:
        raise click.UsageError("use either -o or --out-dir, not both")
    if not out_dir and (len(files) > 1 or len(tlist) > 1 or entry == "auto"):
        raise click.UsageError("several files, targets or --entry auto need --out-dir")
    if reflect and out_dir:
        raise click.UsageError("--reflect names one file; with --out-dir use --reflect-all")
    if reflect_all and not out_dir:
        raise click.UsageError("--reflect-all needs --out-dir")
    if root and not out_dir:
        raise click.UsageError("--root needs --out-dir")
    rel = mirrored_paths(files, root) if out_dir else {}

    opts = _profile_options(profile_options, max_vertices)
    work = [(path, entry, stage, tlist, defs, list(include_dirs), include_root, max_errors, opts, uniform_defaults)
            for path in files]
    if len(files) > 1:
        from .compiler import for_files
        for_files(len(files))
    if jobs > 1 and len(files) > 1:
        chunks = _translate_parallel(work, min(jobs, len(files)), validating=not no_validate)
    else:
        chunks = [_translate_one(w) for w in work]
    results = [r for chunk in chunks for r in chunk]

    if not no_validate:
        ok = [r for r in results if r.ok]
        if ok:
            from .tools import glslang
            try:
                verdicts = glslang.validate_many([(r.stage, r.glsl) for r in ok], jobs=jobs)
            except glslang.ValidatorMissing as e:
                raise CommandError(f"error: {e}", ENVIRONMENT)
            for r, v in zip(ok, verdicts):
                attach_validation(r, v)

    failed = 0
    diags = _Diags(diag_format, color)
    for r in results:
        failed += diags.result(r, quiet_warnings=quiet) > 0 or not r.ok
    diags.finish()
    if failed:
        if len(results) > 1:
            diags.summary(f"{failed} of {len(results)} translations failed; nothing written")
        _end(_failure_status(results))

    # Every output of the command is staged and committed together (outputs.py).
    with Outputs(create_under=out_dir) as out:
        if not out_dir:
            r = results[0]
            out.add(output or "-", r.glsl)
            if reflect:
                out.add(reflect, json.dumps(r.reflection, indent=2) + "\n")
        else:
            for r in results:
                folder = os.path.join(out_dir, r.target) if len(tlist) > 1 else out_dir
                base = os.path.join(folder, f"{rel[r.path]}.{r.entry}.{EXT[r.stage]}")
                out.add(base, r.glsl, origin=r.path)
                if reflect_all:
                    out.add(base + ".json", json.dumps(r.reflection, indent=2) + "\n", origin=r.path)
    _end(0)


AS_PROGRAM = False      # set by quick.main when this process is the cg2glsl program (not a caller's library)


def _end(code: int) -> None:
    """Leave translate with `code`. As the program everything is written by now, and the interpreter's
    teardown would only free the caches and trees one by one (after the 121 bench files ~70 ms at
    load 0.5, more than the commit): the process ends at once (exits.end_process, as the fast path
    does). As a library (tests, callers of cli.main), the usual exit."""
    if AS_PROGRAM:
        from .exits import end_process
        end_process(code)
    if code:
        sys.exit(code)


def _failure_status(results) -> int:
    """2 when an input could not be read, 3 when a tool failed, else 1 (exits.py)."""
    codes = {d.code for r in results for d in r.diagnostics if d.is_error}
    if "io" in codes:
        return USAGE
    if "validator" in codes:
        return ENVIRONMENT
    return FAILED


_POOL: list = []        # in a translate --jobs worker: (work, order, runs, lock, validating, worker number)


def _translate_parallel(work, workers: int, *, validating: bool) -> list:
    """Every work item's results, in order, from `workers` processes: this one and workers - 1 forked.

    Each takes the next file of its own run (files that share headers together, header-less ones
    last: worksplit.py), one file at a time (a file's cost varies 100-fold), then the last of the
    longest run left. This process is one of the workers: it has the stages loaded and its caches on
    already, and translating here instead of waiting spares a process on the cores and the pickling
    of its share of the results.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    from . import worksplit
    from .compiler import preload
    preload()                     # the grammar and every stage, shared with the forked workers
    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else None)
    order, bounds = worksplit.plan([(w[0], w[5]) for w in work], workers)
    runs, lock = ctx.Array("i", bounds, lock=False), ctx.Lock()
    shared = (work, order, runs, lock, ctx.Value("i", 1, lock=False), validating)   # numbers 1.. forked
    chunks: list = [None] * len(work)
    pool = ProcessPoolExecutor(max_workers=workers - 1, mp_context=ctx, initializer=_pool_worker, initargs=shared)
    try:
        forked = [pool.submit(_translate_run) for _ in range(workers - 1)]
        while True:
            with lock:
                pos = worksplit.take(runs, 0)
            if pos is None:
                break
            chunks[order[pos]] = _translate_one(work[order[pos]])
        for f in forked:
            for idx, results in f.result():
                chunks[idx] = results
    except BaseException as e:
        # Ctrl-C (or a worker lost): nothing is written, so the workers are stopped, not waited for
        # (one may be blocked reading an input that never ends).
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.terminate()
        pool.shutdown(wait=True, cancel_futures=True)
        from concurrent.futures.process import BrokenProcessPool
        if isinstance(e, BrokenProcessPool):      # killed from outside (the OOM killer, a container's limit)
            raise CommandError("error: a --jobs worker process was killed (out of memory?); nothing was "
                               "written", ENVIRONMENT) from None
        raise
    pool.shutdown(wait=True)
    return chunks


def _pool_worker(work, order, runs, lock, count, validating) -> None:
    from .compiler import for_files, preload
    with lock:
        number = count.value
        count.value += 1
    _POOL[:] = [work, order, runs, lock, validating, number]
    for_files(len(work))          # inherited where forked; a worker started otherwise turns them on here
    preload()


def _translate_run() -> list:
    """A pool call: translate files of this worker's run, then others' (worksplit.take), until none is
    left; [(index, results)]. Each file is taken once, whichever worker takes it."""
    from . import worksplit
    work, order, runs, lock, validating, number = _POOL
    out = []
    while True:
        with lock:
            pos = worksplit.take(runs, number)
        if pos is None:
            return out
        idx = order[pos]
        results = _translate_one(work[idx])
        for r in results:
            # What the parent does not read is not sent back (a file's line map pickles to ~50 KB):
            # the line map renders diagnostics, the line spans map validator messages onto Cg lines.
            if not validating:
                r.line_spans = []
                if not r.diagnostics:
                    r.line_map = None
        out.append((idx, results))


def _translate_one(job):
    """Translate one file for every target (a process-pool work item: plain data in and out)."""
    from .compiler import Result, Source
    from .diagnostics import Diagnostic, Severity
    path, entry, stage, tlist, defs, include_dirs, include_root, max_errors, opts, udef = job
    try:
        text = _read_source(path)
    except CommandError as e:
        msg = str(e).split(": error: ", 1)[-1]
        return [Result(path, entry, t, diagnostics=[Diagnostic(Severity.ERROR, msg, code="io", file=path)])
                for t in tlist]
    src = Source(text, path if path != "-" else "<stdin>", defines=defs, include_dirs=include_dirs,
                 include_root=include_root)
    if entry != "auto":
        return src.translate_targets(entry, tlist, stage=stage, max_errors=max_errors, options=opts,
                                     uniform_defaults=udef, last=True)
    entries = _discover_entries(src)
    if isinstance(entries, list) and not entries:
        return [Result(path, "auto", t, line_map=src.line_map, diagnostics=[Diagnostic(
            Severity.ERROR, "no entry point found (a function whose parameters or result carry binding "
            "semantics, or main / main_vertex / main_fragment)", code="entry", file=path)]) for t in tlist]
    if not isinstance(entries, list):        # the file does not even parse: report that once
        return src.translate_targets("main", tlist[:1], stage=stage, max_errors=max_errors, last=True)
    return [r for i, (e, st) in enumerate(entries)
            for r in src.translate_targets(e, tlist, stage=stage or st, max_errors=max_errors, options=opts,
                                           uniform_defaults=udef, last=i == len(entries) - 1)]


def _profile_options(profile_options, max_vertices) -> list[str]:
    """`--po A,B --po C=1 --max-vertices N` -> ["A", "B", "C=1", "Vertices=N"] (cgc's -po list)."""
    out = [o.strip() for po in profile_options for o in po.split(",") if o.strip()]
    if max_vertices is not None:
        out.append(f"Vertices={max_vertices}")
    return out


def _discover_entries(src):
    """Entry points of a preprocessed source, or None if it does not parse."""
    from .check.discover import entry_points
    from .diagnostics import Sink
    module = src.parse(Sink())        # kept for the first entry's translation
    return None if module is None else entry_points(module)


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@click.option("--entry", "-e", default="main", show_default=True, help="Entry function (for .cg inputs).")
@click.option("--stage", "-s", type=click.Choice(STAGES), help="Stage of .glsl inputs.")
@click.option("--target", "-t", "targets", multiple=True, metavar="TARGET", help="Targets for .cg inputs.")
@click.option("-D", "defines", multiple=True, metavar="NAME[=VALUE]")
@click.option("-I", "include_dirs", multiple=True, type=click.Path(file_okay=False))
@click.option("--include-root", type=click.Path(file_okay=False),
              help="Refuse any #include that resolves outside this folder.")
@_diag_options
def validate(files, entry, stage, targets, defines, include_dirs, include_root, diag_format, color):
    """Validate GLSL files (.vert, .frag, .glsl) or Cg files (translated first) with glslangValidator."""
    from .compiler import Source, attach_validation
    from .tools import glslang

    tlist = _targets(targets)
    defs = _defines(defines)
    stages = {}
    for path in files:          # usage errors first, before any work
        ext = os.path.splitext(path)[1].lower()
        if ext != ".cg":
            stages[path] = stage or GLSL_STAGES.get(ext)
            if stages[path] is None:
                raise click.UsageError(f"{path}: cannot tell the stage from '{ext}'; pass --stage")
    diags = _Diags(diag_format, color)
    failed = total = tool_failed = 0
    if len(files) - len(stages) > 1:
        from .compiler import for_files
        for_files(len(files) - len(stages))
    try:
        for path in files:
            if path not in stages:
                src = Source(_read_source(path), path, defines=defs, include_dirs=list(include_dirs),
                             include_root=include_root)
                rs = src.translate_targets(entry, tlist, stage=stage, last=True)
                ok = [r for r in rs if r.ok]
                for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
                    attach_validation(r, v)
                for r in rs:
                    total += 1
                    bad = diags.result(r) > 0 or not r.ok
                    failed += bad
                    tool_failed += any(d.code == "validator" for d in r.diagnostics)
                    if not bad:
                        click.echo(f"{path}: {r.entry} ({r.stage}, GLSL {r.target}): ok")
                continue
            total += 1
            v = glslang.validate(stages[path], _read_source(path))
            for m in v.messages:
                diags.plain(m.severity, m.text, file=path, line=m.line, code="glsl")
            if v.failure:
                tool_failed += 1
                diags.plain("error", v.failure, file=path, code="validator")
            if v.ok:
                click.echo(f"{path}: ok")
            else:
                failed += 1
    except glslang.ValidatorMissing as e:
        raise CommandError(f"error: {e}", ENVIRONMENT)
    finally:
        diags.finish()
    if failed:
        diags.summary(f"{failed} of {total} failed validation")
        sys.exit(ENVIRONMENT if tool_failed else FAILED)


def _parse_size(value: str) -> tuple[int, int]:
    try:
        w, h = value.lower().split("x")
        w, h = int(w), int(h)
        if not (1 <= w <= 8192 and 1 <= h <= 8192):
            raise ValueError
        return w, h
    except ValueError:
        raise click.BadParameter(f"'{value}' is not WIDTHxHEIGHT (1..8192)", param_hint="--size")


def _parse_uniform(text: str):
    name, eq, value = text.partition("=")
    if not eq or not name:
        raise click.BadParameter(f"'{text}' is not NAME=VALUE", param_hint="--uniform")
    try:
        parts = [float(v) for v in value.replace(",", " ").split()]
    except ValueError:
        raise click.BadParameter(f"'{text}': values must be numbers", param_hint="--uniform")
    if not parts:
        raise click.BadParameter(f"'{text}': no value", param_hint="--uniform")
    return name, parts[0] if len(parts) == 1 else parts


@main.command()
@click.argument("file", type=click.Path(exists=True, dir_okay=False))
@click.option("--entry", "-e", default="main", show_default=True, help="Fragment entry.")
@click.option("--vertex", "vertex_file", type=click.Path(exists=True, dir_okay=False),
              help="Vertex program (default: a full-screen quad feeding TEXCOORDn = (u, v, 0, 1)).")
@click.option("--vertex-entry", default="main", show_default=True)
@click.option("--geometry-entry", metavar="ENTRY", help="A geometry program of FILE between vertex and fragment.")
@click.option("--tess-control-entry", metavar="ENTRY", help="A tessellation control program of FILE.")
@click.option("--tess-eval-entry", metavar="ENTRY", help="A tessellation evaluation program of FILE.")
@click.option("--target", "-t", default="330", type=click.Choice(TARGET_NAMES), show_default=True)
@click.option("--size", default="512x512", show_default=True, help="WIDTHxHEIGHT.")
@click.option("--uniform", "-u", "uniforms", multiple=True, metavar="NAME=V[,V...]",
              help="Uniform value by Cg name; matrices as 16 row-major numbers.")
@click.option("--texture", "textures", multiple=True, metavar="SAMPLER=IMAGE.png", help="Bind an image.")
@click.option("--blend", type=click.Choice(["none", "alpha", "alpha-separate", "premultiplied", "additive"]),
              default="none", show_default=True, help="Blend state over a black clear color.")
@click.option("-D", "defines", multiple=True, metavar="NAME[=VALUE]")
@click.option("-I", "include_dirs", multiple=True, type=click.Path(file_okay=False))
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), help="PNG to write.")
def render(file, entry, vertex_file, vertex_entry, geometry_entry, tess_control_entry, tess_eval_entry, target,
           size, uniforms, textures, blend, defines, include_dirs, output):
    """Translate and render a fragment program headless (moderngl, EGL) to a PNG.

    With --geometry-entry or the tessellation entries, the whole pipeline of FILE is drawn
    (vertex program from --vertex or FILE): a quad as two triangles, or one patch of control
    points on a grid over the view."""
    from .render import cli_render
    w, h = _parse_size(size)
    values = dict(_parse_uniform(u) for u in uniforms)
    tex = {}
    for t in textures:
        name, eq, path = t.partition("=")
        if not eq:
            raise click.BadParameter(f"'{t}' is not SAMPLER=IMAGE", param_hint="--texture")
        tex[name] = path
    between = {"geometry": geometry_entry, "tess_control": tess_control_entry, "tess_eval": tess_eval_entry}
    if any(between.values()):
        code, messages = cli_render.render_pipeline_command(
            file, entry, vertex_file, vertex_entry, {k: v for k, v in between.items() if v}, target, (w, h),
            values, _defines(defines), list(include_dirs), output)
    else:
        code, messages = cli_render.render_command(
            file, entry, vertex_file, vertex_entry, target, (w, h), values, tex, blend,
            _defines(defines), list(include_dirs), output)
    for m in messages:
        click.echo(m, err=True)
    sys.exit(code)


@main.command()
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--entry", "-e", help="Entry function (a .cg file; not for a .cgp preset).")
@click.option("--stage", "-s", type=click.Choice(STAGES), help="Stage (inferred when omitted).")
@click.option("--vertex-entry", help="Compare the vertex + fragment pair: this vertex entry with --entry "
              "as the fragment program, linked and drawn like a RetroArch pass.")
@click.option("--target", "-t", default="330", type=click.Choice(TARGET_NAMES), show_default=True,
              help="cg2glsl's target (any the GL context runs); cgc runs with -po version=330.")
@click.option("-D", "defines", multiple=True, metavar="NAME[=VALUE]")
@click.option("-I", "include_dirs", multiple=True, type=click.Path(file_okay=False))
@click.option("--heatmap", type=click.Path(dir_okay=False),
              help="Write cgc | cg2glsl | difference (fragments, presets).")
@click.option("--input", "input_image", type=click.Path(dir_okay=False),
              help="A .cgp preset: the input image (default: tests' pixel-art image).")
@click.option("--frames", default=3, show_default=True, type=click.IntRange(1, 1000),
              help="A .cgp preset: frames to render (history and frame counters count).")
@click.option("--viewport", "--size", "viewport", help="A .cgp preset: WIDTHxHEIGHT of the output.")
@click.option("--report", "report_dir", type=click.Path(file_okay=False),
              help="A .cgp preset: write an HTML page with the images there (index.html).")
def compare(file, entry, stage, vertex_entry, target, defines, include_dirs, heatmap, input_image, frames,
            viewport, report_dir):
    """Render cgc's and cg2glsl's translations on identical inputs and compare them.

    Fragment programs: a 64x64 full-screen quad, every varying fed by semantic,
    uniforms and textures derived from their names; agree when >= 99% of pixels
    are within 2/255. Vertex programs: every output captured by transform
    feedback; agree within 1e-4 relative. With --vertex-entry, the pair (that
    vertex entry, --entry as the fragment) is linked and drawn over a quad like a
    RetroArch pass (MVP, video/texture/output sizes, a texture); agree when >= 99%
    of pixels are within 2/255. A .cgp preset: render-preset --via cgc
    vs render-preset of cg2glsl's .glslp, over --frames frames; agree when >=
    99.5% of pixels are within 2/255 in every frame. Exit 0 agree, 1 disagree or
    cannot compare (the reason is printed), 2 usage error, 3 cgc or OpenGL missing.
    """
    if file.lower().endswith(".cgp"):
        from .multipass.report import compare_preset_command
        code, text = compare_preset_command(file, input_image, frames=frames,
                                            viewport=_parse_size(viewport) if viewport else None,
                                            heatmap_path=heatmap, report_dir=report_dir)
        click.echo(text, err=code == 2)
        sys.exit(code)
    if not entry:
        raise click.UsageError("--entry is required for a Cg program")
    from .compare.command import compare_command
    code, text = compare_command(file, entry, stage, target, list(defines), list(include_dirs), heatmap,
                                 vertex_entry=vertex_entry)
    click.echo(text, err=code == 2)
    sys.exit(code)


@main.command("render-preset")
@click.argument("preset", type=click.Path(dir_okay=False))
@click.option("--input", "input_image", required=True, type=click.Path(dir_okay=False),
              help="The input frame (PNG, ...), as a core would hand it to RetroArch.")
@click.option("--frames", default=1, show_default=True, type=click.IntRange(1, 10000),
              help="Frames to render; the last one is written (FrameCount, PREV history, feedback).")
@click.option("--viewport", "--size", "viewport", metavar="WxH",
              help="Size of the output (RetroArch's viewport); default: 4x the input.")
@click.option("--param", "params", multiple=True, metavar="NAME=V",
              help="Override a #pragma parameter (after the preset's own values).")
@click.option("--via", type=click.Choice(["cg2glsl", "cgc"]), default="cg2glsl", show_default=True,
              help="A .cgp: translate its passes with cg2glsl (a .glslp) or compile them with NVIDIA's cgc.")
@click.option("--scroll", default="0,0", show_default=True, metavar="DX,DY",
              help="Move the input by DX,DY pixels each frame (so frame history shows).")
@click.option("--texture-size", type=click.Choice(["pot", "exact"]), default="pot", show_default=True,
              help="Power-of-two textures as RetroArch's GL driver (TextureSize > InputSize), or exact.")
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False), help="PNG to write.")
def render_preset(preset, input_image, frames, viewport, params, via, scroll, texture_size, output):
    """Render a RetroArch preset (.cgp or .glslp) headless, pass by pass, as RetroArch would.

    Scale rules, framebuffer formats, filtering, wrap modes, mipmaps, FrameCount and
    frame_count_mod, PREV..PREV6 history, feedback, look-up textures and parameters follow
    RetroArch's GL driver. Exit 0 written, 1 cannot render (the reason is printed), 2 usage
    (a missing preset or input image), 3 no OpenGL context or, with --via cgc, no cgc.
    """
    from .multipass.command import parse_params, render_preset_command
    try:
        values = parse_params(params)
        dx, dy = (int(x) for x in scroll.split(","))
    except ValueError as e:
        raise click.BadParameter(str(e))
    code, messages = render_preset_command(
        preset, input_image, output, frames=frames, viewport=_parse_size(viewport) if viewport else None,
        params=values, via="cgc" if via == "cgc" else "glsl", scroll=(dx, dy), texture_size=texture_size)
    for m in messages:
        click.echo(m, err=code != 0)
    sys.exit(code)


@main.command()
@click.argument("image_a", type=click.Path(dir_okay=False))
@click.argument("image_b", type=click.Path(dir_okay=False))
@click.option("--tolerance", default=2.0, show_default=True, type=click.FloatRange(0, 255),
              help="Per-channel difference allowed, in 8-bit steps.")
@click.option("--max-fraction", default=0.005, show_default=True, type=click.FloatRange(0, 1),
              help="Share of pixels allowed over the tolerance.")
@click.option("--heatmap", type=click.Path(dir_okay=False), help="Write a heat map of the differences.")
def diff(image_a, image_b, tolerance, max_fraction, heatmap):
    """Compare two images: max error, RMSE, PSNR, share of pixels over tolerance (exit 1 when over)."""
    from .render.imgdiff import diff_command_main
    code, report = diff_command_main(image_a, image_b, tolerance, max_fraction, heatmap)
    click.echo(report, err=code == 2)
    sys.exit(code)


if __name__ == "__main__":  # pragma: no cover
    main()
