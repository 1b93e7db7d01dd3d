"""`make bench`: cg2glsl side by side with cgc, same files, one run.

Sections:
  1. cold single-file latency: process start to output, with and without validation
  2. batch throughput over NVIDIA's example programs: one cg2glsl process vs one cgc process per program
  3. scaling: a generated shader at 1x..64x the length of a typical one (must grow linearly)
Goals (issue #2 / #6): cold start <= 250 ms; batch <= 11 ms per program and at least cgc's throughput.
"""
from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from .corpus import ROOT, programs, table

PY = sys.executable
CG2GLSL = [PY, "-m", "cg2glsl"]


# As installed programs run: bytecode cached (some sandboxes set PYTHONDONTWRITEBYTECODE,
# which would make every "cold" start recompile cg2glsl's sources).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def timed(cmd, *, stdin=None, repeat=7, env=None) -> float:
    """Median wall time of `cmd` in seconds (after one untimed run that warms the bytecode cache)."""
    env = env or ENV
    subprocess.run(cmd, input=stdin, capture_output=True, text=True, env=env)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, input=stdin, capture_output=True, text=True, env=env)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def cold_latency(sample, cgc):
    path, entry, stage = sample
    out = tempfile.mkdtemp(prefix="cg2glsl-bench-")
    try:
        prof = "glslv" if stage == "vertex" else "glslf"
        rows = []
        ours = timed(CG2GLSL + ["translate", path, "--entry", entry, "--stage", stage, "-o", f"{out}/o.glsl"])
        ours_nv = timed(CG2GLSL + ["translate", path, "--entry", entry, "--stage", stage, "-o", f"{out}/o.glsl",
                                   "--no-validate"])
        theirs = timed([cgc, "-profile", prof, "-entry", entry, path, "-o", f"{out}/c.glsl"]) if cgc else None
        rows.append(["cg2glsl translate (validated)", f"{ours * 1000:.0f} ms",
                     f"{ours / theirs:.2f}x" if theirs else "-", "<= 250 ms" if ours <= 0.25 else "MISSED 250 ms"])
        rows.append(["cg2glsl translate --no-validate", f"{ours_nv * 1000:.0f} ms",
                     f"{ours_nv / theirs:.2f}x" if theirs else "-", "<= 250 ms" if ours_nv <= 0.25 else "MISSED 250 ms"])
        if theirs:
            rows.append(["cgc", f"{theirs * 1000:.0f} ms", "1.00x", ""])
        table(f"cold single-file latency ({os.path.basename(path)}, median of 7)", ["command", "time", "vs cgc", "goal"],
              rows)
    finally:
        shutil.rmtree(out, ignore_errors=True)


def batch(progs, cgc):
    lines = "".join(f"{p}\t{e}\t{s}\n" for p, e, s in progs)
    n = len(progs)
    ours_nv = timed(CG2GLSL[:1] + ["-m", "benchmarks.batch"], stdin=lines, repeat=3)
    ours = timed(CG2GLSL[:1] + ["-m", "benchmarks.batch", "--validate"], stdin=lines, repeat=3)
    rows = [["cg2glsl API, one process, --no-validate", f"{ours_nv:.2f} s", f"{ours_nv / n * 1000:.1f} ms"],
            ["cg2glsl API, one process, validated", f"{ours:.2f} s", f"{ours / n * 1000:.1f} ms"]]
    # the command line over a folder: every entry point found (--entry auto), and `check`
    folder = tempfile.mkdtemp(prefix="cg2glsl-bench-")
    files = []
    for i, p in enumerate(sorted({p for p, _, _ in progs})):
        dst = os.path.join(folder, f"{i:02d}_{os.path.basename(p)}")
        shutil.copy(p, dst)
        files.append(dst)
    out = os.path.join(folder, "out")
    for jobs in (1, 2):
        t = timed(CG2GLSL + ["translate", *files, "--entry", "auto", "--out-dir", out, "--jobs", str(jobs),
                             "-q"], repeat=3)
        count = len(os.listdir(out))
        shutil.rmtree(out, ignore_errors=True)
        rows.append([f"cg2glsl translate --entry auto --out-dir, --jobs {jobs} ({count} programs)",
                     f"{t:.2f} s", f"{t / count * 1000:.1f} ms"])
        t = timed(CG2GLSL + ["check", folder, "--no-config", "--target", "330", "--jobs", str(jobs),
                             "--format", "json"], repeat=3)
        rows.append([f"cg2glsl check --target 330, --jobs {jobs}", f"{t:.2f} s", f"{t / count * 1000:.1f} ms"])
    shutil.rmtree(folder, ignore_errors=True)
    if cgc:
        out = tempfile.mkdtemp(prefix="cg2glsl-bench-")
        t = time.perf_counter()
        for p, e, s in progs:
            subprocess.run([cgc, "-profile", "glslv" if s == "vertex" else "glslf", "-entry", e, p, "-o",
                            f"{out}/c.glsl"], capture_output=True)
        theirs = time.perf_counter() - t
        shutil.rmtree(out, ignore_errors=True)
        per_cgc = theirs / n
        for r in rows:
            per = float(r[2].split()[0]) / 1000
            r.append(f"{per_cgc / per:.2f}x cgc's throughput")
        rows.append(["cgc, one process per program", f"{theirs:.2f} s", f"{per_cgc * 1000:.1f} ms", ""])
    table(f"batch throughput over {n} NVIDIA example programs (target 330)",
          ["run", "total", "per program", "vs cgc"], rows)


