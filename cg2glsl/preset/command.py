"""The `preset` click command (registered lazily in cli.py).

    cg2glsl preset crt/crt-geom.cgp --out-dir out/
    cg2glsl preset shaders/ --out-dir glsl-shaders/ --target retroarch

A directory converts every `.cgp` below it, keeping the layout; each preset
is written whole or not at all. Exit status (exits.py): 0 all converted, 1 some
preset failed (malformed, or a pass that does not translate or validate), 2
usage (a bad option, a missing source), 3 environment (glslangValidator missing
or failing, the system refused to write).
"""
from __future__ import annotations

import os

import click

from .convert import PORTABLE, TARGETS, convert
from .model import PresetError, parse_cgp


def _find_presets(directory: str) -> list[str]:
    out = []
    for dirpath, dirnames, filenames in os.walk(directory):
        dirnames.sort()
        out += [os.path.join(dirpath, f) for f in sorted(filenames) if f.lower().endswith(".cgp")]
    return out


def _echo_diag(d, line_map=None, default_file=""):
    from ..diagnostics import render
    click.echo(render(d, line_map, default_file=default_file), err=True)


@click.command()
@click.argument("source", type=click.Path(exists=True))
@click.option("--out-dir", "-o", required=True, type=click.Path(file_okay=False),
              help="Folder for the .glslp, the .glsl passes and the look-up textures (the layout is kept).")
@click.option("--target", "-t", default=PORTABLE, show_default=True, type=click.Choice(TARGETS),
              help="retroarch: one file for every #version RetroArch prepends (1.10, 1.30+, ES 1.00, ES 3.00); "
                   "a version: passes for that version only.")
@click.option("--root", type=click.Path(exists=True, file_okay=False),
              help="Every file a preset names must lie in this folder (default: a directory SOURCE itself; "
                   "for one preset, no limit).")
@click.option("--no-validate", is_flag=True, help="Skip glslangValidator.")
@click.option("--quiet", "-q", is_flag=True, help="Errors only, no warnings or summary.")
def preset(source, out_dir, target, root, no_validate, quiet):
    """Convert RetroArch .cgp presets (a file or a folder of them) to .glslp + GLSL passes."""
    from ..exits import ENVIRONMENT, FAILED, OK, CommandError
    from ..tools import glslang
    if not no_validate:
        try:
            if glslang.find_validator() is None:
                raise glslang.ValidatorMissing("glslangValidator not found (apt-get install glslang-tools) "
                                               "or pass --no-validate")
        except glslang.ValidatorMissing as e:
            raise CommandError(f"error: {e}", ENVIRONMENT)     # the environment's fault, not the command line
    if os.path.isdir(source):
        presets = _find_presets(source)
        base = os.path.abspath(source)
        root = root or source
        if not presets:
            raise click.UsageError(f"no .cgp preset under {source}")
    else:
        presets, base = [source], None
    cache: dict = {}
    written: dict[str, object] = {}
    failed = 0
    tool_failed = False
    shown = set()
    for path in presets:
        try:
            pre = parse_cgp(path, root=root)
        except PresetError as e:
            _echo_diag(e.diagnostic)
            failed += 1
            continue
        if not quiet:
            for w in pre.warnings:
                _echo_diag(w)
        conv = convert(pre, out_dir, target=target, base=base, validate=not no_validate, write=False, cache=cache)
        for p in conv.passes:
            if id(p) in shown:
                continue
            shown.add(id(p))
            for d in p.diagnostics:
                if d.is_error or not quiet:
                    _echo_diag(d, p.line_map, p.source)
                tool_failed |= d.is_error and d.code == "validator"      # glslangValidator itself failed
        clash = [f for f, data in conv.files.items() if f in written and written[f] != data]
        if clash:
            click.echo(f"{path}: error: {clash[0]} was already written differently by another preset "
                       "(its pass is compiled with other alias defines)", err=True)
            failed += 1
            continue
        for d in conv.diagnostics:
            _echo_diag(d)
        if not conv.ok:
            failed += 1
            continue
        from ..outputs import OutputError, write_all
        new = {f: data for f, data in conv.files.items() if written.get(f) != data}
        try:
            write_all(new, create_under=out_dir)      # all of this preset's files, or none
        except OutputError as e:
            click.echo(str(e), err=True)
            raise SystemExit(e.exit_code)
        written.update(new)
        if not quiet:
            click.echo(f"{path} -> {conv.glslp}", err=True)
    if not quiet and len(presets) > 1:
        n_pass = sum(1 for p in cache.values() if p.ok)
        click.echo(f"{len(presets) - failed} of {len(presets)} presets converted; {n_pass} of {len(cache)} pass "
                   "programs translated", err=True)
    raise SystemExit((ENVIRONMENT if tool_failed else FAILED) if failed else OK)
