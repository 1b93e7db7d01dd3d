"""Compile one Cg program with cgc and with cg2glsl, run both on identical inputs, compare.

Fragment programs: a 64x64 full-screen grid; every varying fed by semantic
(inputs.varying_value), uniforms from their names, samplers bound to procedural
textures. They agree when >= 99 % of the pixels of every colour output (and the depth
output) are within 2/255 on every channel (values clamped to [0, 1] as a UNORM target
would store them).
Vertex programs: 96 vertices with every attribute the program reads; gl_Position and
every output varying captured by transform feedback; they agree when every compared
component is within 1e-4 relative (|a - b| <= 1e-4 * max(1, |a|, |b|)), on the
components the Cg output type has.
A program that cannot be compared says why and is never counted as agreeing.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from . import gl as drv
from .cgc import CgcResult, run_cgc
from .iface import Interface, from_cgc, from_reflection

AGREE, DISAGREE, CANNOT = "agree", "disagree", "cannot compare"
PIXEL_TOL = 2.0 / 255.0
PIXEL_FRACTION = 0.99
VERTEX_RTOL = 1e-4


@dataclass
class Comparison:
    status: str
    reason: str
    stage: str | None = None
    metrics: dict = field(default_factory=dict)
    heatmap: np.ndarray | None = None      # (H, W*3, 3) uint8: cgc | cg2glsl | difference
    cgc_glsl: str = ""
    ours_glsl: str = ""

    @property
    def agrees(self) -> bool:
        return self.status == AGREE


_ctx = None


def context():
    global _ctx
    if _ctx is None:
        from ..render.harness import get_context
        _ctx = get_context(330)
    return _ctx


def _first_error(diags, line_map=None, path="<input>") -> str:
    from ..diagnostics import render
    errs = [d for d in diags if d.is_error]
    if not errs:
        return "no GLSL produced"
    text = render(errs[0], line_map, default_file=path).strip().splitlines()
    return text[0] if text else errs[0].message


def translate_ours(text, path, entry, stage, target, defines, include_dirs):
    from ..compiler import Source
    src = Source(text, path, defines=defines, include_dirs=list(include_dirs or ()))
    return src.translate(entry, stage=stage, target=target)


def compare_source(text: str, path: str, entry: str, stage: str | None = None, target: str = "330",
                   defines: dict | None = None, include_dirs=(), *, cgc: CgcResult | None = None,
                   ctx=None) -> Comparison:
    ours = translate_ours(text, path, entry, stage, target, defines, include_dirs)
    if stage is None:
        stage = ours.stage or (ours.reflection or {}).get("stage")
    if stage is None:
        return Comparison(CANNOT, "the stage is unknown (cg2glsl could not infer it: "
                          f"{_first_error(ours.diagnostics, ours.line_map, path)}); pass --stage", None)
    if stage == "geometry":
        return Comparison(CANNOT, "cgc writes geometry programs only as GLSL 1.10 with GL_EXT_geometry_shader4 "
                          "(-profile glslg), which core contexts and Mesa do not offer", stage)
    if stage in ("tess_control", "tess_eval"):
        return Comparison(CANNOT, "cgc has no GLSL profile for tessellation programs (gp5tcp/gp5tep are "
                          "NVIDIA assembly)", stage)
    if cgc is None:
        if os.path.exists(path):
            # NAME=VALUE spelled out: cgc's bare -DNAME would mean 1 where ours means the value given
            cgc = run_cgc(path, entry, stage, defines=[f"{k}={v}" for k, v in (defines or {}).items()],
                          include_dirs=include_dirs)
        else:
            from .cgc import run_cgc_text
            cgc = run_cgc_text(text, entry, stage)
    if not cgc.ok:
        msg = cgc.messages.strip().splitlines()
        return Comparison(CANNOT, "cgc rejects the program: " + (msg[-1] if msg else "no output"), stage)
    if not ours.ok:
        return Comparison(DISAGREE, "cg2glsl rejects a program cgc accepts: " + _first_error(ours.diagnostics, ours.line_map, path),
                          stage, cgc_glsl=cgc.glsl)
    a = from_cgc(cgc, stage)
    b = from_reflection(ours.glsl, ours.reflection)
    return compare_interfaces(a, b, stage, ctx=ctx)


def compare_interfaces(a: Interface, b: Interface, stage: str, *, ctx=None, values=None,
                       textures=None) -> Comparison:
    """a: cgc's program, b: cg2glsl's."""
    ctx = ctx or context()
    base = dict(cgc_glsl=a.glsl, ours_glsl=b.glsl)
    # samplers: the same Cg sampler must be the same kind of GL texture on both sides
    sa = {s.cgname: s.gltype for s in a.samplers}
    for s in b.samplers:
        if s.cgname in sa and sa[s.cgname] and s.gltype and sa[s.cgname] != s.gltype:
            return Comparison(CANNOT, f"sampler '{s.cgname}' is a {sa[s.cgname]} in cgc's GLSL but a "
                              f"{s.gltype} in cg2glsl's (cgc turns tex2Dproj(sampler2D, float4) into a "
                              "shadow lookup; cg2glsl makes it a projective colour lookup, as documented)",
                              stage, **base)
    for s in a.samplers + b.samplers:
        try:
            drv.sampler_kind(s.gltype)
        except drv.CannotRun as e:
            return Comparison(CANNOT, f"sampler '{s.cgname}': {e}", stage, **base)
    try:
        if stage == "fragment":
            return _compare_fragment(ctx, a, b, values, textures, base)
        return _compare_vertex(ctx, a, b, values, textures, base)
    except drv.CannotRun as e:
        if str(e).startswith("cg2glsl"):
            return Comparison(DISAGREE, str(e), stage, **base)
        return Comparison(CANNOT, str(e), stage, **base)


def _to_img(x):
    return np.clip(np.nan_to_num(x, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0)


def heatmap_image(ca: np.ndarray, cb: np.ndarray, diff: np.ndarray, scale: int = 4) -> np.ndarray:
    """cgc | cg2glsl | difference (black: equal, yellow: at tolerance, red: 10x tolerance)."""
    ia = (_to_img(ca)[..., :3] * 255).round().astype(np.uint8)
    ib = (_to_img(cb)[..., :3] * 255).round().astype(np.uint8)
    t = np.clip(diff / (10 * PIXEL_TOL), 0, 1)
    h = np.zeros(diff.shape + (3,), np.uint8)
    h[..., 0] = (np.minimum(1, 3 * t) * 255).astype(np.uint8)
    h[..., 1] = (np.clip(1 - np.abs(t - 0.1) * 10, 0, 1) * 255 * (diff > PIXEL_TOL)).astype(np.uint8)
    sep = np.full((diff.shape[0], 2, 3), 128, np.uint8)
    img = np.concatenate([ia, sep, ib, sep, h], 1)
    return np.repeat(np.repeat(img, scale, 0), scale, 1)


def _run_both(run, ctx, a, b, values, textures):
    """cgc's program, then ours, on the same inputs; a failure of ours is labelled as ours."""
    ra = run(ctx, a, values=values, textures=textures)
    try:
        rb = run(ctx, b, values=values, textures=textures)
    except drv.CannotRun as e:
        raise drv.CannotRun("cg2glsl" + str(e)[7:]) from e
    return ra, rb


