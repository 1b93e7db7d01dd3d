"""Compare a vertex + fragment pair of one Cg file: cgc's pair against cg2glsl's, linked and drawn.

Each compiler's two stages are linked into one program (cg2glsl's as written: a pair that does
not link is cg2glsl's failure) and draw the same frame the way RetroArch draws a pass: a 16x16
grid over the (0,0)-(1,1) quad into a 64x64 target, transformed by an orthographic
``modelViewProj``. Inputs come from names and semantics only, so both programs get identical ones:

* vertex inputs by semantic: POSITION the quad corner (x, y, 0, 1), TEXCOORD0 the texture
  coordinate (ending at video_size / texture_size, as in a power-of-two texture), COLOR white,
  other TEXCOORDn the quad's (0,0)-(1,1), anything else a smooth function of the position;
* uniforms by the last part of their Cg name: ``video_size`` 32x32, ``texture_size`` 64x64,
  ``output_size`` 64x64, ``frame_count`` 3, ``frame_direction`` 1, a float4x4 named like
  ``modelViewProj`` / ``mvp_matrix`` the ortho matrix, a ``#pragma parameter`` its default;
  others as the single-stage comparison gives them (compare/inputs.py);
* every sampler a procedural 64x64 texture chosen by its Cg name.

They agree when >= 99 % of the pixels of every colour output are within 2/255 (diff.py's rule).

cgc's GLSL is patched only where it cannot run at all (multipass/programs.py: a GLSL reserved
word as a struct name; its vertex uniforms renamed so the stages' differing copies of one
struct do not clash) and where a Cg profile with interpolants would carry a varying that cgc's
GLSL drops: semantic-less struct members, which cgc keeps in plain globals, are passed across
by name (``carry_varyings``). Where cgc's pair is wrong by a general rule it is the one at fault
(``CGC_FAULT``), with the reason: a vertex input without a semantic that cgc turns into a uniform
or a saturate through int (both still drawn, the outcome noted), a fragment input without a
semantic that no vertex output fills, GLSL of cgc's that the GL driver rejects.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

import numpy as np

from ..tables import cg_type_names
from . import gl as drv
from . import inputs
from .cgc import CgcResult, run_cgc
from .diff import PIXEL_FRACTION, PIXEL_TOL, _first_error, _to_img, heatmap_image
from .iface import canon, declarations, from_reflection

AGREE, DISAGREE, CGC_FAULT, CANNOT = "agree", "disagree", "cgc at fault", "cannot compare"
OUTPUT = (64, 64)
VIDEO = (32.0, 32.0)
TEXTURE = (64.0, 64.0)
FRAME_COUNT = 3.0
CELLS = 16
# ortho(0, 1, 0, 1, -1, 1) in Cg's row order (multipass/render.py's MVP)
MVP = np.array([[2, 0, 0, -1], [0, 2, 0, -1], [0, 0, -1, 0], [0, 0, 0, 1]], dtype=np.float64)


@dataclass
class PairComparison:
    status: str
    reason: str
    linked: bool | None = None          # cg2glsl's pair links (None: not tried)
    notes: list = field(default_factory=list)
    metrics: dict = field(default_factory=dict)
    heatmap: np.ndarray | None = None
    cgc_glsl: tuple = ("", "")
    ours_glsl: tuple = ("", "")

    @property
    def agrees(self) -> bool:
        return self.status == AGREE


# ----------------------------------------------------------------------------- inputs

def _last(cgname: str) -> str:
    return re.sub(r"\[\d+\]", "", cgname).split(".")[-1].lower()


def uniform_value(cgname: str, cgtype: str, params: dict) -> np.ndarray:
    """The RetroArch-like value of a uniform, by the last part of its Cg name."""
    last = _last(cgname)
    if cgname in params:
        return np.asarray([params[cgname]], dtype=np.float64)
    n = cg_type_names.parse(cgtype)
    shape = None if n is None or n.dims else (n.base, n.rows, n.cols)
    base, rows, cols = shape or ("", -1, -1)
    floats = ("float", "half", "fixed")
    if base in floats and (rows, cols) == (4, 4) and ("modelviewproj" in last or "mvp" in last):
        return MVP.reshape(-1)
    size = {"video_size": VIDEO, "texture_size": TEXTURE, "output_size": OUTPUT}.get(last)
    if size is not None and base in floats + ("int",) and (rows, cols) == (2, 0):
        return np.asarray(size, dtype=np.float64)
    if last == "frame_count" and base in floats + ("int", "uint") and rows <= 1 and not cols:
        return np.asarray([FRAME_COUNT])
    if last == "frame_direction" and base in floats + ("int",) and rows <= 1 and not cols:
        return np.asarray([1.0])
    return inputs.uniform_value(cgname, cgtype)


def attribute_value(sem: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(N, 4) per-vertex values of a canonical semantic on the grid (u, v in [0, 1])."""
    one, zero = np.ones_like(u), np.zeros_like(u)
    if sem == "POSITION":
        return np.stack([u, v, zero, one], -1)
    if sem == "TEXCOORD0":
        return np.stack([u * VIDEO[0] / TEXTURE[0], v * VIDEO[1] / TEXTURE[1], zero, one], -1)
    if sem.startswith("TEXCOORD"):
        return np.stack([u, v, zero, one], -1)
    if sem == "COLOR0":
        return np.stack([one, one, one, one], -1)
    return inputs.varying_value(sem, u, v)


