"""The GrateShader demo, end to end (``make demo`` = ``python -m cg2glsl.demo``).

1. Translate every Cg program in ``original_cg/`` to every GLSL target (110, 330, 300es)
   with the compiler API and validate each output with glslangValidator.
2. Render every variant (kill, alpha, textured, antialiased, clipped_ends) with both
   parameter sets (bars, blinds; alpha also translucent) on every target the OpenGL
   context compiles, using the *compiler's* GLSL and reflection (moderngl harness).
3. Compare each render with the NumPy reference (``render.reference``) under the
   edge-exclusion rule (``reference.exclusion_mask``): pass when at most 0.5 % of the
   remaining pixels differ by more than 2/255 in any channel.
4. Compare the reference with the ray-traced ground truth (``render.groundtruth``):
   exact for infinite bars; the antialiased variant against 8 x 8 supersampled truth
   (far field, where point sampling aliases); clipped_ends against finite bars, next to
   kill (the infinite-bar test) which is expected to show the clipped-ends artifact.
5. Write PNGs, heat maps, the translated GLSL and a static HTML report to ``build/demo/``
   and print a summary table.  Exit status 1 when any check fails.

The functions here are also what ``tests/render/test_demo_render.py`` and
``tests/render/test_goldens.py`` use, so the demo and the tests check the same thing.
"""

from __future__ import annotations

import argparse
import dataclasses
import html
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from cg2glsl.demo import scene as S

TARGETS = ("110", "330", "300es")

# The comparison rule, render vs reference (the numbers).
TOLERANCE = 2.0              # 8-bit units
MAX_FRACTION = 0.005         # of the pixels left after the exclusion rule
MAX_EXCLUDED = 0.025         # the rule may hide at most this share of the image

OUT_DIR = Path("build/demo")


# ------------------------------------------------------------------ cases

@dataclasses.dataclass(frozen=True)
class Case:
    variant: str
    label: str                      # parameter-set label shown in reports
    params: Any                     # a PARAMETER_SETS name or an override dict

    @property
    def key(self) -> str:
        return f"{self.variant}-{self.label}"


TRANSLUCENT = {**S.PARAMETER_SETS["bars"], "slatOpacity": 0.6}


def cases() -> list[Case]:
    """Every (variant, parameter set) the demo and the render tests cover."""
    out = []
    for name in S.VARIANTS:
        for pname in S.PARAMETER_SETS:
            out.append(Case(name, pname, pname))
        if name == "alpha":
            # slatOpacity < 1: exercises the separate alpha blend factors.
            out.append(Case(name, "bars-translucent", TRANSLUCENT))
    return out


def cg_programs() -> list[Path]:
    return sorted(S.CG_DIR.glob("*.cg"))


# ------------------------------------------------------------ translation

@dataclasses.dataclass
class Translation:
    path: Path
    target: str
    result: Any                     # compiler Result
    validated: bool = False         # glslangValidator ran
    messages: list = dataclasses.field(default_factory=list)

    @property
    def ok(self) -> bool:
        return bool(self.result.ok)


def translate(path, target: str, entry: str = "main", stage=None):
    """Translate one Cg file (no validation); returns the compiler Result."""
    from cg2glsl.compiler import Source
    path = Path(path)
    return Source(path.read_text(encoding="utf-8"), str(path)).translate(entry, stage=stage, target=target)


def translate_all(paths=None, targets=TARGETS, validate=True) -> dict:
    """{(file name, target): Translation} for every program and target; one glslang run."""
    from cg2glsl.compiler import attach_validation
    from cg2glsl.diagnostics import render as render_diag
    from cg2glsl.tools import glslang
    paths = cg_programs() if paths is None else [Path(p) for p in paths]
    out = {}
    for p in paths:
        for t in targets:
            out[(p.name, t)] = Translation(p, t, translate(p, t))
    if validate:
        todo = [tr for tr in out.values() if tr.ok]
        try:
            verdicts = glslang.validate_many([(tr.result.stage, tr.result.glsl) for tr in todo])
        except glslang.ValidatorMissing:
            verdicts = None
        if verdicts is not None:
            for tr, v in zip(todo, verdicts):
                attach_validation(tr.result, v)
                tr.validated = True
    for tr in out.values():
        tr.messages = [render_diag(d, tr.result.line_map, default_file=str(tr.path))
                       for d in tr.result.diagnostics]
    return out


