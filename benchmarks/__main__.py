"""`make bench`: cg2glsl side by side with cgc, same files, one run; each goal beside its figure.

Sections (goals from issue 14; a goal not met reads MISSED):
  1. cold start: one `cg2glsl translate` process (the installed command), with and without validation,
     vs one cgc process; wall and CPU time (a busy machine inflates wall time far more)
  2. batch: one process over NVIDIA's examples and the libretro corpus (no validation, one core)
  3. --jobs N over the same files, against --jobs 1
  4. `check` over the libretro corpus, validated, vs cgc once per program
  5. sizes 1 KiB..1 MiB: time and peak memory must grow linearly
  6. depth: long operator chains, deep parentheses and blocks translate; beyond the limit, a diagnostic
Times are medians of CG2GLSL_BENCH_REPEAT runs (default 7) for sections 1, 2 and 5, of
CG2GLSL_BENCH_REPEAT_LONG (default 3) for sections 3 and 4; 2-4 run on every 8th libretro file
(CG2GLSL_BENCH_FULL=1: all of them); each figure is wall clock with CPU time (user + system,
children included) beside it, and the load average, since a busy machine inflates wall clock:
the --jobs goal is judged only while the load leaves the cores free. RSS is the peak resident
set of the process. Knobs: those, and CG2GLSL_BENCH_SECTIONS (e.g. "1,5").
"""
from __future__ import annotations

import json
import re
import os
import shutil
import sys
import tempfile
import time

from . import generate
from .corpus import STRIDE, libretro_files, libretro_programs, programs
from .measure import CG2GLSL, PY, REPEAT, goal, load_note, quiet, run, run_interleaved, table

REPEAT_LONG = int(os.environ.get("CG2GLSL_BENCH_REPEAT_LONG", "3"))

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


def _cgc_all(progs, tmp, repeat=REPEAT):
    """(wall, CPU) seconds to run cgc once per program (medians of `repeat` passes), and how many it compiled."""
    if not CGC:
        return None, 0
    import resource
    import statistics
    import subprocess
    totals, cpus, good = [], [], 0
    for _ in range(repeat):
        t = time.perf_counter()
        c = resource.getrusage(resource.RUSAGE_CHILDREN)
        good = 0
        for path, entry, stage in progs:
            p = subprocess.run([CGC, "-profile", CGC_PROFILE.get(_stage_of(entry, stage), "glslf"), "-entry", entry,
                                path, "-o", os.path.join(tmp, "c.glsl")], capture_output=True,
                               cwd=os.path.dirname(path))
            good += p.returncode == 0
        totals.append(time.perf_counter() - t)
        d = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(d.ru_utime + d.ru_stime - c.ru_utime - c.ru_stime)
    return (statistics.median(totals), statistics.median(cpus)), good


def _faster(theirs: float, ours: float) -> str:
    return f"{theirs / ours:.1f}x faster" if ours <= theirs else f"{ours / theirs:.1f}x slower"


def batch(corpora, tmp):
    rows = []
    cgc_times = {}
    for name, progs in corpora:
        lines = "".join(f"{p}\t{e}\t{s}\n" for p, e, s in progs)
        n = len(progs)
        ours = run(CG2GLSL[:1] + ["-m", "benchmarks.batch"], stdin=lines)
        theirs, good = _cgc_all(progs, tmp)
        cgc_times[name] = theirs
        per, per_cpu = ours.seconds / n * 1000, ours.cpu / n * 1000
        rows.append([f"cg2glsl, one process ({name}: {n} programs; {ours.output.strip()})",
                     f"{ours.seconds:.2f} s / {ours.cpu:.2f} s", f"{per:.2f} ms / {per_cpu:.2f} ms",
                     f"{ours.rss_mib:.0f} MiB", goal(per, 2, " ms", fmt="{:.0f}"), f"{ours.load:.1f}"])
        if theirs is not None:
            rows.append([f"cgc, one process per program ({name}; {good} compiled)",
                         f"{theirs[0]:.2f} s / {theirs[1]:.2f} s", f"{theirs[0] / n * 1000:.2f} ms / "
                         f"{theirs[1] / n * 1000:.2f} ms", "", f"cg2glsl {_faster(theirs[0], ours.seconds)} "
                         f"(CPU: {_faster(theirs[1], ours.cpu)})", ""])
    table(f"2. batch, no validation, one core, median of {REPEAT}",
          ["run", "total (wall / CPU)", "per program (wall / CPU)", "peak RSS", "goal", "load"], rows)
    return cgc_times


