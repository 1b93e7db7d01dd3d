"""What the emitted code costs: frame time of cg2glsl's GLSL 330 vs cgc's GLSL (-po version=330).

For every demo fragment variant (original_cg/grate_*.cg, entry main) and every NVIDIA
example fragment program (tests/corpus/nvidia_examples.toml, kind "cg"), both
compilers' programs are drawn full screen (size x size, RGBA8 target, no blending) with
identical inputs, built by the comparison package (cg2glsl/compare/): the same generated
pass-through vertex shader feeding every varying by semantic, uniforms and textures
derived from Cg names (the demo variants get the demo scene's uniforms, its wood texture
and plausible bar-unit coordinates / eye vectors instead).

Timing: after a warm-up (drivers compile lazily, at the first draw), `rounds` rounds of
A B A B (cg2glsl, cgc; which one goes first alternates between rounds), each measuring
`frames` draws; the median of the rounds is reported. The clock is the GPU timer query
on a real GPU, and the wall clock around ctx.finish() on Mesa's llvmpipe/softpipe, which
render lazily at flush time (their timer queries see only the submission).

Sanity: after timing, one frame of each is read back and compared as
cg2glsl.compare.diff compares fragment programs (>= 99 % of the pixels within 2/255).

NVIDIA's examples hold several byte-identical copies of some programs (C2E2f_passthru
five times, C8E4f_specSurf five times ...): each distinct (source, entry) is timed once,
and its row says how many copies it stands for.
"""
from __future__ import annotations

import hashlib
import os
import re
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .corpus import EXAMPLES, ROOT

DEMO_VARIANTS = ("kill", "alpha", "textured", "antialiased", "clipped_ends")
CELLS = 16                     # the comparison package's full-screen grid (varyings are bilinear in u, v)

# Why a program's cg2glsl GLSL is slower than cgc's (ratio > 1.05), from reading both GLSL
# texts; shown in the note column only where the measured ratio is above 1.05.
EXPLAIN: dict[str, str] = {
    # docs/performance.md has the details
    "C5E7_attenuateLighting:oneLight":
        "llvmpipe: distance(P, L) and normalize(L - P) share no subtraction (cgc writes both L - P)",
    "C5E10_spotAttenLighting:oneLight":
        "llvmpipe: distance(P, L) and normalize(L - P) share no subtraction (cgc writes both L - P)",
    "C3E6f_twoTextures":
        "llvmpipe: lerp -> mix(a, b, 0.5) (Mesa's flrp lowering) vs cgc's a + 0.5 * (b - a)",
}


# ------------------------------------------------------------------ the programs

@dataclass
class Case:
    name: str
    path: str
    entry: str
    defines: dict = field(default_factory=dict)
    demo: bool = False
    copies: int = 1


def _defines(p) -> dict:
    from cg2glsl.preprocess import parse_defines
    return parse_defines(p.get("defines") or [])     # NAME alone is NAME=1, as for -D


def cases(examples: Path = EXAMPLES) -> list[Case]:
    import tomllib
    out = [Case(f"grate_{v}", str(ROOT / "original_cg" / f"grate_{v}.cg"), "main", demo=True)
           for v in DEMO_VARIANTS]
    manifest = tomllib.loads((ROOT / "tests/corpus/nvidia_examples.toml").read_text())
    seen: dict[str, Case] = {}
    for p in manifest["program"]:
        if p.get("kind") != "cg" or p.get("stage") != "fragment":
            continue
        path = Path(examples) / p["file"]
        if not path.exists():
            continue
        d = _defines(p)
        key = hashlib.sha1(path.read_bytes() + repr((p["entry"], sorted(d.items()))).encode()).hexdigest()
        if key in seen:
            seen[key].copies += 1
            continue
        stem = Path(p["file"]).stem
        name = stem if p["entry"] == stem else f"{stem}:{p['entry']}"
        if any(c.name == name for c in out):
            name += f" ({Path(p['file']).parent.name})"
        c = Case(name, str(path), p["entry"], d)
        seen[key] = c
        out.append(c)
    return out


