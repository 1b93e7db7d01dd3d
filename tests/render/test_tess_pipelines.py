"""Proof by rendering, continued: NVIDIA's quad_tri_bezier, terrain_tess and cgfx_tessellation examples.

As in test_stage_pipelines.py: the whole pipeline is drawn on llvmpipe, the
evaluation program's outputs are captured with transform feedback, and NumPy
evaluates the same Cg programs at the gl_TessCoord the tessellator produced
(pipeline.tess_coords), within 1e-4 relative. The level-of-detail paths of
the control programs (doLod / uDoLod) are checked through what they decide:
the number of segments the tessellator made on each outer edge, against the
levels NumPy computes from the same screen positions.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from cg2glsl.render import harness, pipeline

from test_stage_pipelines import EXAMPLES, TESS_TARGETS, _normalize, _tess_stages, close, drawn, mul, vec4

pytestmark = [pytest.mark.render,
              pytest.mark.skipif(not EXAMPLES.is_dir(), reason=f"NVIDIA examples not installed at {EXAMPLES}")]

BEZIER = "tessellation/quad_tri_bezier/quad_tri_bezier.cg"
TERRAIN = "tessellation/terrain_tess/terrain_tess.cgfx"


def _apply_perspective(m, p):
    """quad_tri_bezier's applyPerspective(affine_matrix, float4(p, 1)) (Cg m[r][c])."""
    return np.stack([m[0, 0] * p[:, 0], m[1, 1] * p[:, 1], m[2, 2] * p[:, 2] + m[2, 3],
                     m[3, 2] * p[:, 2] + m[3, 3]], 1)


def _proj():
    proj = np.zeros((4, 4))
    proj[0, 0], proj[1, 1], proj[2, 2], proj[2, 3], proj[3, 2] = 1.1, 0.9, -0.5, -0.2, -1.0
    return proj


def _lerp(a, b, t):
    return a + t * (b - a)


def _curve4(t, p1, p2, p3, p4):
    """ComputeBezierPointFromCurve4 / ...TangentFromCurve4: De Casteljau, (point, c[1] - c[0])."""
    c0, c1, c2 = _lerp(p1, p2, t), _lerp(p2, p3, t), _lerp(p3, p4, t)
    c0, c1 = _lerp(c0, c1, t), _lerp(c1, c2, t)
    return _lerp(c0, c1, t), c1 - c0


def _bezier_quad(uv, P):
    """GetQuadCoordDeCasteljau(uv, positions) -> (pos, normal), for N coordinates and one patch P (16, 3)."""
    u, v = uv[:, :1], uv[:, 1:2]
    rows = [_curve4(u, *P[4 * j:4 * j + 4])[0] for j in range(4)]
    du = _curve4(v, *rows)[1]                      # no overlapping control points in these patches
    cols = [_curve4(v, P[i], P[4 + i], P[8 + i], P[12 + i])[0] for i in range(4)]
    pos, dv = _curve4(u, *cols)
    return pos, _normalize(np.cross(du, dv))


def _bezier_tri(uvw, P):
    """GetTriangularCoordDeCasteljau(stu, pos) -> (point, normal), one patch P (10, 3)."""
    tri = lambda a, b, c: uvw[:, :1] * a + uvw[:, 1:2] * b + uvw[:, 2:3] * c  # noqa: E731
    c = [tri(P[0], P[1], P[4]), tri(P[1], P[2], P[5]), tri(P[2], P[3], P[6]),
         tri(P[4], P[5], P[7]), tri(P[5], P[6], P[8]), tri(P[7], P[8], P[9])]
    c = [tri(c[0], c[1], c[3]), tri(c[1], c[2], c[4]), tri(c[3], c[4], c[5])]
    return tri(c[0], c[1], c[2]), _normalize(np.cross(c[2] - c[0], c[1] - c[0]))


def _bezier_stages(kind, target):
    tc, te = ("mainQuadTC", "mainQuadTE") if kind == "quad" else ("mainTriTC", "mainTriTE")
    return _tess_stages(BEZIER, "mainV", tc, te, "mainF", target)


def _quad_patch(rng, offset):
    g = np.linspace(-0.6, 0.6, 4)
    cp = np.array([[x, y, 0.4 * np.cos(2 * x - y)] for y in g for x in g]) + offset
    return cp + rng.uniform(-0.05, 0.05, cp.shape)