# ----------------------------------------------------------------- render

def harness_mesh():
    from cg2glsl.render import harness as H
    m = S.quad_mesh()
    return H.Mesh({"POSITION": m["position"], "TEXCOORD0": m["texCoord"]}, indices=m["indices"])


def harness_textures(setup) -> dict:
    from cg2glsl.render import harness as H
    out = {}
    for name, spec in setup["textures"].items():
        assert spec.min_filter == spec.mag_filter, "harness uses one filter for min and mag"
        assert spec.wrap_s == spec.wrap_t
        out[name] = H.Texture(spec.data, filter=spec.mag_filter.lower(),
                              wrap={"REPEAT": "repeat", "CLAMP_TO_EDGE": "clamp"}[spec.wrap_s],
                              mipmaps=False)
    return out


_SCENE = object()


def render_case(ctx, case: Case, target: str, size=S.DEFAULT_SIZE, *, vertex=None, fragment=None,
                uniforms=None, blend=_SCENE):
    """Draw one case with the compiler's GLSL for ``target``; returns a RenderResult.

    vertex / fragment: compiler Results (or harness Programs) to use instead of
    translating the variant's Cg files; uniforms: overrides of the scene's values;
    blend: override of the variant's blend state (harness ``RenderState.blend``).
    """
    from cg2glsl.render import harness as H
    setup = S.render_setup(case.variant, size, case.params)

    def program(given, path, entry, stage):
        if given is None:
            given = translate(path, target, entry, stage)
            if not given.ok:
                raise RuntimeError(f"translation of {path} to {target} failed: "
                                   + "; ".join(d.message for d in given.diagnostics))
        if isinstance(given, H.Program):
            return given
        return H.Program(given.glsl, given.reflection)

    vp = program(vertex, setup["vertex_source"], setup["vertex_entry"], "vertex")
    fp = program(fragment, setup["fragment_source"], setup["fragment_entry"], "fragment")
    values = {**setup["vertex_uniforms"], **setup["fragment_uniforms"], **(uniforms or {})}
    state = H.RenderState(clear_color=setup["clear_color"],
                          blend=setup["blend"] if blend is _SCENE else blend,
                          depth_test=setup["depth_test"], cull=None)
    return H.render(ctx, vp, fp, size=setup["size"], mesh=harness_mesh(), uniforms=values,
                    textures=harness_textures(setup), state=state)


# ------------------------------------------------------------- comparison

@dataclasses.dataclass
class Comparison:
    diff: Any                       # imgdiff.DiffResult over the pixels not excluded
    excluded: np.ndarray            # bool (H, W)
    reference: np.ndarray           # float32 (H, W, 4)
    info: Any                       # reference.ReferenceInfo
    derivatives: str | None         # antialiased: which ddx/ddy emulation matched
    unmasked_over: int              # pixels over tolerance with no exclusion at all

    @property
    def passed(self) -> bool:
        return self.diff.passed and self.excluded.mean() <= MAX_EXCLUDED


_ref_cache: dict = {}


def reference(case: Case, size=S.DEFAULT_SIZE, derivatives="fine"):
    """(image, info) of the NumPy reference, cached per case, size and derivative mode."""
    from cg2glsl.render import reference as R
    key = (case.variant, json.dumps(case.params, sort_keys=True), tuple(size), derivatives)
    if key not in _ref_cache:
        _ref_cache[key] = R.render_reference_with_info(case.variant, case.params, size, derivatives)
    return _ref_cache[key]


def compare_to_reference(image, case: Case, size=S.DEFAULT_SIZE,
                         tolerance=TOLERANCE, max_fraction=MAX_FRACTION) -> Comparison:
    """Render (float or uint8 (H, W, 4), row 0 = top) vs the reference, exclusion rule applied.

    GL leaves the derivative granularity of ``dFdx``/``dFdy`` to the implementation, so
    the antialiased variant is compared with both emulations (fine, coarse) and the
    better one is kept.
    """
    from cg2glsl.render import imgdiff as D, reference as R
    best = None
    modes = ("fine", "coarse") if case.variant == "antialiased" else ("fine",)
    for mode in modes:
        ref, info = reference(case, size, mode)
        excl = R.exclusion_mask(info)
        d = D.diff_images(image, ref, tolerance=tolerance, max_fraction=max_fraction, mask=excl)
        if best is None or d.pixels_over < best.diff.pixels_over:
            raw = D.diff_images(image, ref, tolerance=tolerance, max_fraction=max_fraction)
            best = Comparison(d, excl, ref, info, mode if len(modes) > 1 else None, raw.pixels_over)
    return best


