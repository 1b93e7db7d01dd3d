"""RetroArch shader presets: `.cgp` -> `.glslp` conversion.

    from cg2glsl.preset import parse_cgp, convert
    pre = parse_cgp("crt/crt-geom.cgp")            # Preset: passes, textures, parameters
    report = convert(pre, "out/crt")               # writes out/crt/crt-geom.glslp + one .glsl per pass

`model` reads and writes the preset format; `convert` translates each
distinct pass program into RetroArch's one-file GLSL format (both stages
under `#if defined(VERTEX)` / `#elif defined(FRAGMENT)`).
"""
from .model import Pass, Preset, PresetError, Texture, parse_cgp, write_preset_text  # noqa: F401
from .convert import Conversion, PassFile, convert, translate_pass, validate_pass_files  # noqa: F401