def scaling():
    from cg2glsl.compiler import Source
    unit = (ROOT / "original_cg/grate_kill.cg").read_text()
    rows = []
    base = None
    Source(unit, "warmup.cg").translate("main", target="330")      # grammar tables, imports
    for k in (1, 2, 4, 8, 16, 32, 64):
        text = _replicate(unit, k)
        t0 = time.perf_counter()
        reps = max(1, 8 // k)
        for _ in range(reps):
            r = Source(text, "gen.cg").translate("main", target="330")
        dt = (time.perf_counter() - t0) / reps
        assert r.ok, [d.message for d in r.diagnostics]
        base = base or dt
        rows.append([f"{k}x", f"{len(text.splitlines())}", f"{dt * 1000:.1f} ms", f"{dt / base / k:.2f}"])
    table("scaling: generated shader (grate_kill.cg with k copies of its helper functions)",
          ["size", "lines", "translate", "time / (k * time at 1x)  (1.0 = linear)"], rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        out = ROOT / "build" / "bench"
        out.mkdir(parents=True, exist_ok=True)
        xs = [int(r[1]) for r in rows]
        ys = [float(r[2].split()[0]) for r in rows]
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.plot(xs, ys, "o-", label="cg2glsl translate (330, no validation)")
        ax.plot(xs, [ys[0] * x / xs[0] for x in xs], "--", alpha=0.6, label="linear from 1x")
        ax.set_xlabel("source lines")
        ax.set_ylabel("ms")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / "scaling.png", dpi=110)
        print(f"plot: {out / 'scaling.png'}")
    except ImportError:
        pass


def _replicate(text: str, k: int) -> str:
    """k copies of every function (renamed), all called from the entry, so all are translated."""
    import re
    funcs = ["geometry", "faceNormal", "lighting"]
    body = text
    extra = []
    for i in range(1, k):
        copy = text[:text.index("float4 main(")]
        for f in funcs:
            copy = re.sub(rf"\b{f}\b", f"{f}_{i}", copy)
        copy = re.sub(r"#define\s+\w+.*\n", "", copy)
        extra.append(copy)
        body = body.replace("float3 color = lighting(", f"hit = geometry_{i}(u, h, s, N_AXIS, U_AXIS, eye) > 0 ? hit : hit;\n    float3 color = lighting(")
    head, tail = body.split("float4 main(", 1)
    return head + "\n".join(extra) + "\nfloat4 main(" + tail


def main():
    cgc = shutil.which("cgc")
    progs = programs()
    print("cg2glsl benchmarks" + ("" if cgc else "  (cgc not installed: cgc columns left out)"))
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cores")
    if progs:
        cold_latency(next(p for p in progs if "twoLights" in p[0]) if any("twoLights" in p[0] for p in progs)
                     else progs[0], cgc)
        batch(progs, cgc)
    else:
        print("NVIDIA examples not installed: latency and batch sections skipped")
    scaling()


if __name__ == "__main__":
    main()