def masked_heatmap(a, b, excluded, tolerance=TOLERANCE) -> np.ndarray:
    """imgdiff.heatmap with excluded pixels shown grey (unless they are over tolerance)."""
    from cg2glsl.render import imgdiff as D
    hm = D.heatmap(a, b, tolerance)
    quiet = excluded & (hm[..., 0] == 0)
    hm[quiet] = np.maximum(hm[quiet], 70)
    return hm


# ------------------------------------------------------------ summary rows

@dataclasses.dataclass
class Row:
    check: str
    variant: str
    params: str
    target: str
    over: str
    max_err: str
    excluded: str
    passed: bool | None             # None: informational / skipped
    note: str = ""
    images: dict = dataclasses.field(default_factory=dict)   # caption -> relative path

    def __post_init__(self):
        if self.passed is not None:
            self.passed = bool(self.passed)


def _over_text(d) -> str:
    return f"{d.pixels_over}/{d.pixels} ({100 * d.fraction_over:.3f}%)"


def _err_text(x) -> str:
    return f"{255 * x:.2f}/255"


def groundtruth_rows(size=S.DEFAULT_SIZE, out: Path | None = None) -> list[Row]:
    """Reference vs ray-traced ground truth (no GL needed)."""
    from cg2glsl.render import groundtruth as G, imgdiff as D, reference as R
    rows = []
    tol = TOLERANCE / 255 + 1e-9

    def save(name, img):
        if out is None:
            return {}
        D.save_png(out / "img" / name, img)
        return {name.split("_", 1)[1].rsplit(".", 1)[0]: f"img/{name}"}

    for pname in S.PARAMETER_SETS:
        # infinite bars: the paper's test is exact
        for name in ("kill", "alpha", "textured"):
            case = Case(name, pname, pname)
            ref, info = reference(case, size)
            gt, _ = G.render_groundtruth_with_info(name, pname, size, samples=1)
            excl = R.exclusion_mask(info)
            d = D.diff_images(ref, gt, TOLERANCE, MAX_FRACTION, mask=excl)
            imgs = save(f"{case.key}_groundtruth.png", gt)
            rows.append(Row("ref-vs-gt", name, pname, "-", _over_text(d), _err_text(d.max_abs),
                            f"{100 * excl.mean():.2f}%", d.passed, "ray-traced boxes, 1 spp", imgs))
        # antialiased vs supersampled truth, in the far field
        case = Case("antialiased", pname, pname)
        aa, info = reference(case, size)
        kill, _ = reference(Case("kill", pname, pname), size)
        gt8 = G.render_groundtruth("kill", pname, size, samples=8)
        excl = R.exclusion_mask(info)
        far = info.covered & ~excl & (info.footprint > 0.5)
        err_aa = float(np.abs(aa - gt8)[..., :3][far].mean())
        err_pt = float(np.abs(kill - gt8)[..., :3][far].mean())
        ok = far.sum() > 500 and err_aa < 0.015 and err_aa < 0.2 * err_pt
        d = D.diff_images(aa, gt8, TOLERANCE, 1.0, mask=excl)
        imgs = save(f"{case.key}_groundtruth8.png", gt8)
        rows.append(Row("ref-vs-gt8x8", "antialiased", pname, "-", _over_text(d), _err_text(d.max_abs),
                        f"{100 * excl.mean():.2f}%", ok,
                        f"far field ({int(far.sum())} px, >0.5 bar/px): mean err {255 * err_aa:.2f}/255 "
                        f"vs point-sampled kill {255 * err_pt:.2f}/255 (need <3.8/255 and <20%)", imgs))
        # finite bars: clipped_ends exact, kill shows the artifact
        gtf, _ = G.render_groundtruth_with_info("kill", pname, size, finite_bars=True)
        imgs = save(f"clipped_ends-{pname}_groundtruth.png", gtf)
        for name in ("clipped_ends", "kill"):
            ref, info = reference(Case(name, pname, pname), size)
            excl = R.exclusion_mask(info)
            bad = (np.abs(ref.astype(np.float64) - gtf).max(axis=-1) > tol) & ~excl
            frac = float(bad[~excl].mean())
            d = D.diff_images(ref, gtf, TOLERANCE, MAX_FRACTION, mask=excl)
            if name == "clipped_ends":
                rows.append(Row("ref-vs-gt-finite", name, pname, "-", _over_text(d), _err_text(d.max_abs),
                                f"{100 * excl.mean():.2f}%", d.passed,
                                f"bars only in {S.BAR_EXTENT[0]:g} <= v <= {S.BAR_EXTENT[1]:g}", imgs))
            else:
                rows.append(Row("ref-vs-gt-finite", name, pname, "-", _over_text(d), _err_text(d.max_abs),
                                f"{100 * excl.mean():.2f}%", frac > 0.05,
                                "infinite-bar test on finite bars: the clipped-ends artifact "
                                "must show (need > 5% wrong)"))
    return rows