def _tri_patch(rng, offset):
    rows = [[(c - (3 - r) / 2) * 0.4, r * 0.35 - 0.5] for r in range(4) for c in range(4 - r)]
    cp = np.array([[x, y, 0.3 * np.sin(3 * x + y)] for x, y in rows]) + offset
    return cp + rng.uniform(-0.05, 0.05, cp.shape)


def _bezier_uniforms(mv, proj, **kw):
    return {"ModelviewMatrix": mv.astype("f4"), "ModelviewProjectionMatrix": (proj @ mv).astype("f4"),
            "ProjectionMatrix": proj.astype("f4"), "wh": [4.0, 4.0], "doLod": 0, "uDoBezier": 1,
            "uDisplayPatches": 0, "uLightPos": [0, 0, 5], "uScale": 1.0, **kw}


@pytest.mark.parametrize("target", TESS_TARGETS)
@pytest.mark.parametrize("kind", ["quad", "tri"])
def test_bezier_patches(ctx, kind, target):
    """Two cubic Bezier patches (16-point quads, 10-point triangles) at the application's levels."""
    st = _bezier_stages(kind, target)
    rng = np.random.default_rng(21)               # each test its own numbers, whichever tests run
    cps = [(_quad_patch if kind == "quad" else _tri_patch)(rng, np.array(o)) for o in ([-0.3, 0, 0], [0.4, 0.1, 0.2])]
    cp = np.vstack(cps)
    n = len(cp)
    outer, inner = ([3, 4, 5, 2.5], [3.5, 4]) if kind == "quad" else ([3, 4.5, 2, 0], [3.5, 0])
    col = rng.random((n, 4))
    mesh = harness.Mesh({"POSITION": cp.astype("f4"), "TEXCOORD0": np.tile(outer, (n, 1)).astype("f4"),
                         "TEXCOORD1": np.tile(inner, (n, 1)).astype("f4"), "COLOR": col.astype("f4")})
    mv = np.eye(4)
    mv[:3, 3] = [0.05, -0.1, -3]
    proj = _proj()
    U = _bezier_uniforms(mv, proj)
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    coords = pipeline.tess_coords(ctx, st, mesh, U).astype(np.float64)
    assert len(coords) == len(out["gl_Position"]) > 3 * 20
    per_patch = len(coords) // 2                   # same levels for both patches: the same count each
    eye = mul(mv, np.hstack([cp, np.ones((n, 1))]))[:, :3]       # mainV: mul(ModelviewMatrix, float4(p, 1))
    want = {"pos": [], "nrm": [], "col": [], "model": []}
    for t, P in enumerate(np.split(eye, 2)):
        q = coords[t * per_patch:(t + 1) * per_patch]
        C = col[t * len(P):(t + 1) * len(P)]
        if kind == "quad":
            pos, nrm = _bezier_quad(q[:, :2], P)
            u, v = q[:, :1], q[:, 1:2]
            c = _lerp(_lerp(C[0], C[3], u), _lerp(C[12], C[15], u), v)   # bilerp(inColor[0], [3], [12], [15])
        else:
            pos, nrm = _bezier_tri(q, P)
            c = q[:, :1] * C[0] + q[:, 1:2] * C[1] + q[:, 2:3] * C[2]
        want["pos"].append(_apply_perspective(proj, pos))
        want["nrm"].append(nrm)
        want["col"].append(c)
        want["model"].append(pos)
    close(out["gl_Position"], np.vstack(want["pos"]), f"{kind} Bezier patch points")
    close(out["cg_Attr1"], vec4(np.vstack(want["nrm"])), "eyeNormal : ATTR1")
    close(out["cg_Attr2"], vec4(np.vstack(want["model"])), "oModelPosition : ATTR2")
    close(out["cg_FrontColor"], np.vstack(want["col"]), "COLOR")
    drawn(ctx, st, mesh, U)


def _segments(coords, edges):
    """How many segments the tessellator made on each outer edge: edges = [(component, value)], the
    edge being the coordinates whose `component` equals `value`; the segments are the distinct
    points on it less one."""
    out = []
    for comp, value in edges:
        on = coords[coords[:, comp] == value]
        out.append(len({tuple(np.round(p, 6)) for p in on}) - 1)
    return out


