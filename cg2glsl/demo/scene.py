"""The GrateShader scene as data (no OpenGL needed).

Conventions
-----------
* Object space *is* bar space: the quad lies in the plane z = 0, spans
  ``0 <= x <= QUAD_SIZE[0]``, ``0 <= y <= QUAD_SIZE[1]``; texture coordinates
  run 0..1 and ``uvScale = QUAD_SIZE`` turns them into bar units, so
  ``uv == position.xy``.  The frame is ``uAxis = x``, ``vAxis = y``,
  ``nAxis = z`` (unit vectors, object space); the bars lie under the quad
  (negative z), the eye is above it.
* Matrices are NumPy float32 (4, 4) in Cg's row-major convention:
  ``mul(M, v) == M @ v``.  ``modelViewProj = projection @ view`` (the model
  matrix is the identity).  cg2glsl's GLSL keeps Cg's meaning (a GLSL matrix's
  columns are the Cg rows, ``mul(M, v)`` becomes ``v * M``), so upload ``M``'s
  C-order bytes with ``transpose = GL_FALSE`` -- what the harness does.
* Images are float32 H x W x 4 RGBA with row 0 = the *top* row, i.e. the
  GL framebuffer read back (which starts with the bottom row) flipped
  vertically -- the orientation a PNG is written in.
* Texture arrays are uint8 (H, W, 4); row 0 is uploaded first, i.e. it is
  t = 0 (GL convention).  Sampling rule: bilinear (LINEAR min and mag,
  no mipmaps), REPEAT wrap in s and t.  See `sample_texture`.
* No depth test, no face culling.  Vertex order is counter-clockwise seen
  from +n.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np

CG_DIR = Path(__file__).resolve().parents[2] / "original_cg"

DEFAULT_SIZE = (256, 256)  # (width, height)

# Quad extent in bar units (bars spaced 1 apart in u).
QUAD_SIZE = (48.0, 200.0)

# Local frame {u, v, n}, object space.
FRAME = {
    "uAxis": np.array([1.0, 0.0, 0.0], dtype=np.float32),
    "vAxis": np.array([0.0, 1.0, 0.0], dtype=np.float32),
    "nAxis": np.array([0.0, 0.0, 1.0], dtype=np.float32),
}

CLEAR_COLOR = (0.20, 0.25, 0.30, 1.0)


def _normalize(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


# Directional light in frame coordinates (toward the light), Lambert + ambient.
LIGHT = {
    "lightDirection": _normalize([-0.45, -0.30, 0.84]).astype(np.float32),
    "lightColor": np.array([0.80, 0.78, 0.72], dtype=np.float32),
    "ambientColor": np.array([0.18, 0.18, 0.22], dtype=np.float32),
}
SLAT_COLOR = np.array([0.85, 0.70, 0.50], dtype=np.float32)

# Parameter sets of the same programs.  s = 1 - w (space between slats),
# h = height of the slats, both in bar units.
PARAMETER_SETS: dict[str, dict[str, float]] = {
    # window blinds: wide, flat slats
    "blinds": {"s": 0.30, "h": 0.35},
    # prison bars: narrow, deep bars
    "bars": {"s": 0.65, "h": 1.60},
}
DEFAULT_PARAMS = "bars"

# Finite bars (grate_clipped_ends.cg): the bars occupy
# barExtent.x <= v <= barExtent.y of the quad (0..QUAD_SIZE[1]).
BAR_EXTENT = np.array([6.0, 60.0], dtype=np.float32)


@dataclasses.dataclass(frozen=True)
class Camera:
    # Oblique view along the bars, the eye above the quad (both side faces
    # visible); the far end is dense enough to alias badly at 256 x 256.
    eye: tuple[float, float, float] = (18.0, -4.0, 9.0)
    target: tuple[float, float, float] = (28.0, 24.0, -3.0)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fovy_deg: float = 60.0
    aspect: float = 1.0
    near: float = 0.5
    far: float = 200.0

    def view(self) -> np.ndarray:
        return look_at(self.eye, self.target, self.up)

    def projection(self) -> np.ndarray:
        return perspective(self.fovy_deg, self.aspect, self.near, self.far)

    def model_view_proj64(self) -> np.ndarray:
        return self.projection() @ self.view()

    def model_view_proj(self) -> np.ndarray:
        return self.model_view_proj64().astype(np.float32)


def look_at(eye, target, up) -> np.ndarray:
    """gluLookAt as a float64 row-major matrix (world -> eye space)."""
    eye = np.asarray(eye, dtype=np.float64)
    f = _normalize(np.asarray(target, dtype=np.float64) - eye)
    s = _normalize(np.cross(f, up))
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fovy_deg, aspect, near, far) -> np.ndarray:
    """gluPerspective as a float64 row-major matrix."""
    f = 1.0 / math.tan(math.radians(fovy_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def camera_for(size=DEFAULT_SIZE) -> Camera:
    w, h = size
    return Camera(aspect=w / h)


def quad_mesh() -> dict[str, np.ndarray]:
    """Two triangles; positions float4 (object space), texcoords float2."""
    U, V = QUAD_SIZE
    positions = np.array(
        [[0, 0, 0, 1], [U, 0, 0, 1], [U, V, 0, 1], [0, V, 0, 1]], dtype=np.float32)
    texcoords = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)
    indices = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint32)
    return {"position": positions, "texCoord": texcoords, "indices": indices}


# ---------------------------------------------------------------- texture

TEXTURE_SIZE = 64


def make_texture(size: int = TEXTURE_SIZE) -> np.ndarray:
    """Procedural, seamlessly tiling 'brushed wood' RGBA texture (uint8).

    Smooth (bilinear-friendly) but with enough structure to show how the
    texture follows the faces: grain along t, a band across s, a bright
    groove every quarter period of t.
    """
    i = np.arange(size)
    s = (i[None, :] + 0.5) / size   # columns
    t = (i[:, None] + 0.5) / size   # rows (t = 0 first)
    grain = 0.5 + 0.5 * np.sin(2 * np.pi * (3 * s + 0.35 * np.sin(2 * np.pi * t)))
    band = 0.5 + 0.5 * np.cos(2 * np.pi * s)
    groove = np.exp(-((np.mod(t * 4, 1.0) - 0.5) ** 2) / 0.02)
    r = 0.55 + 0.30 * grain + 0.15 * groove
    g = 0.40 + 0.25 * grain * band + 0.15 * groove
    b = 0.25 + 0.20 * band
    r, g, b = np.broadcast_arrays(r, g, b)
    rgba = np.stack([r, g, b, np.ones_like(r)], axis=-1)
    return np.clip(np.rint(rgba * 255.0), 0, 255).astype(np.uint8)


def sample_texture(tex: np.ndarray, st: np.ndarray) -> np.ndarray:
    """GL bilinear sampling with REPEAT wrap, no mipmaps.

    tex: uint8 (H, W, 4), row 0 = t = 0.  st: float (..., 2).
    Returns float64 (..., 4) in [0, 1].  Texel centers at (i + 0.5) / W.
    """
    th, tw = tex.shape[:2]
    x = st[..., 0] * tw - 0.5
    y = st[..., 1] * th - 0.5
    x0 = np.floor(x)
    y0 = np.floor(y)
    fx = (x - x0)[..., None]
    fy = (y - y0)[..., None]
    x0 = x0.astype(np.int64) % tw
    y0 = y0.astype(np.int64) % th
    x1 = (x0 + 1) % tw
    y1 = (y0 + 1) % th
    t = tex.astype(np.float64) / 255.0
    c00, c10 = t[y0, x0], t[y0, x1]
    c01, c11 = t[y1, x0], t[y1, x1]
    return (c00 * (1 - fx) + c10 * fx) * (1 - fy) + (c01 * (1 - fx) + c11 * fx) * fy


@dataclasses.dataclass(frozen=True)
class TextureSpec:
    data: np.ndarray            # uint8 (H, W, 4), row 0 = t = 0
    min_filter: str = "LINEAR"  # no mipmaps
    mag_filter: str = "LINEAR"
    wrap_s: str = "REPEAT"
    wrap_t: str = "REPEAT"


# ------------------------------------------------------------------ blend

# Blend states, as (src_rgb, dst_rgb, src_alpha, dst_alpha) GL factor names;
# None = blending disabled (the fragment color replaces the clear color).
BLEND_OPAQUE = None
BLEND_ALPHA = ("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "ONE", "ONE_MINUS_SRC_ALPHA")
BLEND_PREMULTIPLIED = ("ONE", "ONE_MINUS_SRC_ALPHA", "ONE", "ONE_MINUS_SRC_ALPHA")


# --------------------------------------------------------------- variants

@dataclasses.dataclass(frozen=True)
class Variant:
    name: str
    fragment_file: str                 # file name in original_cg/
    vertex_file: str = "grate_vertex.cg"
    vertex_entry: str = "main"
    fragment_entry: str = "main"
    fragment_uniform_names: tuple[str, ...] = ()
    texture_names: tuple[str, ...] = ()
    blend: tuple[str, str, str, str] | None = BLEND_OPAQUE
    clear_color: tuple[float, float, float, float] = CLEAR_COLOR
    finite_bars: bool = False          # ground truth: bars of length BAR_EXTENT

    @property
    def vertex_path(self) -> Path:
        return CG_DIR / self.vertex_file

    @property
    def fragment_path(self) -> Path:
        return CG_DIR / self.fragment_file


_LIGHTING = ("lightDirection", "lightColor", "ambientColor", "slatColor")

VARIANTS: dict[str, Variant] = {
    "kill": Variant("kill", "grate_kill.cg", fragment_uniform_names=("s", "h") + _LIGHTING),
    "alpha": Variant("alpha", "grate_alpha.cg",
                     fragment_uniform_names=("s", "h") + _LIGHTING + ("slatOpacity",),
                     blend=BLEND_ALPHA),
    "textured": Variant("textured", "grate_textured.cg",
                        fragment_uniform_names=("s", "h") + _LIGHTING + ("textureScale",),
                        texture_names=("slatTexture",)),
    "antialiased": Variant("antialiased", "grate_antialiased.cg",
                           fragment_uniform_names=("s", "h") + _LIGHTING,
                           blend=BLEND_PREMULTIPLIED),
    "clipped_ends": Variant("clipped_ends", "grate_clipped_ends.cg",
                            fragment_uniform_names=("s", "h", "barExtent") + _LIGHTING,
                            finite_bars=True),
}

VERTEX_UNIFORM_NAMES = ("modelViewProj", "eyePosition", "uAxis", "vAxis", "nAxis", "uvScale")


def resolve_params(params: str | dict | None) -> dict[str, Any]:
    """A parameter-set name, or a dict of overrides on top of the default set."""
    if params is None:
        params = DEFAULT_PARAMS
    if isinstance(params, str):
        if params not in PARAMETER_SETS:
            raise KeyError(f"unknown parameter set {params!r}; have {sorted(PARAMETER_SETS)}")
        return dict(PARAMETER_SETS[params])
    out = dict(PARAMETER_SETS[DEFAULT_PARAMS])
    out.update(params)
    return out


def all_uniforms(size=DEFAULT_SIZE, params: str | dict | None = None) -> dict[str, Any]:
    """Every uniform value of the scene keyed by Cg name (float32 arrays / floats).

    Overrides in a params dict may also replace any scene uniform
    (e.g. ``{"barExtent": [0, 32]}``).
    """
    cam = camera_for(size)
    p = resolve_params(params)
    u = {
        "modelViewProj": cam.model_view_proj(),
        "eyePosition": np.array(cam.eye, dtype=np.float32),
        **FRAME,
        "uvScale": np.array(QUAD_SIZE, dtype=np.float32),
        **LIGHT,
        "slatColor": SLAT_COLOR,
        "slatOpacity": 1.0,
        "textureScale": np.array([1.0, 0.125], dtype=np.float32),
        "barExtent": BAR_EXTENT,
    }
    for k, v in p.items():
        u[k] = np.asarray(v, dtype=np.float32) if np.ndim(v) else float(v)
    return u


def get_variant(name: str) -> Variant:
    try:
        return VARIANTS[name]
    except KeyError:
        raise KeyError(f"unknown variant {name!r}; have {sorted(VARIANTS)}") from None


def variant_uniforms(name: str, size=DEFAULT_SIZE, params=None) -> dict[str, dict[str, Any]]:
    """{"vertex": {...}, "fragment": {...}} uniform dicts keyed by Cg name.

    Samplers are not in these dicts; see `variant_textures`.
    """
    v = get_variant(name)
    u = all_uniforms(size, params)
    return {
        "vertex": {k: u[k] for k in VERTEX_UNIFORM_NAMES},
        "fragment": {k: u[k] for k in v.fragment_uniform_names},
    }


def variant_textures(name: str) -> dict[str, TextureSpec]:
    """Textures keyed by sampler uniform name (bind slatTexture to unit 0)."""
    v = get_variant(name)
    return {n: TextureSpec(make_texture()) for n in v.texture_names}


def render_setup(name: str, size=DEFAULT_SIZE, params=None) -> dict[str, Any]:
    """Everything a GPU harness needs to draw one variant."""
    v = get_variant(name)
    u = variant_uniforms(name, size, params)
    return {
        "variant": v,
        "vertex_source": v.vertex_path,
        "fragment_source": v.fragment_path,
        "vertex_entry": v.vertex_entry,
        "fragment_entry": v.fragment_entry,
        "mesh": quad_mesh(),
        "vertex_uniforms": u["vertex"],
        "fragment_uniforms": u["fragment"],
        "textures": variant_textures(name),
        "blend": v.blend,
        "clear_color": v.clear_color,
        "size": tuple(size),
        "depth_test": False,
        "cull_face": False,
    }


def lambert(normal: np.ndarray, albedo: np.ndarray, uniforms: dict) -> np.ndarray:
    """The lighting equation of every variant: albedo * (ambient + light * saturate(N.L)).

    normal: (..., 3) frame coordinates; albedo (..., 3) or (3,). float64 result.
    """
    L = np.asarray(uniforms["lightDirection"], dtype=np.float64)
    diffuse = np.clip(np.asarray(normal, dtype=np.float64) @ L, 0.0, 1.0)[..., None]
    amb = np.asarray(uniforms["ambientColor"], dtype=np.float64)
    lc = np.asarray(uniforms["lightColor"], dtype=np.float64)
    return np.asarray(albedo, dtype=np.float64) * (amb + lc * diffuse)