# ------------------------------------------------------------------- main

def gl_description(ctx) -> str:
    info = ctx.info
    return (f"{info.get('GL_RENDERER', '?')} | {info.get('GL_VERSION', '?')} | "
            f"{info.get('GL_VENDOR', '?')}")


def _write_glsl(out: Path, translations: dict):
    for (fname, target), tr in translations.items():
        r = tr.result
        if not r.ok:
            continue
        d = out / "glsl" / target
        d.mkdir(parents=True, exist_ok=True)
        stem = Path(fname).stem
        ext = "vert" if r.stage == "vertex" else "frag"
        (d / f"{stem}.{ext}").write_text(r.glsl, encoding="utf-8")
        (d / f"{stem}.json").write_text(json.dumps(r.reflection, indent=2) + "\n", encoding="utf-8")


def format_table(rows: list[Row]) -> str:
    head = ("check", "variant", "params", "target", "pixels over 2/255", "max err", "excluded", "result")
    body = [(r.check, r.variant, r.params, r.target, r.over, r.max_err, r.excluded,
             {True: "PASS", False: "FAIL", None: "skip"}[r.passed]) for r in rows]
    widths = [max(len(str(x[i])) for x in [head] + body) for i in range(len(head))]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()  # noqa: E731
    out = [line(head), line("-" * w for w in widths)]
    for r, cells in zip(rows, body):
        out.append(line(cells))
    return "\n".join(out)


def write_html(path: Path, rows: list[Row], gl: str, size, seconds: float, translations: dict):
    e = html.escape
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>cg2glsl GrateShader demo</title>",
        "<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:3px 6px;font-size:13px;vertical-align:top}"
        ".PASS{background:#dfd}.FAIL{background:#fdd}.skip{background:#eee}"
        "img{image-rendering:pixelated;width:256px;height:256px;display:block}"
        "figure{display:inline-block;margin:4px}figcaption{font-size:12px}</style></head><body>",
        "<h1>GrateShader demo</h1>",
        f"<p>Cg programs from <code>original_cg/</code> translated by cg2glsl, rendered at "
        f"{size[0]}x{size[1]} with the compiler's GLSL on <b>{e(gl)}</b>, compared with the NumPy "
        f"reference (pixels over {TOLERANCE:g}/255 must be at most {100 * MAX_FRACTION:g}% after the "
        f"exclusion rule: pixels whose 3x3 neighbourhood straddles the quad's silhouette, or whose "
        f"geometry decision is within 1e-3 bar units of its threshold; excluded pixels are grey in the "
        f"heat maps) and the reference with the ray-traced ground truth. Total {seconds:.1f} s.</p>",
        "<h2>Translations</h2><table><tr><th>program</th>"
        + "".join(f"<th>{t}</th>" for t in TARGETS) + "</tr>",
    ]
    files = sorted({f for f, _ in translations})
    for f in files:
        parts.append(f"<tr><td>{e(f)}</td>")
        for t in TARGETS:
            tr = translations.get((f, t))
            if tr is None:
                parts.append("<td class='skip'>-</td>")
                continue
            ok = tr.ok
            stem = Path(f).stem
            ext = "vert" if tr.result.stage == "vertex" else "frag"
            link = f"<a href='glsl/{t}/{stem}.{ext}'>{ext}</a> <a href='glsl/{t}/{stem}.json'>json</a>" if ok else ""
            status = "validated" if tr.validated and ok else ("ok (not validated)" if ok else "FAILED")
            msgs = "<br>".join(e(m) for m in tr.messages)
            parts.append(f"<td class='{'PASS' if ok else 'FAIL'}'>{status} {link}"
                         f"{'<pre>' + msgs + '</pre>' if msgs else ''}</td>")
        parts.append("</tr>")
    parts.append("</table><h2>Summary</h2><table><tr><th>check</th><th>variant</th><th>params</th>"
                 "<th>target</th><th>pixels over 2/255</th><th>max err</th><th>excluded</th>"
                 "<th>result</th><th>note</th></tr>")
    for r in rows:
        res = {True: "PASS", False: "FAIL", None: "skip"}[r.passed]
        parts.append(f"<tr class='{res}'><td>{e(r.check)}</td><td>{e(r.variant)}</td><td>{e(r.params)}</td>"
                     f"<td>{e(r.target)}</td><td>{e(r.over)}</td><td>{e(r.max_err)}</td>"
                     f"<td>{e(r.excluded)}</td><td>{res}</td><td>{e(r.note)}</td></tr>")
    parts.append("</table><h2>Images</h2>")
    groups: dict = {}
    for r in rows:
        if r.images:
            groups.setdefault((r.variant, r.params), []).append(r)
    for (variant, params), rs in groups.items():
        parts.append(f"<h3>{e(variant)} / {e(params)}</h3>")
        seen = set()
        for r in rs:
            figs = []
            for cap, src in r.images.items():
                if src in seen:
                    continue
                seen.add(src)
                figs.append(f"<figure><img src='{e(src)}' alt='{e(cap)}'><figcaption>{e(cap)}"
                            f"</figcaption></figure>")
            if figs:
                res = {True: "PASS", False: "FAIL", None: "skip"}[r.passed]
                parts.append(f"<div><b>{e(r.check)} {e(r.target)}</b>: {e(r.over)} over, max {e(r.max_err)}, "
                             f"{res} {e(r.note)}<br>" + "".join(figs) + "</div>")
    parts.append("</body></html>\n")
    path.write_text("\n".join(parts), encoding="utf-8")


