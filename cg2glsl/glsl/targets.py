"""GLSL targets as data.

How a version differs from the others is a row here, not an `if version <
330` in the writer: the writer asks a target for its facts. A new target
(120, 450, ES 100) is one more entry in TARGETS.
"""
from __future__ import annotations

from ..records import dataclass, field


@dataclass(frozen=True)
class Target:
    name: str                      # what --target takes
    version: int                   # 110, 330, 300 ...
    es: bool = False
    profile: str = ""              # "" | "core" | "compatibility"
    in_out: bool = True            # in/out (else attribute/varying)
    frag_out_variable: bool = True  # `out vec4 cg_FragColor` (else gl_FragColor/gl_FragData)
    layout_locations: bool = True  # layout(location = N) on attributes and fragment outputs
    modern_texture: bool = True    # texture()/textureProj()/textureLod() (else texture2D()...)
    non_square_matrices: bool = True
    array_constructors: bool = True
    integer_ops: bool = True       # %, bitwise operators, uint (GLSL 1.30+)
    builtin_round: bool = True     # roundEven, trunc, isnan, isinf, sinh... (1.30+)
    mix_bvec: bool = True          # mix(x, y, bvec) selects component-wise (1.30+)
    determinant: bool = True       # determinant() (1.50+, ES 3.00)
    transpose: bool = True         # transpose() (1.20+)
    texture_rect: bool = True
    texture_1d: bool = True
    const_global_arrays: bool = True  # `const float t[3] = float[3](...)` at global scope
    matrix_from_matrix: bool = True   # mat3(mat4) (1.20+)
    uniform_initializers: bool = True  # `uniform float x = 1.0;` (desktop 1.20+, not ES)
    frag_lod_suffix: str = ""         # texture2DLod in fragments: "" (ARB extension), "EXT" (ES 2.0)
    texture_3d: bool = True
    shadow_samplers: bool = True
    grad_suffix: str = "ARB"          # texture2DGradARB / texture2DGradEXT
    precision: bool = False        # precision qualifiers (ES)
    extensions: dict = field(default_factory=dict)   # feature -> extension line needed on this target

    @property
    def family(self) -> str:
        """Key into per-target tables of the built-ins (intrinsics.py): "110" or "*"."""
        return "110" if self.version < 130 else "*"     # ES 1.00 has 1.10's built-ins, not trunc() or transpose()

    def version_line(self) -> str:
        if self.es and self.version == 100:
            return "#version 100"
        if self.es:
            return f"#version {self.version} es"
        return f"#version {self.version}" + (f" {self.profile}" if self.profile and self.version >= 150 else "")


GLSL110 = Target(
    "110", 110, in_out=False, frag_out_variable=False, layout_locations=False, modern_texture=False,
    non_square_matrices=False, array_constructors=False, integer_ops=False, builtin_round=False,
    mix_bvec=False, determinant=False, transpose=False, const_global_arrays=False, matrix_from_matrix=False,
    uniform_initializers=False,
    extensions={"texture_lod_fragment": "#extension GL_ARB_shader_texture_lod : require",
                "texture_grad": "#extension GL_ARB_shader_texture_lod : require",
                "texture_rect": "#extension GL_ARB_texture_rectangle : require"},
)
GLSL120 = Target(
    "120", 120, in_out=False, frag_out_variable=False, layout_locations=False, modern_texture=False,
    integer_ops=False, builtin_round=False, mix_bvec=False, determinant=False,
    extensions=GLSL110.extensions,
)
GLSL330 = Target("330", 330, profile="core", determinant=True)
GLSL450 = Target("450", 450, profile="core")
GLSL300ES = Target("300es", 300, es=True, precision=True, texture_rect=False, texture_1d=False,
                   uniform_initializers=False)

# OpenGL ES 2.0 / WebGL 1: GLSL 1.10's feature set, ES precision, no 1D/3D/RECT textures in core.
GLSL100ES = Target(
    "100es", 100, es=True, precision=True, in_out=False, frag_out_variable=False, layout_locations=False,
    modern_texture=False, non_square_matrices=False, array_constructors=False, integer_ops=False,
    builtin_round=False, mix_bvec=False, determinant=False, transpose=False, const_global_arrays=False,
    matrix_from_matrix=False, uniform_initializers=False, texture_rect=False, texture_1d=False,
    frag_lod_suffix="EXT", grad_suffix="EXT", texture_3d=False, shadow_samplers=False,
    extensions={"texture_lod_fragment": "#extension GL_EXT_shader_texture_lod : require",
                "texture_grad": "#extension GL_EXT_shader_texture_lod : require",
                "derivatives": "#extension GL_OES_standard_derivatives : enable"},
)

TARGETS = {t.name: t for t in (GLSL110, GLSL120, GLSL330, GLSL450, GLSL300ES, GLSL100ES)}
DEFAULT_TARGET = "330"

# ES precision for Cg's float bases: half -> mediump, fixed -> lowp.
PRECISION = {"float": "highp", "double": "highp", "half": "mediump", "fixed": "lowp", "int": "highp", "uint": "highp"}


def get(name: str) -> Target:
    return TARGETS[name]
