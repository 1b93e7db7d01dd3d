"""Proof by rendering: NVIDIA's geometry and tessellation examples, whole pipelines on llvmpipe.

Each pipeline (vertex (+ tessellation) (+ geometry) + fragment, each stage
translated on its own) is drawn; the last vertex-processing stage's outputs
are captured with transform feedback and compared with a NumPy evaluation of
the same Cg programs on the same inputs, within 1e-4 relative. Tessellated
vertices come back in the tessellator's order: a probe evaluation shader with
the same layout (render/pipeline.py tess_coords) reads gl_TessCoord for each
of them, and NumPy evaluates the program at exactly those coordinates.

cgc's own geometry output (`cgc -profile glslg`) is GLSL 1.10 with
GL_EXT_geometry_shader4, which Mesa does not offer: the comparison with it is
skipped, saying so (test_cgc_glslg_output_cannot_run_here).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cg2glsl.compiler import Source
from cg2glsl.render import harness, pipeline

EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")
pytestmark = [pytest.mark.render,
              pytest.mark.skipif(not EXAMPLES.is_dir(), reason=f"NVIDIA examples not installed at {EXAMPLES}")]
RTOL = 1e-4
RNG = np.random.default_rng(13)

_sources: dict = {}


def stage(file, entry, st, target):
    path = EXAMPLES / file
    src = _sources.get(path) or _sources.setdefault(path, Source(path.read_text(errors="replace"), str(path)))
    r = src.translate(entry, stage=st, target=target)
    assert r.ok, "\n".join(d.message for d in r.diagnostics)
    return harness.Program(r.glsl, r.reflection)


def geometry_stages(f, v, g, fr, target):
    """A vertex, geometry and fragment program of one example file, translated for `target`."""
    return {"vertex": stage(f, v, "vertex", target), "geometry": stage(f, g, "geometry", target),
            "fragment": stage(f, fr, "fragment", target)}


def close(actual, expected, what):
    actual, expected = np.asarray(actual, np.float64), np.asarray(expected, np.float64)
    assert actual.shape == expected.shape, f"{what}: {actual.shape} != {expected.shape}"
    scale = max(1.0, float(np.abs(expected).max()))
    err = float(np.abs(actual - expected).max() / scale)
    assert err <= RTOL, f"{what}: max relative error {err:.3g} > {RTOL}"


def vec4(v, pad=(0.0, 0.0, 0.0, 1.0)):
    """A Cg value stored in a vec4 varying: padded with (0, 0, 0, 1) as the writer does."""
    v = np.atleast_2d(np.asarray(v, np.float64))
    n = v.shape[1]
    return np.hstack([v, np.tile(pad[n:], (len(v), 1))]) if n < 4 else v


def mul(m, v):
    """Cg mul(M, v) for a batch of row vectors v."""
    return np.asarray(v) @ np.asarray(m).T


def drawn(ctx, st, mesh, uniforms, textures=None):
    """The whole pipeline, fragment stage included, draws something (fragment uniforms not given are 0;
    a NaN pixel, as pow() of a negative number gives, counts as nothing)."""
    img = pipeline.render_pipeline(ctx, st, size=(32, 32), mesh=mesh, uniforms=uniforms, textures=textures,
                                   allow_missing=True)
    assert (np.abs(img.raw - np.array([0, 0, 0, 1.0])).max(axis=2) > 0.01).any(), "nothing was drawn"


def strip_to_triangles(vertices):
    """What transform feedback records of a triangle strip: triangle i is (i, i+1, i+2), odd ones
    (i+1, i, i+2), so every triangle keeps the strip's winding."""
    out = []
    for i in range(len(vertices) - 2):
        out += [vertices[i], vertices[i + 1], vertices[i + 2]] if i % 2 == 0 else \
            [vertices[i + 1], vertices[i], vertices[i + 2]]
    return np.array(out)


GEOMETRY_TARGETS = ["150", "450"]   # every stage of one target: they link through varying locations
TESS_TARGETS = ["400", "450"]


# ---------------------------------------------------------------- geometry

