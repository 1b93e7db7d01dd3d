"""`cg2glsl render`: translate a fragment (and optionally a vertex) program and draw it.

Without --vertex, a full-screen quad feeds every varying the fragment
program reads: TEXCOORDn = (u, v, 0, 1), COLOR0/1 = (u, v, 0.5, 1), FOG = u,
with u growing rightwards and v upwards. With --vertex, the quad's corners
are POSITION (clip space) and TEXCOORD0 (u, v). Uniforms not given on the
command line are 0 (listed in a warning); samplers without --texture read
(0, 0, 0, 1).
"""
from __future__ import annotations

import numpy as np


def default_varying(semantic: str):
    s = semantic.upper()
    if s.startswith("COLOR") or s.startswith("COL"):
        return lambda u, v: (u, v, 0.5 + 0 * u, 1 + 0 * u)
    if s.startswith("FOG"):
        return lambda u, v: (u,)
    return lambda u, v: (u, v, 0 * u, 1 + 0 * u)


def _translate(path, entry, target, stage, defines, include_dirs):
    from ..compiler import Source, attach_validation
    from ..diagnostics import render as render_diag
    from ..tools import glslang
    from ..inputs import read_source
    text = read_source(path)               # exits.CommandError (2) when unreadable
    src = Source(text, path, defines=defines, include_dirs=include_dirs)
    r = src.translate(entry, stage=stage, target=target)
    if r.ok:
        try:
            attach_validation(r, glslang.validate(r.stage, r.glsl))
        except glslang.ValidatorMissing:
            pass
    messages = [render_diag(d, r.line_map, default_file=path) for d in r.diagnostics]
    return r, messages


def render_command(frag_path, entry, vertex_path, vertex_entry, target, size, uniforms, textures, blend,
                   defines, include_dirs, output):
    """All of `cg2glsl render`; returns (exit code, messages)."""
    from ..exits import ENVIRONMENT, USAGE
    from ..outputs import OutputError
    from . import harness
    from .imgdiff import load_image, save_png, ImageError

    messages: list[str] = []
    fr, msgs = _translate(frag_path, entry, target, "fragment", defines, include_dirs)
    messages += msgs
    if not fr.ok:
        return 1, messages
    vr = None
    if vertex_path:
        vr, msgs = _translate(vertex_path, vertex_entry, target, "vertex", defines, include_dirs)
        messages += msgs
        if not vr.ok:
            return 1, messages
    try:
        ctx = harness.get_context()
    except harness.RenderUnavailable as e:
        return ENVIRONMENT, messages + [f"error: no OpenGL context for rendering: {e}"]
    if target not in harness.supported_targets(ctx):
        return ENVIRONMENT, messages + [f"error: this OpenGL context cannot compile GLSL {target}"]
    tex = {}
    for name, path in textures.items():
        try:
            img = load_image(path)
        except ImageError as e:
            return USAGE, messages + [f"error: {e}"]
        tex[name] = harness.Texture(np.flipud(img).copy(), filter="linear", wrap="repeat")
    known = {u["name"] for r in (fr, vr) if r for u in r.reflection["uniforms"]}
    unknown = sorted(set(uniforms) - known)
    if unknown:
        return USAGE, messages + [f"error: no uniform named {', '.join(unknown)} (uniforms: {', '.join(sorted(known)) or 'none'})"]
    missing = sorted(n for n in known if n not in uniforms and n not in tex
                     and not any(u["name"] == n and u["binding"] is not None
                                 for r in (fr, vr) if r for u in r.reflection["uniforms"]))
    if missing:
        messages.append(f"warning: uniforms left at 0: {', '.join(missing)}")
    values = {k: np.asarray(v, dtype=np.float32).reshape(4, 4) if isinstance(v, list) and len(v) == 16
              else v for k, v in uniforms.items()}
    state = harness.RenderState(clear_color=(0, 0, 0, 1), blend=None if blend == "none" else blend)
    fprog = harness.Program(fr.glsl, fr.reflection)
    try:
        if vr is None:
            reads = [i["semantic"] for i in fr.reflection["inputs"] if not i["glsl"].startswith("gl_")]
            res = harness.render_fullscreen(ctx, fprog, size=size, varyings={s: default_varying(s) for s in reads},
                                            uniforms=values, textures=tex, state=state, allow_missing=True)
        else:
            res = harness.render(ctx, harness.Program(vr.glsl, vr.reflection), fprog, size=size,
                                 mesh=harness.Mesh.quad(), uniforms=values, textures=tex, state=state,
                                 allow_missing=True)
    except harness.RenderError as e:
        return 1, messages + [f"error: {e}"]
    try:
        save_png(output, res.rgba8)
    except OutputError as e:
        return e.exit_code, messages + [str(e)]
    messages.append(f"wrote {output} ({size[0]}x{size[1]}, GLSL {target}, {ctx.info.get('GL_RENDERER', '?')})")
    return 0, messages


