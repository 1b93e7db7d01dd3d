"""`make bench`: cg2glsl side by side with cgc, same files, one run; each goal beside its figure.

Sections (goals from issue 14; a goal not met reads MISSED):
  1. cold start: one `cg2glsl translate` process (the installed command), with and without validation,
     vs one cgc process; wall and CPU time (a busy machine inflates wall time far more)
  2. batch: one process over NVIDIA's examples and the libretro corpus (no validation, one core)
  3. --jobs N over the same files, against --jobs 1
  4. `check` over the libretro corpus, validated, vs cgc once per program
  5. sizes 1 KiB..1 MiB: time and peak memory must grow linearly
  6. depth: long operator chains, deep parentheses and blocks translate; beyond the limit, a diagnostic
Times are medians of CG2GLSL_BENCH_REPEAT runs (default 7); RSS is the peak resident set of the process.
Knobs: CG2GLSL_BENCH_REPEAT, CG2GLSL_BENCH_SECTIONS (e.g. "1,5").
"""
from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time

from . import generate
from .corpus import libretro_programs, programs
from .measure import CG2GLSL, PY, REPEAT, goal, run, run_interleaved, table

SECTIONS = os.environ.get("CG2GLSL_BENCH_SECTIONS", "1,2,3,4,5,6").split(",")
CGC = shutil.which("cgc")
CGC_PROFILE = {"vertex": "glslv", "fragment": "glslf"}


def _stage_of(entry, stage):
    return stage or ("vertex" if "vert" in entry.lower() else "fragment")


def _installed_command():
    """The `cg2glsl` console script beside this Python (what a build system runs), if it is the fast one."""
    script = os.path.join(os.path.dirname(PY), "cg2glsl")
    try:
        with open(script) as fh:
            return [script] if "cg2glsl.quick" in fh.read(4096) else None
    except OSError:
        return None


def cold_start(sample, tmp):
    path, entry, stage = sample
    out = os.path.join(tmp, "o.glsl")
    command = _installed_command() or CG2GLSL
    args = ["translate", path, "--entry", entry, "--stage", stage, "-o", out]
    name = "cg2glsl" if command is not CG2GLSL else "python -m cg2glsl"
    run(command + args + ["--no-validate"], repeat=1)           # the output glslangValidator reads
    cmds = {"nv": command + args + ["--no-validate"], "val": command + args, "py": [PY, "-c", "pass"]}
    if command is not CG2GLSL:
        cmds["m"] = CG2GLSL + args + ["--no-validate"]
    if CGC:
        cmds["cgc"] = [CGC, "-profile", CGC_PROFILE[stage], "-entry", entry, path, "-o", os.path.join(tmp, "c.glsl")]
        cmds["glslang"] = ["glslangValidator", "-S", "vert" if stage == "vertex" else "frag", out]
    r = run_interleaved(cmds)
    nv, val, py = r["nv"], r["val"], r["py"]
    rows = [["python -c pass (the floor)", f"{py.ms:.1f} ms", f"{py.cpu_ms:.1f} ms", "", f"{py.rss_mib:.0f} MiB", ""]]
    if "m" in r:
        m = r["m"]
        rows.append(["python -m cg2glsl translate --no-validate", f"{m.ms:.1f} ms", f"{m.cpu_ms:.1f} ms", "",
                     f"{m.rss_mib:.0f} MiB", "(runpy's imports on top)"])
    if CGC:
        cgc, glslang = r["cgc"], r["glslang"]
        rows += [[f"{name} translate --no-validate", f"{nv.ms:.1f} ms", f"{nv.cpu_ms:.1f} ms", f"{nv.ms / cgc.ms:.1f}x",
                  f"{nv.rss_mib:.0f} MiB", goal(nv.ms, 4 * cgc.ms, " ms (4x cgc)")],
                 [f"{name} translate (validated)", f"{val.ms:.1f} ms", f"{val.cpu_ms:.1f} ms",
                  f"{val.ms / cgc.ms:.1f}x", f"{val.rss_mib:.0f} MiB",
                  goal(val.ms, 4 * cgc.ms + glslang.ms, " ms (4x cgc + glslang)")],
                 ["cgc", f"{cgc.ms:.1f} ms", f"{cgc.cpu_ms:.1f} ms", "1.0x", f"{cgc.rss_mib:.0f} MiB", ""],
                 ["glslangValidator (one shader)", f"{glslang.ms:.1f} ms", f"{glslang.cpu_ms:.1f} ms", "",
                  f"{glslang.rss_mib:.0f} MiB", ""],
                 ["CPU time: --no-validate", "", f"{nv.cpu_ms / cgc.cpu_ms:.1f}x cgc", "", "",
                  goal(nv.cpu_ms, 4 * cgc.cpu_ms, " ms (4x cgc)")],
                 ["CPU time: validated", "", f"{(val.cpu_ms - glslang.cpu_ms) / cgc.cpu_ms:.1f}x cgc + glslang",
                  "", "", goal(val.cpu_ms, 4 * cgc.cpu_ms + glslang.cpu_ms, " ms (4x cgc + glslang)")]]
    else:
        rows += [[f"{name} translate --no-validate", f"{nv.ms:.1f} ms", f"{nv.cpu_ms:.1f} ms", "-",
                  f"{nv.rss_mib:.0f} MiB", "(no cgc)"],
                 [f"{name} translate (validated)", f"{val.ms:.1f} ms", f"{val.cpu_ms:.1f} ms", "-",
                  f"{val.rss_mib:.0f} MiB", "(no cgc)"]]
    table(f"1. cold start: {os.path.basename(path)} ({entry}), median of {REPEAT}, interleaved; load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}",
          ["command", "wall", "CPU (user+sys)", "vs cgc", "peak RSS", "goal (wall; CPU in the last rows)"], rows)