@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
@pytest.mark.parametrize("example", ["gs_simple", "gs_shrinky"])
def test_pass_through_and_shrunk_triangles(ctx, example, target):
    f = f"advanced/{example}/{example}.cg"
    gs = "geometry_passthru" if example == "gs_simple" else "triangle_shrinky"
    st = geometry_stages(f, "vertex_passthru", gs, "fragment_passthru", target)
    pos = RNG.uniform(-0.9, 0.9, (12, 2)).astype("f4")
    col = RNG.random((12, 4)).astype("f4")
    k = 0.3
    out = pipeline.capture_pipeline(ctx, st, harness.Mesh({"POSITION": pos, "COLOR": col}), {"shrinkFactor": k})
    tri = pos.reshape(-1, 3, 2).astype(np.float64)
    if example == "gs_shrinky":
        avg = tri.mean(axis=1, keepdims=True)          # average(position)
        tri = tri + k * (avg - tri)                    # lerp(position[i], averagePosition, shrinkFactor)
    close(out["gl_Position"], vec4(tri.reshape(-1, 2)), "gl_Position")
    close(out["cg_FrontColor"], col, "COLOR")
    drawn(ctx, st, harness.Mesh({"POSITION": pos, "COLOR": col}), {"shrinkFactor": k})


def _torus(param, M, N):
    s, t = 2 * np.pi * param[:, 0], 2 * np.pi * param[:, 1]
    pos = np.stack([(M + N * np.cos(t)) * np.cos(s), (M + N * np.cos(t)) * np.sin(s), N * np.sin(t)], 1)
    normal = np.stack([np.cos(s) * np.cos(t), np.sin(s) * np.cos(t), np.sin(t)], 1)
    return pos, normal


def _midnormal(P1, N1, P2, N2):
    M = P2 - P1
    Navg = N1 + N2
    R = Navg - 2 * (M * Navg).sum(1, keepdims=True) / (M * M).sum(1, keepdims=True) * M
    w = np.clip((N1 * N2).sum(1, keepdims=True), 0, 1)
    Nmid = Navg + w * (R - Navg)
    return Nmid / np.linalg.norm(Nmid, axis=1, keepdims=True)


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_quadratic_normal_setup(ctx, target):
    f = "advanced/gs_quadnormal/gs_quadnormal.cgfx"
    st = geometry_stages(f, "quadraticNormalTorus", "quadraticNormalSetup", "quadraticNormalPerPixelLighting", target)
    param = RNG.random((9, 2)).astype("f4")
    mvp = np.diag([0.1, 0.1, 0.1, 1.0]).astype("f4")
    mvp[0, 3] = 0.05
    U = {"lightPosition": [-8, 0, 15], "eyePosition": [0, 0, 18], "modelViewProj": mvp, "torusInfo": [6, 2],
         "ambient": 0.3, "shininessExponent": 40, "opacity": 1, "LMd": [0.9, 0.6, 0.3], "LMs": [1, 1, 1]}
    out = pipeline.capture_pipeline(ctx, st, harness.Mesh({"POSITION": param}), U)
    P, Nrm = _torus(param.astype(np.float64), 6.0, 2.0)
    clip = mul(mvp.astype(np.float64), np.hstack([P, np.ones((len(P), 1))]))
    light, eye = np.array([-8.0, 0, 15]) - P, np.array([0.0, 0, 18]) - P
    P, Nrm = P.reshape(-1, 3, 3), Nrm.reshape(-1, 3, 3)
    N1, N2, N3 = Nrm[:, 0], Nrm[:, 1], Nrm[:, 2]
    P1, P2, P3 = P[:, 0], P[:, 1], P[:, 2]
    N12, N23, N31 = _midnormal(P1, N1, P2, N2), _midnormal(P2, N2, P3, N3), _midnormal(P3, N3, P1, N1)
    A, B, C = 2 * (N1 + N2 - 2 * N12), 2 * (N1 + N3 - 2 * N31), 4 * (N1 + N23 - N31 - N12)
    z = np.zeros_like(A)
    uv = np.tile([[0, 0], [1, 0], [0, 1]], (len(A), 1))
    Au = np.stack([z, A, z], 1).reshape(-1, 3)
    BvCu = np.stack([z, C, B], 1).reshape(-1, 3)
    DuEvF = np.stack([N1, N2 - A, N3 - B], 1).reshape(-1, 3)
    close(out["gl_Position"], clip, "POSITION")
    close(out["cg_TexCoord0"], vec4(uv), "uv : TEXCOORD0")
    close(out["cg_TexCoord1"], vec4(light), "lightDir : TEXCOORD1")
    close(out["cg_TexCoord2"], vec4(eye), "eyeDir : TEXCOORD2")
    close(out["cg_TexCoord3"], vec4(Au), "Au : TEXCOORD3")
    close(out["cg_TexCoord4"], vec4(BvCu), "BvCu : TEXCOORD4")
    close(out["cg_TexCoord5"], vec4(DuEvF), "DuEvF : TEXCOORD5 (the quadratic normal's coefficients)")
    drawn(ctx, st, harness.Mesh({"POSITION": param}), U)


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_interpolated_quad(ctx, target):
    f = "advanced/gs_interp_quad/gs_interp_quad.cgfx"
    st = geometry_stages(f, "vertexPassThru", "gs_interp_quad", "fs_interp_quad", target)
    quads = np.array([[-0.8, -0.8], [-0.8, 0.7], [0.6, 0.8], [0.9, -0.6]])
    pos = np.hstack([quads, np.zeros((4, 1)), RNG.uniform(0.8, 1.5, (4, 1))]).astype("f4")
    rgb = RNG.random((4, 4)).astype("f4")
    out = pipeline.capture_pipeline(ctx, st, harness.Mesh({"POSITION": pos, "COLOR": rgb}), {})
    p, c = pos.astype(np.float64), rgb[:, :3].astype(np.float64)
    w1 = 1 / p[:, 3]
    v = p[:, :2] * w1[:, None]
    rgbw = np.hstack([c * w1[:, None], w1[:, None]])
    want = {k: [] for k in ["gl_Position"] + [f"cg_TexCoord{i}" for i in range(8)]}
    for ii in (0, 1, 3, 2):
        s = v - v[ii]
        area = s[:, 0] * np.roll(s, -1, 0)[:, 1] - s[:, 1] * np.roll(s, -1, 0)[:, 0]
        want["gl_Position"].append(p[ii] / p[ii, 3])
        for j in range(4):
            want[f"cg_TexCoord{j}"].append([*s[j], area[j], 1.0])
            want[f"cg_TexCoord{4 + j}"].append(rgbw[j])
    for k, vals in want.items():
        close(out[k], strip_to_triangles(vals), k)
    drawn(ctx, st, harness.Mesh({"POSITION": pos, "COLOR": rgb}), {})


