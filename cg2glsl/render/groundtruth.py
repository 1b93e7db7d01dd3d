"""Ray-traced ground truth of the GrateShader scene (NumPy, vectorised).

Independent of the paper's geometry() shortcut: the bars are real boxes.
Bar space = object space (see `cg2glsl.demo.scene`): the quad is the
opening 0 <= u <= U, 0 <= v <= V of the plane n = 0; below it, for every
integer cell k, a box

    k + s <= u <= k + 1,   -h <= n <= 0,   v0 <= v <= v1

(v0, v1 = -inf, inf for infinite bars, ``barExtent`` for finite ones).
Only eye rays that pass through the opening can see the bars (the quad is
the window the technique shades); such a ray is intersected with the
candidate boxes by the standard slab test and the nearest entry wins.  The
face of entry gives the normal (top n, sides -/+u, ends -/+v); it is shaded
with the scene's lighting (`scene.lambert`) and, for the textured variant,
the same face texture coordinates as grate_textured.cg (top: (u - k - s, v),
sides: (depth, v), in bar units times textureScale), sampled bilinearly.

The loop runs over the *cells a ray can reach* (bounded by where it enters
the opening and where it reaches depth h, plus one cell either side), not
over pixels; every iteration is vectorised over all rays.

Supersampling: ``samples=N`` traces N x N rays per pixel on a regular grid
(offsets (i + 0.5) / N) and averages the composited colors (a box filter
over the pixel, i.e. the coverage-weighted average the antialiased variant
approximates).
"""

from __future__ import annotations

import numpy as np

from cg2glsl.demo import scene as S
from cg2glsl.render import reference as R

BIG = 1e30