def _spaced(level, spacing):
    """The segments an outer edge of this level gets (GL 4.0 11.2.2, fractional spacing)."""
    if spacing == "fractional_even":
        return int(2 * np.ceil(max(level, 2.0) / 2))
    return int(2 * np.ceil((max(level, 1.0) - 1) / 2) + 1)


def _clear_of_steps(levels, spacing):
    """No level within 0.02 of where its segment count steps (float rounding could go either way)."""
    lo, step0 = (2.0, 0.0) if spacing == "fractional_even" else (1.0, 1.0)
    for lv in levels:
        if lv > lo:
            f = (lv - step0) / 2 - np.floor((lv - step0) / 2)
            assert 0.01 < f < 0.99, f"level {lv} is too close to a step: move the patch"


QUAD_EDGES = [(0, 0.0), (1, 0.0), (0, 1.0), (1, 1.0)]   # gl_TessLevelOuter[0..3]: u = 0, v = 0, u = 1, v = 1
TRI_EDGES = [(0, 0.0), (1, 0.0), (2, 0.0)]              # [0..2]: u = 0, v = 0, w = 0


def _arc_length(a, b, c, d):
    """approxCubicArcLength"""
    dist = lambda x, y: np.linalg.norm(x - y)  # noqa: E731
    return max(1.0, 0.5 * (dist(a, b) + dist(b, c) + dist(c, d)) + 0.5 * dist(d, a))


@pytest.mark.parametrize("kind", ["quad", "tri"])
def test_bezier_level_of_detail(ctx, kind):
    """doLod = 1: the control program sets each edge's level from the window-space length of its control
    polygon; uDisplayPatches = 1 paints the patch outline green."""
    target = "450"
    st = _bezier_stages(kind, target)
    rng = np.random.default_rng(22)
    cp = (_quad_patch if kind == "quad" else _tri_patch)(rng, np.zeros(3))
    n = len(cp)
    mv = np.eye(4)
    mv[:3, 3] = [0, 0, -3]
    proj = _proj()
    U = _bezier_uniforms(mv, proj, doLod=1, uDisplayPatches=1, wh=[7.0, 5.0] if kind == "quad" else [11.0, 6.0])
    mesh = harness.Mesh({"POSITION": cp.astype("f4"), "TEXCOORD0": np.full((n, 4), 1.0, "f4"),
                         "TEXCOORD1": np.full((n, 2), 1.0, "f4"), "COLOR": rng.random((n, 4)).astype("f4")})
    coords = pipeline.tess_coords(ctx, st, mesh, U).astype(np.float64)
    ndc = mul(proj @ mv, np.hstack([cp, np.ones((n, 1))]))
    s = np.array(U["wh"]) * ndc[:, :2] / ndc[:, 3:]          # scaled_window_space_pos
    if kind == "quad":
        levels = [_arc_length(*s[[12, 8, 4, 0]]), _arc_length(*s[[0, 1, 2, 3]]),
                  _arc_length(*s[[3, 7, 11, 15]]), _arc_length(*s[[15, 14, 13, 12]])]
        edges = QUAD_EDGES
    else:
        levels = [_arc_length(*s[[3, 6, 8, 9]]), _arc_length(*s[[9, 7, 4, 0]]), _arc_length(*s[[0, 1, 2, 3]])]
        edges = TRI_EDGES
    _clear_of_steps(levels, "fractional_even")
    want = [_spaced(lv, "fractional_even") for lv in levels]
    assert max(want) > 2, levels
    assert _segments(coords, edges) == want, f"levels {levels}"
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    edge = np.any(np.isin(coords[:, :2], (0.0, 1.0)) if kind == "quad" else coords == 0.0, axis=1)
    assert edge.any() and not edge.all()
    inside = (_lerp(_lerp(mesh.attributes["COLOR"][0], mesh.attributes["COLOR"][3], coords[:, :1]),
                    _lerp(mesh.attributes["COLOR"][12], mesh.attributes["COLOR"][15], coords[:, :1]),
                    coords[:, 1:2]) if kind == "quad" else np.tile([0.4, 0.6, 0.8, 1.0], (len(coords), 1)))
    close(out["cg_FrontColor"], np.where(edge[:, None], [0.0, 1.0, 0.0, 1.0], inside),
          "patch outline colours")