def run(size=S.DEFAULT_SIZE, out: Path = OUT_DIR, targets=TARGETS, render: bool = True,
        echo=print) -> int:
    from cg2glsl.render import imgdiff as D
    t0 = time.perf_counter()
    size = tuple(size)
    out = Path(out)
    (out / "img").mkdir(parents=True, exist_ok=True)
    failed = False

    # 1. translate + validate
    translations = translate_all(targets=targets)
    _write_glsl(out, translations)
    n_ok = sum(tr.ok for tr in translations.values())
    n_val = sum(tr.validated and tr.ok for tr in translations.values())
    echo(f"translated {n_ok}/{len(translations)} programs x targets "
         f"({n_val} validated by glslangValidator) in {time.perf_counter() - t0:.2f} s")
    for tr in translations.values():
        for m in tr.messages:
            echo(m)
        if not tr.ok:
            failed = True
            echo(f"FAIL: {tr.path.name} -> {tr.target}")
        elif not tr.validated:
            echo(f"warning: {tr.path.name} -> {tr.target} not validated (glslangValidator missing)")

    rows: list[Row] = []
    # 2./3. render vs reference
    ctx = None
    if render:
        from cg2glsl.render import harness as H
        try:
            ctx = H.get_context()
        except H.RenderUnavailable as exc:
            echo(f"error: no OpenGL context, renders not checked: {exc}")
            failed = True
    if ctx is not None:
        from cg2glsl.render import harness as H
        supported = H.supported_targets(ctx)
        echo(f"GL renderer: {gl_description(ctx)}")
        echo(f"GLSL targets this context compiles: {', '.join(t for t in targets if t in supported)}")
        t1 = time.perf_counter()
        for case in cases():
            setup = S.render_setup(case.variant, size, case.params)
            ref_saved = False
            for target in targets:
                vt = translations.get((Path(setup["vertex_source"]).name, target))
                ft = translations.get((Path(setup["fragment_source"]).name, target))
                if target not in supported:
                    rows.append(Row("render-vs-ref", case.variant, case.label, target, "-", "-", "-", None,
                                    "context cannot compile this GLSL version"))
                    continue
                if vt is None or ft is None or not (vt.ok and ft.ok):
                    rows.append(Row("render-vs-ref", case.variant, case.label, target, "-", "-", "-", False,
                                    "translation failed"))
                    failed = True
                    continue
                try:
                    res = render_case(ctx, case, target, size, vertex=vt.result, fragment=ft.result)
                except H.RenderError as exc:
                    rows.append(Row("render-vs-ref", case.variant, case.label, target, "-", "-", "-", False,
                                    f"render error: {str(exc).splitlines()[0]}"))
                    failed = True
                    continue
                cmp = compare_to_reference(res.rgba_float, case, size)
                imgs = {}
                if not ref_saved:
                    D.save_png(out / "img" / f"{case.key}_reference.png", cmp.reference)
                    ref_saved = True
                imgs["reference"] = f"img/{case.key}_reference.png"
                D.save_png(out / "img" / f"{case.key}_render_{target}.png", res.rgba8)
                D.save_png(out / "img" / f"{case.key}_diff_{target}.png",
                           masked_heatmap(res.rgba_float, cmp.reference, cmp.excluded))
                imgs[f"render {target}"] = f"img/{case.key}_render_{target}.png"
                imgs[f"diff {target}"] = f"img/{case.key}_diff_{target}.png"
                note = f"{cmp.unmasked_over} px over without exclusion"
                if cmp.derivatives:
                    note += f"; ddx/ddy matched as {cmp.derivatives}"
                rows.append(Row("render-vs-ref", case.variant, case.label, target, _over_text(cmp.diff),
                                _err_text(cmp.diff.max_abs), f"{100 * cmp.excluded.mean():.2f}%",
                                cmp.passed, note, imgs))
                failed |= not cmp.passed
        echo(f"rendered and compared {sum(r.check == 'render-vs-ref' and r.passed is not None for r in rows)} "
             f"images in {time.perf_counter() - t1:.2f} s")

    # 4. reference vs ground truth
    t2 = time.perf_counter()
    gt_rows = groundtruth_rows(size, out)
    # show each ground truth next to its reference/render images
    for r in gt_rows:
        if r.images:
            key = f"{r.variant}-{r.params}"
            if (out / "img" / f"{key}_reference.png").exists():
                r.images = {"reference": f"img/{key}_reference.png", **r.images}
    rows += gt_rows
    failed |= any(r.passed is False for r in gt_rows)
    echo(f"reference vs ground truth in {time.perf_counter() - t2:.2f} s")

    seconds = time.perf_counter() - t0
    gl = gl_description(ctx) if ctx is not None else "no OpenGL context"
    write_html(out / "index.html", rows, gl, size, seconds, translations)
    (out / "summary.json").write_text(json.dumps(
        {"gl": gl, "size": list(size), "seconds": seconds, "passed": not failed,
         "rows": [dataclasses.asdict(r) for r in rows]}, indent=1) + "\n", encoding="utf-8")
    echo("")
    echo(format_table(rows))
    echo("")
    for r in rows:
        if "need" in r.note:
            echo(f"note: {r.check} {r.variant} {r.params}: {r.note}")
    for r in rows:
        if r.passed is False and r.note:
            echo(f"FAIL {r.check} {r.variant} {r.params} {r.target}: {r.note}")
    n_fail = sum(r.passed is False for r in rows)
    echo(f"{len(rows)} checks, {n_fail} failed; report: {out / 'index.html'} ({seconds:.1f} s)")
    echo("RESULT: " + ("FAIL" if failed else "PASS"))
    return 1 if failed else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m cg2glsl.demo", description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default=f"{S.DEFAULT_SIZE[0]}x{S.DEFAULT_SIZE[1]}",
                    help="render size WxH (even numbers; default %(default)s)")
    ap.add_argument("--out", default=str(OUT_DIR), help="output folder (default %(default)s)")
    ap.add_argument("--targets", default=",".join(TARGETS), help="GLSL targets (default %(default)s)")
    ap.add_argument("--no-render", action="store_true",
                    help="translate, validate and check reference vs ground truth only (no OpenGL)")
    a = ap.parse_args(argv)
    try:
        w, h = (int(x) for x in a.size.lower().split("x"))
        if w <= 0 or h <= 0 or w % 2 or h % 2:
            raise ValueError
    except ValueError:
        ap.error(f"--size must be WxH with positive even numbers, got {a.size!r}")
    targets = tuple(t.strip() for t in a.targets.split(",") if t.strip())
    bad = [t for t in targets if t not in TARGETS]
    if bad:
        ap.error(f"unknown target(s) {bad}; the demo renders {', '.join(TARGETS)}")
    return run((w, h), Path(a.out), targets, render=not a.no_render)


if __name__ == "__main__":
    sys.exit(main())
