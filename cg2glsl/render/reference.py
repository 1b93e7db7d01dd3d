"""NumPy reference renderer of the GrateShader demo.

The scene of `cg2glsl.demo.scene` rendered with the paper's equations
("Shading Shades", F. Jargstorff 2004), vectorised over pixels:

Rasterisation
    For every pixel center (GL window coordinates x + 0.5, y + 0.5) the eye
    ray is unprojected with the inverse of ``modelViewProj`` and intersected
    with the plane of the quad.  A pixel is covered iff that point lies in
    the quad (all quad vertices are in front of the camera, so this is the
    projected quad's coverage; ties on the silhouette are not resolved by
    GL's top-left rule -- silhouette pixels are excluded by `exclusion_mask`).
    Since uv and the eye vector are affine functions of the object-space
    position, their perspective-correct interpolation at the pixel center
    is exactly their value at that point, which is what is used.  Pixels
    outside the quad get the same projective extrapolation (needed for the
    2x2-quad derivatives, as GL's helper pixels do).

Per fragment
    The same math as the Cg programs in ``original_cg/`` (float64 here,
    float32 on the GPU -- decisions can only differ where the decision
    quantity is within rounding of its threshold; `exclusion_mask` drops
    pixels whose *margin* is below ``tau`` bar units).

Derivatives (antialiased)
    ``ddx``/``ddy`` as GL computes them on 2x2 pixel quads (quads aligned to
    even GL window coordinates, counted from the bottom-left):
    ``derivatives="fine"``: ddx = u(x|1, y) - u(x&~1, y) (same row),
    ddy = u(x, y|1) - u(x, y&~1) (same column);  ``"coarse"``: one ddx (from
    the quad's bottom row) and one ddy (from its left column) per quad.

Blending against the variant's clear color as its blend state says.

Images are float32 H x W x 4, row 0 = top (GL read-back flipped vertically).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cg2glsl.demo import scene as S

NONE, TOP, RIGHT, LEFT, START, END = 0, 1, 2, 3, 4, 5

# Face normals in frame coordinates, indexed by hit code.
NORMALS = np.array([
    [0, 0, 1],   # NONE (unused)
    [0, 0, 1],   # TOP      n
    [1, 0, 0],   # RIGHT    u   (right side of the slat to the left)
    [-1, 0, 0],  # LEFT    -u   (left side of the slat to the right)
    [0, -1, 0],  # START   -v   (end face at v = barExtent.x)
    [0, 1, 0],   # END      v   (end face at v = barExtent.y)
], dtype=np.float64)

DEFAULT_TAU = 1e-3  # decision margin (bar units) below which a pixel is "ambiguous"


@dataclasses.dataclass
class Fragments:
    """Per-pixel interpolants, GL window orientation (row 0 = bottom)."""
    covered: np.ndarray     # bool (H, W)
    point: np.ndarray       # (H, W, 3) object-space point on the quad plane
    uv: np.ndarray          # (H, W, 2) bar units
    eye: np.ndarray         # (H, W, 3) eye vector in the {u, v, n} frame
    t: np.ndarray           # (H, W) ray parameter (eye + t * dir) of the point
    origin: np.ndarray      # (3,) eye position
    direction: np.ndarray   # (H, W, 3) ray directions (object space)


def pixel_rays(uniforms: dict, size, offsets=((0.5, 0.5),)) -> tuple[np.ndarray, np.ndarray]:
    """Object-space rays through sample positions of every pixel.

    Returns (origin (3,), directions (len(offsets), H, W, 3)), GL window
    orientation.  offsets are positions inside the pixel (0..1).
    """
    w, h = size
    M = np.asarray(uniforms["modelViewProj"], dtype=np.float64)
    Minv = np.linalg.inv(M)
    eye = np.asarray(uniforms["eyePosition"], dtype=np.float64)
    offsets = np.asarray(offsets, dtype=np.float64)
    ys, xs = np.mgrid[0:h, 0:w].astype(np.float64)
    xn = 2.0 * (xs[None] + offsets[:, 0, None, None]) / w - 1.0
    yn = 2.0 * (ys[None] + offsets[:, 1, None, None]) / h - 1.0
    far = np.stack([xn, yn, np.ones_like(xn), np.ones_like(xn)], axis=-1) @ Minv.T
    far = far[..., :3] / far[..., 3:]
    return eye, far - eye


def _quad_affine(uniforms):
    """Affine map object point -> uv (bar units) and the quad's plane."""
    mesh = S.quad_mesh()
    P = mesh["position"][:3, :3].astype(np.float64)
    T = mesh["texCoord"][:3].astype(np.float64) * np.asarray(uniforms["uvScale"], np.float64)
    # uv = A @ (p - P0) + T0 within the plane; solve with the plane's normal added.
    e1, e2 = P[1] - P[0], P[2] - P[0]
    nrm = np.cross(e1, e2)
    nrm /= np.linalg.norm(nrm)
    B = np.stack([e1, e2, nrm], axis=1)          # columns
    Binv = np.linalg.inv(B)
    D = np.stack([T[1] - T[0], T[2] - T[0], np.zeros(2)], axis=1)  # 2x3
    A = D @ Binv
    return P[0], nrm, A, T[0]