# ---------------------------------------------------------------- terrain_tess

def _terrain_stages(technique, target):
    tc, te, fr = {"texcoord": ("TexcoordTC", "TexcoordTE", "TexcoordFragmentHeightColor"),
                  "bspline": ("BsplineTC", "BsplineTE", "BsplineFragmentHeightColor")}[technique]
    return _tess_stages(TERRAIN, "vertexTransform", tc, te, fr, target)


TEX = 16


def _height_map(rng, linear):
    """A TEX x TEX float displacement map: channel x the height (linear in (s, t) where the map is bilinearly
    filtered between texel centres, so the filtered value is exact), y and z the fragment program's slopes."""
    s = (np.arange(TEX) + 0.5) / TEX
    S, T = np.meshgrid(s, s)                       # row = t, column = s
    h = 0.1 + 0.3 * S + 0.2 * T if linear else rng.uniform(0.05, 0.6, (TEX, TEX))
    data = np.dstack([h, rng.uniform(-0.2, 0.2, (TEX, TEX, 2)), np.ones((TEX, TEX))]).astype("f4")
    return data, (lambda st: 0.1 + 0.3 * st[:, 0] + 0.2 * st[:, 1]) if linear else None


def _terrain_uniforms(mv, proj, **kw):
    return {"uModelView": mv.astype("f4"), "uProjection": proj.astype("f4"), "uEdgeTess": [3, 4.5, 2, 5],
            "uInnerTess": [3.5, 2.5], "uWh": [4.0, 4.0], "uDoLod": 0, "modelview": mv.astype("f4"),
            "groundWH": [2.0, 2.0], **kw}


def _terrain_view():
    mv = np.eye(4)
    mv[:3, :3] = [[1, 0, 0], [0, 0.8, -0.6], [0, 0.6, 0.8]]    # tilted ground plane
    mv[:3, 3] = [0.05, -0.1, -3]
    return mv, _proj()


def _vertex_transform(pos, mv, proj):
    """vertexTransform: (oPosition, oModelPos, oNormal)"""
    model = mul(mv, np.hstack([pos, np.ones((len(pos), 1))]))[:, :3]
    normal = (mv @ [0, 0, 1, 0])[:3]
    return mul(proj, np.hstack([model, np.ones((len(model), 1))])), model, normal


def _bilerp(uv, p1, p2, p3, p4):
    u, v = uv[:, :1], uv[:, 1:2]
    return (1 - v) * ((1 - u) * p1 + u * p2) + v * ((1 - u) * p3 + u * p4)


def _quads(n, size=0.5):
    """n flat quad patches in the ground plane, corners in bilerp's order (0,0) (1,0) (0,1) (1,1), with
    texture coordinates inside the map's texel centres."""
    pos, tc = [], []
    for k in range(n):
        x0, y0 = -0.7 + 0.8 * k, -0.3 + 0.1 * k
        for dy in (0, 1):
            for dx in (0, 1):
                pos.append([x0 + size * dx, y0 + size * dy, 0.0])
                tc.append([0.15 + 0.3 * k + 0.3 * dx, 0.2 + 0.55 * dy])
    return np.array(pos), np.array(tc)


