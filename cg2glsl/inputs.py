"""Reading inputs and naming outputs after them (light: the translate path imports it)."""
from __future__ import annotations

import os
import sys

from .exits import USAGE, CommandError


def read_source(path: str) -> str:
    """A Cg source file ('-': stdin) as text; exits.CommandError (exit 2) when it cannot be read."""
    from .preprocess import MAX_SOURCE_BYTES
    if path == "-":
        return sys.stdin.read()
    try:
        size = os.path.getsize(path)
        if size > MAX_SOURCE_BYTES:
            raise CommandError(f"{path}: error: file is larger than {MAX_SOURCE_BYTES} bytes", USAGE)
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as e:
        raise CommandError(f"{path}: error: cannot read: {e.strerror or e}", USAGE)
    from .preprocess import read_text
    return read_text(data)


def mirrored_paths(files, root: str | None) -> dict[str, str]:
    """Each input -> its path under --out-dir without the extension: relative to --root, else to
    the inputs' common folder, so equal file names from different folders never collide."""
    real = {f: os.path.abspath(f) for f in files if f != "-"}
    if root:
        base = os.path.abspath(root)
    elif real:
        base = os.path.commonpath([os.path.dirname(p) for p in real.values()])
    else:
        base = os.getcwd()
    out = {"-": "stdin"}
    for f, p in real.items():
        r = os.path.relpath(p, base)
        if r.startswith(os.pardir + os.sep) or os.path.isabs(r):
            raise CommandError(f"error: {f} is not under --root {root}", USAGE)
        out[f] = os.path.splitext(r)[0]
    return out