# ------------------------------------------------------------------ demo inputs

def _demo_inputs(case: Case):
    """Uniform values, textures and a varying function for a GrateShader variant."""
    from cg2glsl.compare import inputs
    from cg2glsl.demo import scene
    values = dict(scene.all_uniforms())
    textures = {"slatTexture": (scene.make_texture(), "linear")}

    def varying(sem, u, v):
        one = np.ones_like(u)
        if sem == "TEXCOORD0":       # bar units: 24 bars across the screen, v spans the bar extent's ends
            return np.stack([24.0 * u, 66.0 * v, 0 * u, one], -1)
        if sem == "TEXCOORD1":       # eye vector in the {u, v, n} frame: eye above the middle
            return np.stack([8.0 * (0.5 - u), 20.0 * (0.5 - v), 6.0 * one, one], -1)
        return inputs.varying_value(sem, u, v)
    return values, textures, varying


# ------------------------------------------------------------------ drawing one program repeatedly

class Bench:
    """One fragment program bound for repeated full-screen draws (the setup of
    cg2glsl.compare.gl.render_fragment, kept alive instead of released after one draw)."""

    def __init__(self, ctx, it, size, values=None, textures=None, varying_fn=None):
        from cg2glsl.compare import gl as drv
        from cg2glsl.compare import inputs
        self.ctx, self.it, self.size = ctx, it, size
        self._res, self._made = [], []
        varying_fn = varying_fn or inputs.varying_value
        locs = {}
        for o in it.outputs:
            m = re.fullmatch(r"COLOR(\d)", o.semantic)
            if m:
                locs[o.glsl] = int(m.group(1))
        self.writes_depth = any(o.semantic == "DEPTH" for o in it.outputs)
        try:
            self.prog = ctx.program(vertex_shader=drv._vs_for(it), fragment_shader=it.glsl,
                                    fragment_outputs=locs if it.compiler == "cgc" else None)
        except Exception as exc:
            raise drv.CannotRun(f"{it.compiler}'s fragment program does not build: {str(exc).strip()[:500]}") from exc
        try:
            u, v, idx = drv.grid_mesh(CELLS)
            pos = np.stack([2 * u - 1, 2 * v - 1, np.zeros_like(u), np.ones_like(u)], -1)
            members = drv._members(self.prog)
            content = []
            if "h_pos" in members:
                content.append((self._keep(ctx.buffer(pos.astype("f4").tobytes())), "4f", "h_pos"))
            for i, var in enumerate(it.varyings):
                if f"h_v{i}" in members:
                    data = np.ascontiguousarray(varying_fn(var.semantic, u, v), dtype="f4")
                    content.append((self._keep(ctx.buffer(data.tobytes())), "4f", f"h_v{i}"))
            ib = self._keep(ctx.buffer(idx.tobytes()))
            self.nidx = len(idx)
            self.vao = self._keep(ctx.vertex_array(self.prog, content, index_buffer=ib, index_element_size=4))
            self.units, self._made = drv.bind_uniforms(self.prog, it, values, textures)
            n_color = max(locs.values(), default=0) + 1
            self.n_color = n_color
            colors = [self._keep(ctx.texture((size, size), 4, dtype="f1")) for _ in range(n_color)]
            depth = self._keep(ctx.depth_texture((size, size))) if self.writes_depth else None
            self.fbo = self._keep(ctx.framebuffer(color_attachments=colors, depth_attachment=depth))
        except Exception:
            self.release()
            raise

    def _keep(self, r):
        self._res.append(r)
        return r

    def draw(self):
        from cg2glsl.compare import gl as drv
        ctx = self.ctx
        self.fbo.use()
        self.fbo.viewport = (0, 0, self.size, self.size)
        ctx.disable(ctx.BLEND | ctx.CULL_FACE | ctx.DEPTH_TEST)
        if self.writes_depth:
            ctx.enable(ctx.DEPTH_TEST)
            ctx.depth_func = "1"
        drv.bind_textures(self.units)
        self.vao.render(ctx.TRIANGLES, vertices=self.nidx)

    def image(self) -> dict:
        """One cleared frame, read back: {location: (H, W, 4) float32 in [0, 1]}."""
        self.fbo.use()
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.draw()
        self.ctx.disable(self.ctx.DEPTH_TEST)
        out = {}
        for i in range(self.n_color):
            data = self.fbo.read(components=4, attachment=i)
            out[i] = np.frombuffer(data, dtype=np.uint8).reshape(self.size, self.size, 4) / 255.0
        return out

    def release(self):
        from cg2glsl.compare import gl as drv
        for r in reversed(self._res):
            try:
                r.release()
            except Exception:
                pass
        self._res = []
        drv.delete_textures(self._made)
        self._made = []
        try:
            self.prog.release()
        except Exception:
            pass