def _run_terrain(ctx, st, pos, tc, col, tex):
    """Two terrain patches through the whole pipeline, captured: the outputs, each point's tessellation
    coordinate, the points a patch, and what the reference needs (vertexTransform's model positions and
    normal, the projection; the mesh and uniforms for the drawing check)."""
    mv, proj = _terrain_view()
    U = _terrain_uniforms(mv, proj)
    mesh = harness.Mesh({"POSITION": pos.astype("f4"), "COLOR": col.astype("f4"), "TEXCOORD0": tc.astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U, textures=tex)
    coords = pipeline.tess_coords(ctx, st, mesh, U, textures=tex).astype(np.float64)
    assert len(coords) == len(out["gl_Position"]) > 3 * 20
    _, model, normal = _vertex_transform(pos, mv, proj)
    return SimpleNamespace(out=out, coords=coords, per_patch=len(coords) // 2, model=model, normal=normal,
                           proj=proj, mesh=mesh, U=U)


@pytest.mark.parametrize("target", TESS_TARGETS)
def test_terrain_displacement(ctx, target):
    """AdaptiveTexcoord: flat quads, tessellated, each point displaced along the normal by the map's height
    at its interpolated texture coordinate (sampled in the evaluation program)."""
    st = _terrain_stages("texcoord", target)
    rng = np.random.default_rng(23)
    pos, tc = _quads(2)
    col = rng.random((len(pos), 4))
    data, height = _height_map(rng, linear=True)
    tex = {"uDispTexture": harness.Texture(data), "displacementTexture": harness.Texture(data)}
    run = _run_terrain(ctx, st, pos, tc, col, tex)
    out, coords, per_patch, model, normal, proj = run.out, run.coords, run.per_patch, run.model, run.normal, run.proj
    want = {k: [] for k in ("pos", "col", "tc", "h")}
    for t in range(2):
        uv = coords[t * per_patch:(t + 1) * per_patch, :2]
        c4 = slice(4 * t, 4 * t + 4)
        st_ = _bilerp(uv, *tc[c4])
        h = height(st_)[:, None]
        p = _bilerp(uv, *model[c4]) + h * normal
        want["pos"].append(mul(proj, np.hstack([p, np.ones((len(p), 1))])))
        want["col"].append(_bilerp(uv, *col[c4]))
        want["tc"].append(st_)
        want["h"].append(h)
    close(out["gl_Position"], np.vstack(want["pos"]), "displaced terrain points")
    close(out["cg_FrontColor"], np.vstack(want["col"]), "COLOR")
    close(out["cg_TexCoord0"], vec4(np.vstack(want["tc"])), "oTexCoord : TEXCOORD0")
    close(out["cg_TexCoord1"], vec4(np.tile(normal, (len(coords), 1))), "oNormal : TEXCOORD1")
    close(out["cg_TexCoord2"], vec4(np.vstack(want["h"])), "oHeight : TEXCOORD2")
    drawn(ctx, st, run.mesh, run.U, tex)


def _bspline(t, p0, p1, p2, p3):
    """A uniform cubic B-spline segment (what ComputeBsplineFromCurve's de Boor steps add up to)."""
    return ((1 - t) ** 3 * p0 + (3 * t ** 3 - 6 * t ** 2 + 4) * p1 + (-3 * t ** 3 + 3 * t ** 2 + 3 * t + 1) * p2
            + t ** 3 * p3) / 6


def _bspline_tangent(t, p0, p1, p2, p3):
    """ComputeBsplineTangentFromCurve, its own weights."""
    c0, c1, c2 = p1 - p0, p2 - p1, p3 - p2
    c0, c1 = (0.25 - t / 4) * c0 + (0.25 + t / 4) * c1, (0.5 - t / 4) * c1 + t / 4 * c2
    return (0.2 - t / 5) * c0 + t / 5 * c1


@pytest.mark.parametrize("target", TESS_TARGETS)
def test_terrain_bspline(ctx, target):
    """AdaptiveBspline: 4 x 4 height samples (read by the control program at texel centres) make one
    bicubic B-spline patch each; the evaluation program gives its points, normals and heights."""
    st = _terrain_stages("bspline", target)
    rng = np.random.default_rng(24)
    data, _ = _height_map(rng, linear=False)
    tex = {"uDispTexture": harness.Texture(data)}
    pos, tc = [], []
    for k in range(2):
        for j in range(4):
            for i in range(4):
                pos.append([-0.8 + 0.2 * i + 0.9 * k, -0.4 + 0.25 * j, 0.0])
                tc.append([(1 + i + 5 * k + 0.5) / TEX, (2 + j + 0.5) / TEX])    # texel centres
    pos, tc = np.array(pos), np.array(tc)
    col = rng.random((len(pos), 4))
    run = _run_terrain(ctx, st, pos, tc, col, tex)
    out, coords, per_patch, model, normal, proj = run.out, run.coords, run.per_patch, run.model, run.normal, run.proj
    texel = np.floor(tc * TEX).astype(int)
    height = data[texel[:, 1], texel[:, 0], 0].astype(np.float64)
    P = model + height[:, None] * normal            # BsplineTC: inModelPos + oheight * iNormals
    want = {k: [] for k in ("pos", "col", "n", "h")}
    for t in range(2):
        uv = coords[t * per_patch:(t + 1) * per_patch, :2]
        u, v = uv[:, :1], uv[:, 1:2]
        Q, H, C = P[16 * t:16 * t + 16], height[16 * t:16 * t + 16], col[16 * t:16 * t + 16]
        cols = [_bspline(v, Q[i], Q[i + 4], Q[i + 8], Q[i + 12]) for i in range(4)]
        p = _bspline(u, *cols)
        rows = [_bspline(u, *Q[4 * i:4 * i + 4]) for i in range(4)]
        tU, tV = _bspline_tangent(v, *rows), _bspline_tangent(u, *cols)
        want["pos"].append(mul(proj, np.hstack([p, np.ones((len(p), 1))])))
        want["col"].append(_bilerp(uv, *C[:4]))
        want["n"].append(_normalize(np.cross(tV, tU)))
        want["h"].append(_bilerp(uv, H[5], H[6], H[9], H[10])[:, None] if np.ndim(H[5]) else
                         ((1 - v) * ((1 - u) * H[5] + u * H[6]) + v * ((1 - u) * H[9] + u * H[10])))
    close(out["gl_Position"], np.vstack(want["pos"]), "B-spline terrain points")
    close(out["cg_FrontColor"], np.vstack(want["col"]), "COLOR")
    close(out["cg_Attr0"], vec4(np.vstack(want["n"])), "oNormal : ATTR0")
    close(out["cg_TexCoord0"], vec4(np.vstack(want["h"])), "oHeight : TEXCOORD0")
    drawn(ctx, st, run.mesh, run.U, tex)


@pytest.mark.parametrize("technique", ["texcoord", "bspline"])
def test_terrain_level_of_detail(ctx, technique):
    """uDoLod: each edge's level is the window-space length between two corners of the patch
    (fractional odd spacing)."""
    st = _terrain_stages(technique, "450")
    rng = np.random.default_rng(25)
    data, _ = _height_map(rng, linear=technique == "texcoord")
    tex = {"uDispTexture": harness.Texture(data)}
    if technique == "texcoord":
        pos, tc = _quads(1, size=0.9)
    else:
        pos = np.array([[-0.6 + 0.4 * i, -0.5 + 0.35 * j, 0.0] for j in range(4) for i in range(4)])
        tc = np.array([[(2 + i + 0.5) / TEX, (3 + j + 0.5) / TEX] for j in range(4) for i in range(4)])
    mv, proj = _terrain_view()
    U = _terrain_uniforms(mv, proj, uDoLod=1, uWh=[9.3, 7.9] if technique == "texcoord" else [25.1, 21.3])
    mesh = harness.Mesh({"POSITION": pos.astype("f4"), "COLOR": rng.random((len(pos), 4)).astype("f4"),
                         "TEXCOORD0": tc.astype("f4")})
    coords = pipeline.tess_coords(ctx, st, mesh, U, textures=tex).astype(np.float64)
    screen, _, _ = _vertex_transform(pos, mv, proj)
    s = np.array(U["uWh"]) * screen[:, :2] / screen[:, 3:]
    levels = [np.linalg.norm(s[a] - s[b]) for a, b in ((1, 3), (3, 2), (2, 0), (0, 1))]
    _clear_of_steps(levels, "fractional_odd")
    want = [_spaced(lv, "fractional_odd") for lv in levels]
    assert max(want) > 1, levels
    assert _segments(coords, QUAD_EDGES) == want, f"levels {levels}"


# ---------------------------------------------------------------- cgfx_tessellation

CGFX_TESS = "tessellation/cgfx_tessellation/cgfx_tessellation.cgfx"
# the effect's tessellation passes have no vertex program (fixed function passes the patch through):
# this Cg pass-through stands in for it
PASS_THROUGH = """void vp(float4 p : POSITION, float2 t : TEXCOORD0, out float4 op : POSITION, out float2 ot : TEXCOORD0)
{ op = p; ot = t; }
"""


def _bernstein(t):
    return np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t * t * (1 - t), t ** 3])


