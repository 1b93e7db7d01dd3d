"""The command line's entry point, with a fast path for the commonest call.

`cg2glsl translate FILE [-e ENTRY] [-s STAGE] [-t TARGET] [-o OUT] [--no-validate] [-q]
[-D NAME[=VALUE]]... [-I DIR]...` is what build systems run once per file, so its cold start is
what users feel. click alone costs ~15 ms to import (about cgc's whole run), so this module
parses exactly those options itself and runs the translation without importing click.

It never decides anything click would decide differently: the fast path only finishes when
every argument is one it knows, the translation (and validation) is clean (no diagnostic at
all) and the output is written; in every other case (--help, another option, a warning,
an error, an unreadable file) it has printed and written nothing, and the full click
command (cli.py) runs from the start and does everything as before. tests/unit/test_quick.py
holds the two paths to the same output.
"""
from __future__ import annotations

import os
import sys

# translate's options the fast path understands: name -> (dest, takes a value, repeatable)
_OPTIONS = {
    "--entry": ("entry", True, False), "-e": ("entry", True, False),
    "--stage": ("stage", True, False), "-s": ("stage", True, False),
    "--target": ("targets", True, True), "-t": ("targets", True, True),
    "--output": ("output", True, False), "-o": ("output", True, False),
    "-D": ("defines", True, True),
    "-I": ("include_dirs", True, True),
    "--no-validate": ("no_validate", False, False),
    "--quiet": ("quiet", False, False), "-q": ("quiet", False, False),
}
_STAGES = ("vertex", "fragment")


def main(argv: list[str] | None = None):
    args = sys.argv[1:] if argv is None else list(argv)
    if args[:1] == ["translate"]:
        import gc
        gc_was_on = gc.isenabled()
        gc.disable()        # a cold start allocates ~100,000 objects that all live to the end: nothing to collect
        try:
            code = fast_translate(args[1:])
        except KeyboardInterrupt:        # as the click command says it
            sys.stderr.write("interrupted\n")
            sys.exit(130)
        if code is not None:
            if argv is None:
                from .exits import end_process
                end_process(code)
            sys.exit(code)
        if gc_was_on:
            gc.enable()
    from . import cli
    from .cli import main as click_main
    if argv is None:
        cli.AS_PROGRAM = True        # commands that hold much may end the process themselves (cli._end)
        click_main()
    else:
        click_main(args)


def parse(args: list[str]) -> dict | None:
    """translate's arguments as the fast path takes them, or None if any is not for it."""
    opts = {"entry": "main", "stage": None, "targets": [], "output": None, "defines": [], "include_dirs": [],
            "no_validate": False, "quiet": False}
    files = []
    i = 0
    while i < len(args):
        a = args[i]
        i += 1
        if a.startswith("--") and "=" in a:
            a, value = a.split("=", 1)
            inline = True
        elif a.startswith("-") and not a.startswith("--") and len(a) > 2 and a[:2] in _OPTIONS \
                and _OPTIONS[a[:2]][1]:
            a, value = a[:2], a[2:]
            inline = True
        else:
            value, inline = None, False
        if a == "-" or a == "--":
            return None
        if not a.startswith("-"):
            files.append(a)
            continue
        spec = _OPTIONS.get(a)
        if spec is None:
            return None
        dest, takes_value, repeatable = spec
        if not takes_value:
            if inline:
                return None
            opts[dest] = True
            continue
        if not inline:
            if i >= len(args):
                return None
            value = args[i]
            i += 1
        if repeatable:
            opts[dest].append(value)
        else:
            opts[dest] = value
    if len(files) != 1 or opts["stage"] not in (None, *_STAGES):
        return None
    targets = [t.strip().lower() for v in opts["targets"] for t in v.split(",") if t.strip()]
    if len(set(targets)) > 1 or opts["entry"] == "auto":
        return None
    opts["target"] = targets[0] if targets else "330"
    opts["file"] = files[0]
    # what click.Path checks: an existing path of the wrong kind is a usage error
    if os.path.isdir(opts["file"]) or (opts["output"] and os.path.isdir(opts["output"])) \
            or any(os.path.exists(d) and not os.path.isdir(d) for d in opts["include_dirs"]):
        return None
    return opts


def fast_translate(args: list[str]) -> int | None:
    """0 when translated cleanly and written; None (nothing printed or written) otherwise."""
    opts = parse(args)
    if opts is None:
        return None
    from .compiler import Source, attach_validation
    from .glsl.targets import TARGETS
    from .preprocess import parse_defines
    if opts["target"] not in TARGETS:
        return None
    try:
        defines = parse_defines(opts["defines"])
        text = _read(opts["file"])
    except (ValueError, OSError):
        return None
    path = opts["file"]
    r = Source(text, path, defines=defines, include_dirs=list(opts["include_dirs"])).translate_targets(
        opts["entry"], [opts["target"]], stage=opts["stage"], max_errors=20, last=True)[0]
    if not r.ok or r.diagnostics:
        return None
    if not opts["no_validate"]:
        from .tools import glslang
        try:
            verdict = glslang.validate_one(r.stage, r.glsl)
        except Exception:
            return None
        attach_validation(r, verdict)
        if not r.ok or r.diagnostics:
            return None
    from .outputs import OutputError, write_all
    try:
        write_all({opts["output"] or "-": r.glsl})     # as cli.translate writes it (outputs.py)
    except BrokenPipeError:          # `cg2glsl translate x.cg | head`: as the click command does
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 1
    except OutputError:              # nothing was written: the click command reports it
        return None
    return 0


def _read(path: str) -> str:
    """The file's text as cli._read_source reads it; ValueError/OSError where that one would complain."""
    from .preprocess import MAX_SOURCE_BYTES, read_text
    if os.path.getsize(path) > MAX_SOURCE_BYTES:
        raise ValueError(path)
    with open(path, "rb") as fh:
        return read_text(fh.read())