# ------------------------------------------------------------------ clocks

def default_rounds() -> int:
    return int(os.environ.get("CG2GLSL_BENCH_ROUNDS", "5"))


def gpu_timer_meaningful(ctx) -> bool:
    r = ctx.info.get("GL_RENDERER", "")
    return not any(k in r for k in ("llvmpipe", "softpipe", "lavapipe", "swrast"))


def clock_name(ctx) -> str:
    return "GPU timer queries" if gpu_timer_meaningful(ctx) else "wall clock around ctx.finish() (llvmpipe renders lazily)"


def time_draws(ctx, draw, frames: int, gpu: bool) -> float:
    """ms per frame over `frames` draws."""
    if gpu:
        q = ctx.query(time=True)
        with q:
            for _ in range(frames):
                draw()
        ctx.finish()
        ms = q.elapsed / frames / 1e6
        q.release() if hasattr(q, "release") else None
        return ms
    ctx.finish()
    t = time.perf_counter()
    for _ in range(frames):
        draw()
    ctx.finish()
    return (time.perf_counter() - t) / frames * 1e3


def _agreement(ia: dict, ib: dict):
    """(fraction of pixels within 2/255 on the worst output, max diff in 1/255)."""
    from cg2glsl.compare.diff import PIXEL_TOL
    worst = (1.0, 0.0)
    for loc in set(ia) & set(ib):
        d = np.abs(ia[loc] - ib[loc]).max(-1)
        frac = float((d <= PIXEL_TOL + 1e-6).mean())
        if frac < worst[0] or (frac == worst[0] and d.max() * 255 > worst[1]):
            worst = (frac, float(d.max()) * 255)
    return worst


# ------------------------------------------------------------------ the benchmark

def _compile(case: Case):
    """(cgc Interface, cg2glsl Interface) or raises RuntimeError with a reason."""
    from cg2glsl.compare.cgc import run_cgc
    from cg2glsl.compare.diff import translate_ours
    from cg2glsl.compare.iface import from_cgc, from_reflection
    text = Path(case.path).read_text(encoding="utf-8", errors="replace")
    ours = translate_ours(text, case.path, case.entry, "fragment", "330", case.defines, ())
    if not ours.ok:
        raise RuntimeError("cg2glsl rejects it")
    res = run_cgc(case.path, case.entry, "fragment",
                  defines=[f"{k}={v}" if v not in (None, "") else k for k, v in case.defines.items()])
    if not res.ok:
        raise RuntimeError("cgc rejects it: " + (res.messages.strip().splitlines() or ["?"])[-1])
    return from_cgc(res, "fragment"), from_reflection(ours.glsl, ours.reflection)