def jobs(files, tmp):
    """Throughput of --jobs 1..cores. The goal is wall-clock scaling, which only a quiet machine shows;
    CPU per program says whether the workers repeat work (it should not grow with N). The runs take
    turns (--jobs 1, 2, ..., then again), so a machine whose speed drifts meanwhile moves them alike."""
    cores = os.cpu_count() or 1
    rows = []
    base = None
    was_quiet = quiet(cores)
    runs = run_interleaved({n: CG2GLSL + ["translate", *files, "--entry", "auto", "--no-validate", "--out-dir",
                                          os.path.join(tmp, f"jobs{n}"), "-q", "--jobs", str(n)]
                            for n in range(1, cores + 1)}, repeat=REPEAT_LONG, warm=0)
    for n, r in runs.items():
        out = os.path.join(tmp, f"jobs{n}")
        count = sum(len(fs) for _, _, fs in os.walk(out))
        shutil.rmtree(out, ignore_errors=True)
        failed = re.search(r"(\d+) of (\d+) translations failed", r.output)
        if failed:            # one failure and nothing is written: count the translations made
            count = int(failed.group(2))
        tput = count / r.seconds
        base = base or tput or 1e-9
        speedup = tput / base
        if n == 1:
            g = ""
        elif was_quiet and quiet(cores):
            g = goal(speedup, 0.8 * n, "x", fmt="{:.1f}", higher_is_better=True)
        else:
            g = f"not judged (busy machine; >= {0.8 * n:.1f}x)"
        made = f"{count} translations" + (f" ({failed.group(1)} failed)" if failed else "")
        rows.append([f"--jobs {n}", made, f"{r.seconds:.2f} s", f"{r.cpu:.2f} s",
                     f"{r.cpu / max(count, 1) * 1000:.1f} ms", f"{r.rss_mib:.0f} MiB", f"{tput:.0f}/s",
                     f"{speedup:.2f}x", g, f"{r.load:.1f}"])
    table(f"3. translate --entry auto --no-validate --out-dir over {len(files)} files ({cores} cores), "
          f"median of {REPEAT_LONG}", ["run", "outputs", "wall", "CPU", "CPU a program", "peak RSS", "throughput",
                                       "vs --jobs 1", "goal", "load"], rows)


def check(files, progs, cgc, tmp):
    """`check` as CI would run it (validated, --jobs = cores) against cgc once per program, serially."""
    n = os.cpu_count() or 1
    r = run(CG2GLSL + ["check", *files, "--no-config", "--target", "330", "--jobs", str(n), "--format", "json"],
            repeat=REPEAT_LONG, warm=0)
    summary = ""
    try:
        data = json.loads(r.output[r.output.index("{"):])
        summary = ", ".join(f"{k} {v}" for k, v in data.get("summary", {}).items() if isinstance(v, int))
    except (ValueError, AttributeError):
        pass
    rows = [[f"cg2glsl check --target 330 --jobs {n} (validated; {summary})", f"{r.seconds:.2f} s", f"{r.cpu:.2f} s",
             f"{r.rss_mib:.0f} MiB", goal(r.seconds, cgc[0], " s (cgc)", fmt="{:.2f}") if cgc else "(no cgc)",
             f"{r.load:.1f}"]]
    if cgc:
        rows.append([f"cgc once per program ({len(progs)})", f"{cgc[0]:.2f} s", f"{cgc[1]:.2f} s", "", "",
                     load_note().split()[1]])
    table(f"4. check over {len(files)} libretro files, median of {REPEAT_LONG}",
          ["run", "wall", "CPU", "peak RSS", "goal", "load"], rows)


CGC_SIZES = (16, 256, 1024) if os.environ.get("CG2GLSL_BENCH_FULL") else (16, 256)   # cgc: 90 s CPU at 1 MiB


def sizes(tmp):
    """Time and memory per KiB must not grow; the goals are judged on CPU time (what a busy
    machine inflates least; on a quiet one wall clock is the same for an in-process run)."""
    rows = []
    ref = None
    for kb in (1, 4, 16, 64, 256, 1024):
        path = os.path.join(tmp, f"size{kb}.cg")
        with open(path, "w") as fh:
            fh.write(generate.sized(kb))
        r = run(CG2GLSL[:1] + ["-m", "benchmarks.one", path, str(REPEAT)], repeat=1, warm=0)
        d = json.loads(r.output)
        per_kb = d["cpu"] / kb * 1000
        mem_kb = max(0.0, d["rss_peak_mib"] - d["rss_base_mib"]) / kb * 1024
        if kb == 16:
            ref = (per_kb, mem_kb)
        lin = f"{per_kb / ref[0]:.2f} / {mem_kb / max(ref[1], 1e-9):.2f}" if ref and kb >= 16 else ""
        g = ""
        if ref and kb > 16:
            g = "linear" if per_kb <= 1.5 * ref[0] and mem_kb <= 1.5 * ref[1] else "MISSED (linear: <= 1.5)"
        if kb == 1024:
            g = "; ".join([g, goal(d["cpu"], 1.5, " s", fmt="{:.1f}"), goal(d["rss_peak_mib"], 100, " MiB")])
        cgc = ""
        if CGC and kb in CGC_SIZES:
            c = run([CGC, "-profile", "glslf", "-entry", "main", path, "-o", os.path.join(tmp, "c.glsl")],
                    repeat=1, warm=0)
            cgc = f"{c.cpu * 1000:.0f} ms, {c.rss_mib:.0f} MiB{'' if c.ok else ' (failed)'}"
        rows.append([f"{kb} KiB", "ok" if d["ok"] else f"FAILED: {d['message']}",
                     f"{d['seconds'] * 1000:.1f} / {d['cpu'] * 1000:.1f} ms", f"{per_kb:.2f} ms",
                     f"{d['rss_peak_mib']:.0f} MiB", f"{mem_kb:.0f} KiB", lin, cgc, g, f"{r.load:.1f}"])
    table(f"5. size: generated program (helpers called from main), in-process translation, no validation, "
          f"median of {REPEAT}", ["size", "result", "time (wall / CPU)", "CPU per KiB", "peak RSS",
                                  "RSS per KiB", "vs 16 KiB (CPU/mem)", "cgc (CPU, RSS)", "goal", "load"], rows)


