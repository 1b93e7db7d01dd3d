"""GLSL spellings that cgc accepts in Cg source, with the Cg meaning cgc gives them.

Probed with cgc 3.1: tests/compare/test_glsl_spellings.py pins each type name against cgc's own
reflection, tests/in/glsl_spellings.cg draws the functions against cgc.
Types: vecN, ivecN, uvecN, bvecN, dvecN, matN, matNxM, dmat... are the Cg
types of the same shape; `matNxM` is Cg's N rows by M columns (`mat2x3` is a
`float2x3`) and `mat2(1)` smears the scalar like `float2x2(1)`, unlike GLSL's
identity. Not accepted by cgc: vec1, mat1, imatN, `texture2D()`/`texture()`
as functions (Cg reads them as the texture types).
"""
from __future__ import annotations

GLSL_TYPE_ALIASES: dict[str, str] = {}
for _g, _b in (("", "float"), ("i", "int"), ("u", "uint"), ("b", "bool"), ("d", "double")):
    for _n in "234":
        GLSL_TYPE_ALIASES[f"{_g}vec{_n}"] = f"{_b}{_n}"
for _g, _b in (("", "float"), ("d", "double")):
    for _n in "234":
        GLSL_TYPE_ALIASES[f"{_g}mat{_n}"] = f"{_b}{_n}x{_n}"
        for _m in "234":
            GLSL_TYPE_ALIASES[f"{_g}mat{_n}x{_m}"] = f"{_b}{_n}x{_m}"