def run(ctx, *, frames: int = 30, size: int = 1024, rounds: int | None = None, log=print,
        only=None, results: list | None = None):
    """Rows [program, cg2glsl ms, cgc ms, ratio, note]; None when cgc is not installed.

    `results`, when given, receives one dict a program with every round's timings."""
    from cg2glsl.compare.cgc import cgc_path
    from cg2glsl.compare.gl import CannotRun
    if cgc_path() is None:
        return None
    n_rounds = rounds or default_rounds()
    gpu = gpu_timer_meaningful(ctx)
    log(f"  shader cost: {clock_name(ctx)}; {n_rounds} rounds x {frames} frames a program, "
        f"cg2glsl and cgc alternating (A B A B), median of the rounds")
    rows = []
    for case in cases():
        if only and not any(o in case.name for o in only):
            continue
        name = case.name + (f" (x{case.copies})" if case.copies > 1 else "")
        try:
            a, b = _compile(case)
        except RuntimeError as e:
            rows.append([name, "-", "-", "-", str(e)])
            continue
        notes = []
        sa = {s.cgname: s.gltype for s in a.samplers}
        for s in b.samplers:
            if sa.get(s.cgname) and s.gltype and sa[s.cgname] != s.gltype:
                notes.append(f"not comparable: cgc makes tex2Dproj({s.cgname}) a shadow lookup "
                             f"({sa[s.cgname]}), cg2glsl a projective colour one")
        values, textures, vfn = _demo_inputs(case) if case.demo else (None, None, None)
        benches = {}
        try:
            try:
                benches["cgc"] = Bench(ctx, a, size, values, textures, vfn)
                benches["ours"] = Bench(ctx, b, size, values, textures, vfn)
            except CannotRun as e:
                rows.append([name, "-", "-", "-", str(e)[:120]])
                continue
            for k in ("ours", "cgc"):                 # warm-up: lazy compiles, texture uploads
                for _ in range(3):
                    benches[k].draw()
            ctx.finish()
            t = {"ours": [], "cgc": []}
            for r in range(n_rounds):
                order = ("ours", "cgc") if r % 2 == 0 else ("cgc", "ours")
                for k in order:
                    t[k].append(time_draws(ctx, benches[k].draw, frames, gpu))
            frac, maxd = _agreement(benches["cgc"].image(), benches["ours"].image())
        finally:
            for bn in benches.values():
                bn.release()
        mo, mc = statistics.median(t["ours"]), statistics.median(t["cgc"])
        ratio = mo / mc if mc > 0 else float("nan")
        spread = max((max(v) - min(v)) / statistics.median(v) for v in t.values() if statistics.median(v) > 0)
        if frac < 0.99 and not notes:
            notes.append(f"IMAGES DIFFER: {100 * frac:.1f}% of pixels within 2/255")
        fastest = min(t["ours"]) / min(t["cgc"]) if min(t["cgc"]) > 0 else float("nan")
        if ratio > 1.05 and not notes:
            if case.name in EXPLAIN:
                notes.append(EXPLAIN[case.name])
            elif fastest <= 1.05:
                notes.append(f"noise: fastest rounds' ratio {fastest:.3f}, round-to-round spread {100 * spread:.0f}%")
            else:
                notes.append(f"unexplained: fastest rounds' ratio {fastest:.3f}, spread {100 * spread:.0f}%")
        if results is not None:
            results.append({"program": case.name, "copies": case.copies, "ours_ms": t["ours"],
                            "cgc_ms": t["cgc"], "agree_fraction": frac, "max_diff_255": maxd,
                            "spread": spread, "clock": "gpu" if gpu else "wall"})
        rows.append([name, f"{mo:.3f}", f"{mc:.3f}", f"{ratio:.3f}", "; ".join(notes)])
        log(f"  {name:<40} cg2glsl {mo:8.3f} ms  cgc {mc:8.3f} ms  ratio {ratio:.3f}  "
            f"(fastest rounds {fastest:.3f}; agree {100 * frac:.2f}%, max diff {maxd:.0f}/255; "
            f"spread {100 * spread:.0f}%)")
    return rows


def main(argv=None):
    import sys
    from cg2glsl.render.harness import get_context
    argv = sys.argv[1:] if argv is None else argv
    frames = int(os.environ.get("CG2GLSL_BENCH_FRAMES", "30"))
    ctx = get_context()
    print(f"GL_RENDERER: {ctx.info.get('GL_RENDERER')}")
    rows = run(ctx, frames=frames, size=int(os.environ.get("CG2GLSL_BENCH_SIZE", "1024")), only=argv or None)
    if rows is None:
        print("cgc not installed")
        return 0
    from .gpu import table
    table("shader cost", ["program", "cg2glsl ms", "cgc ms", "ratio", "note"], rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
