"""GLSL features as a table: one line a feature, the versions that have it, the extension that brings it earlier.

As naga's GLSL back end does it: the writer *requests* a feature where a
construct needs it (`Writer.require`), the target answers from this table
(`Target.has`, `Target.extension`), and a missing feature is reported at the
construct that needed it -- every one of a program, not just the first.
Adding a GLSL version (1.40, ES 3.10) is one line in targets.py; a new
feature is one line here.

Columns: first desktop GLSL version, first GLSL ES version (None: never in
core), then the extensions that bring it earlier as (desktop or "es",
first version the extension works with, the #extension line). `what` is
how a diagnostic names the feature.
"""
from __future__ import annotations

from ..records import dataclass


@dataclass(frozen=True)
class Feature:
    name: str
    desktop: int | None
    es: int | None
    what: str
    extensions: tuple = ()     # (("desktop" | "es", min version, "#extension ..."), ...)


_ARB_LOD = "#extension GL_ARB_shader_texture_lod : require"
_EXT_LOD = "#extension GL_EXT_shader_texture_lod : require"

_ROWS = [
    # ---- the shape of a shader: declarations and interface
    Feature("in_out", 130, 300, "'in'/'out' instead of 'attribute'/'varying'"),
    Feature("frag_out_variable", 130, 300, "user-declared fragment outputs"),
    Feature("layout_locations", 330, 300, "layout(location) on attributes and fragment outputs"),
    Feature("precision", None, 100, "precision qualifiers"),
    Feature("uniform_initializers", 120, None, "uniform initializers"),
    Feature("const_global_arrays", 120, 300, "constant arrays at global scope"),
    Feature("array_constructors", 120, 300, "array constructors"),
    Feature("array_assignment", 120, 300, "assignment of whole arrays"),
    Feature("arrays_of_arrays", 430, 310, "arrays of arrays"),
    Feature("non_square_matrices", 120, 300, "non-square matrices"),
    Feature("matrix_from_matrix", 120, 300, "matrix-from-matrix constructors"),
    Feature("uint", 130, 300, "unsigned integers"),
    Feature("integer_ops", 130, 300, "integer '%', bitwise operators and shifts"),
    Feature("mix_bvec", 130, 300, "mix() with a boolean vector selector"),
    Feature("mix_bvec_int", 450, 310, "mix() of integer and boolean vectors with a boolean selector"),
    Feature("switch", 130, 300, "the switch statement"),
    Feature("double", 400, None, "double precision"),
    Feature("scalar_swizzle", 420, None, "swizzles of scalars"),
    Feature("utf8_comments", 420, 300, "UTF-8 characters in comments"),   # else an ASCII spelling
    Feature("uniform_buffers", 140, 300, "uniform blocks",
            (("desktop", 110, "#extension GL_ARB_uniform_buffer_object : require"),)),
    Feature("layout_binding", 420, 310, "layout(binding) on uniforms and blocks"),
    Feature("explicit_uniform_location", 430, 310, "layout(location) on uniforms"),
    Feature("precise", 400, 320, "the 'precise' qualifier",
            (("es", 310, "#extension GL_EXT_gpu_shader5 : require"),)),
    # ---- interpolation
    Feature("flat", 130, 300, "flat interpolation"),
    Feature("noperspective", 130, None, "noperspective interpolation"),
    Feature("centroid", 120, 300, "centroid interpolation"),
    # ---- stages
    Feature("geometry_shader", 150, 320, "geometry shaders",
            (("desktop", 110, "#extension GL_EXT_geometry_shader4 : require"),
             ("es", 310, "#extension GL_EXT_geometry_shader : require"))),
    Feature("tessellation_shader", 400, 320, "tessellation shaders",
            (("desktop", 150, "#extension GL_ARB_tessellation_shader : require"),
             ("es", 310, "#extension GL_EXT_tessellation_shader : require"))),
    Feature("frag_depth", 110, 300, "gl_FragDepth",
            (("es", 100, "#extension GL_EXT_frag_depth : require"),)),
    # ---- built-in functions
    Feature("builtins_130", 130, 300, "trunc, roundEven, isnan, isinf, sinh, cosh, tanh, modf"),
    Feature("transpose", 120, 300, "transpose()"),
    Feature("inverse", 140, 300, "inverse()"),
    Feature("determinant", 150, 300, "determinant()"),
    Feature("derivatives", 110, 300, "dFdx, dFdy and fwidth",
            (("es", 100, "#extension GL_OES_standard_derivatives : enable"),)),
    # ---- textures
    Feature("modern_texture", 130, 300, "texture(), textureLod() and their overloads"),
    Feature("texture_lod_fragment", 130, 300, "explicit-LOD lookups in fragment shaders",
            (("desktop", 110, _ARB_LOD), ("es", 100, _EXT_LOD))),
    Feature("texture_grad", 130, 300, "lookups with explicit derivatives",
            (("desktop", 110, _ARB_LOD), ("es", 100, _EXT_LOD))),
    Feature("texture_size_fetch", 130, 300, "textureSize() and texelFetch()"),
    Feature("texture_1d", 110, None, "1D textures"),
    Feature("texture_3d", 110, 300, "3D textures"),
    Feature("texture_rect", 140, None, "rectangle textures",
            (("desktop", 110, "#extension GL_ARB_texture_rectangle : require"),)),
    Feature("texture_array", 130, 300, "texture arrays"),
    Feature("texture_cube_array", 400, 320, "cube map arrays"),
    Feature("texture_buffer", 140, 320, "buffer textures"),
    Feature("shadow_samplers", 110, 300, "shadow samplers"),
]

FEATURES: dict[str, Feature] = {f.name: f for f in _ROWS}


def version_name(version: int, es: bool) -> str:
    """`GLSL 1.30`, `GLSL ES 3.00`: how a diagnostic names a version."""
    return f"GLSL {'ES ' if es else ''}{version // 100}.{version % 100:02d}"


def needs(feature: str, es: bool | None = None) -> str:
    """`GLSL 1.20 or later`: the versions that have a feature, the target's family (ES or not) first."""
    f = FEATURES[feature]
    desktop = f"GLSL {f.desktop // 100}.{f.desktop % 100:02d} or later" if f.desktop else None
    gles = f"GLSL ES {f.es // 100}.{f.es % 100:02d} or later" if f.es else None
    if es is None:
        have = [h for h in (desktop, gles) if h]
        return " or ".join(have) if have else "a GLSL version that has it"
    own, other = (gles, desktop) if es else (desktop, gles)
    if own:
        return own
    return f"{'desktop ' + other if es else other} (no {'GLSL ES' if es else 'desktop GLSL'} version has it)" \
        if other else "a GLSL version that has it"
