"""What the harness is given and gives back: programs, meshes, textures, render state, results."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

from .context import BindingError

# ----------------------------------------------------------------------------- data classes

@dataclass
class Program:
    """One translated Cg program: GLSL source plus its ``--reflect`` dict."""
    glsl: str
    reflection: dict

    @property
    def stage(self) -> str:
        return self.reflection.get("stage", "")

    @property
    def target(self) -> str:
        return str(self.reflection.get("target", ""))


@dataclass
class Mesh:
    """Per-semantic vertex arrays (``{"POSITION": (N, 4) float32, "TEXCOORD0": (N, 2)}``).

    Semantics are matched case-insensitively, ``TEXCOORD`` == ``TEXCOORD0``,
    ``COLOR`` == ``COLOR0`` == ``DIFFUSE`` and NVIDIA's ``ATTRn`` aliases are understood.
    Arrays are padded / truncated to each attribute's width; missing components take
    GL's defaults (0, 0, 0, 1).  ``indices`` (optional) index the vertices; ``mode`` is a
    moderngl primitive name: triangles, triangle_strip, triangle_fan, lines, line_strip,
    points.
    """
    attributes: dict
    indices: Any = None
    mode: str = "triangles"

    @property
    def vertex_count(self) -> int:
        counts = {len(np.asarray(a)) for a in self.attributes.values()}
        if len(counts) != 1:
            raise BindingError(f"mesh arrays have different vertex counts: "
                               f"{ {k: len(np.asarray(a)) for k, a in self.attributes.items()} }")
        return counts.pop()

    @staticmethod
    def quad(z: float = 0.0) -> "Mesh":
        """Full-screen quad: POSITION in clip space [-1, 1]^2, TEXCOORD0 in [0, 1]^2."""
        return Mesh.grid(1, z=z)

    @staticmethod
    def grid(cells: int = 1, *, z: float = 0.0) -> "Mesh":
        """(cells+1)^2 vertices covering clip space; TEXCOORD0 = (u, v) in [0, 1]^2,
        u grows to the right, v upwards (v = 1 is the top row of the rendered image)."""
        n = int(cells)
        if n < 1:
            raise ValueError("grid needs at least one cell")
        t = np.linspace(0.0, 1.0, n + 1, dtype=np.float64)
        v, u = np.meshgrid(t, t, indexing="ij")          # vertex (j, i): u = t[i], v = t[j]
        u = u.reshape(-1)
        v = v.reshape(-1)
        pos = np.stack([2 * u - 1, 2 * v - 1, np.full_like(u, z), np.ones_like(u)], -1)
        idx = []
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i
                b, c, d = a + 1, a + n + 1, a + n + 2
                idx += [a, b, d, a, d, c]                  # counter-clockwise
        return Mesh({"POSITION": pos.astype(np.float32),
                     "TEXCOORD0": np.stack([u, v], -1).astype(np.float32)},
                    indices=np.asarray(idx, dtype=np.uint32))


@dataclass
class Texture:
    """Texture contents and sampling state for one sampler.

    ``data``: uint8 (normalized) or float32, shape (H, W[, C]) for 2D samplers,
    (6, S, S[, C]) for cube samplers, (D, H, W[, C]) for 3D samplers, (H, W) float depth
    for sampler2DShadow (compare LEQUAL).  GLSL sampler1D / sampler2DRect are not
    supported (moderngl has no such textures): the GLSL must use sampler2D for them.
    ``filter``: 'nearest' | 'linear'; ``wrap``: 'repeat' | 'clamp' (clamp to edge);
    ``mipmaps``: build a mip chain and use NEAREST_MIPMAP_NEAREST / LINEAR_MIPMAP_LINEAR.
    """
    data: Any
    filter: str = "linear"
    wrap: str = "repeat"
    mipmaps: bool = False


# Named blend modes -> (src_rgb, dst_rgb, src_alpha, dst_alpha) GL factor names.
BLEND_MODES = {
    # glBlendFunc(SRC_ALPHA, ONE_MINUS_SRC_ALPHA) on all four channels
    "alpha": ("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"),
    # glBlendFuncSeparate(SRC_ALPHA, ONE_MINUS_SRC_ALPHA, ONE, ONE_MINUS_SRC_ALPHA)
    "alpha-separate": ("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "ONE", "ONE_MINUS_SRC_ALPHA"),
    # premultiplied colour: glBlendFunc(ONE, ONE_MINUS_SRC_ALPHA)
    "premultiplied": ("ONE", "ONE_MINUS_SRC_ALPHA", "ONE", "ONE_MINUS_SRC_ALPHA"),
    "additive": ("ONE", "ONE", "ONE", "ONE"),
}
_BLEND_FACTOR_NAMES = frozenset({
    "ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "DST_COLOR", "ONE_MINUS_DST_COLOR",
    "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "DST_ALPHA", "ONE_MINUS_DST_ALPHA"})


def blend_factors(blend) -> tuple | None:
    """``RenderState.blend`` -> (src_rgb, dst_rgb, src_alpha, dst_alpha) factor names, or None.

    Accepts None (blending off), a name of :data:`BLEND_MODES`, or an explicit tuple of 2
    (same factors for colour and alpha) or 4 GL factor names (``"SRC_ALPHA"``, ...,
    case-insensitive, optional ``GL_`` prefix).  Equation: FUNC_ADD.
    """
    if blend is None:
        return None
    if isinstance(blend, str):
        try:
            return BLEND_MODES[blend]
        except KeyError:
            raise BindingError(f"unknown blend mode {blend!r} (None, one of {sorted(BLEND_MODES)} "
                               f"or a tuple of 2 or 4 GL factor names)") from None
    try:
        names = [str(f).upper().removeprefix("GL_") for f in blend]
    except TypeError:
        raise BindingError(f"blend must be None, a mode name or a factor tuple, got {blend!r}") from None
    if len(names) == 2:
        names = names * 2
    bad = [n for n in names if n not in _BLEND_FACTOR_NAMES]
    if len(names) != 4 or bad:
        raise BindingError(f"blend factors {blend!r}: need 2 or 4 of {sorted(_BLEND_FACTOR_NAMES)}")
    return tuple(names)


@dataclass
class RenderState:
    clear_color: Sequence[float] = (0.0, 0.0, 0.0, 1.0)
    blend: Any = None                     # None | mode name (BLEND_MODES) | 2/4 factor names
    depth_test: bool = False              # depth func LESS, cleared to clear_depth
    clear_depth: float = 1.0
    cull: str | None = None               # None | 'back' | 'front' (front face = CCW)


@dataclass
class RenderResult:
    rgba_float: np.ndarray                # (H, W, 4) float32 in [0, 1], row 0 = top
    rgba8: np.ndarray                     # (H, W, 4) uint8
    raw: np.ndarray | None = None         # (H, W, 4) float32 unclamped
    targets: dict = field(default_factory=dict)   # colour location -> raw (H, W, 4), all of them
    depth: np.ndarray | None = None       # (H, W) float32 window depth, when depth_test

    def save_png(self, path) -> None:
        from PIL import Image
        Image.fromarray(self.rgba8, "RGBA").save(path)

