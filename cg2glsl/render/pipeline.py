"""Whole pipelines: vertex (+ tessellation control + evaluation) (+ geometry) + fragment.

Each stage is a translated program (GLSL text + reflection), translated on its
own; they link through the varyings' semantic names and locations. Two uses:

    out = capture_pipeline(ctx, stages, mesh, uniforms)   # transform feedback of the
    out["gl_Position"]                                      # last vertex-processing stage
    res = render_pipeline(ctx, stages, size=(64, 64), mesh=mesh, uniforms=...)

``stages`` maps "vertex", "tess_control", "tess_eval", "geometry", "fragment"
to harness Programs (vertex is required; fragment only for render_pipeline).
A tessellation pipeline draws GL_PATCHES of the control program's patch size;
geometry output and tessellated primitives come back as independent points,
lines or triangles, in the order the GL produced them (tessellators order
vertices as they like: compare tessellated output as a set).
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from .context import BindingError
from .gldriver import (bind_uniforms, gl_function, build_vao, is_builtin, output_widths, primitive_mode, read_back,
                       release_all)
from .model import Mesh, Program, RenderResult

ORDER = ("vertex", "tess_control", "tess_eval", "geometry", "fragment")
_TF_PER_PRIMITIVE = {"points": 1, "line_strip": 2, "triangle_strip": 3, "lines": 2, "triangles": 3}


def last_vertex_stage(stages: Mapping[str, Program]) -> str:
    return next(s for s in ("geometry", "tess_eval", "vertex") if s in stages)


def _captured(prog: Program) -> list[str]:
    names = []
    for o in prog.reflection.get("outputs", []):
        g = o.get("glsl")
        if g and g not in names and (not is_builtin(g) or g in ("gl_Position", "gl_PointSize")):
            names.append(g)
    return names


def _draw_mode(ctx, stages, mesh: Mesh):
    """(GL mode, vertices per input primitive) for drawing `mesh` into this pipeline."""
    if "tess_control" in stages or "tess_eval" in stages:
        first = stages.get("tess_control") or stages["tess_eval"]
        n = first.reflection["tessellation"]["patch_vertices"]
        ctx.patch_vertices = n
        return ctx.PATCHES, n
    if "geometry" in stages:
        gi = stages["geometry"].reflection["geometry"]
        mode = {"points": "points", "lines": "lines", "lines_adjacency": "lines_adjacency",
                "triangles": "triangles", "triangles_adjacency": "triangles_adjacency"}[gi["input"]]
        return primitive_mode(ctx, mode), gi["vertices_in"]
    return primitive_mode(ctx, mesh.mode), 1


def _output_per_primitive(stages) -> int:
    if "geometry" in stages:
        return _TF_PER_PRIMITIVE[stages["geometry"].reflection["geometry"]["output"]]
    if "tess_eval" in stages:
        te = stages["tess_eval"]
        refl = te.reflection["tessellation"]
        if refl.get("point_mode"):
            return 1
        return 2 if refl["domain"] == "isolines" else 3
    return 1


def _program(ctx, stages: Mapping[str, Program], varyings=()):
    kw = {"vertex_shader": stages["vertex"].glsl,
          "fragment_shader": stages["fragment"].glsl if "fragment" in stages else None,
          "geometry_shader": stages["geometry"].glsl if "geometry" in stages else None,
          "tess_control_shader": stages["tess_control"].glsl if "tess_control" in stages else None,
          "tess_evaluation_shader": stages["tess_eval"].glsl if "tess_eval" in stages else None}
    try:
        return ctx.program(varyings=tuple(varyings), **kw)
    except Exception as e:  # moderngl raises its own Error with the driver's log
        raise BindingError(f"the pipeline does not compile or link: {e}") from None


def _declared(stages, values):
    """The values that some stage declares (one dict of uniforms serves a whole pipeline and its probes)."""
    names = {u["name"] for p in stages.values() for u in p.reflection.get("uniforms", [])}
    return {k: v for k, v in (values or {}).items() if k in names}


def capture_pipeline(ctx, stages: Mapping[str, Program], mesh: Mesh, uniforms: Mapping[str, Any] | None = None,
                     *, textures: Mapping[str, Any] | None = None, allow_missing: bool = False,
                     max_output: int = 1 << 16) -> dict:
    """Draw `mesh` (its vertices in order, indices ignored) through the pipeline and capture the last
    vertex-processing stage's outputs: ``{glsl name: (N, k) float32}``, N = vertices written."""
    last = stages[last_vertex_stage(stages)]
    names = _captured(last)
    if not names:
        raise BindingError(f"the {last_vertex_stage(stages)} program has no outputs to capture")
    widths = output_widths(last.glsl, names, last.reflection)
    stride = sum(widths)
    per_prim = _output_per_primitive(stages)
    resources: list = []
    stages = {k: v for k, v in stages.items() if k != "fragment"}
    prog = _program(ctx, stages, names)
    resources.append(prog)
    try:
        bind_uniforms(ctx, prog, tuple(stages.values()), _declared(stages, uniforms), _declared(stages, textures),
                      allow_missing, resources)
        vao, n = build_vao(ctx, prog, stages["vertex"], mesh, allow_missing, resources, with_indices=False)
        mode, _ = _draw_mode(ctx, stages, mesh)
        out = ctx.buffer(reserve=max_output * stride * 4)
        resources.append(out)
        fbo_tex = ctx.texture((1, 1), 4, dtype="f1")      # surfaceless EGL drops draws without a framebuffer
        fbo = ctx.framebuffer(color_attachments=[fbo_tex])
        resources += [fbo_tex, fbo]
        fbo.use()
        query = ctx.query(primitives=True)
        resources.append(query)
        with query:
            if mode == ctx.PATCHES:
                _transform_patches(prog, vao, out, per_prim, n)   # moderngl's transform() has no patches
            else:
                vao.transform(out, mode=mode, vertices=n)
        count = query.primitives * per_prim
        if count > max_output:
            raise BindingError(f"the pipeline wrote {count} vertices, more than max_output={max_output}")
        data = np.frombuffer(out.read(size=count * stride * 4), dtype=np.float32).reshape(count, stride)
    finally:
        release_all(resources)
    result, off = {}, 0
    for g, k in zip(names, widths):
        result[g] = data[:, off:off + k].copy()
        off += k
    return result


