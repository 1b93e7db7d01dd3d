"""Writing outputs so that nothing is ever half-written.

Every output goes to a temporary file in the destination's own folder and is
renamed over the destination only once complete: a crash, a full disk or an
error leaves the old file (or no file), never a truncated one, and no
temporary file behind.
"""
from __future__ import annotations

import os
import tempfile


def atomic_write(path: str, data: str | bytes) -> None:
    folder = os.path.dirname(os.path.abspath(path)) or "."
    os.makedirs(folder, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=".cg2glsl-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, mode, **({} if isinstance(data, bytes) else {"encoding": "utf-8"})) as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_all(files: dict[str, str | bytes]) -> None:
    """Write several files; if one fails, the ones already renamed stay (each is whole)."""
    for path, data in files.items():
        atomic_write(path, data)
