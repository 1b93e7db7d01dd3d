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


# The libretro corpus's programs cost 5 ms to 1.3 s each (their headers), 75 s of CPU in all: the
# benchmark takes every STRIDE-th .cg file in path order (a spread over every folder; ~45 files,
# ~90 programs) unless CG2GLSL_BENCH_FULL=1.
STRIDE = 1 if os.environ.get("CG2GLSL_BENCH_FULL") else 8


def libretro_files(stride: int = 1) -> list[str]:
    """The corpus's .cg files, sorted, every `stride`-th."""
    if not LIBRETRO.is_dir():
        return []
    from cg2glsl.check.discover import find_files
    return [f for f in find_files([str(LIBRETRO)]) if f.endswith(".cg")][::stride]


def libretro_programs(stride: int = 1):
    """[(path, entry, stage)] of every entry point (as `check` finds them) of the libretro corpus's .cg
    files (every `stride`-th file)."""
    from cg2glsl.check.discover import entry_points
    from cg2glsl.compiler import Source
    from cg2glsl.diagnostics import Sink
    out = []
    for f in libretro_files(stride):
        src = Source(Path(f).read_text(encoding="utf-8", errors="replace"), f)
        module = src.parse(Sink())
        for entry, stage in (entry_points(module) if module is not None else []):
            out.append((f, entry, stage or ""))
    return out