# ----------------------------------------------------------------------------- one side

@dataclass
class Side:
    compiler: str
    vs: str
    fs: str
    uniforms: list           # (cgname, cgtype, glsl ref, rows: --reflect's, else ())
    samplers: list           # (cgname, GLSL sampler type, glsl ref)
    attributes: dict         # canonical semantic -> GLSL attribute name
    outputs: dict            # fragment output glsl name -> location
    notes: list = field(default_factory=list)


def translate_pair(text, path, ventry, fentry, target="330", defines=None, include_dirs=()):
    """cg2glsl's two stages: (vertex Result, fragment Result, {#pragma parameter: default})."""
    from ..compiler import Source
    src = Source(text, path, defines=defines or {}, include_dirs=list(include_dirs or ()))
    rv = src.translate(ventry, stage="vertex", target=target)
    rf = src.translate(fentry, stage="fragment", target=target)
    return rv, rf, parameter_defaults(src)


def parameter_defaults(src) -> dict:
    return {p.name: float(p.default) for p in (src.pre.parameters if src.pre else ())}


def _ours(rv, rf) -> Side:
    iv = from_reflection(rv.glsl, rv.reflection)
    it = from_reflection(rf.glsl, rf.reflection)
    uniforms, samplers = [], []
    for i in (iv, it):
        uniforms += [(u.cgname, u.cgtype, u.glsl, u.rows) for u in i.uniforms]
        samplers += [(s.cgname, s.gltype, s.glsl) for s in i.samplers]
    attrs = {a.semantic: a.glsl for a in iv.attributes}
    outs = {}
    for o in rf.reflection.get("outputs", []):
        m = re.fullmatch(r"COLOR(\d)", canon(o["semantic"]))
        if m:
            outs[o["glsl"]] = int(m.group(1))
    return Side("cg2glsl", rv.glsl, rf.glsl, uniforms, samplers, attrs, outs)


def _widths(rf) -> dict:
    """Colour output location -> components the Cg type has (a float3 COLOR leaves alpha undefined)."""
    from .iface import cg_width
    out = {}
    for o in rf.reflection.get("outputs", []):
        m = re.fullmatch(r"COLOR(\d)", canon(o["semantic"]))
        if m:
            out[int(m.group(1))] = max(1, min(4, cg_width(o["type"])))
    return out


# cgc's GLSL saturates a half/fixed vector through int (`max(ivec3(0, 0, 0), ivec3(int(x), ...))`
# after `min(vec3(1.0, ...), x)`): every value is truncated to 0 or 1
_INT_SATURATE = re.compile(r"\bmax\(\s*(?:ivec[234]\(\s*0(?:\s*,\s*0)*\s*\)|0)\s*,\s*(?:ivec[234]\(\s*)?int\(")