def quad_uv(uniforms, points):
    p0, _, A, t0 = _quad_affine(uniforms)
    return (points - p0) @ A.T + t0


def in_quad(uniforms, points):
    """Point (on the quad's plane) inside the quad? (Parallelogram test.)"""
    mesh = S.quad_mesh()
    P = mesh["position"][:, :3].astype(np.float64)
    inside = np.ones(points.shape[:-1], dtype=bool)
    for i in range(4):
        a, b = P[i], P[(i + 1) % 4]
        nrm = np.cross(P[1] - P[0], P[2] - P[0])
        side = np.cross(b - a, points - a) @ nrm
        inside &= side >= 0
    return inside


def rasterize(uniforms: dict, size) -> Fragments:
    eye, d = pixel_rays(uniforms, size)
    d = d[0]
    p0, nrm, _, _ = _quad_affine(uniforms)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = ((p0 - eye) @ nrm) / (d @ nrm)
    point = eye + t[..., None] * d
    uv = quad_uv(uniforms, point)
    e = eye - point
    frame = np.stack([np.asarray(uniforms[k], np.float64) for k in ("uAxis", "vAxis", "nAxis")])
    eye_frame = e @ frame.T
    # In front of the eye, inside the quad, and within the near/far planes
    # (GL clips against -w <= z <= w).
    M = np.asarray(uniforms["modelViewProj"], dtype=np.float64)
    clip = np.concatenate([point, np.ones_like(t[..., None])], axis=-1) @ M.T
    with np.errstate(invalid="ignore"):
        in_depth = (clip[..., 2] >= -clip[..., 3]) & (clip[..., 2] <= clip[..., 3])
    covered = np.isfinite(t) & (t > 0) & in_quad(uniforms, point) & in_depth
    return Fragments(covered, point, uv, eye_frame, t, eye, d)


# ------------------------------------------------------------ fragment math

def geometry(u, h, s, e):
    """The paper's geometry() (stable form); returns (hit code, hit depth, margin).

    u: position in the cell [0, 1); e: eye vector in the frame.  margin:
    distance (bar units along u) of u to the nearest decision threshold.
    """
    eu, en = e[..., 0], e[..., 2]
    HdotEU = h * eu
    top = u >= s
    right = ~top & (u * en < HdotEU)
    left = ~top & ~right & (HdotEU < (u - s) * en)
    hit = np.where(top, TOP, np.where(right, RIGHT, np.where(left, LEFT, NONE)))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = eu / en
        depth = np.where(right, u * en / eu, np.where(left, (u - s) * en / eu, 0.0))
        margin = np.minimum.reduce([
            np.abs(u - s), u, 1.0 - u,              # top test, frac() wrap
            np.abs(u - h * a), np.abs(u - s - h * a),  # side tests
        ])
    return hit, depth, margin


