"""The benchmark corpora: NVIDIA's example programs (installed nvidia-cg-doc) and ../shared/corpora/libretro-dev."""
from __future__ import annotations

import os
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = Path(os.environ.get("CG2GLSL_CG_EXAMPLES", "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"))
LIBRETRO = Path(os.environ.get("CG2GLSL_LIBRETRO", ROOT.parent / "shared/corpora/libretro-dev"))


def programs():
    """[(path, entry, stage)] of every vertex/fragment program in NVIDIA's examples."""
    manifest = tomllib.loads((ROOT / "tests/corpus/nvidia_examples.toml").read_text())
    out = []
    for p in manifest["program"]:
        if p["kind"] == "cg" and p["stage"] in ("vertex", "fragment"):
            path = EXAMPLES / p["file"]
            if path.exists():
                out.append((str(path), p["entry"], p["stage"]))
    return out


def libretro_programs():
    """[(path, entry, stage)] of every entry point (as `check` finds them) of the libretro corpus's .cg files."""
    if not LIBRETRO.is_dir():
        return []
    from cg2glsl.check.discover import entry_points, find_files
    from cg2glsl.compiler import Source
    from cg2glsl.diagnostics import Sink
    out = []
    for f in find_files([str(LIBRETRO)]):
        if not f.endswith(".cg"):
            continue
        src = Source(Path(f).read_text(encoding="utf-8", errors="replace"), f)
        module = src.parse(Sink())
        for entry, stage in (entry_points(module) if module is not None else []):
            out.append((f, entry, stage or ""))
    return out
