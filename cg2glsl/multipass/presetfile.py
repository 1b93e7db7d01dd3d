"""Read a preset file (.cgp or .glslp) with cg2glsl's preset parser into the renderer's Chain."""
from __future__ import annotations

from .chain import Chain, ChainError, chain_from_preset


def load_chain(path: str) -> Chain:
    """Parse a .cgp / .glslp and plan its rendering (ChainError: file, line and reason)."""
    import os
    from ..preset import PresetError, parse_cgp
    if not os.path.isfile(path):
        raise ChainError(f"{path}: no such file")
    try:
        preset = parse_cgp(path)
    except PresetError as e:
        raise ChainError(str(e)) from None
    for p in preset.passes:
        if not os.path.isfile(p.path):
            raise ChainError(f"{path}: pass {p.index}: {p.shader}: no such file")
    for t in preset.textures:
        if not os.path.isfile(t.path):
            raise ChainError(f"{path}: look-up texture {t.name}: {t.value}: no such file")
    return chain_from_preset(preset, path)