def _all_targets() -> str:
    from cg2glsl.cli import TARGET_NAMES       # the targets `translate -t` takes
    return ",".join(TARGET_NAMES)


def depth(tmp):
    """Ordinary deep code translates for every target, validated; beyond the documented limit
    (sema's MAX_DEPTH) a program gets the limit diagnostic, not a crash."""
    cases = [("flat chain, 10,000 terms", generate.chain(10_000), True),
             ("1,000 nested parentheses", generate.parens(1_000), True),
             ("1,000 nested blocks", generate.blocks(1_000), True),
             ("100,000 nested parentheses (pathological)", generate.parens(100_000), False)]
    rows = []
    every = _all_targets()
    for name, text, must_pass in cases:
        path = os.path.join(tmp, "deep.cg")
        with open(path, "w") as fh:
            fh.write(text)
        out = os.path.join(tmp, "deep")
        args = (["-t", every, "--out-dir", out] if must_pass else
                ["--no-validate", "-o", os.path.join(tmp, "deep.glsl")])
        r = run(CG2GLSL + ["translate", path, *args], repeat=1, warm=0)
        written = sum(len(fs) for _, _, fs in os.walk(out))
        shutil.rmtree(out, ignore_errors=True)
        first = next((ln for ln in r.output.splitlines() if ": error:" in ln), "")
        result = (f"{written} targets, validated" if must_pass else "translated") if r.ok else \
            (first.split(": error: ", 1)[-1][:60] or r.output.strip()[-60:])
        if must_pass:
            g = "translates" if r.ok and written == len(every.split(",")) else "MISSED (translates)"
        else:
            g = "limit diagnostic" if not r.ok and "nested more than" in r.output and "Traceback" not in r.output \
                else "MISSED (a limit diagnostic)"
        cgc = ""
        if CGC:
            c = run([CGC, "-profile", "glslf", "-entry", "main", path, "-o", os.path.join(tmp, "c.glsl")],
                    repeat=1, warm=0)
            cgc = f"{'ok' if c.ok else 'fails'}, {c.cpu * 1000:.0f} ms"
        rows.append([name, result, f"{r.seconds * 1000:.0f} / {r.cpu * 1000:.0f} ms", f"{r.rss_mib:.0f} MiB", cgc,
                     g, f"{r.load:.1f}"])
    table("6. depth: one translate process each (every target, validated; the pathological one: 330, unvalidated)",
          ["program", "result", "time (wall / CPU)", "peak RSS", "cgc (CPU)", "goal", "load"], rows)


def main():
    print("cg2glsl benchmarks" + ("" if CGC else "  (cgc not installed: cgc columns left out)"))
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cores, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())} (a busy machine inflates every wall-clock figure)")
    tmp = tempfile.mkdtemp(prefix="cg2glsl-bench-")
    t0 = time.perf_counter()
    try:
        nvidia = programs()
        need = [x for x in ("2", "3", "4") if x in SECTIONS]
        sample = libretro_files(STRIDE) if need else []
        libretro = libretro_programs(STRIDE) if "2" in SECTIONS or "4" in SECTIONS else []
        if sample:
            print(f"libretro sample: every {STRIDE}th of the corpus's .cg files ({len(sample)} files"
                  f"{f', {len(libretro)} programs' if libretro else ''}; CG2GLSL_BENCH_FULL=1 for all)")
        if "1" in SECTIONS and nvidia:
            one = next((p for p in nvidia if "twoLights" in p[0]), nvidia[0])
            cold_start(one, tmp)
        corpora = [(n, p) for n, p in (("NVIDIA examples", nvidia), ("libretro-dev sample", libretro)) if p]
        cgc_times = {}
        if "2" in SECTIONS and corpora:
            cgc_times = batch(corpora, tmp)
        if "3" in SECTIONS and (nvidia or sample):
            jobs(sorted({p for p, _, _ in nvidia} | set(sample)), tmp)
        if "4" in SECTIONS and sample:
            cgc = cgc_times.get("libretro-dev sample") or _cgc_all(libretro, tmp, REPEAT_LONG)[0]
            check(sample, libretro, cgc, tmp)
        if "5" in SECTIONS:
            sizes(tmp)
        if "6" in SECTIONS:
            depth(tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"\n(make bench: {time.perf_counter() - t0:.0f} s; {load_note()})")


if __name__ == "__main__":
    main()