def pipeline_mesh(stages) -> "object":
    """What `render --geometry-entry/--tess-*-entry` draws: two triangles over the view (as the
    geometry program's primitive wants them), or one patch of control points on a grid."""
    from . import harness
    if "tess_control" in stages or "tess_eval" in stages:
        n = (stages.get("tess_control") or stages["tess_eval"]).reflection["tessellation"]["patch_vertices"]
        side = int(round(n ** 0.5))
        if side * side == n:
            t = np.linspace(-0.8, 0.8, side)
            pos = [(x, y, 0.0, 1.0) for y in t for x in t]
        else:                                   # a fan of control points on a circle
            a = np.linspace(0, 2 * np.pi, n, endpoint=False)
            pos = [(0.8 * np.cos(x), 0.8 * np.sin(x), 0.0, 1.0) for x in a]
        pos = np.asarray(pos, np.float32)
        return harness.Mesh({"POSITION": pos, "TEXCOORD0": (pos[:, :2] + 1) / 2, "COLOR0": np.ones((n, 4), "f4")})
    quad = harness.Mesh.quad()
    idx = np.asarray(quad.indices)
    gi = stages["geometry"].reflection["geometry"]
    per = gi["vertices_in"]
    attrs = {k: np.asarray(v)[idx] for k, v in quad.attributes.items()}
    if per == 4:                                # lines with adjacency: the quad's corners in order
        attrs = {k: np.asarray(v)[[0, 1, 3, 2]] for k, v in quad.attributes.items()}
    else:
        n = max(per, len(idx) // per * per)
        attrs = {k: v[:n] for k, v in attrs.items()}
    attrs["COLOR0"] = np.ones((len(next(iter(attrs.values()))), 4), "f4")
    return harness.Mesh(attrs)


def render_pipeline_command(path, entry, vertex_path, vertex_entry, between, target, size, uniforms,
                            defines, include_dirs, output):
    """`cg2glsl render FILE --geometry-entry G` (and tessellation entries): every stage translated on
    its own, linked, drawn; returns (exit code, messages)."""
    from . import harness, pipeline
    from .imgdiff import save_png

    messages: list[str] = []
    stages = {}
    wanted = [("vertex", vertex_path or path, vertex_entry)] + \
        [(st, path, e) for st, e in between.items()] + [("fragment", path, entry)]
    for st, p, e in wanted:
        r, msgs = _translate(p, e, target, st, defines, include_dirs)
        messages += msgs
        if not r.ok:
            return 1, messages
        stages[st] = harness.Program(r.glsl, r.reflection)
    try:
        ctx = harness.get_context()
    except harness.RenderUnavailable as e:
        return 1, messages + [f"error: no OpenGL context for rendering: {e}"]
    values = {k: np.asarray(v, dtype=np.float32).reshape(4, 4) if isinstance(v, list) and len(v) == 16
              else v for k, v in uniforms.items()}
    try:
        res = pipeline.render_pipeline(ctx, stages, size=size, mesh=pipeline_mesh(stages), uniforms=values,
                                       allow_missing=True)
    except harness.RenderError as e:
        return 1, messages + [f"error: {e}"]
    save_png(output, res.rgba8)
    names = " + ".join(stages)
    messages.append(f"wrote {output} ({size[0]}x{size[1]}, GLSL {target}, {names}, "
                    f"{ctx.info.get('GL_RENDERER', '?')})")
    return 0, messages