def _bernstein_d(t):
    return np.hstack([-3 * (1 - t) ** 2, -6 * t * (1 - t) + 3 * (1 - t) ** 2, -3 * t * t + 6 * t * (1 - t), 3 * t * t])


@pytest.mark.parametrize("target", TESS_TARGETS)
def test_cgfx_bezier_patch(ctx, target):
    """cgfx_tessellation's main/main: a bicubic Bezier patch with its partial derivatives and normal.
    Drawn with fragmentNormal: fragmentLighting (the Lighting technique) reads TEXCOORD0, which its
    evaluation program never writes, and GLSL does not link an input without an output."""
    from test_stage_pipelines import stage
    from cg2glsl.compiler import Source
    vs = Source(PASS_THROUGH, "pass_through.cg").translate("vp", stage="vertex", target=target)
    assert vs.ok
    st = {"vertex": harness.Program(vs.glsl, vs.reflection),
          "tess_control": stage(CGFX_TESS, "main", "tess_control", target),
          "tess_eval": stage(CGFX_TESS, "main", "tess_eval", target),
          "fragment": stage(CGFX_TESS, "fragmentNormal", "fragment", target)}
    rng = np.random.default_rng(26)
    g = np.linspace(-0.7, 0.7, 4)
    cps = [np.array([[x + 0.9 * k - 0.45, y, 0.3 * np.sin(2 * x + y + k)] for y in g for x in g]) * 0.6
           + rng.uniform(-0.03, 0.03, (16, 3)) for k in range(2)]
    cp = np.vstack(cps)
    mv = np.eye(4)
    mv[:3, 3] = [0.05, -0.1, -2.5]
    proj = _proj()
    U = {"innerTess": [3.5, 4], "outerTess": [3, 4, 2, 5], "modelView": mv.astype("f4"),
         "projection": proj.astype("f4")}
    mesh = harness.Mesh({"POSITION": np.hstack([cp, np.ones((32, 1))]).astype("f4"),
                         "TEXCOORD0": rng.random((32, 2)).astype("f4")})
    out = pipeline.capture_pipeline(ctx, st, mesh, U)
    coords = pipeline.tess_coords(ctx, st, mesh, U).astype(np.float64)
    assert len(coords) == len(out["gl_Position"]) > 3 * 20
    per_patch = len(coords) // 2
    eye = mul(mv, np.hstack([cp, np.ones((32, 1))]))[:, :3]      # the control program's mul(modelView, p)
    want = {k: [] for k in ("pos", "gu", "gv", "n", "uv")}
    for t in range(2):
        q = coords[t * per_patch:(t + 1) * per_patch, :2]
        P = eye[16 * t:16 * t + 16].reshape(4, 4, 3)              # P[k, j] = position[4 k + j]
        Bu, Bv, dBu, dBv = _bernstein(q[:, :1]), _bernstein(q[:, 1:]), _bernstein_d(q[:, :1]), _bernstein_d(q[:, 1:])
        pos = np.einsum("nj,nk,kjc->nc", Bv, Bu, P)              # sum_j Bv[j] w_j, w_j = sum_k Bu[k] P[k, j]
        gu = np.einsum("nj,nk,kjc->nc", Bv, dBu, P)
        gv = np.einsum("nk,nj,kjc->nc", Bu, dBv, P)              # sum_k Bu[k] vw_k, vw_k = sum_j dBv[j] P[k, j]
        want["pos"].append(mul(proj, np.hstack([pos, np.ones((len(pos), 1))])))
        want["gu"].append(gu)
        want["gv"].append(gv)
        want["n"].append(np.cross(gv, gu))
        want["uv"].append(q)
    close(out["gl_Position"], np.vstack(want["pos"]), "Bezier patch points")
    close(out["cg_TexCoord3"], vec4(np.vstack(want["gu"])), "oGradU : TEXCOORD3")
    close(out["cg_TexCoord4"], vec4(np.vstack(want["gv"])), "oGradV : TEXCOORD4")
    close(out["cg_TexCoord1"], vec4(np.vstack(want["n"])), "oNormal : TEXCOORD1")
    close(out["cg_TexCoord2"], vec4(np.vstack(want["uv"])), "oUV : TEXCOORD2")
    close(out["cg_TexCoord5"], np.tile([1, 1, 0, 0], (len(coords), 1)), "oTexCoord : TEXCOORD5")
    drawn(ctx, st, mesh, U)
