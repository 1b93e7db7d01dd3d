"""One output written the safe way (see outputs.py, which stages several together)."""
from __future__ import annotations

from .outputs import write_all


def atomic_write(path: str, data: str | bytes) -> None:
    """Write one output (raises outputs.OutputError; nothing is written then)."""
    write_all({path: data})