def _cgc_all(progs, tmp):
    """Seconds to run cgc once per program (median of REPEAT passes), and how many it compiled."""
    if not CGC:
        return None, 0
    import statistics
    import subprocess
    totals, good = [], 0
    for _ in range(REPEAT):
        t = time.perf_counter()
        good = 0
        for path, entry, stage in progs:
            p = subprocess.run([CGC, "-profile", CGC_PROFILE[_stage_of(entry, stage)], "-entry", entry, path,
                                "-o", os.path.join(tmp, "c.glsl")], capture_output=True, cwd=os.path.dirname(path))
            good += p.returncode == 0
        totals.append(time.perf_counter() - t)
    return statistics.median(totals), good


def batch(corpora, tmp):
    rows = []
    cgc_times = {}
    for name, progs in corpora:
        lines = "".join(f"{p}\t{e}\t{s}\n" for p, e, s in progs)
        n = len(progs)
        ours = run(CG2GLSL[:1] + ["-m", "benchmarks.batch"], stdin=lines)
        theirs, good = _cgc_all(progs, tmp)
        cgc_times[name] = theirs
        per = ours.seconds / n * 1000
        rows.append([f"cg2glsl, one process ({name}: {n} programs; {ours.output.strip()})", f"{ours.seconds:.2f} s",
                     f"{per:.2f} ms", f"{ours.rss_mib:.0f} MiB", goal(per, 2, " ms", fmt="{:.0f}")])
        if theirs is not None:
            rows.append([f"cgc, one process per program ({name}; {good} compiled)", f"{theirs:.2f} s",
                         f"{theirs / n * 1000:.2f} ms", "", f"cg2glsl {theirs / ours.seconds:.1f}x faster"])
    table(f"2. batch, no validation, one core, median of {REPEAT}",
          ["run", "total", "per program", "peak RSS", "goal"], rows)
    return cgc_times


def jobs(files, tmp):
    cores = os.cpu_count() or 1
    rows = []
    base = None
    for n in range(1, cores + 1):
        out = os.path.join(tmp, f"jobs{n}")
        r = run(CG2GLSL + ["translate", *files, "--entry", "auto", "--no-validate", "--out-dir", out, "-q",
                           "--jobs", str(n)])
        count = sum(len(fs) for _, _, fs in os.walk(out))
        shutil.rmtree(out, ignore_errors=True)
        tput = count / r.seconds
        base = base or tput
        speedup = tput / base
        rows.append([f"--jobs {n}", f"{count} programs", f"{r.seconds:.2f} s", f"{tput:.0f}/s", f"{speedup:.2f}x",
                     "" if n == 1 else goal(speedup, 0.8 * n, "x", fmt="{:.1f}", higher_is_better=True)])
    table(f"3. translate --entry auto --no-validate --out-dir over {len(files)} files ({cores} cores), "
          f"median of {REPEAT}", ["run", "outputs", "total", "throughput", "vs --jobs 1", "goal"], rows)


def check(progs, cgc_seconds, tmp):
    from .corpus import LIBRETRO
    rows = []
    for n in (1, os.cpu_count() or 1) if (os.cpu_count() or 1) > 1 else (1,):
        r = run(CG2GLSL + ["check", str(LIBRETRO), "--no-config", "--target", "330", "--jobs", str(n),
                           "--format", "json"])
        summary = ""
        try:
            data = json.loads(r.output[r.output.index("{"):])
            summary = ", ".join(f"{k} {v}" for k, v in data.get("summary", {}).items() if isinstance(v, int))
        except (ValueError, AttributeError):
            pass
        rows.append([f"cg2glsl check --target 330 --jobs {n} (validated; {summary})", f"{r.seconds:.2f} s",
                     f"{r.rss_mib:.0f} MiB",
                     goal(r.seconds, cgc_seconds, " s (cgc)", fmt="{:.2f}") if cgc_seconds else "(no cgc)"])
    if cgc_seconds:
        rows.append([f"cgc once per program ({len(progs)})", f"{cgc_seconds:.2f} s", "", ""])
    table(f"4. check over the libretro corpus, median of {REPEAT}", ["run", "total", "peak RSS", "goal"], rows)