def cgc_fault(rv: CgcResult, rf: CgcResult) -> str | None:
    """Why cgc's pair cannot mean what the Cg program means (every rule that applies); None if it can."""
    why = []
    for v in rv.vars:
        if v.direction == "in" and v.referenced and v.glsl.startswith("_"):
            why.append(f"cgc turns the vertex input {v.name} (no semantic) into a uniform: "
                       "it cannot vary per vertex")
            break
    dropped = [v.name for v in rv.vars if v.direction == "out" and v.referenced and v.glsl.startswith("_")]
    if dropped:
        from .iface import varying_semantic
        written = {d.name for d in declarations(rv.glsl) if d.storage in ("out", "varying")}
        for d in declarations(rf.glsl):
            if d.storage in ("in", "varying") and varying_semantic(d.name) and d.name not in written:
                why.append(f"cgc's vertex GLSL keeps its outputs without a semantic ({', '.join(dropped[:3])}"
                           f"{' ...' if len(dropped) > 3 else ''}) in globals, so nothing writes the fragment "
                           f"input {varying_semantic(d.name)} (cg2glsl gives them the free TEXCOORDn)")
                break
    for r in (rv, rf):
        if _INT_SATURATE.search(r.glsl):
            why.append("cgc's GLSL saturates a half value through int (max(ivecN(0), ivecN(int(x)))): "
                       "every value becomes 0 or 1")
            break
    return "; ".join(why) or None


def _cgc(rv: CgcResult, rf: CgcResult, what: str):
    """cgc's pair, mended where its GLSL profile drops what Cg means; (None, fault) if it cannot be."""
    from ..multipass.programs import CannotRender, _rename_vertex_uniforms, carry_varyings, patch_cgc_glsl
    notes = []
    try:
        vtext, ftext = carry_varyings(patch_cgc_glsl(rv.glsl), patch_cgc_glsl(rf.glsl), rv.vars, rf.vars, what)
    except CannotRender as e:
        return None, str(e)
    if ftext != patch_cgc_glsl(rf.glsl):
        notes.append("cgc's semantic-less varyings (plain globals in its GLSL) were carried across by name")
    vs, ren = _rename_vertex_uniforms(vtext)
    uniforms, samplers = [], []
    st = {d.name: d.type for d in declarations(vs) + declarations(ftext) if d.storage == "uniform"}
    for r, rename in ((rv, ren), (rf, {})):
        for v in r.vars:
            # a semantic-less vertex input that cgc made a uniform (cgc_fault) is fed as one
            made_uniform = v.direction == "in" and v.glsl.startswith("_")
            if (v.direction != "uniform" and not made_uniform) or not v.glsl:
                continue
            head = re.match(r"\w+", v.glsl)
            ref = v.glsl
            if head and head.group(0) in rename:
                ref = rename[head.group(0)] + v.glsl[head.end():]
            if v.cgtype.lower().startswith("sampler"):
                from .iface import _CG_SAMPLER_GLSL
                gltype = st.get(ref) or _CG_SAMPLER_GLSL.get(v.cgtype.lower(), "")
                samplers.append((v.name, gltype, ref))
            else:
                uniforms.append((v.name, v.cgtype, ref, ()))
    from ..tables.semantics import CGC_ATTRIBUTES
    attrs = {}
    for d in declarations(vs):
        if d.storage in ("in", "attribute"):
            attrs.setdefault(canon(CGC_ATTRIBUTES.get(d.name, d.name)), d.name)
    outs = {}
    for v in rf.vars:
        if v.direction == "out":
            m = re.fullmatch(r"COLOR(\d)", canon(v.semantic))
            if m:
                k = int(m.group(1))
                outs["cg_FragColor" if k == 0 else f"cg_FragData{k}"] = k
    return Side("cgc", vs, ftext, uniforms, samplers, attrs, outs, notes), None


# ----------------------------------------------------------------------------- drawing

class _BuildError(Exception):
    pass


