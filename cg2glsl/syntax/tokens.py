"""Token passes between the lexer and the parser.

CgFX render state is set aside (drop_effect_state), `unsigned int` becomes one
type name, and Cg 3.x's `[precise]` becomes the `precise` qualifier, so the
grammar sees only the language it describes.
"""
from __future__ import annotations

from .lexer import Token

# CgFX effect files (.cgfx) wrap ordinary Cg functions in render state: techniques and
# passes (`VertexProgram = compile vp40 main_v(...)`), `sampler_state { ... }` initializers
# and `texture` declarations. None of it is GLSL's business, so the tokens are set aside
# before parsing and the programs inside translate like any other.
EFFECT_BLOCKS = {"technique", "technique10", "technique11"}
EFFECT_TEXTURE_TYPES = {"texture", "texture1D", "texture2D", "texture3D", "textureCUBE", "textureRECT",
                        # shader arrays: `vertexshader Torus[6] = { compile vp40 f(...), ... };`
                        "vertexshader", "pixelshader", "geometryshader", "fragmentshader",
                        "VertexShader", "PixelShader", "GeometryShader"}


def drop_effect_state(tokens: list[Token]) -> list[Token]:
    if not any(t.type == "IDENT" and (t in EFFECT_BLOCKS or t == "sampler_state" or t in EFFECT_TEXTURE_TYPES)
               for t in tokens):
        return tokens
    out: list[Token] = []
    depth = 0
    i = 0
    n = len(tokens)
    while i < n:
        t = tokens[i]
        at_top = depth == 0
        if at_top and t.type == "IDENT" and t in EFFECT_BLOCKS:
            i = _after_block(tokens, i)                 # technique NAME <...> { pass ... }
            continue
        if at_top and t.type == "IDENT" and t in EFFECT_TEXTURE_TYPES and i + 1 < n and tokens[i + 1].type == "IDENT":
            inner = 0                                    # texture decalTex <...> = ...;
            while i < n and not (tokens[i].type == "_SEMI" and inner == 0):
                inner += {"LBRACE": 1, "RBRACE": -1}.get(tokens[i].type, 0)
                i += 1
            i += 1
            continue
        if t.type == "EQUALS" and i + 1 < n and tokens[i + 1].type == "IDENT" and tokens[i + 1] == "sampler_state":
            i = _after_block(tokens, i + 1)              # sampler2D s = sampler_state { ... };
            continue
        if t.type == "LBRACE":
            depth += 1
        elif t.type == "RBRACE":
            depth -= 1
        out.append(t)
        i += 1
    return out


def _after_block(tokens: list[Token], i: int) -> int:
    """Index just past the brace block that starts at or after tokens[i]."""
    n = len(tokens)
    while i < n and tokens[i].type != "LBRACE":
        if tokens[i].type == "_SEMI":
            return i + 1
        i += 1
    depth = 0
    while i < n:
        if tokens[i].type == "LBRACE":
            depth += 1
        elif tokens[i].type == "RBRACE":
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return n


def merge_unsigned(tokens: list[Token]) -> list[Token]:
    """`unsigned int4` is one type: uint4."""
    out: list[Token] = []
    for t in tokens:
        prev = out[-1] if out else None
        if prev is not None and prev.type == "TYPE_NAME" and prev == "unsigned" and t.type == "TYPE_NAME" \
                and str(t).startswith("int"):
            out[-1] = Token("TYPE_NAME", "u" + str(t), prev.start_pos, None, None, None, None, t.end_pos)
            continue
        out.append(t)
    return out


def merge_precise(tokens: list[Token]) -> list[Token]:
    """`[precise] float3 w = ...` (Cg 3.x's attribute spelling) is the qualifier `precise`."""
    if not any(t.type == "QUALIFIER" and t == "precise" for t in tokens):
        return tokens
    out: list[Token] = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t.type == "_LBRACKET" and i + 2 < len(tokens) and tokens[i + 1].type == "QUALIFIER" \
                and tokens[i + 1] == "precise" and tokens[i + 2].type == "_RBRACKET":
            out.append(tokens[i + 1])
            i += 3
            continue
        out.append(t)
        i += 1
    return out
