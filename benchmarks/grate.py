"""The paper's claim, measured: one shaded quad vs 100,000 quads of real geometry.

*Shading Shades* (section 2): a 1 m^2 man-hole grate with bars at 1 cm needs
100 x 100 cells x 10 quads = 100,000 quads as geometry, and the hardware
renders all of them even when the grate covers a handful of pixels; the
per-pixel shader instead scales with the screen area the grate covers.

Geometry side: 100 x 100 cells, each one bar along u and one along v
(top, bottom, two sides and one end cap each: 10 quads a cell), drawn with a
Lambert shader and a depth test. Shader side: one quad running cg2glsl's
GLSL 330 of original_cg/grate_vertex.cg + grate_kill.cg (bars in one
direction; a cross grate would run the hit test twice per pixel). The camera
looks straight down from the distance that makes the grate cover a given
share of a 1024 x 1024 frame.
"""
from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np

CELLS = 100
BAR = 0.35          # bar width, in cell units (1 cell = 1 cm)
DEPTH = 1.0         # bar height


def grate_mesh(cells: int = CELLS):
    """Positions (N, 3), normals (N, 3), triangle indices: 10 quads a cell."""
    quads = []

    def box_faces(x0, x1, y0, y1, z0, z1, axis):
        # top, bottom, two long sides, one end cap: 5 quads
        top = [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1)
        bottom = [(x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (x0, y0, z0)], (0, 0, -1)
        if axis == "v":     # bar runs along y: sides face -x and +x, cap faces -y
            s1 = [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)], (-1, 0, 0)
            s2 = [(x1, y1, z0), (x1, y1, z1), (x1, y0, z1), (x1, y0, z0)], (1, 0, 0)
            cap = [(x1, y0, z0), (x1, y0, z1), (x0, y0, z1), (x0, y0, z0)], (0, -1, 0)
        else:               # bar runs along x
            s1 = [(x1, y0, z0), (x1, y0, z1), (x0, y0, z1), (x0, y0, z0)], (0, -1, 0)
            s2 = [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)], (0, 1, 0)
            cap = [(x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0)], (-1, 0, 0)
        return [top, bottom, s1, s2, cap]

    for j in range(cells):
        for i in range(cells):
            quads += box_faces(i + 1 - BAR, i + 1, j, j + 1, -DEPTH, 0.0, "v")
            quads += box_faces(i, i + 1, j + 1 - BAR, j + 1, -DEPTH, 0.0, "u")
    pos = np.array([v for q, _n in quads for v in q], dtype=np.float32)
    nrm = np.array([n for q, n in quads for _ in range(4)], dtype=np.float32)
    base = np.arange(len(quads), dtype=np.uint32)[:, None] * 4
    idx = (base + np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)).reshape(-1)
    return pos, nrm, idx, len(quads)


GEOMETRY_VS = """#version 330 core
layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;
uniform mat4 modelViewProj;
out vec3 vNormal;
void main() { vNormal = normal; gl_Position = vec4(position, 1.0) * modelViewProj; }
"""
GEOMETRY_FS = """#version 330 core
in vec3 vNormal;
uniform vec3 lightDirection, lightColor, ambientColor, slatColor;
layout(location = 0) out vec4 color;
void main() {
    float d = clamp(dot(normalize(vNormal), lightDirection), 0.0, 1.0);
    color = vec4(slatColor * (ambientColor + lightColor * d), 1.0);
}
"""


def camera(coverage: float, size: int, cells: int = CELLS):
    """modelViewProj (Cg row-major) and eye position for a top-down view covering `coverage` of the frame."""
    from cg2glsl.demo.scene import look_at, perspective
    side = math.sqrt(coverage)                     # share of the frame's width the grate spans
    fov = 60.0
    dist = cells / (2 * math.tan(math.radians(fov / 2)) * side)
    c = cells / 2
    eye = np.array([c, c - 0.15 * dist, dist], dtype=np.float64)   # slightly oblique: sides show
    view = look_at(eye, (c, c, 0.0), (0.0, 1.0, 0.0))
    proj = perspective(fov, 1.0, max(0.05, dist * 0.05), dist * 4 + 10)
    return (proj @ view).astype(np.float32), eye.astype(np.float32)


def frame_time(ctx, draw, frames: int) -> tuple[float, float | None]:
    """(wall ms per frame with finish(), GPU timer-query ms per frame or None).

    Mesa llvmpipe renders lazily at flush time, so its timer query sees only
    the submission: on llvmpipe the wall clock is the number that counts."""
    draw()
    ctx.finish()
    t = time.perf_counter()
    for _ in range(frames):
        draw()
    ctx.finish()
    wall = (time.perf_counter() - t) / frames * 1e3
    gpu = None
    try:
        q = ctx.query(time=True)
        with q:
            for _ in range(frames):
                draw()
        ctx.finish()
        if q.elapsed > 0:
            gpu = q.elapsed / frames / 1e6
    except Exception:
        pass
    return wall, gpu


def use_gpu_timer(ctx) -> bool:
    return "llvmpipe" not in ctx.info.get("GL_RENDERER", "") and "softpipe" not in ctx.info.get("GL_RENDERER", "")


COVERAGES = (0.00001, 0.0001, 0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 0.2, 0.5, 1.0)