def _normalize(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_quad_to_triangle_pair(ctx, target):
    """gs_interp_quad's conventional technique: a QUAD (4 vertices) out as a two-triangle strip 0, 1, 3, 2."""
    f = "advanced/gs_interp_quad/gs_interp_quad.cgfx"
    st = geometry_stages(f, "vertexPassThru", "quadToTrianglePair", "interpolateColor", target)
    rng = np.random.default_rng(32)
    quads = np.array([[-0.8, -0.8], [-0.8, 0.7], [0.6, 0.8], [0.9, -0.6]] * 2) * np.repeat([[1.0], [0.5]], 4, 0)
    pos = np.hstack([quads, np.zeros((8, 1)), np.ones((8, 1))]).astype("f4")
    rgb = rng.random((8, 4)).astype("f4")
    mesh = harness.Mesh({"POSITION": pos, "COLOR": rgb})
    out = pipeline.capture_pipeline(ctx, st, mesh, {})
    order = [4 * q + i for q in range(2) for i in (0, 1, 3, 2)]
    want_p = np.vstack([strip_to_triangles(pos[order[4 * q:4 * q + 4]]) for q in range(2)])
    want_c = np.vstack([strip_to_triangles(vec4(rgb[order[4 * q:4 * q + 4], :3])) for q in range(2)])
    close(out["gl_Position"], want_p, "strip positions")
    close(out["cg_FrontColor"], want_c, "rgb : COLOR")
    drawn(ctx, st, mesh, {})


def _det3(a, b, c):
    return np.linalg.det(np.stack([a, b, c], 1))


def shadow_faces(L):
    """gs_md2shadowvol's facing tests of one triangle with adjacency (6 light-space positions): the three
    neighbours' and the triangle's own, each negative when it faces the light."""
    return _det3(L[0], L[1], L[2]), _det3(L[2], L[3], L[4]), _det3(L[4], L[5], L[0]), _det3(L[0], L[2], L[4])


def extruded_volume(P, I, faces, col, c1, c2):
    """NumPy reference of md2shadowvol_geometry for one triangle with adjacency, as transform feedback
    records it: (positions, colours) of its triangles. P: the 6 clip-space positions, I: the same
    extruded to infinity, faces: shadow_faces, col/c1/c2: the program's colours."""
    x, y, z, w = faces
    lit = w < 0
    near_far = lambda i, cond: P[i] if cond else I[i]  # noqa: E731
    strip, colors = [near_far(0, x < 0), near_far(2, lit), near_far(0, lit), near_far(4, lit)], [col] * 4
    if w * z < 0:
        strip.append(near_far(4, not lit))
        colors.append(c2)
    tri_p, tri_c = list(strip_to_triangles(strip)), list(strip_to_triangles(colors))
    if w * y < 0:
        tri_p += [near_far(2, lit), near_far(2, not lit), near_far(4, lit)]
        tri_c += [c1, c2, c1]
    return tri_p, tri_c


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_shadow_volume_silhouette(ctx, target):
    """TRIANGLE_ADJ in, LINE_OUT with restartStrip(): silhouette edges seen from the light."""
    f = "advanced/gs_md2render/gs_md2shadowvol.cg"
    st = geometry_stages(f, "md2shadowvol_vertex", "md2shadowvol_geometry_silhouette", "md2shadowvol_fragment", target)
    a = RNG.uniform(-1, 1, (6 * 8, 3)).astype("f4")
    b = RNG.uniform(-1, 1, (6 * 8, 3)).astype("f4")
    light, blend = np.array([0.2, -0.1, 3.0]), 0.25
    mvp = np.diag([0.5, 0.5, 0.5, 1]).astype("f4")
    out = pipeline.capture_pipeline(ctx, st, harness.Mesh({"POSITION": a, "TEXCOORD1": b}),
                                    {"keyFrameBlend": blend, "lightPosition": light, "modelViewProj": mvp})
    pos = a + blend * (b - a)
    clip = mul(mvp.astype(np.float64), np.hstack([pos, np.ones((len(pos), 1))]))
    ls = pos - light
    want_p, want_c = [], []
    for t in range(len(pos) // 6):
        L, C = ls[6 * t:6 * t + 6], clip[6 * t:6 * t + 6]
        faces = shadow_faces(L)
        for k, (i, j), col in ((0, (0, 2), (1, 1, 0, 1)), (1, (2, 4), (0, 1, 1, 1)), (2, (4, 0), (1, 0, 1, 1))):
            if faces[3] < 0 and faces[k] >= 0:
                want_p += [C[i], C[j]]
                want_c += [col, col]
    assert want_p, "the random triangles should make some silhouette edges"
    close(out["gl_Position"], np.array(want_p), "silhouette edge vertices")
    close(out["cg_FrontColor"], np.array(want_c), "edge colours")
    drawn(ctx, st, harness.Mesh({"POSITION": a, "TEXCOORD1": b}),
          {"keyFrameBlend": blend, "lightPosition": light, "modelViewProj": mvp})


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_shadow_volume_extrusion(ctx, target):
    """md2shadowvol_geometry: each triangle (with adjacency) becomes a strip of its near or far cap and
    the sides of its silhouette edges, vertices at the clip position or projected to infinity."""
    f = "advanced/gs_md2render/gs_md2shadowvol.cg"
    st = geometry_stages(f, "md2shadowvol_vertex", "md2shadowvol_geometry", "md2shadowvol_fragment", target)
    rng = np.random.default_rng(33)
    a = rng.uniform(-1, 1, (6 * 10, 3)).astype("f4")
    b = rng.uniform(-1, 1, (6 * 10, 3)).astype("f4")
    light, blend = np.array([0.2, -0.1, 3.0]), 0.4
    mvp = np.diag([0.5, 0.5, 0.5, 1]).astype("f4")
    mvp[3, 2] = 0.1
    U = {"keyFrameBlend": blend, "lightPosition": light, "modelViewProj": mvp}
    mesh = harness.Mesh({"POSITION": a, "TEXCOORD1": b})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    pos = a + blend * (b - a)
    ls = pos - light
    clip = mul(mvp.astype(np.float64), np.hstack([pos, np.ones((len(pos), 1))]))
    inf = mul(mvp.astype(np.float64), np.hstack([ls, np.zeros((len(pos), 1))]))
    c1, c2 = np.array([0, 0.2, 0.2, 0]), np.array([0, 0.2, 0.6, 0])
    want_p, want_c = [], []
    for t in range(len(pos) // 6):
        s = slice(6 * t, 6 * t + 6)
        tri_p, tri_c = extruded_volume(clip[s], inf[s], shadow_faces(ls[s]), 2 * np.sin(clip[s][0] * 0.1) - 1, c1, c2)
        want_p += tri_p
        want_c += tri_c
    close(out["gl_Position"], np.array(want_p), "shadow volume strip vertices")
    close(out["cg_FrontColor"], np.array(want_c), "visualisation colours")
    drawn(ctx, st, mesh, U)


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
def test_md2_bump_texture_space(ctx, target):
    """gs_md2bump: keyframe blending in the vertex program, a per-triangle texture-space basis in the
    geometry program, light and view vectors leaving it in texture space."""
    f = "advanced/gs_md2render/gs_md2bump.cg"
    st = geometry_stages(f, "md2bump_vertex", "md2bump_geometry", "md2bump_fragment", target)
    rng = np.random.default_rng(31)
    n = 3 * 4
    pa, pb = rng.uniform(-0.8, 0.8, (n, 3)), rng.uniform(-0.8, 0.8, (n, 3))
    na, nb = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    tc = rng.uniform(0, 200, (n, 2))
    blend, eye, light, scale = 0.35, np.array([0.3, 0.2, 4.0]), np.array([-2.0, 3.0, 2.5]), np.array([1 / 256, 1 / 200])
    mvp = np.diag([0.7, 0.6, 0.5, 1.0])
    mvp[0, 3], mvp[3, 2] = 0.1, 0.05
    U = {"keyFrameBlend": blend, "eyePosition": eye, "lightPosition": light, "scaleFactor": scale,
         "modelViewProj": mvp.astype("f4"), "ambient": 0.3, "shininess": 40.2, "shineColor": [1, 1, 1],
         "geometricSelfShadowDiffuseFallOffRange": [-0.05, 0.1]}
    mesh = harness.Mesh({"POSITION": pa.astype("f4"), "NORMAL": na.astype("f4"), "TEXCOORD0": tc.astype("f4"),
                         "TEXCOORD1": pb.astype("f4"), "TEXCOORD2": nb.astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    p = pa + blend * (pb - pa)                                  # md2bump_vertex
    nrm = _normalize(na + blend * (nb - na))
    clip = mul(mvp, np.hstack([p, np.ones((n, 1))]))
    uv = tc * scale
    view, lvec = _normalize(eye - p), _normalize(light - p)
    want_l, want_v = [], []
    for t in range(n // 3):                                     # md2bump_geometry
        P0, P1, P2 = p[3 * t:3 * t + 3]
        (s0, t0), (s1, t1), (s2, t2) = uv[3 * t:3 * t + 3]
        Cn = _normalize(t0 * P1 - t0 * P2 - t1 * P0 + t1 * P2 - t2 * P1 + t2 * P0)
        Dn = _normalize(-s1 * P0 + s1 * P2 + s0 * P1 - s0 * P2 - s2 * P1 + s2 * P0)
        for i in range(3 * t, 3 * t + 3):
            basis = np.array([np.cross(Dn, nrm[i]), np.cross(Cn, nrm[i]), nrm[i]])   # rows: tangent, binormal, N
            want_l.append(basis @ lvec[i])
            want_v.append(basis @ view[i])
    close(out["gl_Position"], clip, "POSITION")
    close(out["cg_TexCoord0"], vec4(uv), "texCoord : TEXCOORD0")
    close(out["cg_TexCoord1"], vec4(np.array(want_l)), "surfaceLightVector : TEXCOORD1")
    close(out["cg_TexCoord2"], vec4(np.array(want_v)), "surfaceViewVector : TEXCOORD2")
    maps = {"decalGlossMap": harness.Texture(rng.random((8, 8, 4)).astype("f4")),
            "normalMap": harness.Texture(np.tile([0.5, 0.5, 1.0, 1.0], (8, 8, 1)).astype("f4"))}
    # md2bump_fragment takes `color : COLOR` and never reads it, and the geometry program emits no COLOR:
    # the unread input is left out (as cgc does), or VS+GS+FS would not link where locations are explicit
    drawn(ctx, st, mesh, U, maps)


# ---------------------------------------------------------------- tessellation

def _tess_stages(f, v, tc, te, fr, target, files=None):
    files = files or {}
    return {"vertex": stage(files.get("vertex", f), v, "vertex", target),
            "tess_control": stage(files.get("tess_control", f), tc, "tess_control", target),
            "tess_eval": stage(files.get("tess_eval", f), te, "tess_eval", target),
            "fragment": stage(files.get("fragment", f), fr, "fragment", target)}


@pytest.mark.parametrize("target", TESS_TARGETS)
@pytest.mark.parametrize("example", ["tess_simple", "tess_bezier"])
def test_quad_patches(ctx, example, target):
    f = f"tessellation/{example}/{example}.cg"
    st = _tess_stages(f, "mainV", "main", "main", "mainF", target)
    n = 4 if example == "tess_simple" else 16
    side = int(np.sqrt(n))
    g = np.linspace(-0.8, 0.8, side)
    cp = np.array([[x, y, 0.3 * np.sin(3 * x + 2 * y), 1] for y in g for x in g])
    cp[:, :3] += RNG.uniform(-0.05, 0.05, (n, 3))
    mv = np.eye(4)
    mv[:3, 3] = [0.1, -0.05, 0.2]
    proj = np.diag([0.9, 1.1, 0.5, 1.0])
    proj[3, 2] = 0.1
    U = {"innerTess": [3, 4], "outerTess": [2, 3, 4, 5], "modelview": mv.astype("f4"), "projection": proj.astype("f4")}
    mesh = harness.Mesh({"POSITION": cp.astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    uv = pipeline.tess_coords(ctx, st, mesh, U)[:, :2].astype(np.float64)
    assert len(uv) == len(out["gl_Position"]) > 3 * 12
    P = mul(mv, cp)                                              # the control program's mul(modelview, p)
    u, v = uv[:, :1], uv[:, 1:2]
    if example == "tess_simple":
        pos = u * v * P[0] + (1 - u) * v * P[1] + u * (1 - v) * P[2] + (1 - u) * (1 - v) * P[3]
    else:
        def bern(t):
            return np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3])
        Bu, Bv = bern(u), bern(v)
        xyz = P[:, :3].reshape(4, 4, 3)                          # [row j][column i]: position[4 j + i]
        w = np.einsum("ni,jik->njk", Bu, xyz.transpose(1, 0, 2))  # w_j = sum_i Bu[i] * position[4 i + j]
        sum_ = np.einsum("nj,njk->nk", Bv, w)
        pos = np.hstack([sum_, np.ones((len(sum_), 1))])
        close(out["cg_FrontColor"], np.tile([0, 0.4, 0, 1], (len(pos), 1)), "COLOR")
    close(out["gl_Position"], mul(proj, pos), f"{example} patch points")
    drawn(ctx, st, mesh, U)


def _perspective(m, p):
    """The examples' applyPerspective(affineMatrix, float4(p, 1)) (Cg m[r][c])."""
    return np.stack([m[0, 0] * p[:, 0], m[1, 1] * p[:, 1], m[2, 2] * p[:, 2] + m[2, 3],
                     m[3, 2] * p[:, 2] + m[3, 3]], 1)


def _tri_mesh(n=2):
    pos = RNG.uniform(-0.8, 0.8, (3 * n, 3))
    nrm = RNG.normal(size=(3 * n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    col = RNG.random((3 * n, 4))
    return pos, nrm, col


def _eye(pos, nrm, mv):
    eye_pos = mul(mv, np.hstack([pos, np.ones((len(pos), 1))]))[:, :3]
    eye_nrm = _normalize(nrm @ mv[:3, :3].T)        # transformNormal: dot(norm, modelview[r].xyz)
    return eye_pos, eye_nrm


def _proj():
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1], proj[2, 2], proj[2, 3], proj[3, 2] = 1.2, 0.9, -0.5, -0.2, -1.0
    return proj


@pytest.mark.parametrize("target", TESS_TARGETS)
def test_pn_triangles(ctx, target):
    d = "tessellation/pn_triangles/"
    files = {k: d + f"pn_triangles_{s}.cg" for k, s in
             (("vertex", "vp"), ("tess_control", "tcp"), ("tess_eval", "tep"), ("fragment", "fp"))}
    st = _tess_stages(None, "main", "main", "main", "main", target, files)
    pos, nrm, col = _tri_mesh()
    mv = np.eye(4)
    mv[:3, 3] = [0, 0, -3]
    proj = _proj()
    U = {"uModelviewMatrix": mv.astype("f4"), "uModelviewProjectionMatrix": (proj @ mv).astype("f4"),
         "uWh": [64, 64], "uDoPntri": 1, "uDoLOD": 0, "uInnerLOD": 3.0, "uOuterLOD": [2, 3, 4],
         "uProjectionMatrix": proj.astype("f4"), "uDoPatchOutline": 0, "uLightPos": [0, 0, 5], "uScale": 1.0,
         "uDoSpecular": 0}
    mesh = harness.Mesh({"POSITION": pos.astype("f4"), "NORMAL": nrm.astype("f4"), "COLOR": col.astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    uvw = pipeline.tess_coords(ctx, st, mesh, U).astype(np.float64)
    # which patch each tessellated vertex came from: the tessellator emits patches in order
    per_patch = len(uvw) // 2
    eye_pos, eye_nrm = _eye(pos, nrm, mv)
    want_p, want_n, want_c = [], [], []
    for t in range(2):
        P, N, Col = eye_pos[3 * t:3 * t + 3], eye_nrm[3 * t:3 * t + 3], col[3 * t:3 * t + 3]
        ccw, cw, mid = [], [], []
        for i in range(3):
            a, b = (i + 1) % 3, (i + 2) % 3
            ccw.append((2 * P[i] + P[a] - np.dot(P[a] - P[i], N[i]) * N[i]) / 3)
            cw.append((2 * P[i] + P[b] - np.dot(P[b] - P[i], N[i]) * N[i]) / 3)
            vv = 2 * np.dot(P[a] - P[i], N[i] + N[a]) / np.dot(P[a] - P[i], P[a] - P[i])
            mid.append(_normalize(N[i] + N[a] - vv * (P[a] - P[i])))
        V = P.mean(0)
        b111 = sum(1.5 / 6 * (ccw[i] + cw[i]) - 0.5 / 3 * V for i in range(3))
        cps = [P[0], ccw[0], cw[1], P[1], cw[0], b111, ccw[1], ccw[2], cw[2], P[2]]
        q = uvw[t * per_patch:(t + 1) * per_patch]
        lerp3 = lambda a, b, c: q[:, :1] * a + q[:, 1:2] * b + q[:, 2:3] * c  # noqa: E731
        c = [lerp3(cps[0], cps[1], cps[4]), lerp3(cps[1], cps[2], cps[5]), lerp3(cps[2], cps[3], cps[6]),
             lerp3(cps[4], cps[5], cps[7]), lerp3(cps[5], cps[6], cps[8]), lerp3(cps[7], cps[8], cps[9])]
        c = [lerp3(c[0], c[1], c[3]), lerp3(c[1], c[2], c[4]), lerp3(c[3], c[4], c[5])]
        p = lerp3(c[0], c[1], c[2])
        u, v, w = q[:, :1], q[:, 1:2], q[:, 2:3]
        normal = (N[0] * u * u + N[1] * v * v + N[2] * w * w + mid[0] * u * v + mid[1] * v * w + mid[2] * u * w)
        want_p.append(_perspective(proj, p))
        want_n.append(_normalize(normal))
        want_c.append(u * Col[0] + v * Col[1] + w * Col[2])
    close(out["gl_Position"], np.vstack(want_p), "PN triangle points")
    close(out["cg_TexCoord1"], vec4(np.vstack(want_n)), "PN triangle normals")
    close(out["cg_FrontColor"], np.vstack(want_c), "colours")
    drawn(ctx, st, mesh, U)


@pytest.mark.parametrize("target", TESS_TARGETS)
def test_phong_tessellation(ctx, target):
    d = "tessellation/phong_tess/"
    files = {k: d + f"phong_tess_{s}.cg" for k, s in
             (("vertex", "vp"), ("tess_control", "tcp"), ("tess_eval", "tep"), ("fragment", "fp"))}
    st = _tess_stages(None, "main", "main", "main", "main", target, files)
    pos, nrm, col = _tri_mesh()
    mv = np.eye(4)
    mv[:3, 3] = [0, 0, -3]
    proj = _proj()
    alpha = 0.75
    U = {"uModelviewMatrix": mv.astype("f4"), "uModelviewProjectionMatrix": (proj @ mv).astype("f4"),
         "uWh": [64, 64], "uDoLOD": 0, "uInnerLOD": 4.0, "uOuterLOD": [3, 2, 4],
         "uProjectionMatrix": proj.astype("f4"), "uDoPatchOutline": 0, "uCurveParam": alpha,
         "uLightPos": [0, 0, 5], "uScale": 1.0, "uDoSpecular": 0}
    mesh = harness.Mesh({"POSITION": pos.astype("f4"), "NORMAL": nrm.astype("f4"), "COLOR": col.astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    uvw = pipeline.tess_coords(ctx, st, mesh, U).astype(np.float64)
    per_patch = len(uvw) // 2
    eye_pos, eye_nrm = _eye(pos, nrm, mv)
    want_p, want_m, want_n = [], [], []
    for t in range(2):
        P, N = eye_pos[3 * t:3 * t + 3], eye_nrm[3 * t:3 * t + 3]
        q = uvw[t * per_patch:(t + 1) * per_patch]
        plerp = q @ P
        proj_to = [plerp - ((plerp - P[i]) @ N[i])[:, None] * N[i] for i in range(3)]
        curve = q[:, :1] * proj_to[0] + q[:, 1:2] * proj_to[1] + q[:, 2:3] * proj_to[2]
        model = (1 - alpha) * plerp + alpha * curve
        want_m.append(model)
        want_n.append(q @ N)
        want_p.append(_perspective(proj, model))
    close(out["gl_Position"], np.vstack(want_p), "Phong tessellation points")
    close(out["cg_Attr1"], vec4(np.vstack(want_m)), "oModelPos : ATTR1")
    close(out["cg_Attr0"], vec4(np.vstack(want_n)), "oNorm : ATTR0")
    drawn(ctx, st, mesh, U)


def test_render_command_draws_a_pipeline(ctx, tmp_path):
    from click.testing import CliRunner
    from cg2glsl.cli import main
    from cg2glsl.render.imgdiff import load_image
    out = tmp_path / "p.png"
    r = CliRunner().invoke(main, ["render", str(EXAMPLES / "advanced/gs_shrinky/gs_shrinky.cg"),
                                  "--vertex-entry", "vertex_passthru", "--geometry-entry", "triangle_shrinky",
                                  "--entry", "fragment_passthru", "-u", "shrinkFactor=0.5", "--target", "450",
                                  "--size", "32x32", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "vertex + geometry + fragment" in r.output
    img = load_image(str(out))
    # the quad's two triangles, each shrunk halfway to its centroid: lit there, dark at the corners and
    # along the diagonal between them
    assert img[21, 21, :3].min() > 0.8 and img[10, 10, :3].min() > 0.8
    assert img[16, 16, :3].max() == 0 and img[0, 0, :3].max() == 0 and img[31, 31, :3].max() == 0


def test_cgc_glslg_output_cannot_run_here(ctx):
    exts = set(ctx.extensions)
    if "GL_EXT_geometry_shader4" in exts or "GL_ARB_geometry_shader4" in exts:
        pytest.fail("this GL offers GL_EXT_geometry_shader4: add the comparison with cgc's glslg output")
    pytest.skip("cgc's geometry output (-profile glslg) is GLSL 1.10 + GL_EXT_geometry_shader4, which this GL "
                f"({ctx.info.get('GL_RENDERER', '?')}) does not offer: only the NumPy comparison runs")