_GL_TRANSFORM_FEEDBACK_BUFFER = 0x8C8E
_GL_PATCHES = 0x000E
_TF_MODE = {1: 0x0000, 2: 0x0001, 3: 0x0004}     # GL_POINTS, GL_LINES, GL_TRIANGLES


def _transform_patches(prog, vao, buffer, per_prim: int, n: int):
    """Transform feedback of a tessellation pipeline, in raw GL calls."""
    import ctypes
    u = ctypes.c_uint
    gl_function("glUseProgram", u)(prog.glo)
    gl_function("glBindVertexArray", u)(vao.glo)
    gl_function("glBindBufferBase", u, u, u)(_GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer.glo)
    gl_function("glBeginTransformFeedback", u)(_TF_MODE[per_prim])
    gl_function("glDrawArrays", u, ctypes.c_int, ctypes.c_int)(_GL_PATCHES, 0, n)
    gl_function("glEndTransformFeedback")()
    gl_function("glBindVertexArray", u)(0)


def render_pipeline(ctx, stages: Mapping[str, Program], *, size=(64, 64), mesh: Mesh,
                    uniforms: Mapping[str, Any] | None = None, textures: Mapping[str, Any] | None = None,
                    clear_color=(0, 0, 0, 1), allow_missing: bool = False) -> RenderResult:
    """Draw `mesh` through the whole pipeline into a ``size`` RGBA32F target (row 0 = top)."""
    w, h = int(size[0]), int(size[1])
    resources: list = []
    prog = _program(ctx, stages)
    resources.append(prog)
    try:
        bind_uniforms(ctx, prog, tuple(stages.values()), _declared(stages, uniforms), _declared(stages, textures),
                      allow_missing, resources)
        vao, n = build_vao(ctx, prog, stages["vertex"], mesh, allow_missing, resources, with_indices=False)
        mode, _ = _draw_mode(ctx, stages, mesh)
        color = ctx.texture((w, h), 4, dtype="f4")
        fbo = ctx.framebuffer(color_attachments=[color])
        resources += [color, fbo]
        fbo.use()
        fbo.viewport = (0, 0, w, h)
        fbo.clear(*tuple(clear_color)[:4])
        ctx.disable(ctx.BLEND | ctx.DEPTH_TEST | ctx.CULL_FACE)
        vao.render(mode, vertices=n)
        targets, _ = read_back(fbo, 1, None, w, h)
    finally:
        release_all(resources)
    raw = targets[0]
    rgba = np.clip(raw, 0.0, 1.0)
    rgba8 = np.round(np.nan_to_num(rgba, nan=0.0) * 255.0).astype(np.uint8)
    return RenderResult(rgba_float=rgba, rgba8=rgba8, raw=raw, targets=targets, depth=None)


def tess_coords(ctx, stages: Mapping[str, Program], mesh: Mesh, uniforms: Mapping[str, Any] | None = None,
                **kw) -> np.ndarray:
    """gl_TessCoord of each vertex the tessellator makes for this pipeline, in capture order: the
    pipeline drawn again with a probe evaluation shader of the same layout (domain, spacing, winding)
    that writes gl_TessCoord, so a reference can evaluate the program at exactly those coordinates.
    (N, 3) float32."""
    te = stages["tess_eval"]
    info = te.reflection["tessellation"]
    parts = [info["domain"], info["spacing"]] + ([info["order"]] if info["domain"] != "isolines" else [])
    if info.get("point_mode"):
        parts.append("point_mode")
    from ..glsl.targets import TARGETS
    tg = TARGETS.get(te.target)      # the reflection's target; a hand-written program keeps its own line
    version = tg.version_line() if tg is not None else te.glsl.split("\n", 1)[0]
    glsl = "\n".join([version, f"layout({', '.join(parts)}) in;", "out vec3 cg_probe;",
                      "void main() { cg_probe = gl_TessCoord; gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }", ""])
    probe = Program(glsl, {"stage": "tess_eval", "target": te.reflection.get("target"), "inputs": [],
                           "outputs": [{"glsl": "cg_probe"}], "uniforms": [], "tessellation": info})
    staged = {k: v for k, v in stages.items() if k not in ("geometry", "fragment")}
    staged["tess_eval"] = probe
    return capture_pipeline(ctx, staged, mesh, uniforms, **kw)["cg_probe"]
