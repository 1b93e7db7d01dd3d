"""The `check` click command (registered in cli.py with `main.add_command(check)`).

    cg2glsl check                       # every .cg under . (or the config's paths)
    cg2glsl check shaders/ --target 330,300es --link --format junit -o report.xml
    cg2glsl check a.cg b.cg --entry main --jobs 4 --format github

Exit status (exits.py): 0 every check passed (warnings allowed), 1 a
translation, validation, link or render failed (or a file failed to
preprocess or parse, timed out or hit a compiler bug), 2 usage: bad option
or configuration, no .cg file found, a file that cannot be read, 3
glslangValidator missing or failing while validation is on, or the report
or --out-dir cannot be written.
"""
from __future__ import annotations

import os
import sys
import time

import click

from ..exits import ENVIRONMENT, USAGE, CommandError
from . import config as cfgmod
from .discover import find_files, matches
from .report import FORMATS, format_reports, summarize, summary_line
from .runner import Job, run_jobs

DEFAULT_TARGETS = ["110", "330", "300es"]
EXT = {"vertex": "vert", "fragment": "frag"}
PROGRESS_MIN_FILES = 4


def _split(values) -> list[str]:
    out = []
    for v in values:
        for t in v.split(","):
            t = t.strip()
            if t and t not in out:
                out.append(t)
    return out


def _defines(values) -> dict[str, str]:
    from ..cli import _defines as parse
    return parse(values)


def _validator_problem() -> str | None:
    from ..tools import glslang
    try:
        tool = glslang.find_validator()
    except glslang.ValidatorMissing as e:
        return str(e)
    if tool is None:
        return ("glslangValidator not found: install it (Debian/Ubuntu: apt-get install glslang-tools), "
                "point CG2GLSL_GLSLANG at it, or pass --no-validate")
    if os.sep in tool and not (os.path.isfile(tool) and os.access(tool, os.X_OK)):
        return f"glslangValidator '{tool}' (from CG2GLSL_GLSLANG) does not exist or is not executable"
    return None


def build_jobs(files, cfg: cfgmod.Config, *, targets, entries, defines, include_dirs, validate, link, render,
               max_errors, include_root=None, uniform_defaults=None) -> list[Job]:
    jobs = []
    for path in files:
        job = Job(path, list(targets or cfg.targets or DEFAULT_TARGETS), validate=validate, link=link,
                  render=render, max_errors=max_errors)
        job.defines = {**cfg.defines}
        job.include_dirs = list(cfg.include_dirs)
        job.include_root = include_root or cfg.include_root
        job.uniform_defaults = cfg.uniform_defaults
        skip = False
        for rule in cfg.rules:
            if not matches(path, rule.match, cfg.root):
                continue
            skip = rule.skip
            if rule.entries is not None:
                job.entries = list(rule.entries)
            job.stages.update(rule.stages)
            if rule.targets is not None and not targets:
                job.targets = list(rule.targets)
            job.defines.update(rule.defines)
            job.include_dirs = rule.include_dirs + job.include_dirs
            if rule.link is not None:
                job.link_pairs = list(rule.link)
            if rule.uniform_defaults is not None:
                job.uniform_defaults = rule.uniform_defaults
        if skip:
            continue
        if entries:
            job.entries = list(entries)
        job.defines.update(defines)
        job.include_dirs = list(include_dirs) + job.include_dirs
        if uniform_defaults:
            job.uniform_defaults = uniform_defaults
        jobs.append(job)
    return jobs


@click.command("check", context_settings={"help_option_names": ["-h", "--help"]})
@click.argument("paths", nargs=-1, type=click.Path(exists=True))
@click.option("--target", "-t", "targets", multiple=True, metavar="TARGET",
              help="Comma-separated or repeated; default: the config's, else 110,330,300es.")
@click.option("--entry", "-e", "entries", multiple=True, metavar="NAME",
              help="Check these entries in every file instead of discovering them (repeatable).")
@click.option("-D", "defines", multiple=True, metavar="NAME[=VALUE]", help="Define a preprocessor macro.")
@click.option("-I", "include_dirs", multiple=True, type=click.Path(file_okay=False), help="Add an include folder.")
@click.option("--include-root", type=click.Path(file_okay=False),
              help="Refuse any #include that resolves outside this folder (default: the config's include-root).")
@click.option("--config", "config_path", type=click.Path(exists=True, dir_okay=False),
              help="cg2glsl.toml or pyproject.toml (default: the one in the working directory).")
@click.option("--no-config", is_flag=True, help="Ignore any configuration file.")
@click.option("--uniform-defaults", type=click.Choice(cfgmod.UNIFORM_DEFAULTS), default=None,
              help="As translate's (default: the config's uniform-defaults, else const).")
@click.option("--link", is_flag=True, help="Link each file's vertex/fragment pair (glslang and OpenGL).")
@click.option("--render", is_flag=True, help="Render a small smoke frame of each fragment program (OpenGL).")
@click.option("--no-validate", is_flag=True, help="Skip glslangValidator.")
@click.option("--format", "--diagnostics-format", "fmt", type=click.Choice(FORMATS), default="text",
              show_default=True, help="Report format (sarif: SARIF 2.1.0 for GitHub code scanning and editors).")