def draw(ctx, side: Side, params: dict) -> dict:
    """{location: (H, W, 4) float32, row 0 = top} of the pair's frame."""
    from ..multipass.programs import _unhook_includes
    from ..render.harness import read_back, release_all
    outputs = {k: v for k, v in side.outputs.items() if k in side.fs} if side.compiler == "cgc" else None
    try:
        prog = ctx.program(vertex_shader=_unhook_includes(side.vs), fragment_shader=_unhook_includes(side.fs),
                           fragment_outputs=outputs or None)
    except Exception as e:
        msg = re.sub(r"\n+", "\n", str(e).strip())
        raise _BuildError(f"{side.compiler}'s pair does not link: {msg[:1500]}") from None
    res, made = [], []
    try:
        members = {name: prog[name] for name in prog}
        written = set()
        bufs = {}
        for cgname, cgtype, ref, rows in side.uniforms:
            if ref in written:
                continue
            try:
                val = uniform_value(cgname, cgtype, params)
            except ValueError:
                continue
            if drv.stage_uniform(bufs, members, ref, val, rows):
                written.add(ref)
        drv.write_staged(bufs)
        units, unit_of = {}, {}
        for cgname, gltype, ref in side.samplers:
            mem = members.get(ref)
            if mem is None:
                continue
            if cgname not in unit_of:
                try:
                    kind = drv.sampler_kind(gltype)
                except drv.CannotRun as e:
                    raise _BuildError(f"sampler '{cgname}': {e}") from None
                tex = drv.make_texture(inputs.texture_data(cgname, "SHADOW" if kind.endswith("SHADOW") else kind),
                                       kind)
                made.append(tex)
                unit_of[cgname] = len(units)
                units[len(units)] = tex
            mem.value = unit_of[cgname]
        u, v, idx = drv.grid_mesh(CELLS)
        content = []
        for sem, name in side.attributes.items():
            mem = members.get(name)
            if mem is None or type(mem).__name__ != "Attribute":
                continue
            w = int(mem.dimension) if hasattr(mem, "dimension") else 4
            data = attribute_value(sem, u, v)[:, :w]
            ints = (mem.shape if hasattr(mem, "shape") else "f") in ("i", "I")
            b = ctx.buffer(np.ascontiguousarray(data, dtype="i4" if ints else "f4").tobytes())
            res.append(b)
            content.append((b, f"{w}{'i' if ints else 'f'}", name))
        ib = ctx.buffer(idx.tobytes())
        res.append(ib)
        vao = ctx.vertex_array(prog, content, index_buffer=ib, index_element_size=4)
        res.append(vao)
        n_color = max(side.outputs.values(), default=0) + 1
        w, h = OUTPUT
        colors = [ctx.texture((w, h), 4, dtype="f4") for _ in range(n_color)]
        res.extend(colors)
        fbo = ctx.framebuffer(color_attachments=colors)
        res.append(fbo)
        fbo.use()
        fbo.viewport = (0, 0, w, h)
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        ctx.disable(ctx.BLEND | ctx.CULL_FACE | ctx.DEPTH_TEST)
        drv.bind_textures(units)
        vao.render(ctx.TRIANGLES, vertices=len(idx))
        out, _depth = read_back(fbo, n_color, None, w, h)
        return out
    finally:
        release_all(res)
        drv.delete_textures(made)
        prog.release()


# ----------------------------------------------------------------------------- the comparison