class Row(NamedTuple):
    coverage: float            # the share of the frame the camera makes the grate span
    drawn: float               # the share of the shaded quad's image that is not background
    geometry: float            # ms per frame on the clock that counts (GPU timer on a GPU, else wall)
    quad: float
    geometry_wall: float
    quad_wall: float
    geometry_gpu: float | None
    quad_gpu: float | None
    clock: str                 # "GPU timer" | "wall clock"


def run(ctx, *, size=1024, coverages=COVERAGES, frames=20, log=print):
    from cg2glsl.compiler import Source
    from cg2glsl.demo import scene
    from cg2glsl.demo.scene import CG_DIR

    pos, nrm, idx, nquads = grate_mesh()
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((size, size), 4, dtype="f1")],
                          depth_attachment=ctx.depth_renderbuffer((size, size)))
    geo = ctx.program(vertex_shader=GEOMETRY_VS, fragment_shader=GEOMETRY_FS)
    vbo_p, vbo_n, ibo = ctx.buffer(pos.tobytes()), ctx.buffer(nrm.tobytes()), ctx.buffer(idx.tobytes())
    geo_vao = ctx.vertex_array(geo, [(vbo_p, "3f", "position"), (vbo_n, "3f", "normal")], index_buffer=ibo)

    vs = Source((CG_DIR / "grate_vertex.cg").read_text(), "grate_vertex.cg").translate("main", target="330")
    fs = Source((CG_DIR / "grate_kill.cg").read_text(), "grate_kill.cg").translate("main", target="330")
    assert vs.ok and fs.ok
    quad = ctx.program(vertex_shader=vs.glsl, fragment_shader=fs.glsl)
    qpos = np.array([[0, 0, 0, 1], [CELLS, 0, 0, 1], [CELLS, CELLS, 0, 1], [0, CELLS, 0, 1]], dtype=np.float32)
    quv = np.array([[0, 0], [1, 1e-9], [1, 1], [0, 1]], dtype=np.float32)
    quv[1, 1] = 0
    qidx = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)
    quad_vao = ctx.vertex_array(quad, [(ctx.buffer(qpos.tobytes()), "4f", "position"),
                                       (ctx.buffer(quv.tobytes()), "2f", "texCoord")],
                                index_buffer=ctx.buffer(qidx.tobytes()))
    params = scene.PARAMETER_SETS["bars"]
    light = {**scene.LIGHT, "slatColor": scene.SLAT_COLOR}

    def setu(prog, name, value):
        if name in prog:
            m = prog[name]
            arr = np.asarray(value, dtype=np.float32)
            m.write(arr.tobytes())

    rows = []
    for cov in coverages:
        mvp, eye = camera(cov, size)
        for k, v in light.items():
            setu(geo, k, v)
            setu(quad, k, v)
        setu(geo, "modelViewProj", mvp)
        setu(quad, "modelViewProj", mvp)
        setu(quad, "eyePosition", eye)
        for k in ("uAxis", "vAxis", "nAxis"):
            setu(quad, k, scene.FRAME[k])
        setu(quad, "uvScale", np.array([CELLS, CELLS], dtype=np.float32))
        setu(quad, "s", params["s"])
        setu(quad, "h", params["h"])

        def draw_geo():
            fbo.use()
            ctx.enable(ctx.DEPTH_TEST)
            fbo.clear(0.2, 0.25, 0.3, 1.0, depth=1.0)
            geo_vao.render()

        def draw_quad():
            fbo.use()
            ctx.disable(ctx.DEPTH_TEST)
            fbo.clear(0.2, 0.25, 0.3, 1.0)
            quad_vao.render()

        gw, gg = frame_time(ctx, draw_geo, frames)
        qw, qg = frame_time(ctx, draw_quad, frames)
        gpu = use_gpu_timer(ctx) and gg is not None and qg is not None
        g, q = (gg, qg) if gpu else (gw, qw)
        img = np.frombuffer(fbo.read(components=4), dtype=np.uint8).reshape(size, size, 4)
        background = np.array([0.2, 0.25, 0.3]) * 255
        covered = float(np.mean(np.any(np.abs(img[..., :3] - background) > 1.0, axis=-1)))
        rows.append(Row(cov, covered, g, q, gw, qw, gg, qg, "GPU timer" if gpu else "wall clock"))
        log(f"  coverage {cov:>7.2%} (quad image {covered:6.2%} drawn): geometry {g:8.3f} ms   "
            f"shaded quad {q:8.3f} ms   [{'GPU timer' if gpu else 'wall clock'}]")
    ctx.disable(ctx.DEPTH_TEST)
    return rows, nquads


def plot(rows, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cov = [r.coverage * 100 for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    clock = rows[0].clock if rows else ""
    ax.plot(cov, [r.geometry for r in rows], "o-", color="C0", label=f"100,000 quads of geometry ({clock})")
    ax.plot(cov, [r.quad for r in rows], "s-", color="C1",
            label=f"one quad, GrateShader (cg2glsl GLSL 330) ({clock})")
    if clock == "GPU timer":
        ax.plot(cov, [r.geometry_wall for r in rows], "o--", color="C0", alpha=0.45, lw=1, ms=3,
                label="geometry, wall clock")
        ax.plot(cov, [r.quad_wall for r in rows], "s--", color="C1", alpha=0.45, lw=1, ms=3,
                label="shaded quad, wall clock")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("screen coverage of the grate (% of 1024x1024)")
    ax.set_ylabel("frame time (ms)")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
