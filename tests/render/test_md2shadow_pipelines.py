"""Proof by rendering, continued: the seven geometry programs of NVIDIA's gs_md2shadow.cgfx.

Each is drawn with the vertex and fragment programs its technique pairs it with (the effect file read
in place), every stage translated on its own; the geometry program's outputs are captured with
transform feedback and compared with a NumPy evaluation of the same Cg programs within 1e-4 relative.
The uniform the zpass technique computes in its compile call (`mul(modelViewProj,
float4(-lightPosition,-1))`) is computed here and set directly.
"""
from __future__ import annotations

import numpy as np
import pytest

from cg2glsl.render import harness, pipeline
from test_stage_pipelines import EXAMPLES, GEOMETRY_TARGETS, _normalize, close, drawn, extruded_volume, \
    geometry_stages, mul, shadow_faces as _faces, vec4

pytestmark = [pytest.mark.render,
              pytest.mark.skipif(not EXAMPLES.is_dir(), reason=f"NVIDIA examples not installed at {EXAMPLES}")]
FX = "advanced/gs_md2render/gs_md2shadow.cgfx"

# geometry entry -> (vertex entry, fragment entry), as the effect's techniques pair them
PROGRAMS = {
    "ShadowVolumeExtrude_geometry": ("MD2_ShadowVolumeExtrude_vertex", "InterpolateColor_fragment"),
    "ShadowVolumeExtrude_zpass_geometry": ("MD2_ShadowVolumeExtrude_vertex", "InterpolateColor_fragment"),
    "ShadowVolumeSilhouette_geometry": ("MD2_ShadowVolumeExtrude_vertex", "InterpolateColor_fragment"),
    "MD2_AddSingleLight_geometry": ("MD2_AddSingleLight_vertex", "DiffuseOnly_fragment"),
    "MD2_InterpolatedBasisAddSingleLight_geometry": ("MD2_AddSingleLight_vertex",
                                                     "InterpolatedBasisDiffuseOnly_fragment"),
    "MD2_VisualizeSignFlips_geometry": ("MD2_AddSingleLight_vertex", "passcolor"),
    "MD2_AddSingleLight_geometry_sans_normal": ("MD2_AddSingleLight_vertex_sans_normal", "DiffuseOnly_fragment"),
}


def _inputs(adjacency):
    rng = np.random.default_rng(34)
    n = 6 * 10 if adjacency else 3 * 8
    pa, pb = rng.uniform(-1, 1, (n, 3)), rng.uniform(-1, 1, (n, 3))
    na, nb = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    tc = rng.uniform(0, 200, (n, 2))
    mvp = np.diag([0.5, 0.6, 0.5, 1.0])
    mvp[0, 3], mvp[3, 2] = 0.1, 0.1
    U = {"keyFrameBlend": 0.4, "eyePosition": np.array([0.3, 0.2, 4.0]), "lightPosition": np.array([0.2, -0.1, 3.0]),
         "scaleFactor": np.array([1 / 256, 1 / 200]), "modelViewProj": mvp}
    U["negatedClipSpaceLightPosition"] = mvp @ np.append(-U["lightPosition"], -1.0)
    mesh = harness.Mesh({"POSITION": pa.astype("f4"), "NORMAL": na.astype("f4"), "TEXCOORD0": tc.astype("f4"),
                         "TEXCOORD1": pb.astype("f4"), "TEXCOORD2": nb.astype("f4")})
    return mesh, U, (pa, pb, na, nb, tc)


def _vertex(U, pa, pb, na, nb, tc):
    """MD2_KeyFrame_vertex: everything the vertex programs pass on."""
    b = U["keyFrameBlend"]
    p = pa + b * (pb - pa)
    ls = p - U["lightPosition"]
    return {"p": p, "clip": mul(U["modelViewProj"], np.hstack([p, np.ones((len(p), 1))])),
            "inf": mul(U["modelViewProj"], np.hstack([ls, np.zeros((len(p), 1))])), "ls": ls,
            "uv": tc * U["scaleFactor"], "nrm": _normalize(na + b * (nb - na)),
            "view": _normalize(U["eyePosition"] - p), "light": _normalize(U["lightPosition"] - p)}


