"""Deterministic inputs shared by both programs of a comparison.

Every value is a function of a name only (a uniform's Cg name, a semantic, a sampler's
Cg name), so cgc's program and cg2glsl's get bit-identical inputs however each compiler
names or lays them out.
"""
from __future__ import annotations

import re
import zlib

import numpy as np

from ..tables import cg_type_names


def rng(*key) -> np.random.Generator:
    return np.random.default_rng(zlib.crc32("/".join(map(str, key)).encode()))


def parse_cgtype(cgtype: str):
    """'float3x4[2]' -> ('float', 3, 4, [2]); vectors have cols None; None if not numeric
    (tables/cg_type_names.py parses it)."""
    n = cg_type_names.parse(cgtype)
    if n is None:
        return None
    return n.base, max(n.rows, 1), (n.cols or None), list(n.dims)


def _range_for(name: str):
    n = name.lower().split(".")[-1]
    n = re.sub(r"\[\d+\]", "", n)
    if any(k in n for k in ("shin", "power", "exponent", "gloss", "specexp")):
        return 4.0, 32.0
    if any(k in n for k in ("position", "pos", "eye", "light", "center", "origin")) and "color" not in n:
        return -3.0, 3.0
    if "eta" in n or "ior" in n or "ratio" in n:
        return 0.6, 0.95
    if any(k in n for k in ("dir", "axis", "normal")):
        return -1.0, 1.0
    if any(k in n for k in ("time", "scale", "size", "radius", "freq", "count", "density", "width",
                            "height", "range", "strength", "amount", "speed", "bias", "fresnel")):
        return 0.5, 2.0
    return 0.1, 0.9          # colours, coefficients, anything else: in [0, 1]


def uniform_value(name: str, cgtype: str) -> np.ndarray:
    """Flat float64/int array of the value for Cg uniform `name` of `cgtype` (Cg row-major)."""
    p = parse_cgtype(cgtype)
    if p is None:
        raise ValueError(f"no value rule for uniform {name} of type {cgtype}")
    base, rows, cols, dims = p
    if dims:
        n = dims[0]
        inner = re.sub(r"\[\d+\]", "", cgtype, count=1)
        return np.concatenate([uniform_value(f"{name}[{i}]", inner) for i in range(n)])
    r = rng("uniform", name)
    if base == "bool":
        return np.ones(rows * (cols or 1))
    if base in ("int", "uint", "short", "long"):
        return r.integers(1, 4, rows * (cols or 1)).astype(np.float64)
    if cols is not None:
        # well-conditioned: identity plus a modest perturbation, a translation in the last column
        m = np.eye(rows, cols) + r.uniform(-0.3, 0.3, (rows, cols))
        return m.reshape(-1)
    lo, hi = _range_for(name)
    return r.uniform(lo, hi, rows)


# ---- vertex attributes -------------------------------------------------------------

def attribute_value(sem: str, n: int) -> np.ndarray:
    """(n, 4) values for a canonical semantic."""
    r = rng("attribute", sem)
    if sem == "POSITION":
        a = np.concatenate([r.uniform(-1, 1, (n, 3)), np.ones((n, 1))], 1)
    elif sem in ("NORMAL", "TANGENT", "BINORMAL"):
        v = r.normal(size=(n, 3))
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        a = np.concatenate([v, np.zeros((n, 1))], 1)
    elif sem == "BLENDINDICES":
        a = r.integers(0, 2, (n, 4)).astype(np.float64)
    elif sem == "PSIZE":
        a = r.uniform(1, 4, (n, 4))
    elif sem.startswith("TEXCOORD"):
        a = np.concatenate([r.uniform(0, 1, (n, 3)), r.uniform(0.5, 1.5, (n, 1))], 1)
    else:                      # colours, weights, fog, ATTRn
        a = r.uniform(0, 1, (n, 4))
    return a


# ---- fragment varyings -------------------------------------------------------------

def varying_value(sem: str, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(N, 4): each component a bilinear function of (u, v), scaled to its range."""
    r = rng("varying", sem)
    comps = []
    for k in range(4):
        a, b, c, d = r.uniform(-1, 1, 4)
        f = lambda uu, vv: a + b * uu + c * vv + d * uu * vv
        corners = np.array([f(0, 0), f(1, 0), f(0, 1), f(1, 1)])
        lo_c, hi_c = corners.min(), corners.max()
        if sem.startswith("COLOR") or sem == "FOG":
            lo, hi = 0.0, 1.0
        elif k == 3:
            lo, hi = 0.5, 1.5             # w: projective divisions stay finite
        else:
            lo, hi = -1.0, 1.5
        span = max(hi_c - lo_c, 1e-6)
        comps.append(lo + (f(u, v) - lo_c) / span * (hi - lo))
    return np.stack(comps, -1)


# ---- textures ----------------------------------------------------------------------

def texture_data(name: str, kind: str, size: int = 64) -> np.ndarray:
    """Procedural RGBA8 contents (gradient + noise) for a Cg sampler kind.

    kind: 1D (W, 4); 2D / RECT (H, W, 4); 3D (D, H, W, 4); CUBE (6, S, S, 4);
    2DARRAY (L, H, W, 4); SHADOW (H, W) float depth in [0, 1].
    """
    r = rng("texture", name, kind)
    if kind == "1D":
        x = np.linspace(0, 1, size)
        g = np.stack([x, 1 - x, 0.5 + 0.5 * np.sin(7 * x), np.ones_like(x)], -1)
        g = 0.8 * g + 0.2 * r.uniform(0, 1, g.shape)
        return np.round(np.clip(g, 0, 1) * 255).astype(np.uint8)
    if kind == "SHADOW":
        y, x = np.mgrid[0:size, 0:size] / (size - 1)
        return np.clip(0.3 + 0.4 * x + 0.2 * y + 0.1 * r.uniform(0, 1, (size, size)), 0, 1).astype(np.float32)
    if kind == "3D":
        s = 16
        z, y, x = np.mgrid[0:s, 0:s, 0:s] / (s - 1)
        g = np.stack([x, y, z, 0.5 + 0.5 * np.sin(5 * (x + y + z))], -1)
        g = 0.7 * g + 0.3 * r.uniform(0, 1, g.shape)
        return np.round(np.clip(g, 0, 1) * 255).astype(np.uint8)
    layers = {"CUBE": 6, "2DARRAY": 4}.get(kind)
    s = 32 if kind == "CUBE" else size
    y, x = np.mgrid[0:s, 0:s] / (s - 1)
    def one(i):
        g = np.stack([x, y, 0.5 + 0.5 * np.sin(6.0 * x + 4.0 * y + i), 0.5 + 0.5 * np.cos(3.0 * x - 5.0 * y + i)], -1)
        g = 0.75 * g + 0.25 * r.uniform(0, 1, g.shape)
        if layers:
            g[..., i % 3] = 0.5 * g[..., i % 3] + 0.5 * (i + 1) / layers
        return np.round(np.clip(g, 0, 1) * 255).astype(np.uint8)
    if layers:
        return np.stack([one(i) for i in range(layers)])
    return one(0)