def _compare_fragment(ctx, a, b, values, textures, base):
    oa = {o.semantic for o in a.outputs}
    ob = {o.semantic for o in b.outputs}
    if oa != ob:
        return Comparison(DISAGREE, f"outputs differ: cgc writes {sorted(oa)}, cg2glsl {sorted(ob)}",
                          "fragment", **base)
    ra, rb = _run_both(drv.render_fragment, ctx, a, b, values, textures)
    metrics = {}
    worst = None
    heat = None
    for loc in sorted(set(ra.colors) & set(rb.colors)):
        if f"COLOR{loc}" not in oa:
            continue
        xa, xb = _to_img(ra.colors[loc]), _to_img(rb.colors[loc])
        d = np.abs(xa - xb).max(-1)
        frac = float((d <= PIXEL_TOL + 1e-6).mean())
        metrics[f"COLOR{loc}"] = {"within": frac, "max_diff": float(d.max()), "mean_diff": float(d.mean())}
        if heat is None or loc == 0:
            heat = heatmap_image(ra.colors[loc], rb.colors[loc], d)
        if worst is None or frac < worst[1]:
            worst = (f"COLOR{loc}", frac, float(d.max()))
    if ra.depth is not None and rb.depth is not None:
        d = np.abs(np.nan_to_num(ra.depth) - np.nan_to_num(rb.depth))
        frac = float((d <= PIXEL_TOL + 1e-6).mean())
        metrics["DEPTH"] = {"within": frac, "max_diff": float(d.max()), "mean_diff": float(d.mean())}
        if worst is None or frac < worst[1]:
            worst = ("DEPTH", frac, float(d.max()))
    if worst is None:
        return Comparison(CANNOT, "no colour or depth output to compare", "fragment", **base)
    ok = all(m["within"] >= PIXEL_FRACTION for m in metrics.values())
    summary = "; ".join(f"{k}: {100 * m['within']:.2f}% of pixels within 2/255, max diff "
                        f"{255 * m['max_diff']:.1f}/255" for k, m in metrics.items())
    return Comparison(AGREE if ok else DISAGREE, summary, "fragment", metrics, heat, **base)


