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

import os
import re
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = [
    "RenderError", "RenderUnavailable", "ShaderError", "BindingError",
    "create_context", "get_context", "supported_targets",
    "Program", "Mesh", "Texture", "RenderState", "RenderResult", "BLEND_MODES", "blend_factors",
    "render", "render_fullscreen", "capture_vertex", "fullscreen_vertex_glsl",
]


# ----------------------------------------------------------------------------- errors

class RenderError(Exception):
    """Base class of everything the harness raises on purpose."""


class RenderUnavailable(RenderError):
    """No usable OpenGL / EGL context on this machine (tests should skip)."""


class ShaderError(RenderError):
    """A GLSL program failed to compile or link; the message has the driver's log."""


class BindingError(RenderError, ValueError):
    """Inputs do not fit the programs: missing uniform, semantic, texture, varying ..."""


# ----------------------------------------------------------------------------- context

_TARGET_VERSION_LINE = {"110": "#version 110", "330": "#version 330", "300es": "#version 300 es"}
_ES_PRECISION = "precision highp float;\nprecision highp int;\n"


def create_context(require: int = 330, *, backend: str = "egl", device_index: int | None = None,
                   **kwargs: Any):
    """A new standalone (headless) moderngl context, GL >= ``require`` (core profile).

    ``device_index`` picks the EGL device (default: env ``CG2GLSL_EGL_DEVICE`` or 0).
    Raises :class:`RenderUnavailable` when moderngl, EGL or a GL driver is missing.
    """
    try:
        import moderngl
    except Exception as exc:  # pragma: no cover - depends on the machine
        raise RenderUnavailable(f"moderngl is not importable: {exc}") from exc
    if device_index is None and os.environ.get("CG2GLSL_EGL_DEVICE"):
        device_index = int(os.environ["CG2GLSL_EGL_DEVICE"])
    if device_index is not None and backend == "egl":
        kwargs["device_index"] = device_index
    try:
        ctx = moderngl.create_standalone_context(require=require, backend=backend, **kwargs)
    except Exception as exc:
        raise RenderUnavailable(
            f"cannot create a standalone OpenGL {require // 100}.{require % 100 // 10} context "
            f"with backend {backend!r}: {type(exc).__name__}: {exc}") from exc
    return ctx


_shared_ctx = None


def get_context(require: int = 330):
    """A process-wide shared context (created on first use, then reused)."""
    global _shared_ctx
    if _shared_ctx is None or _shared_ctx.version_code < require:
        _shared_ctx = create_context(require=require)
    return _shared_ctx


_targets_cache: "weakref.WeakKeyDictionary[Any, frozenset]" = weakref.WeakKeyDictionary()

_PROBE = {
    "110": ("#version 110\nattribute vec4 p;\nvarying vec4 cg_Color0;\n"
            "void main() { cg_Color0 = p; gl_Position = p; }\n",
            "#version 110\nvarying vec4 cg_Color0;\n"
            "void main() { gl_FragColor = cg_Color0; }\n"),
    "330": ("#version 330\nlayout(location = 0) in vec4 p;\nout vec4 cg_Color0;\n"
            "void main() { cg_Color0 = p; gl_Position = p; }\n",
            "#version 330\nin vec4 cg_Color0;\nlayout(location = 0) out vec4 o;\n"
            "void main() { o = cg_Color0; }\n"),
    "300es": ("#version 300 es\nlayout(location = 0) in vec4 p;\nout vec4 cg_Color0;\n"
              "void main() { cg_Color0 = p; gl_Position = p; }\n",
              "#version 300 es\nprecision highp float;\nin vec4 cg_Color0;\n"
              "layout(location = 0) out vec4 o;\nvoid main() { o = cg_Color0; }\n"),
}


def supported_targets(ctx) -> frozenset:
    """Which of "110", "330", "300es" this context compiles and links (probed once, cached)."""
    try:
        return _targets_cache[ctx]
    except KeyError:
        pass
    ok = set()
    for target, (vs, fs) in _PROBE.items():
        try:
            prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        except Exception:
            continue
        prog.release()
        ok.add(target)
    result = frozenset(ok)
    _targets_cache[ctx] = result
    return result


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


# ----------------------------------------------------------------------------- helpers

_CG_SCALAR = r"(?:float|half|fixed|double|int|uint|bool|short|long|unsigned int)"
_CG_TYPE_RE = re.compile(rf"^\s*({_CG_SCALAR})([1-4])?(?:x([1-4]))?\s*((?:\[\s*\d+\s*\])*)\s*$")