def geometry_clipped(uv, h, s, ext, e):
    """grate_clipped_ends.cg's geometryClipped(); returns (hit, margin)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a = e[..., 0] / e[..., 2]          # dU/dDepth
        b = e[..., 1] / e[..., 2]          # dV/dDepth
        v = uv[..., 1]
        d0 = np.zeros_like(v)
        d1 = np.full_like(v, h)
        pos, neg = b > 0, b < 0
        d0 = np.where(pos, np.maximum(d0, (v - ext[1]) / b), d0)
        d1 = np.where(pos, np.minimum(d1, (v - ext[0]) / b), d1)
        d0 = np.where(neg, np.maximum(d0, (v - ext[0]) / b), d0)
        d1 = np.where(neg, np.minimum(d1, (v - ext[1]) / b), d1)
        d1 = np.where(~pos & ~neg & ((v < ext[0]) | (v > ext[1])), -1.0, d1)
        inside = d1 > d0
        ustart = uv[..., 0] - d0 * a
        u = ustart - np.floor(ustart)
        on_slat = u >= s
        end_code = np.where(b > 0, END, START)
        hs = d1 - d0
        HdotEU = hs * e[..., 0]
        en = e[..., 2]
        right = u * en < HdotEU
        left = ~right & (HdotEU < (u - s) * en)
        side = np.where(right, RIGHT, np.where(left, LEFT, NONE))
        hit = np.where(~inside, NONE,
                       np.where(on_slat, np.where(d0 > 0, end_code, TOP), side))
        margin = np.minimum.reduce([
            np.abs(v - ext[0]), np.abs(v - ext[1]),       # v against the ends
            np.abs(d1 - d0) * np.abs(b),                  # empty interval
            np.abs(u - s), u, 1.0 - u,                    # on a slat, frac()
            np.abs(u - hs * a), np.abs(u - s - hs * a),   # side tests
        ])
    return hit, np.where(np.isfinite(margin), margin, np.inf)


def shade_hits(hit, uniforms, albedo=None):
    """Lambert color (float64 (..., 3)) of the faces given by hit codes."""
    if albedo is None:
        albedo = np.asarray(uniforms["slatColor"], np.float64)
    return S.lambert(NORMALS[hit], albedo, uniforms)


def _derivatives(q, mode):
    """GL-style ddx, ddy of a (H, W) array in window orientation (row 0 = bottom)."""
    h, w = q.shape
    assert h % 2 == 0 and w % 2 == 0, "derivative emulation needs even image sizes"
    qq = q.reshape(h // 2, 2, w // 2, 2)        # [qy, row-in-quad, qx, col-in-quad]
    if mode == "fine":
        dx = qq[:, :, :, 1:2] - qq[:, :, :, 0:1]
        dy = qq[:, 1:2, :, :] - qq[:, 0:1, :, :]
        dx = np.broadcast_to(dx, qq.shape)
        dy = np.broadcast_to(dy, qq.shape)
    elif mode == "coarse":
        dx = qq[:, 0:1, :, 1:2] - qq[:, 0:1, :, 0:1]
        dy = qq[:, 1:2, :, 0:1] - qq[:, 0:1, :, 0:1]
        dx = np.broadcast_to(dx, qq.shape)
        dy = np.broadcast_to(dy, qq.shape)
    else:
        raise ValueError(f"derivatives must be 'fine' or 'coarse', not {mode!r}")
    return dx.reshape(h, w), dy.reshape(h, w)


def _box_integral(x, a, b):
    return np.floor(x) * (b - a) + np.clip(x - np.floor(x) - a, 0.0, b - a)


def _box_coverage(u0, u1, a, b):
    return (_box_integral(u1, a, b) - _box_integral(u0, a, b)) / (u1 - u0)


MIN_FOOTPRINT = 1e-4


def antialiased_fragment(uv, e, uniforms, derivatives="fine"):
    """grate_antialiased.cg: premultiplied RGBA (float64 (H, W, 4)), footprint fw."""
    s, h = float(uniforms["s"]), float(uniforms["h"])
    dx, dy = _derivatives(uv[..., 0], derivatives)
    fw = np.maximum(np.hypot(dx, dy), MIN_FOOTPRINT)
    u = uv[..., 0] - np.floor(uv[..., 0])
    u0, u1 = u - 0.5 * fw, u + 0.5 * fw
    with np.errstate(divide="ignore", invalid="ignore"):
        c = h * e[..., 0] / e[..., 2]
    r = np.clip(c, 0.0, s)
    l = np.clip(-c, 0.0, s)
    cov_top = _box_coverage(u0, u1, s, 1.0)
    cov_right = _box_coverage(u0, u1, 0.0, r)
    cov_left = _box_coverage(u0, u1, s - l, s)
    c_top = shade_hits(np.array(TOP), uniforms)
    c_right = shade_hits(np.array(RIGHT), uniforms)
    c_left = shade_hits(np.array(LEFT), uniforms)
    rgb = (cov_top[..., None] * c_top + cov_right[..., None] * c_right
           + cov_left[..., None] * c_left)
    alpha = np.clip(cov_top + cov_right + cov_left, 0.0, 1.0)
    return np.concatenate([rgb, alpha[..., None]], axis=-1), fw


def blend(src, dst_color, mode):
    """Blend float (H, W, 4) fragments over a constant clear color."""
    dst = np.asarray(dst_color, np.float64)
    if mode is None:
        return src
    if mode == S.BLEND_ALPHA:
        a = src[..., 3:4]
        rgb = src[..., :3] * a + dst[:3] * (1 - a)
        alpha = a + dst[3] * (1 - a)
    elif mode == S.BLEND_PREMULTIPLIED:
        a = src[..., 3:4]
        rgb = src[..., :3] + dst[:3] * (1 - a)
        alpha = a + dst[3] * (1 - a)
    else:
        raise ValueError(f"unsupported blend state {mode!r}")
    return np.concatenate([rgb, alpha], axis=-1)


# ------------------------------------------------------------------ render

@dataclasses.dataclass
class ReferenceInfo:
    """Per-pixel side results, image orientation (row 0 = top)."""
    covered: np.ndarray     # bool (H, W): the quad covers the pixel center
    hit: np.ndarray         # int (H, W): hit code (NONE where not covered)
    margin: np.ndarray      # float (H, W): decision margin, bar units (inf if none)
    uv: np.ndarray          # (H, W, 2)
    footprint: np.ndarray | None = None  # antialiased: fw (bar units / pixel)


def render_reference_with_info(variant, params=None, size=S.DEFAULT_SIZE,
                               derivatives="fine", uniforms=None):
    if isinstance(variant, str):
        variant = S.get_variant(variant)
    size = tuple(size)
    w, hgt = size
    U = S.all_uniforms(size, params) if uniforms is None else uniforms
    fr = rasterize(U, size)
    s, h = float(U["s"]), float(U["h"])
    uv, e = fr.uv, fr.eye
    u = uv[..., 0] - np.floor(uv[..., 0])
    footprint = None

    if variant.name == "antialiased":
        src, footprint = antialiased_fragment(uv, e, U, derivatives)
        hit = np.full((hgt, w), NONE)
        margin = np.full((hgt, w), np.inf)
        alive = fr.covered
    else:
        if variant.name == "clipped_ends":
            hit, margin = geometry_clipped(uv, h, s, np.asarray(U["barExtent"], np.float64), e)
            depth = None
        else:
            hit, depth, margin = geometry(u, h, s, e)
        albedo = np.asarray(U["slatColor"], np.float64)
        if variant.name == "textured":
            with np.errstate(divide="ignore", invalid="ignore"):
                st = np.where((hit == TOP)[..., None],
                              np.stack([u - s, uv[..., 1]], axis=-1),
                              np.stack([depth, uv[..., 1] - depth * e[..., 1] / e[..., 2]], axis=-1))
            st = np.where(np.isfinite(st), st, 0.0)
            tex = S.make_texture()
            albedo = albedo * S.sample_texture(tex, st * np.asarray(U["textureScale"], np.float64))[..., :3]
        rgb = shade_hits(hit, U, albedo)
        if variant.name == "alpha":
            a = np.where(hit != NONE, float(U["slatOpacity"]), 0.0)
            rgb = np.where((hit != NONE)[..., None], rgb, 0.0)
            src = np.concatenate([rgb, a[..., None]], axis=-1)
            alive = fr.covered
        else:
            src = np.concatenate([rgb, np.ones_like(rgb[..., :1])], axis=-1)
            alive = fr.covered & (hit != NONE)     # discard / clip()

    clear = np.asarray(variant.clear_color, np.float64)
    out = np.broadcast_to(clear, (hgt, w, 4)).copy()
    blended = blend(src, clear, variant.blend)
    out[alive] = blended[alive]
    out = np.clip(out, 0.0, 1.0)

    hit = np.where(fr.covered, hit, NONE)
    margin = np.where(fr.covered, margin, np.inf)
    flip = lambda a: None if a is None else np.ascontiguousarray(a[::-1])  # noqa: E731
    info = ReferenceInfo(flip(fr.covered), flip(hit), flip(margin), flip(uv), flip(footprint))
    return flip(out).astype(np.float32), info


def render_reference(variant, params=None, size=S.DEFAULT_SIZE, derivatives="fine") -> np.ndarray:
    """The variant rendered by the paper's equations: float32 (H, W, 4), row 0 = top.

    variant: name in `scene.VARIANTS` (or a Variant); params: parameter-set
    name ("bars", "blinds"), a dict of uniform overrides, or None (default).
    size: (width, height).
    """
    return render_reference_with_info(variant, params, size, derivatives)[0]


# ---------------------------------------------------------- exclusion rule

def neighbourhood_straddles(mask: np.ndarray) -> np.ndarray:
    """True where the 3x3 neighbourhood of a pixel contains both values of mask."""
    m = np.pad(mask, 1, mode="edge")
    h, w = mask.shape
    any_ = np.zeros_like(mask)
    all_ = np.ones_like(mask)
    for dy in range(3):
        for dx in range(3):
            win = m[dy:dy + h, dx:dx + w]
            any_ |= win
            all_ &= win
    return any_ & ~all_


def exclusion_mask(info: ReferenceInfo, tau: float = DEFAULT_TAU) -> np.ndarray:
    """The edge-exclusion rule for comparisons against this reference.

    A pixel is excluded iff
      (a) its 3x3 neighbourhood straddles the quad's coverage boundary
          (silhouette of the quad: GL's tie rule and sub-pixel rounding of
          the vertex positions decide these), or
      (b) its decision margin is below ``tau`` bar units (a hit/miss or
          face decision that float32 rounding could flip).
    """
    return neighbourhood_straddles(info.covered) | (info.margin < tau)