def sizes(tmp):
    rows = []
    ref = None
    for kb in (1, 4, 16, 64, 256, 1024):
        path = os.path.join(tmp, f"size{kb}.cg")
        with open(path, "w") as fh:
            fh.write(generate.sized(kb))
        reps = max(1, min(REPEAT, 256 // kb))
        r = run(CG2GLSL[:1] + ["-m", "benchmarks.one", path, str(reps)], repeat=1, warm=0)
        d = json.loads(r.output)
        per_kb = d["seconds"] / kb * 1000
        mem_kb = max(0.0, d["rss_peak_mib"] - d["rss_base_mib"]) / kb * 1024
        if kb == 16:
            ref = (per_kb, mem_kb)
        lin = f"{per_kb / ref[0]:.2f} / {mem_kb / max(ref[1], 1e-9):.2f}" if ref and kb >= 16 else ""
        g = ""
        if ref and kb > 16:
            g = "linear" if per_kb <= 1.5 * ref[0] and mem_kb <= 1.5 * ref[1] else "MISSED (linear: <= 1.5)"
        if kb == 1024:
            g = "; ".join([g, goal(d["seconds"], 1.5, " s", fmt="{:.1f}"), goal(d["rss_peak_mib"], 100, " MiB")])
        cgc = ""
        if CGC and kb in (16, 1024):
            c = run([CGC, "-profile", "glslf", "-entry", "main", path, "-o", os.path.join(tmp, "c.glsl")],
                    repeat=1, warm=0)
            cgc = f"{c.seconds * 1000:.0f} ms, {c.rss_mib:.0f} MiB{'' if c.ok else ' (failed)'}"
        rows.append([f"{kb} KiB", "ok" if d["ok"] else f"FAILED: {d['message']}", f"{d['seconds'] * 1000:.1f} ms",
                     f"{per_kb:.2f} ms", f"{d['rss_peak_mib']:.0f} MiB", f"{mem_kb:.0f} KiB", lin, cgc, g])
    table("5. size: generated program (helpers called from main), in-process translation, no validation",
          ["size", "result", "time", "per KiB", "peak RSS", "RSS per KiB", "vs 16 KiB (time/mem)", "cgc",
           "goal"], rows)


def depth(tmp):
    cases = [("flat chain, 10,000 terms", generate.chain(10_000), True),
             ("1,000 nested parentheses", generate.parens(1_000), True),
             ("1,000 nested blocks", generate.blocks(1_000), True),
             ("100,000 nested parentheses (pathological)", generate.parens(100_000), False)]
    rows = []
    for name, text, must_pass in cases:
        path = os.path.join(tmp, "deep.cg")
        with open(path, "w") as fh:
            fh.write(text)
        r = run(CG2GLSL + ["translate", path, "--no-validate", "-o", os.path.join(tmp, "deep.glsl")],
                repeat=1, warm=0)
        first = next((ln for ln in r.output.splitlines() if ": error:" in ln), "")
        result = "translated" if r.ok else (first.split(": error: ", 1)[-1][:70] or r.output.strip()[-70:])
        if must_pass:
            g = "translates" if r.ok else "MISSED (translates)"
        else:
            g = "limit diagnostic" if not r.ok and "nested more than" in r.output and "Traceback" not in r.output \
                else "MISSED (a limit diagnostic)"
        cgc = ""
        if CGC:
            c = run([CGC, "-profile", "glslf", "-entry", "main", path, "-o", os.path.join(tmp, "c.glsl")],
                    repeat=1, warm=0)
            cgc = f"{'ok' if c.ok else 'fails'}, {c.seconds * 1000:.0f} ms"
        rows.append([name, result, f"{r.seconds * 1000:.0f} ms", f"{r.rss_mib:.0f} MiB", cgc, g])
    table("6. depth: one translate process each", ["program", "result", "time", "peak RSS", "cgc", "goal"], rows)


def main():
    print("cg2glsl benchmarks" + ("" if CGC else "  (cgc not installed: cgc columns left out)"))
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cores, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())} (a busy machine inflates every figure)")
    tmp = tempfile.mkdtemp(prefix="cg2glsl-bench-")
    try:
        nvidia = programs()
        libretro = libretro_programs()
        if "1" in SECTIONS and nvidia:
            sample = next((p for p in nvidia if "twoLights" in p[0]), nvidia[0])
            cold_start(sample, tmp)
        corpora = [(n, p) for n, p in (("NVIDIA examples", nvidia), ("libretro-dev", libretro)) if p]
        cgc_times = {}
        if "2" in SECTIONS and corpora:
            cgc_times = batch(corpora, tmp)
        if "3" in SECTIONS and corpora:
            jobs(sorted({p for _, progs in corpora for p, _, _ in progs}), tmp)
        if "4" in SECTIONS and libretro:
            if "libretro-dev" not in cgc_times:
                cgc_times["libretro-dev"] = _cgc_all(libretro, tmp)[0]
            check(libretro, cgc_times["libretro-dev"], tmp)
        if "5" in SECTIONS:
            sizes(tmp)
        if "6" in SECTIONS:
            depth(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