def _cg_component_count(cgtype: str) -> int | None:
    """Number of scalars in a Cg type ('float3x4[2]' -> 24); None if not a numeric type."""
    m = _CG_TYPE_RE.match(cgtype or "")
    if not m:
        return None
    rows = int(m.group(2) or 1)
    cols = int(m.group(3) or 1)
    n = rows * cols
    for dim in re.findall(r"\d+", m.group(4) or ""):
        n *= int(dim)
    return n


def _is_sampler_type(cgtype: str) -> bool:
    return (cgtype or "").strip().lower().startswith(("sampler", "texture"))


def _is_builtin(glsl_name: str | None) -> bool:
    return bool(glsl_name) and glsl_name.startswith("gl_")


_NV_ATTR = {0: "POSITION", 1: "BLENDWEIGHT", 2: "NORMAL", 3: "COLOR0", 4: "COLOR1",
            5: "FOGCOORD", 6: "PSIZE", 7: "BLENDINDICES"}
_NV_ATTR.update({8 + i: f"TEXCOORD{i}" for i in range(8)})
_SEM_ALIAS = {"COLOR": "COLOR0", "DIFFUSE": "COLOR0", "SPECULAR": "COLOR1", "TEXCOORD": "TEXCOORD0",
              "TANGENT": "TANGENT0", "BINORMAL": "BINORMAL0", "NORMAL0": "NORMAL",
              "POSITION0": "POSITION", "PSIZE0": "PSIZE", "FOG": "FOGCOORD", "FOG0": "FOGCOORD",
              "BLENDWEIGHT0": "BLENDWEIGHT", "BLENDINDICES0": "BLENDINDICES"}


def _canon_semantic(sem: str) -> str:
    s = (sem or "").strip().upper()
    m = re.fullmatch(r"ATTR(\d+)", s)
    if m and int(m.group(1)) in _NV_ATTR:
        return _NV_ATTR[int(m.group(1))]
    return _SEM_ALIAS.get(s, s)


def _lookup_semantic(arrays: Mapping[str, Any], sem: str):
    want = _canon_semantic(sem)
    for key, arr in arrays.items():
        if _canon_semantic(key) == want:
            return arr
    return None


def _color_location(out: dict) -> int | None:
    """Colour-attachment index of a fragment output, or None if it is not a colour."""
    sem = (out.get("semantic") or "").upper()
    glsl = out.get("glsl") or ""
    if out.get("location") is not None and not sem.startswith("DEPTH"):
        return int(out["location"])
    m = re.fullmatch(r"gl_FragData\[(\d+)\]", glsl)
    if m:
        return int(m.group(1))
    if glsl == "gl_FragColor":
        return 0
    m = re.fullmatch(r"COLOR(\d*)", sem)
    if m:
        return int(m.group(1) or 0)
    return None


def _numbered(src: str) -> str:
    return "\n".join(f"{i:4d}| {line}" for i, line in enumerate(src.splitlines(), 1))


def _compile(ctx, vs: str, fs: str | None, varyings: Sequence[str] = ()):
    try:
        return ctx.program(vertex_shader=vs, fragment_shader=fs, varyings=tuple(varyings))
    except Exception as exc:
        msg = str(exc)
        parts = [f"GLSL program failed to build: {msg.strip()}"]
        low = msg.lower()
        if "vertex_shader" in low or fs is None or "fragment_shader" not in low:
            parts.append("--- vertex shader ---\n" + _numbered(vs))
        if fs is not None and ("fragment_shader" in low or "vertex_shader" not in low):
            parts.append("--- fragment shader ---\n" + _numbered(fs))
        raise ShaderError("\n".join(parts)) from exc


# Programs are cached per context (compiling is the slow part on llvmpipe).
_prog_cache: "weakref.WeakKeyDictionary[Any, OrderedDict]" = weakref.WeakKeyDictionary()
_PROG_CACHE_SIZE = 64


def _cached_program(ctx, vs: str, fs: str | None, varyings: Sequence[str] = ()):
    cache = _prog_cache.setdefault(ctx, OrderedDict())
    key = (vs, fs, tuple(varyings))
    prog = cache.get(key)
    if prog is not None:
        cache.move_to_end(key)
        return prog
    prog = _compile(ctx, vs, fs, varyings)
    cache[key] = prog
    while len(cache) > _PROG_CACHE_SIZE:
        _, old = cache.popitem(last=False)
        old.release()
    return prog


def _members(prog) -> dict:
    return {name: prog[name] for name in prog}