def _extrude(v, U):
    want_p, want_c = [], []
    c1, c2 = np.array([0, 0.2, 0.2]), np.array([0, 0.2, 0.6])
    for t in range(len(v["p"]) // 6):
        s = slice(6 * t, 6 * t + 6)
        P = v["clip"][s]
        tri_p, tri_c = extruded_volume(P, v["inf"][s], _faces(v["ls"][s]), 2 * np.sin(P[0, :3] * 0.1) - 1, c1, c2)
        want_p += tri_p
        want_c += tri_c
    return {"gl_Position": want_p, "cg_FrontColor": vec4(np.array(want_c))}


def _zpass(v, U):
    want_p, want_c = [], []
    neg = U["negatedClipSpaceLightPosition"]
    edges = (((0, 2), np.eye(3)[0]), ((2, 4), np.eye(3)[1]), ((4, 0), np.eye(3)[2]))
    for t in range(len(v["p"]) // 6):
        s = slice(6 * t, 6 * t + 6)
        P, faces = v["clip"][s], _faces(v["ls"][s])
        for k, ((i, j), c) in enumerate(edges):
            if faces[3] < 0 and faces[k] >= 0:
                want_p += [P[i], neg, P[j]]
                want_c += [c, 0.5 * c, 0.8 * c]
    return {"gl_Position": want_p, "cg_FrontColor": vec4(np.array(want_c))}


def _silhouette(v, U):
    want_p, want_c = [], []
    edges = (((0, 2), (1, 1, 0)), ((2, 4), (0, 1, 1)), ((4, 0), (1, 0, 1)))
    for t in range(len(v["p"]) // 6):
        s = slice(6 * t, 6 * t + 6)
        P, faces = v["clip"][s], _faces(v["ls"][s])
        for k, ((i, j), c) in enumerate(edges):
            if faces[3] < 0 and faces[k] >= 0:
                want_p += [P[i], P[j]]
                want_c += [c, c]
    return {"gl_Position": want_p, "cg_FrontColor": vec4(np.array(want_c, np.float64))}


def _cd(v, t):
    P0, P1, P2 = v["p"][3 * t:3 * t + 3]
    (s0, t0), (s1, t1), (s2, t2) = v["uv"][3 * t:3 * t + 3]
    C = t0 * P1 - t0 * P2 - t1 * P0 + t1 * P2 - t2 * P1 + t2 * P0
    D = -s1 * P0 + s1 * P2 + s0 * P1 - s0 * P2 - s2 * P1 + s2 * P0
    return C, D


def _area(uv):
    a, b = uv[1] - uv[0], uv[2] - uv[0]
    return a[0] * b[1] - a[1] * b[0]


def _single_light(v, U, sans_normal=False):
    want_l, want_v = [], []
    for t in range(len(v["p"]) // 3):
        C, D = _cd(v, t)
        Cn, Dn = _normalize(C), _normalize(D)
        flat = np.cross(Dn, Cn) * (-1 if _area(v["uv"][3 * t:3 * t + 3]) < 0 else 1)
        for i in range(3 * t, 3 * t + 3):
            n = flat if sans_normal else v["nrm"][i]
            basis = np.array([np.cross(Dn, n), np.cross(Cn, n), n])     # rows: tangent, binormal, normal
            want_l.append(basis @ v["light"][i])
            want_v.append(basis @ v["view"][i])
    return {"gl_Position": v["clip"], "cg_TexCoord0": vec4(v["uv"]), "cg_TexCoord1": vec4(np.array(want_l)),
            "cg_TexCoord2": vec4(np.array(want_v))}


def _interpolated_basis(v, U):
    C, D = zip(*(_cd(v, t) for t in range(len(v["p"]) // 3)))
    return {"gl_Position": v["clip"], "cg_TexCoord0": vec4(v["uv"]), "cg_TexCoord1": vec4(v["light"]),
            "cg_TexCoord2": vec4(v["view"]), "cg_TexCoord3": vec4(np.repeat(C, 3, 0)),
            "cg_TexCoord4": vec4(np.repeat(D, 3, 0)), "cg_TexCoord5": vec4(v["nrm"])}


def _sign_flips(v, U):
    area = np.array([_area(v["uv"][3 * t:3 * t + 3]) for t in range(len(v["p"]) // 3)])
    rgb = np.stack([area < 0, area >= 0, np.zeros_like(area)], 1).astype(np.float64)
    return {"gl_Position": v["clip"], "cg_FrontColor": vec4(np.repeat(rgb, 3, 0))}


MODELS = {"ShadowVolumeExtrude_geometry": _extrude, "ShadowVolumeExtrude_zpass_geometry": _zpass,
          "ShadowVolumeSilhouette_geometry": _silhouette, "MD2_AddSingleLight_geometry": _single_light,
          "MD2_InterpolatedBasisAddSingleLight_geometry": _interpolated_basis,
          "MD2_VisualizeSignFlips_geometry": _sign_flips,
          "MD2_AddSingleLight_geometry_sans_normal": lambda v, U: _single_light(v, U, sans_normal=True)}


@pytest.mark.parametrize("target", GEOMETRY_TARGETS)
@pytest.mark.parametrize("gs", list(PROGRAMS))
def test_md2shadow_geometry(ctx, gs, target):
    vs, fs = PROGRAMS[gs]
    st = geometry_stages(FX, vs, gs, fs, target)
    mesh, U, raw = _inputs(adjacency=gs.startswith("ShadowVolume"))
    U32 = {k: np.asarray(x, "f4") if np.ndim(x) else x for k, x in U.items()}
    out = pipeline.capture_pipeline(ctx, st, mesh, U32, allow_missing=True)
    v = _vertex(U, *raw)
    want = MODELS[gs](v, U)
    assert len(want["gl_Position"]), "the inputs should make the program emit something"
    if gs.startswith("ShadowVolume"):     # both near and far caps, i.e. both branches of facesLight
        w = np.array([_faces(v["ls"][6 * t:6 * t + 6])[3] for t in range(len(v["p"]) // 6)])
        assert (w < 0).any() and (w >= 0).any(), "the inputs should have triangles facing and not facing the light"
    else:                                 # mirrored and unmirrored texture space (the area < 0 branches)
        area = np.array([_area(v["uv"][3 * t:3 * t + 3]) for t in range(len(v["p"]) // 3)])
        assert (area < 0).any() and (area >= 0).any(), "the inputs should have mirrored and unmirrored triangles"
    for name, values in want.items():
        close(out[name], np.asarray(values), f"{gs} {name}")
    maps = {"normalMap": harness.Texture(np.tile([0.5, 0.5, 1.0, 1.0], (8, 8, 1)).astype("f4"))}
    drawn(ctx, st, mesh, {**U32, "normalizeInterpolatedLightVec": 1, "lightColor": [1, 1, 1]}, maps)