def compare_pair(text: str, path: str, vertex_entry: str, fragment_entry: str, target: str = "330",
                 defines: dict | None = None, include_dirs=(), *, cgc=None, ours=None, ctx=None) -> PairComparison:
    """``cgc``: (vertex CgcResult, fragment CgcResult) already run with -po version=330, or None;
    ``ours``: (vertex Result, fragment Result, parameter defaults) already translated, or None."""
    if cgc is None:
        defs = [f"{k}={v}" for k, v in (defines or {}).items()]
        cgc = tuple(run_cgc(path, e, s, defines=defs, include_dirs=include_dirs)
                    for e, s in ((vertex_entry, "vertex"), (fragment_entry, "fragment")))
    rv, rf = cgc
    for r, e in ((rv, vertex_entry), (rf, fragment_entry)):
        if not r.ok:
            msg = r.messages.strip().splitlines()
            return PairComparison(CANNOT, f"cgc rejects {e}: " + (msg[-1] if msg else "no output"))
    if ours is None:
        ours = translate_pair(text, path, vertex_entry, fragment_entry, target, defines, include_dirs)
    ov, of, params = ours
    cglsl = (rv.glsl, rf.glsl)
    for r in (ov, of):
        if not r.ok:
            return PairComparison(DISAGREE, f"cg2glsl rejects {r.entry}: "
                                  f"{_first_error(r.diagnostics, r.line_map, path)}", None, cgc_glsl=cglsl)
    side_b = _ours(ov, of)
    oglsl = (side_b.vs, side_b.fs)
    ctx = ctx or _context()
    try:
        b = draw(ctx, side_b, params)
    except _BuildError as e:
        linked = False if str(e).startswith("cg2glsl's pair does not link") else None
        return PairComparison(DISAGREE, str(e), linked, cgc_glsl=cglsl, ours_glsl=oglsl)
    # a fault of cgc's is reported as such; the pair is still drawn where it can be (cg2glsl, too,
    # makes a semantic-less vertex input of a struct parameter a uniform, as cgc does)
    fault = cgc_fault(rv, rf)
    side_a, unmendable = _cgc(rv, rf, os.path.basename(path))
    if side_a is None:
        return PairComparison(CGC_FAULT, unmendable, True, cgc_glsl=cglsl, ours_glsl=oglsl)
    cglsl = (side_a.vs, side_a.fs)
    try:
        a = draw(ctx, side_a, params)
    except _BuildError as e:
        return PairComparison(CGC_FAULT, "the GL driver rejects cgc's GLSL: " + _driver_error(str(e)), True,
                              side_a.notes, cgc_glsl=cglsl, ours_glsl=oglsl)
    oa, ob = set(side_a.outputs.values()), set(side_b.outputs.values())
    if oa != ob:
        return PairComparison(DISAGREE, f"colour outputs differ: cgc writes {sorted(oa)}, cg2glsl {sorted(ob)}",
                              True, side_a.notes, cgc_glsl=cglsl, ours_glsl=oglsl)
    widths = _widths(of)
    metrics, heat = {}, None
    for loc in sorted(oa):
        k = widths.get(loc, 4)
        xa, xb = _to_img(a[loc])[..., :k], _to_img(b[loc])[..., :k]
        d = np.abs(xa - xb).max(-1)
        metrics[f"COLOR{loc}"] = {"within": float((d <= PIXEL_TOL + 1e-6).mean()), "max_diff": float(d.max()),
                                  "components": k}
        if heat is None:
            heat = heatmap_image(a[loc], b[loc], d)
    if not metrics:
        return PairComparison(CANNOT, "no colour output to compare", True, side_a.notes)
    ok = all(m["within"] >= PIXEL_FRACTION for m in metrics.values())
    summary = "; ".join(f"{k}: {100 * m['within']:.2f}% of pixels within 2/255, max diff "
                        f"{255 * m['max_diff']:.1f}/255" for k, m in metrics.items())
    if fault:
        notes = side_a.notes + [f"drawn anyway, the pairs {'agree' if ok else 'differ'}: {summary}"]
        return PairComparison(CGC_FAULT, fault, True, notes, metrics, heat, cglsl, oglsl)
    return PairComparison(AGREE if ok else DISAGREE, summary, True, side_a.notes, metrics, heat, cglsl, oglsl)


def _driver_error(text: str) -> str:
    """The first error line of a GL driver's compile log (Mesa: `0:80(23): error: ...`)."""
    for line in text.splitlines():
        m = re.search(r"\berror:\s*(.*)", line)
        if m:
            return m.group(1).strip()
    return text.strip().splitlines()[-1] if text.strip() else "no log"


def context_330():
    """The comparisons' shared OpenGL 3.3 context (RenderUnavailable without one)."""
    from .diff import context
    return context()


_context = context_330