def _pack_value(value, cgtype: str, member, cg_name: str) -> bytes:
    """Uniform value -> bytes for ``member.write`` (handles arrays trimmed by the linker)."""
    kind = (member.fmt or "f")[-1]
    dtype = {"f": np.float32, "d": np.float64, "i": np.int32, "I": np.uint32}.get(kind, np.float32)
    arr = np.asarray(value)
    if arr.dtype == np.bool_ or kind in "iI":
        if arr.dtype.kind == "f" and kind in "iI" and not np.all(arr == np.round(arr)):
            raise BindingError(f"uniform {cg_name!r} ({cgtype}) takes integers, got {value!r}")
    flat = arr.astype(dtype).reshape(-1)
    expected = _cg_component_count(cgtype)
    if expected is not None and flat.size != expected:
        raise BindingError(f"uniform {cg_name!r} is {cgtype} ({expected} components) "
                           f"but the value has {flat.size}: {value!r}")
    need = int(member.array_length) * int(member.dimension)
    if flat.size < need:
        raise BindingError(f"uniform {cg_name!r}: GLSL uniform {member.name!r} needs "
                           f"{need} components, value has {flat.size}")
    return flat[:need].tobytes()


def _find_member(members: dict, glsl_name: str):
    m = members.get(glsl_name)
    if m is None and glsl_name.endswith("[0]"):
        m = members.get(glsl_name[:-3])
    if m is None:
        m = members.get(glsl_name + "[0]")
    return m


# GL sampler types (glGetActiveUniform)
_GL_SAMPLER_1D, _GL_SAMPLER_2D, _GL_SAMPLER_3D, _GL_SAMPLER_CUBE = 0x8B5D, 0x8B5E, 0x8B5F, 0x8B60
_GL_SAMPLER_1D_SHADOW, _GL_SAMPLER_2D_SHADOW = 0x8B61, 0x8B62
_GL_SAMPLER_2D_RECT, _GL_SAMPLER_2D_RECT_SHADOW, _GL_SAMPLER_CUBE_SHADOW = 0x8B63, 0x8B64, 0x8DC5
_GL_NEAREST, _GL_LINEAR = 0x2600, 0x2601
_GL_NEAREST_MIPMAP_NEAREST, _GL_LINEAR_MIPMAP_LINEAR = 0x2700, 0x2703
_GL_PROGRAM_POINT_SIZE = 0x8642
_GL_DITHER = 0x0BD0


def _tex_dtype(data: np.ndarray, name: str):
    if data.dtype == np.uint8:
        return data, "f1"
    if data.dtype == np.float16:
        return data, "f2"
    if data.dtype.kind == "f":
        return data.astype(np.float32), "f4"
    raise BindingError(f"texture for {name!r}: data must be uint8 or float, got {data.dtype}")