@click.option("--color", type=click.Choice(["auto", "always", "never"]), default="auto", show_default=True,
              help="Colour the text report (auto: on a terminal, unless NO_COLOR is set).")
@click.option("-o", "--output", type=click.Path(dir_okay=False), help="Write the report here (atomically), "
              "not to stdout.")
@click.option("--out-dir", type=click.Path(file_okay=False),
              help="Also write the GLSL of every translation that passed: DIR/TARGET/PATH.ENTRY.vert|frag.")
@click.option("--root", type=click.Path(file_okay=False),
              help="With --out-dir: mirror paths relative to DIR [default: the files' common folder].")
@click.option("--jobs", "-j", default=1, show_default=True, type=click.IntRange(1, 256), help="Worker processes.")
@click.option("--timeout", default=60.0, show_default=True, type=click.FloatRange(0),
              help="Seconds allowed per file (0: no limit).")
@click.option("--max-errors", default=20, show_default=True, type=click.IntRange(1, 1000),
              help="Errors reported per translation before it stops.")
@click.option("--quiet", "-q", is_flag=True, help="Errors only: no warnings or notes.")
@click.option("--verbose", "-v", is_flag=True, help="Also list every check that passed (text format).")
def check(paths, targets, entries, defines, include_dirs, include_root, config_path, no_config, uniform_defaults, link, render,
          no_validate, fmt, color, output, out_dir, root, jobs, timeout, max_errors, quiet, verbose):
    """Translate and validate every Cg program (.cg, .cgfx) under PATHS (default: .), for CI and pre-commit.

    Entry points come from the configuration ([tool.cg2glsl] in pyproject.toml,
    or cg2glsl.toml) or are discovered: functions with binding semantics that
    no other function calls, and functions named main, main_vertex or
    main_fragment. Every entry is translated for every target and checked with
    glslangValidator. The report (-o) and --out-dir's GLSL are written together
    at the end, or not at all when one of them cannot be written.

    Exit 0: all passed; 1: something failed; 2: usage or an unreadable file;
    3: glslangValidator missing or failing, or an output cannot be written.
    """
    t0 = time.perf_counter()
    try:
        path = None if no_config else (config_path or cfgmod.find_config("."))
        cfg = cfgmod.load(path)
        tlist = cfgmod._targets(_split(targets), "--target") if targets else None
    except cfgmod.ConfigError as e:
        raise click.UsageError(str(e))
    search = list(paths) or cfg.paths or ["."]
    files = find_files(search, cfg.exclude, cfg.root)
    if not files:
        raise click.UsageError(f"no .cg files under {', '.join(search)}")
    if not no_validate:
        problem = _validator_problem()
        if problem:
            click.echo(f"error: {problem}", err=True)
            sys.exit(ENVIRONMENT)
    if root and not out_dir:
        raise click.UsageError("--root needs --out-dir")
    job_list = build_jobs(files, cfg, targets=tlist, entries=_split(entries), defines=_defines(defines),
                          include_dirs=include_dirs, validate=not no_validate, link=link, render=render,
                          max_errors=max_errors, include_root=include_root, uniform_defaults=uniform_defaults)
    if out_dir:
        from ..inputs import mirrored_paths
        try:
            rel = mirrored_paths([j.path for j in job_list], root)
        except CommandError as e:
            raise click.UsageError(str(e).removeprefix("error: "))
        for j in job_list:
            j.keep_glsl = True

    show_bar = fmt == "text" and sys.stderr.isatty() and len(job_list) >= PROGRESS_MIN_FILES
    if show_bar:
        with click.progressbar(length=len(job_list), label="checking", file=sys.stderr,
                               item_show_func=lambda r: r.path if r else None) as bar:
            reports = run_jobs(job_list, workers=jobs, timeout=timeout or None,
                               on_done=lambda r: bar.update(1, r))
    else:
        reports = run_jobs(job_list, workers=jobs, timeout=timeout or None)
    s = summarize(reports, time.perf_counter() - t0)
    text = format_reports(fmt, reports, s, warnings=not quiet, verbose=verbose)
    if fmt == "text":
        from ..diagformat import colorize, use_color
        if use_color(color, sys.stdout) if not output else color == "always":
            text = colorize(text)
    from ..outputs import OutputError, Outputs
    try:
        with Outputs(create_under=out_dir) as out:
            if out_dir:
                for rep in reports:
                    for c in rep.cases:
                        if c.kind == "translate" and c.ok and (c.entry, c.target) in rep.glsl:
                            stage, glsl = rep.glsl[(c.entry, c.target)]
                            out.add(os.path.join(out_dir, c.target, f"{rel[rep.path]}.{c.entry}.{EXT[stage]}"),
                                    glsl, origin=rep.path)
            out.add(output or "-", text)        # stdout: bytes as they are, colour kept
    except OutputError as e:
        click.echo(str(e), err=True)
        sys.exit(e.exit_code)
    if output:
        click.echo(summary_line(s), err=True)
    sys.exit(exit_status(reports, s))


def exit_status(reports, s) -> int:
    """exits.py's table: 2 an input could not be read, 3 the validator failed or the system killed a
    worker, else 0 or 1."""
    if s.ok:
        return 0
    codes = {i.code for rep in reports for i in rep.all_issues() if i.is_error}
    return USAGE if "io" in codes else ENVIRONMENT if codes & {"validator", "killed"} else 1