def _compare_vertex(ctx, a, b, values, textures, base):
    wa = {o.semantic: o for o in a.outputs}
    wb = {o.semantic: o for o in b.outputs}
    if set(wa) != set(wb):
        return Comparison(DISAGREE, f"outputs differ: cgc writes {sorted(wa)}, cg2glsl {sorted(wb)}",
                          "vertex", **base)
    ca, cb = _run_both(drv.capture_vertex, ctx, a, b, values, textures)
    metrics = {}
    bad = []
    for sem in sorted(wa):
        ga, gb = wa[sem].glsl, wb[sem].glsl
        if ga not in ca or gb not in cb:
            continue
        k = min(wa[sem].width, wb[sem].width, ca[ga].shape[1], cb[gb].shape[1])
        x, y = ca[ga][:, :k].astype(np.float64), cb[gb][:, :k].astype(np.float64)
        both_nan = np.isnan(x) & np.isnan(y)
        same_inf = np.isinf(x) & (x == y)
        err = np.abs(x - y) / np.maximum(1.0, np.maximum(np.abs(x), np.abs(y)))
        err = np.where(both_nan | same_inf, 0.0, np.nan_to_num(err, nan=np.inf))
        m = float(err.max()) if err.size else 0.0
        metrics[sem] = {"max_rel_err": m, "components": k, "bad": int((err > VERTEX_RTOL).sum())}
        if m > VERTEX_RTOL:
            i, j = np.unravel_index(np.argmax(err), err.shape)
            bad.append(f"{sem} ({ga}): {metrics[sem]['bad']} of {err.size} components differ, worst "
                       f"vertex {i} component {'xyzw'[j]}: cgc {x[i, j]:.6g}, cg2glsl {y[i, j]:.6g}")
    if not metrics:
        return Comparison(CANNOT, "no outputs were captured on both sides", "vertex", **base)
    if bad:
        return Comparison(DISAGREE, "; ".join(bad), "vertex", metrics, **base)
    worst = max(m["max_rel_err"] for m in metrics.values())
    return Comparison(AGREE, f"{len(metrics)} outputs, max relative error {worst:.2e}", "vertex", metrics, **base)
