"""The benchmark corpus (NVIDIA's example programs, from the installed nvidia-cg-doc) and table printing."""
from __future__ import annotations

import os
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = Path(os.environ.get("CG2GLSL_CG_EXAMPLES", "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"))


def programs():
    """[(path, entry, stage)] of every vertex/fragment program in the examples."""
    manifest = tomllib.loads((ROOT / "tests/corpus/nvidia_examples.toml").read_text())
    out = []
    for p in manifest["program"]:
        if p["kind"] == "cg" and p["stage"] in ("vertex", "fragment"):
            path = EXAMPLES / p["file"]
            if path.exists():
                out.append((str(path), p["entry"], p["stage"]))
    return out


def table(title, header, rows):
    print(f"\n== {title}")
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    print(fmt.format(*header))
    print(fmt.format(*("-" * w for w in widths)))
    for r in rows:
        print(fmt.format(*r))
