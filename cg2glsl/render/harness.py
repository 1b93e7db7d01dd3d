"""Headless OpenGL harness: run translated GLSL programs and read back what they produce.

The harness consumes what the compiler emits for one Cg program -- GLSL text plus the
reflection dict of ``cg2glsl --reflect`` -- and drives it with moderngl on a standalone
EGL context (Mesa llvmpipe on CI, NVIDIA through EGL elsewhere; nothing here is
driver-specific).

Main entry points::

    ctx = create_context()                       # or get_context() (cached, shared)
    supported_targets(ctx)                       # e.g. {"110", "330", "300es"}
    res = render(ctx, Program(vs_glsl, vs_refl), Program(fs_glsl, fs_refl),
                 size=(64, 64), mesh=Mesh.quad(), uniforms={...}, textures={...},
                 state=RenderState(...))
    res.rgba_float, res.rgba8                    # (H, W, 4), row 0 = top of the image
    res = render_fullscreen(ctx, Program(fs_glsl, fs_refl), size=(64, 64),
                            varyings={"TEXCOORD0": lambda u, v: (u, v, 0, 1)})
    out = capture_vertex(ctx, Program(vs_glsl, vs_refl), mesh, uniforms)
    out["gl_Position"]                           # (N, 4) float32, via transform feedback

The parts: context.py (contexts, errors), model.py (Program, Mesh, Texture, RenderState,
RenderResult), gldriver.py (binding uniforms, textures and vertex arrays by reflection);
this module draws.

Conventions (the contract with the NumPy reference renderer):

* Images come back with row 0 = the TOP row (GL's bottom-up rows are flipped).
* Texture data is uploaded as is: ``data[j, i]`` is texel ``(i, j)``, so row 0 of the
  array is at t = 0, which GL calls the bottom.  Texel (i, j) covers
  ``[i/W, (i+1)/W) x [j/H, (j+1)/H)`` in (s, t).  To show a top-first image (as PIL
  loads it) upright on a quad whose TEXCOORD0 t grows upwards, pass ``np.flipud(img)``.
  uint8 data is normalized (``x / 255``), float data is used as is (RGBA32F etc.).
  Cube maps: ``(6, H, W, C)`` in GL face order +X, -X, +Y, -Y, +Z, -Z; 3D: ``(D, H, W, C)``.
* Matrices: a Cg ``floatRxC`` value is a NumPy ``(R, C)`` array in Cg convention
  (``mul(M, v) == M @ v``), uploaded in C order with transpose = false.
* ``rgba_float`` is the RGBA32F colour attachment clamped to [0, 1] (what a UNORM
  framebuffer would store); ``raw`` is the unclamped attachment; ``rgba8`` is
  ``round(rgba_float * 255)``.
* Blending ``'alpha'`` is glBlendFunc(SRC_ALPHA, ONE_MINUS_SRC_ALPHA) with FUNC_ADD on all
  four channels (so alpha' = a_s * a_s + a_d * (1 - a_s)), done on the float attachment,
  i.e. on unclamped values.  Other modes: ``'alpha-separate'``, ``'premultiplied'``,
  ``'additive'`` (see ``BLEND_MODES``), or an explicit ``(src_rgb, dst_rgb, src_alpha,
  dst_alpha)`` tuple of GL factor names, e.g. ``scene.BLEND_ALPHA``
  (glBlendFuncSeparate).
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from .context import (BindingError, RenderError, RenderUnavailable, ShaderError, create_context,
                      get_context, supported_targets)
from .gldriver import (bind_uniforms, build_vao, cached_program, canon_semantic, check_varyings,
                       color_location, is_builtin, lookup_semantic, output_widths, pad_components,
                       primitive_mode, read_back, release_all, varying_layout)
from .model import (BLEND_MODES, Mesh, Program, RenderResult, RenderState, Texture,
                    blend_factors)

__all__ = [
    "RenderError", "RenderUnavailable", "ShaderError", "BindingError",
    "create_context", "get_context", "supported_targets",
    "Program", "Mesh", "Texture", "RenderState", "RenderResult", "BLEND_MODES", "blend_factors",
    "render", "render_fullscreen", "capture_vertex", "fullscreen_vertex_glsl",
    "read_back", "release_all",
]


_ES_PRECISION = "precision highp float;\nprecision highp int;\n"
_GL_PROGRAM_POINT_SIZE = 0x8642
_GL_DITHER = 0x0BD0


# ----------------------------------------------------------------------------- render

def render(ctx, vertex: Program, fragment: Program, *, size=(64, 64), mesh: Mesh | None = None,
           uniforms: Mapping[str, Any] | None = None, textures: Mapping[str, Any] | None = None,
           state: RenderState | None = None, allow_missing: bool = False) -> RenderResult:
    """Draw ``mesh`` with the two programs into a ``size = (width, height)`` RGBA32F target.

    ``uniforms`` / ``textures`` are keyed by Cg name and shared by both programs.
    """
    if mesh is None:
        mesh = Mesh.quad()
    state = state or RenderState()
    w, h = int(size[0]), int(size[1])
    check_varyings(vertex, fragment)
    prog = cached_program(ctx, vertex.glsl, fragment.glsl)

    color_locs = sorted({loc for o in fragment.reflection.get("outputs", [])
                         if (loc := color_location(o)) is not None} or {0})
    n_color = max(color_locs) + 1
    resources: list = []
    try:
        bind_uniforms(ctx, prog, (vertex, fragment), uniforms, textures, allow_missing, resources)
        vao, n = build_vao(ctx, prog, vertex, mesh, allow_missing, resources)

        colors = [ctx.texture((w, h), 4, dtype="f4") for _ in range(n_color)]
        resources.extend(colors)
        depth = ctx.depth_texture((w, h)) if state.depth_test else None
        if depth is not None:
            resources.append(depth)
        fbo = ctx.framebuffer(color_attachments=colors, depth_attachment=depth)
        resources.append(fbo)
        fbo.use()
        fbo.viewport = (0, 0, w, h)
        ctx.scissor = None
        cc = tuple(state.clear_color) + (0.0,) * (4 - len(tuple(state.clear_color)))
        fbo.clear(*cc[:4], depth=state.clear_depth)

        ctx.disable(ctx.BLEND | ctx.DEPTH_TEST | ctx.CULL_FACE)
        factors = blend_factors(state.blend)
        if factors is not None:
            ctx.enable(ctx.BLEND)
            ctx.blend_func = tuple(getattr(ctx, f) for f in factors)
            ctx.blend_equation = ctx.FUNC_ADD
        if state.depth_test:
            ctx.enable(ctx.DEPTH_TEST)
            ctx.depth_func = "<"
        if state.cull:
            ctx.enable(ctx.CULL_FACE)
            ctx.front_face = "ccw"
            ctx.cull_face = {"back": "back", "front": "front"}[state.cull]
        # point size from the shader only when it writes one (else it would be undefined)
        if any(o.get("glsl") == "gl_PointSize" for o in vertex.reflection.get("outputs", [])):
            ctx.enable_direct(_GL_PROGRAM_POINT_SIZE)
        else:
            ctx.disable_direct(_GL_PROGRAM_POINT_SIZE)
            ctx.point_size = 1.0
        ctx.disable_direct(_GL_DITHER)

        count = len(np.asarray(mesh.indices)) if mesh.indices is not None else n
        vao.render(primitive_mode(ctx, mesh.mode), vertices=count)

        targets, depth_img = read_back(fbo, n_color, depth, w, h)
        ctx.disable(ctx.BLEND | ctx.DEPTH_TEST | ctx.CULL_FACE)
    finally:
        release_all(resources)

    raw = targets[0]
    rgba = np.clip(raw, 0.0, 1.0)
    rgba8 = np.round(np.nan_to_num(rgba, nan=0.0) * 255.0).astype(np.uint8)
    return RenderResult(rgba_float=rgba, rgba8=rgba8, raw=raw, targets=targets, depth=depth_img)


# ----------------------------------------------------------------------------- fullscreen

_POS_SEMANTIC = "CG2GLSL_HARNESS_CLIPPOS"


def fullscreen_vertex_glsl(target: str, varyings: Sequence[str]) -> str:
    """Pass-through vertex shader: gl_Position from attribute 0, each varying (vec4) from
    attribute i+1 named ``cg_h_in<i>``, written for the target (glsl/targets.py)."""
    from ..glsl.targets import TARGETS
    tg = TARGETS.get(target)
    if tg is None:
        raise BindingError(f"unknown GLSL target {target!r}")
    lines = [tg.version_line()]
    if tg.varying_locations not in ("", "core"):
        lines.append(f"#extension {tg.varying_locations} : require")     # 150, 400: as the translator does
    if tg.precision:
        lines.append(_ES_PRECISION.strip())
    if not tg.in_out:
        lines.append("attribute vec4 cg_h_position;")
        lines += [f"attribute vec4 cg_h_in{i};" for i in range(len(varyings))]
        lines += [f"varying vec4 {v};" for v in varyings]
    else:
        loc = (lambda i: f"layout(location = {i}) ") if tg.layout_locations else (lambda i: "")
        lines.append(f"{loc(0)}in vec4 cg_h_position;")
        lines += [f"{loc(i + 1)}in vec4 cg_h_in{i};" for i in range(len(varyings))]
        lines += [f"{varying_layout(target, v)}out vec4 {v};" for v in varyings]
    lines.append("void main()\n{")
    lines.append("    gl_Position = cg_h_position;")
    lines += [f"    {v} = cg_h_in{i};" for i, v in enumerate(varyings)]
    lines.append("}")
    return "\n".join(lines) + "\n"


def _eval_varying(spec, u: np.ndarray, v: np.ndarray, sem: str, cells: int) -> np.ndarray:
    n = u.shape[0]
    if callable(spec):
        val = spec(u, v)
        if isinstance(val, (tuple, list)):
            comps = [np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in val]
            arr = np.stack(comps, -1)
        else:
            arr = np.asarray(val, dtype=np.float64)
            if arr.ndim == 1 and arr.shape[0] == n:
                arr = arr[:, None]
            elif arr.ndim == 1:
                arr = np.broadcast_to(arr, (n, arr.shape[0]))
            elif arr.ndim == 0:
                arr = np.full((n, 1), float(arr))
    else:
        arr = np.asarray(spec, dtype=np.float64)
        if arr.ndim == 0:
            arr = np.full((n, 1), float(arr))
        elif arr.ndim == 1:
            arr = np.broadcast_to(arr, (n, arr.shape[0]))
        elif arr.ndim == 3 and arr.shape[:2] == (cells + 1, cells + 1):
            arr = arr.reshape(n, arr.shape[2])
        else:
            raise BindingError(f"varying {sem}: expected a callable f(u, v), a constant vector or "
                               f"a ({cells + 1}, {cells + 1}, k) array, got shape {arr.shape}")
    if arr.ndim != 2 or arr.shape[0] != n or not 1 <= arr.shape[1] <= 4:
        raise BindingError(f"varying {sem}: values must have shape (N, k<=4), got {arr.shape}")
    return pad_components(arr.astype(np.float32), 4)


def render_fullscreen(ctx, fragment: Program, *, size=(64, 64),
                      varyings: Mapping[str, Any] | None = None, grid: int = 1,
                      uniforms: Mapping[str, Any] | None = None,
                      textures: Mapping[str, Any] | None = None,
                      state: RenderState | None = None, allow_missing: bool = False,
                      z: float = 0.0) -> RenderResult:
    """Run a fragment program over the whole image.

    A generated vertex shader (same GLSL target as ``fragment``) draws a grid of
    ``grid x grid`` cells covering clip space; every varying the fragment program reads is
    a vec4 vertex value: ``varyings[semantic]`` is a callable ``f(u, v)`` evaluated at the
    grid vertices (u, v in [0, 1]; u grows rightwards, v upwards, so image row r has
    v = 1 - (r + 0.5) / H at its pixel centres), returning a tuple of up to 4 arrays /
    scalars or an (N, k) array, or a constant vector, or a (grid+1, grid+1, k) array of
    vertex values indexed [j (along v), i (along u)].  Values between vertices are
    interpolated linearly (w = 1, so perspective correction does not matter); missing
    components default to (0, 0, 0, 1).  A varying read but not given is an error unless
    ``allow_missing`` (then it is 0, 0, 0, 1).
    """
    from ..glsl.targets import TARGETS
    target = fragment.target
    located = target in TARGETS and TARGETS[target].layout_locations
    varyings = dict(varyings or {})
    reads = []
    for inp in fragment.reflection.get("inputs", []):
        g = inp.get("glsl")
        if g and not is_builtin(g) and g not in [r[1] for r in reads]:
            reads.append((inp.get("semantic") or "", g, inp.get("name")))
    mesh = Mesh.grid(grid, z=z)
    uv = mesh.attributes["TEXCOORD0"].astype(np.float64)
    u, v = uv[:, 0], uv[:, 1]
    attrs = {_POS_SEMANTIC: mesh.attributes["POSITION"]}
    vin = [{"name": "position", "semantic": _POS_SEMANTIC, "type": "float4",
            "glsl": "cg_h_position", "location": 0 if located else None}]
    vout = [{"name": "position", "semantic": "POSITION", "type": "float4",
             "glsl": "gl_Position", "location": None}]
    missing = []
    used = set()
    for i, (sem, g, cgname) in enumerate(reads):
        key = f"CG2GLSL_HARNESS_V{i}"
        spec = lookup_semantic(varyings, sem)
        if spec is None:
            missing.append(f"{sem} ({cgname})")
            spec = (0.0, 0.0, 0.0, 1.0)
        else:
            used.update(k for k in varyings if canon_semantic(k) == canon_semantic(sem))
        attrs[key] = _eval_varying(spec, u, v, sem, grid)
        vin.append({"name": f"in{i}", "semantic": key, "type": "float4", "glsl": f"cg_h_in{i}",
                    "location": i + 1 if located else None})
        vout.append({"name": cgname, "semantic": sem, "type": "float4", "glsl": g, "location": None})
    if missing and not allow_missing:
        raise BindingError("no value for varying semantic(s) the fragment program reads: "
                           + ", ".join(missing) + f"; given {sorted(varyings)}")
    extra = sorted(set(varyings) - used)
    if extra:
        raise BindingError(f"varyings given that the fragment program does not read: {extra}; "
                           f"it reads {[r[0] for r in reads]}")
    vs = Program(fullscreen_vertex_glsl(target, [r[1] for r in reads]),
                 {"stage": "vertex", "entry": "main", "target": target,
                  "inputs": vin, "outputs": vout, "uniforms": []})
    return render(ctx, vs, fragment, size=size, mesh=Mesh(attrs, indices=mesh.indices),
                  uniforms=uniforms, textures=textures, state=state, allow_missing=allow_missing)


# ----------------------------------------------------------------------------- capture

def _es_dummy_fragment(target: str) -> str | None:
    """ES 3.x links no program without a fragment shader: a transform-feedback capture gets one."""
    from ..glsl.targets import TARGETS
    tg = TARGETS.get(target)
    if tg is None or not (tg.es and tg.in_out):
        return None
    return (f"{tg.version_line()}\nprecision highp float;\nlayout(location = 0) out vec4 cg_h_out;\n"
            "void main() { cg_h_out = vec4(0.0); }\n")


def capture_vertex(ctx, vertex: Program, mesh: Mesh, uniforms: Mapping[str, Any] | None = None, *,
                   textures: Mapping[str, Any] | None = None,
                   allow_missing: bool = False) -> dict:
    """Run ``vertex`` once per mesh vertex (indices ignored) with transform feedback.

    Returns ``{output glsl name: (N, k) float32}`` for gl_Position and every output
    varying (k = 4 for vec4 varyings and gl_Position, 1 for gl_PointSize).
    """
    names = []
    for o in vertex.reflection.get("outputs", []):
        g = o.get("glsl")
        if not g or g in names:
            continue
        if is_builtin(g) and g not in ("gl_Position", "gl_PointSize") \
                and not g.startswith("gl_ClipDistance"):
            continue
        names.append(g)
    if not names:
        raise BindingError("vertex program has no outputs to capture")
    widths = output_widths(vertex.glsl, names, vertex.reflection)
    fs = _es_dummy_fragment(vertex.target)
    prog = cached_program(ctx, vertex.glsl, fs, names)
    resources: list = []
    try:
        bind_uniforms(ctx, prog, (vertex,), uniforms, textures, allow_missing, resources)
        vao, n = build_vao(ctx, prog, vertex, mesh, allow_missing, resources, with_indices=False)
        stride = sum(widths)
        out = ctx.buffer(reserve=n * stride * 4)
        resources.append(out)
        # A surfaceless EGL context has no complete default framebuffer, and draw calls --
        # transform feedback ones included -- are dropped without one (seen on Mesa).
        fbo_tex = ctx.texture((1, 1), 4, dtype="f1")
        resources.append(fbo_tex)
        fbo = ctx.framebuffer(color_attachments=[fbo_tex])
        resources.append(fbo)
        fbo.use()
        vao.transform(out, mode=ctx.POINTS, vertices=n)
        data = np.frombuffer(out.read(), dtype=np.float32).reshape(n, stride)
    finally:
        release_all(resources)
    result = {}
    off = 0
    for g, k in zip(names, widths):
        result[g] = data[:, off:off + k].copy()
        off += k
    return result