def _slab(o, d, lo, hi):
    """Per-axis entry/exit parameters of rays o + t d against [lo, hi]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1 = (lo - o) * inv
        t2 = (hi - o) * inv
    tn = np.minimum(t1, t2)
    tf = np.maximum(t1, t2)
    par = d == 0                      # parallel: inside the slab or never
    inside = (o >= lo) & (o <= hi)
    tn = np.where(par, np.where(inside, -np.inf, np.inf), tn)
    tf = np.where(par, np.where(inside, np.inf, -np.inf), tf)
    return tn, tf


def trace(origin, dirs, uniforms, finite_bars: bool):
    """Trace rays (object = bar space).  Returns (hit code, hit point, k, window).

    origin (3,), dirs (..., 3).  hit code as in `reference` (NONE/TOP/RIGHT/
    LEFT/START/END); k the cell index of the box hit; window: ray passes
    through the quad's opening.
    """
    s, h = float(uniforms["s"]), float(uniforms["h"])
    U, V = S.QUAD_SIZE
    if finite_bars:
        v0, v1 = (float(x) for x in uniforms["barExtent"])
    else:
        v0, v1 = -BIG, BIG
    o = np.asarray(origin, np.float64)
    d = np.asarray(dirs, np.float64)
    shape = d.shape[:-1]
    d = d.reshape(-1, 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        tq = -o[2] / d[:, 2]                       # through the plane n = 0
        th = (-h - o[2]) / d[:, 2]                 # reaching depth h
    pq = o + tq[:, None] * d
    window = (np.isfinite(tq) & (tq > 0) & (d[:, 2] < 0)
              & (pq[:, 0] >= 0) & (pq[:, 0] <= U) & (pq[:, 1] >= 0) & (pq[:, 1] <= V))
    uq = pq[:, 0]
    uh = o[0] + th * d[:, 0]
    kmin = np.floor(np.minimum(uq, uh)) - 1
    kmax = np.floor(np.maximum(uq, uh)) + 1
    kmin = np.where(window, kmin, 0)
    kmax = np.where(window, kmax, -1)
    ncand = int(np.max(kmax - kmin + 1, initial=0))

    best_t = np.full(d.shape[0], np.inf)
    best_axis = np.full(d.shape[0], -1)
    best_k = np.zeros(d.shape[0])
    # Slabs that do not depend on k.
    tn_v, tf_v = _slab(o[1], d[:, 1], v0, v1)
    tn_n, tf_n = _slab(o[2], d[:, 2], -h, 0.0)
    for j in range(ncand):
        k = kmin + j
        valid = window & (k <= kmax)
        tn_u, tf_u = _slab(o[0], d[:, 0], k + s, k + 1.0)
        tns = np.stack([tn_u, tn_v, tn_n])
        tnear = tns.max(axis=0)
        axis = tns.argmax(axis=0)
        tfar = np.minimum(np.minimum(tf_u, tf_v), tf_n)
        hit = valid & (tnear <= tfar) & (tnear >= 0) & (tnear < best_t)
        best_t = np.where(hit, tnear, best_t)
        best_axis = np.where(hit, axis, best_axis)
        best_k = np.where(hit, k, best_k)

    p = o + np.where(np.isfinite(best_t), best_t, 0.0)[:, None] * d
    code = np.full(d.shape[0], R.NONE)
    code = np.where(best_axis == 2, R.TOP, code)
    code = np.where((best_axis == 0) & (d[:, 0] < 0), R.RIGHT, code)   # face u = k + 1, normal +u
    code = np.where((best_axis == 0) & (d[:, 0] > 0), R.LEFT, code)    # face u = k + s, normal -u
    code = np.where((best_axis == 1) & (d[:, 1] > 0), R.START, code)   # face v = v0, normal -v
    code = np.where((best_axis == 1) & (d[:, 1] < 0), R.END, code)     # face v = v1, normal +v
    return (code.reshape(shape), p.reshape(shape + (3,)), best_k.reshape(shape),
            window.reshape(shape))


def shade(code, p, k, uniforms, textured: bool):
    """Lambert (+ texture) color of the hit faces, float64 (..., 3)."""
    albedo = np.asarray(uniforms["slatColor"], np.float64)
    if textured:
        s = float(uniforms["s"])
        top = (code == R.TOP)[..., None]
        st = np.where(top,
                      np.stack([p[..., 0] - k - s, p[..., 1]], axis=-1),
                      np.stack([-p[..., 2], p[..., 1]], axis=-1))
        tex = S.sample_texture(S.make_texture(), st * np.asarray(uniforms["textureScale"], np.float64))
        albedo = albedo * tex[..., :3]
    return S.lambert(R.NORMALS[code], albedo, uniforms)


def render_groundtruth_with_info(variant, params=None, size=S.DEFAULT_SIZE, samples=1,
                                 finite_bars=None, uniforms=None, rows=None):
    """Ground truth image float32 (H, W, 4) (row 0 = top) and per-sample hit codes.

    finite_bars: default = the variant's (`Variant.finite_bars`); pass True to
    trace the finite bars of ``barExtent`` for any variant.
    rows: optional slice of image rows (row 0 = top) to trace (others = clear).
    """
    if isinstance(variant, str):
        variant = S.get_variant(variant)
    size = tuple(size)
    w, hgt = size
    U = S.all_uniforms(size, params) if uniforms is None else uniforms
    finite = variant.finite_bars if finite_bars is None else finite_bars
    n = int(samples)
    offs = [((i + 0.5) / n, (j + 0.5) / n) for j in range(n) for i in range(n)]
    clear = np.asarray(variant.clear_color, np.float64)
    acc = np.zeros((hgt, w, 4))
    codes = np.zeros((len(offs), hgt, w), dtype=np.int64)
    eye, _ = R.pixel_rays(U, size, offs[:1])
    # Work in chunks of samples to bound memory.
    gl_rows = None
    if rows is not None:
        r0, r1, _ = rows.indices(hgt)
        gl_rows = slice(hgt - r1, hgt - r0)       # window orientation
    for i, off in enumerate(offs):
        _, dirs = R.pixel_rays(U, size, [off])
        dirs = dirs[0]
        if gl_rows is not None:
            sub = np.zeros(dirs.shape[:2], dtype=bool)
            sub[gl_rows] = True
        code, p, k, _ = trace(eye, dirs if gl_rows is None else dirs[gl_rows], U, finite)
        if gl_rows is not None:
            full = np.full((hgt, w), R.NONE)
            full[gl_rows] = code
            pf = np.zeros((hgt, w, 3)); pf[gl_rows] = p
            kf = np.zeros((hgt, w)); kf[gl_rows] = k
            code, p, k = full, pf, kf
        rgb = shade(code, p, k, U, variant.name == "textured")
        col = np.where((code != R.NONE)[..., None], np.concatenate([rgb, np.ones_like(rgb[..., :1])], -1), clear)
        acc += col
        codes[i] = code
    img = np.clip(acc / len(offs), 0.0, 1.0)
    return img[::-1].astype(np.float32), codes[:, ::-1]


def render_groundtruth(variant, params=None, size=S.DEFAULT_SIZE, samples=1, finite_bars=None):
    """Ray-traced image of the real bar geometry, float32 (H, W, 4), row 0 = top.

    For every variant the geometry is opaque boxes (hit = lit face, miss =
    clear color); ``alpha`` (slatOpacity = 1) therefore equals ``kill``.
    ``antialiased`` should be compared against ``samples >= 4``.
    """
    return render_groundtruth_with_info(variant, params, size, samples, finite_bars)[0]
