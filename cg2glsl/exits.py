"""Exit statuses, one table for every subcommand (README "Exit codes", `cg2glsl --help`).

A light module (no click): the fast translate path imports it.
"""
from __future__ import annotations

import os
import sys

OK = 0             # success
FAILED = 1         # the input has errors: diagnostics, validation, links or renders that differ
USAGE = 2          # bad option or value, unknown target, a missing or unreadable input, an impossible output path
ENVIRONMENT = 3    # a tool (glslangValidator, cgc, OpenGL) missing or failing; the system refused to write
                   # or killed a --jobs worker

TABLE = """Exit status (every subcommand):
  0  success
  1  the input has errors (diagnostics, validation, link, renders that differ)
  2  usage: bad option, unknown target, missing or unreadable input file, an impossible output path
     (its folder missing, a folder named as the file, two outputs of one command colliding)
  3  environment: a tool (glslangValidator, cgc, OpenGL) missing or failing, or the system refused to
     write (permission, read-only or full file system) or killed a --jobs worker (out of memory)"""


class CommandError(Exception):
    """A one-line error that ends the command with `exit_code` (printed as is)."""

    def __init__(self, message: str, exit_code: int = USAGE):
        super().__init__(message)
        self.exit_code = exit_code


def end_process(code: int):
    """End the process now, as the program: everything is written and flushed, so the interpreter's
    teardown (freeing every module and object: ~5 ms of a ~40 ms cold run, ~70 ms after a batch that
    holds its caches) has nothing left to do."""
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):    # a closed or broken stdout: what sys.exit's own flush would meet
        code = code or 120
    os._exit(code)