def _make_texture(ctx, tex: Texture, gl_type: int, name: str, cgtype: str, resources: list):
    if not isinstance(tex, Texture):
        tex = Texture(tex)
    data = np.ascontiguousarray(np.asarray(tex.data))
    data, dtype = _tex_dtype(data, name)
    if tex.filter not in ("nearest", "linear"):
        raise BindingError(f"texture for {name!r}: filter must be 'nearest' or 'linear'")
    if tex.wrap not in ("repeat", "clamp"):
        raise BindingError(f"texture for {name!r}: wrap must be 'repeat' or 'clamp'")

    if gl_type in (_GL_SAMPLER_2D_SHADOW,):
        if data.ndim == 3 and data.shape[-1] == 1:
            data = data[..., 0]
        if data.ndim != 2:
            raise BindingError(f"shadow texture for {name!r} must be (H, W) depth values")
        h, w = data.shape
        gltex = ctx.depth_texture((w, h), data=np.ascontiguousarray(data, np.float32).tobytes())
        compare = "<="
    elif gl_type in (_GL_SAMPLER_2D, _GL_SAMPLER_1D):
        if gl_type == _GL_SAMPLER_1D:
            raise BindingError(f"sampler {name!r}: GLSL sampler1D is not supported by the harness "
                               f"(moderngl has no 1D textures); translate to sampler2D")
        if data.ndim == 2:
            data = data[..., None]
        if data.ndim != 3 or not 1 <= data.shape[2] <= 4:
            raise BindingError(f"texture for {name!r} ({cgtype}) must be (H, W, C), C <= 4, "
                               f"got {data.shape}")
        h, w, c = data.shape
        gltex = ctx.texture((w, h), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    elif gl_type == _GL_SAMPLER_CUBE:
        if data.ndim == 3:
            data = data[..., None]
        if data.ndim != 4 or data.shape[0] != 6 or data.shape[1] != data.shape[2] \
                or not 1 <= data.shape[3] <= 4:
            raise BindingError(f"cube texture for {name!r} must be (6, S, S, C), got {data.shape}")
        _, s, _, c = data.shape
        gltex = ctx.texture_cube((s, s), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    elif gl_type == _GL_SAMPLER_3D:
        if data.ndim == 3:
            data = data[..., None]
        if data.ndim != 4 or not 1 <= data.shape[3] <= 4:
            raise BindingError(f"3D texture for {name!r} must be (D, H, W, C), got {data.shape}")
        d, h, w, c = data.shape
        gltex = ctx.texture3d((w, h, d), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    else:
        raise BindingError(f"sampler {name!r}: GL sampler type 0x{gl_type:04X} is not supported "
                           f"by the harness (2D, 3D, cube and 2D shadow are)")
    resources.append(gltex)

    mag = _GL_NEAREST if tex.filter == "nearest" else _GL_LINEAR
    if tex.mipmaps:
        gltex.build_mipmaps()
        minf = _GL_NEAREST_MIPMAP_NEAREST if tex.filter == "nearest" else _GL_LINEAR_MIPMAP_LINEAR
    else:
        minf = mag
    rep = tex.wrap == "repeat"
    sampler = ctx.sampler(repeat_x=rep, repeat_y=rep, repeat_z=rep, filter=(minf, mag),
                          texture=gltex, compare_func=compare or "?")
    resources.append(sampler)
    return sampler


def _bind_uniforms(ctx, prog, programs: Sequence[Program], uniforms: Mapping[str, Any] | None,
                   textures: Mapping[str, Any] | None, allow_missing: bool, resources: list):
    """Set every reflected uniform of ``programs`` in the linked ``prog``."""
    uniforms = dict(uniforms or {})
    textures = dict(textures or {})
    members = _members(prog)
    entries: dict[str, dict] = {}
    for p in programs:
        for u in p.reflection.get("uniforms", []):
            entries.setdefault(u["name"], u)

    # samplers given through `uniforms` by mistake are accepted if they are Textures
    for name in list(uniforms):
        if name in entries and _is_sampler_type(entries[name].get("type", "")) \
                and isinstance(uniforms[name], Texture):
            textures.setdefault(name, uniforms.pop(name))

    unknown = sorted(set(uniforms) - set(entries)) + sorted(set(textures) - set(entries))
    if unknown:
        raise BindingError(f"values given for names that no program declares: {unknown}; "
                           f"declared uniforms: {sorted(entries)}")

    used_units = {int(u["binding"]) for u in entries.values() if u.get("binding") is not None}
    next_unit = max(used_units, default=-1) + 1
    missing = []
    set_glsl = set()
    for name, u in entries.items():
        glsl = u.get("glsl") or name
        cgtype = u.get("type", "")
        member = _find_member(members, glsl)
        if _is_sampler_type(cgtype):
            if member is None or glsl in set_glsl:
                if name not in textures:
                    missing.append(f"{name} ({cgtype}, texture)")
                continue               # optimized away by the GLSL compiler / already bound
            unit = u.get("binding")
            if unit is None:
                unit, next_unit = next_unit, next_unit + 1
            if name not in textures:
                missing.append(f"{name} ({cgtype}, texture)")
                # nothing bound on that unit: sampling an incomplete texture gives (0, 0, 0, 1)
                member.value = int(unit)
                continue
            sampler = _make_texture(ctx, textures[name], member.gl_type, name, cgtype, resources)
            sampler.use(int(unit))
            member.value = int(unit)
            set_glsl.add(glsl)
            continue
        if name not in uniforms:
            missing.append(f"{name} ({cgtype})")
            if member is not None and glsl not in set_glsl and allow_missing:
                # programs are cached: reset what an earlier render may have set
                member.write(bytes(int(member.array_length) * int(member.element_size)))
            continue
        if member is None or glsl in set_glsl:
            continue                   # optimized away: fine
        member.write(_pack_value(uniforms[name], cgtype, member, name))
        set_glsl.add(glsl)
    if missing and not allow_missing:
        raise BindingError("no value for uniform(s): " + ", ".join(missing)
                           + " (pass allow_missing=True to leave them at 0)")


def _pad_components(arr: np.ndarray, width: int) -> np.ndarray:
    """(N, k) -> (N, width) with GL's default (0, 0, 0, 1) for missing components."""
    n, k = arr.shape
    if k == width:
        return arr
    if k > width:
        return arr[:, :width]
    out = np.zeros((n, width), dtype=arr.dtype)
    if width == 4 and k < 4:
        out[:, 3] = 1
    out[:, :k] = arr
    return out


def _build_vao(ctx, prog, program: Program, mesh: Mesh, allow_missing: bool, resources: list,
               with_indices: bool = True):
    members = _members(prog)
    n = mesh.vertex_count
    content = []
    missing = []
    for inp in program.reflection.get("inputs", []):
        glsl = inp.get("glsl") or inp.get("name")
        if _is_builtin(glsl):
            continue
        sem = inp.get("semantic") or ""
        attr = members.get(glsl)
        arr = _lookup_semantic(mesh.attributes, sem)
        if arr is None:
            missing.append(f"{sem} (input {inp.get('name')!r}, {inp.get('type')})")
            continue
        if attr is None:
            continue                   # inactive attribute
        loc = inp.get("location")
        # GLSL 110 has no layout(location): the reflected number is the one a host would
        # pass to glBindAttribLocation before linking; moderngl binds attributes by name,
        # so only targets that state locations in the source are checked.
        if program.target == "110" and "layout" not in program.glsl:
            loc = None
        if loc is not None and int(attr.location) != int(loc):
            raise BindingError(f"vertex input {inp.get('name')!r} ({sem}): reflection says "
                               f"location {loc}, the linked program has {glsl!r} at "
                               f"location {attr.location}")
        arr = np.asarray(arr)
        if arr.ndim == 1:
            arr = arr[:, None]
        arr = arr.reshape(len(arr), -1)
        width = int(attr.array_length) * int(attr.dimension)
        if attr.shape in ("i", "I"):
            data = _pad_components(arr.astype(np.int32 if attr.shape == "i" else np.uint32), width)
            fmt = f"{width}{attr.shape.lower() if attr.shape == 'i' else 'u'}"
        else:
            data = _pad_components(arr.astype(np.float32), width)
            fmt = f"{width}f"
        buf = ctx.buffer(np.ascontiguousarray(data).tobytes())
        resources.append(buf)
        content.append((buf, fmt, glsl))
    if missing and not allow_missing:
        raise BindingError("mesh has no array for vertex input semantic(s): " + ", ".join(missing)
                           + f"; mesh has {sorted(mesh.attributes)}")
    ibuf = None
    if with_indices and mesh.indices is not None:
        ibuf = ctx.buffer(np.ascontiguousarray(np.asarray(mesh.indices, dtype=np.uint32)).tobytes())
        resources.append(ibuf)
    vao = ctx.vertex_array(prog, content, index_buffer=ibuf, index_element_size=4)
    resources.append(vao)
    return vao, n


def _check_varyings(vertex: Program, fragment: Program):
    written = {o.get("glsl") for o in vertex.reflection.get("outputs", [])}
    missing = [f"{i.get('semantic')} ({i.get('glsl')})"
               for i in fragment.reflection.get("inputs", [])
               if i.get("glsl") and not _is_builtin(i["glsl"]) and i["glsl"] not in written]
    if missing:
        raise BindingError("fragment program reads varying(s) the vertex program does not write: "
                           + ", ".join(missing) + "; vertex outputs: "
                           + ", ".join(sorted(str(w) for w in written if w)))


def _mode(ctx, name: str):
    try:
        return getattr(ctx, name.upper())
    except AttributeError:
        raise BindingError(f"unknown primitive mode {name!r}") from None


def read_back(fbo, n_color: int, depth, w: int, h: int):
    """({attachment: (H, W, 4) float32}, (H, W) depth or None), row 0 = the image's top."""
    colors = {}
    for i in range(n_color):
        data = fbo.read(components=4, attachment=i, dtype="f4")
        colors[i] = np.frombuffer(data, dtype=np.float32).reshape(h, w, 4)[::-1].copy()
    depth_img = None
    if depth is not None:
        depth_img = np.frombuffer(depth.read(alignment=4), dtype=np.float32).reshape(h, w)[::-1].copy()
    return colors, depth_img


def release_all(resources: list):
    """Release moderngl objects, newest first; a failure to release one does not stop the rest."""
    for r in reversed(resources):
        try:
            r.release()
        except Exception:
            pass
    resources.clear()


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
    _check_varyings(vertex, fragment)
    prog = _cached_program(ctx, vertex.glsl, fragment.glsl)

    color_locs = sorted({loc for o in fragment.reflection.get("outputs", [])
                         if (loc := _color_location(o)) is not None} or {0})
    n_color = max(color_locs) + 1
    resources: list = []
    try:
        _bind_uniforms(ctx, prog, (vertex, fragment), uniforms, textures, allow_missing, resources)
        vao, n = _build_vao(ctx, prog, vertex, mesh, allow_missing, resources)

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
        vao.render(_mode(ctx, mesh.mode), vertices=count)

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
    attribute i+1 named ``cg_h_in<i>``."""
    if target not in _TARGET_VERSION_LINE:
        raise BindingError(f"unknown GLSL target {target!r}")
    lines = [_TARGET_VERSION_LINE[target]]
    if target == "110":
        lines.append("attribute vec4 cg_h_position;")
        lines += [f"attribute vec4 cg_h_in{i};" for i in range(len(varyings))]
        lines += [f"varying vec4 {v};" for v in varyings]
    else:
        if target == "300es":
            lines.append(_ES_PRECISION.strip())
        lines.append("layout(location = 0) in vec4 cg_h_position;")
        lines += [f"layout(location = {i + 1}) in vec4 cg_h_in{i};" for i in range(len(varyings))]
        lines += [f"out vec4 {v};" for v in varyings]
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
    return _pad_components(arr.astype(np.float32), 4)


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
    target = fragment.target
    varyings = dict(varyings or {})
    reads = []
    for inp in fragment.reflection.get("inputs", []):
        g = inp.get("glsl")
        if g and not _is_builtin(g) and g not in [r[1] for r in reads]:
            reads.append((inp.get("semantic") or "", g, inp.get("name")))
    mesh = Mesh.grid(grid, z=z)
    uv = mesh.attributes["TEXCOORD0"].astype(np.float64)
    u, v = uv[:, 0], uv[:, 1]
    attrs = {_POS_SEMANTIC: mesh.attributes["POSITION"]}
    vin = [{"name": "position", "semantic": _POS_SEMANTIC, "type": "float4",
            "glsl": "cg_h_position", "location": None if target == "110" else 0}]
    vout = [{"name": "position", "semantic": "POSITION", "type": "float4",
             "glsl": "gl_Position", "location": None}]
    missing = []
    used = set()
    for i, (sem, g, cgname) in enumerate(reads):
        key = f"CG2GLSL_HARNESS_V{i}"
        spec = _lookup_semantic(varyings, sem)
        if spec is None:
            missing.append(f"{sem} ({cgname})")
            spec = (0.0, 0.0, 0.0, 1.0)
        else:
            used.update(k for k in varyings if _canon_semantic(k) == _canon_semantic(sem))
        attrs[key] = _eval_varying(spec, u, v, sem, grid)
        vin.append({"name": f"in{i}", "semantic": key, "type": "float4", "glsl": f"cg_h_in{i}",
                    "location": None if target == "110" else i + 1})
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

_GLSL_WIDTH = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "ivec2": 2, "ivec3": 3,
               "ivec4": 4, "uint": 1, "uvec2": 2, "uvec3": 3, "uvec4": 4}


def _varying_width(glsl_src: str, name: str) -> int:
    if name == "gl_Position":
        return 4
    if name in ("gl_PointSize",) or name.startswith("gl_ClipDistance"):
        return 1
    m = re.search(rf"\b(?:out|varying)\s+(?:\w+\s+)*?(float|[iu]?vec[234]|int|uint)\s+{re.escape(name)}\s*;",
                  glsl_src)
    return _GLSL_WIDTH[m.group(1)] if m else 4


_ES_DUMMY_FS = ("#version 300 es\nprecision highp float;\nlayout(location = 0) out vec4 cg_h_out;\n"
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
        if _is_builtin(g) and g not in ("gl_Position", "gl_PointSize") \
                and not g.startswith("gl_ClipDistance"):
            continue
        names.append(g)
    if not names:
        raise BindingError("vertex program has no outputs to capture")
    widths = [_varying_width(vertex.glsl, g) for g in names]
    fs = _ES_DUMMY_FS if vertex.target == "300es" else None
    prog = _cached_program(ctx, vertex.glsl, fs, names)
    resources: list = []
    try:
        _bind_uniforms(ctx, prog, (vertex,), uniforms, textures, allow_missing, resources)
        vao, n = _build_vao(ctx, prog, vertex, mesh, allow_missing, resources, with_indices=False)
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
