"""`make bench-gpu`: what the emitted GLSL costs on a GPU, and the paper's claim.

Runs on whatever EGL gives: Mesa llvmpipe on a CPU machine, the NVIDIA
driver on the device machine. Prints one table per section and writes the
plots under build/bench/.

  1. frame time of cg2glsl's GLSL vs cgc's GLSL (-po version=330), full screen at 1024x1024:
     every demo variant and NVIDIA's example fragment programs
  2. the paper's claim: 100,000 quads of geometry vs one shaded quad, as coverage grows
"""
from __future__ import annotations

import os
import sys

from .corpus import ROOT, table

OUT = ROOT / "build" / "bench"


def emitted_code_cost(ctx, frames: int, size: int):
    from . import shader_cost
    rows = shader_cost.run(ctx, frames=frames, size=size)
    if rows is None:
        print("\n== emitted code cost: skipped (cgc not installed)")
        return
    table(f"frame time, cg2glsl GLSL vs cgc GLSL (330), full screen {size}x{size}, {frames} frames x "
          f"{shader_cost.default_rounds()} rounds, median; {shader_cost.clock_name(ctx)}; "
          f"{ctx.info.get('GL_RENDERER', '?')}",
          ["program", "cg2glsl ms", "cgc ms", "ratio", "note"], rows)


def _ms(x):
    return "-" if x is None else f"{x:.3f}"


def paper_claim(ctx, frames: int):
    from . import grate
    renderer = ctx.info.get("GL_RENDERER", "?")
    print(f"\n== the paper's claim: {grate.CELLS}x{grate.CELLS} cells x 10 quads of geometry vs one shaded quad "
          f"(1024x1024, {frames} frames)")
    rows, nquads = grate.run(ctx, frames=frames)
    clock = rows[0].clock if rows else "?"
    table(f"{nquads:,} quads vs 1 quad on {renderer} (geometry/quad ms: {clock})",
          ["coverage", "quad drawn", "geometry ms", "shaded quad ms", "faster",
           "geometry wall", "quad wall", "geometry GPU", "quad GPU"],
          [[f"{r.coverage:.3%}", f"{r.drawn:.3%}", f"{r.geometry:.3f}", f"{r.quad:.3f}",
            f"{'quad' if r.quad < r.geometry else 'geometry'} x{max(r.geometry, r.quad) / min(r.geometry, r.quad):.1f}",
            _ms(r.geometry_wall), _ms(r.quad_wall), _ms(r.geometry_gpu), _ms(r.quad_gpu)]
           for r in rows])
    OUT.mkdir(parents=True, exist_ok=True)
    tag = "nvidia" if "NVIDIA" in ctx.info.get("GL_VENDOR", "") else "llvmpipe" if "llvmpipe" in renderer else "gpu"
    path = OUT / f"grate_claim_{tag}.png"
    try:
        grate.plot(rows, path, f"Shading Shades: geometry vs shaded quad ({renderer})")
        print(f"plot: {path}")
    except ImportError:
        print("matplotlib not installed: no plot")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    frames = int(os.environ.get("CG2GLSL_BENCH_FRAMES", "30"))
    from cg2glsl.render.harness import RenderUnavailable, get_context
    try:
        ctx = get_context()
    except RenderUnavailable as e:
        print(f"no OpenGL context: {e}")
        return 1
    print(f"GL_RENDERER: {ctx.info.get('GL_RENDERER')}  GL_VERSION: {ctx.info.get('GL_VERSION')}")
    if "--claim-only" not in argv:
        emitted_code_cost(ctx, frames, 1024)
    paper_claim(ctx, frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
