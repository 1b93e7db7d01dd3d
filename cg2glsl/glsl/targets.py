"""GLSL targets as data: a target is (version, es, profile); what it can do comes from features.py.

How a version differs from the others is a row of the feature table, not an
`if version < 330` in the writer: the writer asks `target.has(feature)` and
`target.extension(feature)`. A new target (1.40, ES 3.10) is one more line in
TARGETS.
"""
from __future__ import annotations

from ..records import dataclass
from .features import FEATURES, version_name


class _Has:
    """`target.integer_ops` is `target.has("integer_ops")` (or `.available(...)`), read once and kept in
    the instance's __dict__ (a non-data descriptor: the kept value is found first after that)."""
    __slots__ = ("feature", "name", "available")

    def __init__(self, feature: str, available: bool = False):
        self.feature = feature
        self.available = available
        self.name = feature

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        found = obj.available(self.feature) if self.available else obj.has(self.feature)
        obj.__dict__[self.name] = found           # not a field: eq, hash and repr stay the fields'
        return found


@dataclass(frozen=True)
class Target:
    name: str                      # what --target takes
    version: int                   # 110, 330, 300 ...
    es: bool = False
    profile: str = ""              # "" | "core" | "compatibility"
    without: frozenset = frozenset()   # features this target leaves out although its version has them

    def has(self, feature: str) -> bool:
        """In the core language of this version (remembered: a target is immutable, and the writer
        asks at every node)."""
        memo = self.__dict__.get("_has_memo")
        if memo is None:
            memo = {}
            object.__setattr__(self, "_has_memo", memo)      # not a field: eq, hash and repr stay the fields'
        found = memo.get(feature)
        if found is None:
            found = memo[feature] = self._has_feature(feature)
        return found

    def _has_feature(self, feature: str) -> bool:
        if feature in self.without:
            return False
        f = FEATURES[feature]
        first = f.es if self.es else f.desktop
        return first is not None and self.version >= first

    def extension(self, feature: str) -> str | None:
        """The `#extension` line that brings a feature this version lacks, if one does."""
        if self.has(feature):
            return None
        for kind, first, line in FEATURES[feature].extensions:
            if (kind == "es") == self.es and self.version >= first:
                return line
        return None

    def available(self, feature: str) -> bool:
        return self.has(feature) or self.extension(feature) is not None

    # ---- geometry and tessellation stages (glsl/stages.py)
    def stage_support(self, stage: str) -> bool:
        """Whether this target has geometry / tessellation shaders at all."""
        if stage == "geometry":
            return self.version >= (320 if self.es else 150) or bool(self.geometry_ext)
        if stage in ("tess_control", "tess_eval"):
            return self.version >= (320 if self.es else 400)
        return True

    def stage_needs(self, stage: str) -> str:
        if self.es:
            return "ES 3.2"
        return "GLSL 1.50" if stage == "geometry" else "GLSL 4.00"

    @property
    def varying_locations(self) -> str:
        """layout(location = n) on varyings: "core" (desktop 4.10+, ES 3.10+), the extension that gives
        them on the targets new with geometry/tessellation (150, 400), else "" (330 and older keep
        name matching, as cgc's GLSL does). Geometry and tessellation stages always locate them."""
        if self.version >= (310 if self.es else 410):
            return "core"
        return SSO if not self.es and self.name in ("150", "400") else ""

    @property
    def geometry_ext(self) -> str:
        """GLSL 1.x geometry shaders go through GL_EXT_geometry_shader4, as cgc's glslg writes them."""
        return GEOMETRY_SHADER4 if not self.es and self.version < 150 else ""

    @property
    def glsl_name(self) -> str:
        return version_name(self.version, self.es)

    def version_line(self) -> str:
        if self.es and self.version == 100:
            return "#version 100"
        if self.es:
            return f"#version {self.version} es"
        return f"#version {self.version}" + (f" {self.profile}" if self.profile and self.version >= 150 else "")

    # ---- shorthands the writer reads often
    in_out = _Has("in_out")
    frag_out_variable = _Has("frag_out_variable")
    layout_locations = _Has("layout_locations")
    modern_texture = _Has("modern_texture")
    non_square_matrices = _Has("non_square_matrices")
    array_constructors = _Has("array_constructors")
    integer_ops = _Has("integer_ops")
    builtin_round = _Has("builtins_130")
    mix_bvec = _Has("mix_bvec")
    transpose = _Has("transpose")
    texture_rect = _Has("texture_rect", available=True)
    texture_1d = _Has("texture_1d")
    texture_3d = _Has("texture_3d")
    shadow_samplers = _Has("shadow_samplers")
    const_global_arrays = _Has("const_global_arrays")
    matrix_from_matrix = _Has("matrix_from_matrix")
    uniform_initializers = _Has("uniform_initializers")
    precision = _Has("precision")
    # explicit-LOD names: texture2DLod (ARB_shader_texture_lod) / texture2DLodEXT (EXT_shader_texture_lod)
    frag_lod_suffix = property(lambda self: "EXT" if self.es else "")
    grad_suffix = property(lambda self: "EXT" if self.es else "ARB")

    @property
    def extensions(self) -> dict:
        """feature -> the #extension line this target needs for it (features it lacks in core)."""
        return {n: ext for n in FEATURES if (ext := self.extension(n)) is not None}


TARGETS = {t.name: t for t in (
    Target("110", 110),
    Target("120", 120),
    Target("150", 150, profile="core"),   # geometry shaders' first core version
    Target("330", 330, profile="core"),
    Target("400", 400, profile="core"),   # tessellation shaders' first version
    Target("450", 450, profile="core"),
    Target("300es", 300, es=True),
    Target("320es", 320, es=True),        # ES 3.2: geometry and tessellation shaders
    Target("100es", 100, es=True),        # OpenGL ES 2.0 / WebGL 1
)}
SSO = "GL_ARB_separate_shader_objects"    # varying locations before GLSL 4.10
GEOMETRY_SHADER4 = "#extension GL_EXT_geometry_shader4 : require"
DEFAULT_TARGET = "330"

# ES precision for Cg's float bases: half -> mediump, fixed -> lowp.
PRECISION = {"float": "highp", "double": "highp", "half": "mediump", "fixed": "lowp", "int": "highp", "uint": "highp"}


def get(name: str) -> Target:
    return TARGETS[name]
