"""What the renderer needs to know about a preset: its passes, look-up textures and parameters.

A ``Chain`` is the render plan of a ``.cgp`` or ``.glslp``: per pass its program file and
RetroArch's settings (scale rules, framebuffer format, filtering of its *input*, wrap mode,
mipmaps, frame_count_mod, alias), the look-up textures, the preset's parameter overrides
and the feedback pass. ``chain_from_preset`` builds it from the preset model of
:mod:`cg2glsl.preset` (``presetfile.load_chain`` reads a preset file into one).

Defaults are RetroArch's (gfx/video_shader_parse.c): a pass without ``scale_type`` renders
at 1x its source, or at the viewport when it is the last pass; ``scale`` defaults to 1;
an axis without its own type follows ``scale_type`` or else ``source``; wrap mode
``clamp_to_border``; look-up textures filter linearly unless ``NAME_linear = false``.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

SCALE_TYPES = ("source", "viewport", "absolute")
WRAP_MODES = ("clamp_to_border", "clamp_to_edge", "repeat", "mirrored_repeat")
MAX_PASSES = 26          # RetroArch's GFX_MAX_SHADERS
MAX_PREV = 7             # PREV, PREV1 .. PREV6


class ChainError(Exception):
    """The preset cannot be rendered (unreadable, malformed, missing file ...): file and reason."""


@dataclass
class PassSpec:
    path: str                             # the pass's program (.cg or .glsl), absolute
    filter_linear: bool | None = None     # how this pass samples its input; None: the default
    wrap_mode: str = "clamp_to_border"    # of this pass's input
    mipmap_input: bool = False
    alias: str = ""
    float_framebuffer: bool = False       # this pass's output
    srgb_framebuffer: bool = False
    scale_type_x: str | None = None       # None: no scale given
    scale_type_y: str | None = None
    scale_x: float = 1.0                  # a factor, or pixels for "absolute"
    scale_y: float = 1.0
    frame_count_mod: int = 0

    @property
    def scaled(self) -> bool:
        return self.scale_type_x is not None or self.scale_type_y is not None


@dataclass
class LutSpec:
    name: str
    path: str
    linear: bool = True
    wrap_mode: str = "clamp_to_border"
    mipmap: bool = False


@dataclass
class Chain:
    path: str
    passes: list[PassSpec]
    luts: list[LutSpec] = field(default_factory=list)
    parameters: dict[str, float] = field(default_factory=dict)   # the preset's overrides
    feedback_pass: int | None = None

    @property
    def kind(self) -> str:
        """'cg' or 'glsl': the language of the pass programs."""
        exts = {os.path.splitext(p.path)[1].lower() for p in self.passes}
        return "cg" if exts <= {".cg"} else "glsl"


# ----------------------------------------------------------------------------- parameters

_PRAGMA = re.compile(r'^\s*#pragma\s+parameter\s+(\w+)\s+"[^"]*"\s+([-+.\deE]+)', re.M)


def pragma_parameters(text: str) -> dict[str, float]:
    """``#pragma parameter NAME "desc" default min max step`` lines -> {NAME: default}."""
    out = {}
    for m in _PRAGMA.finditer(text):
        try:
            out.setdefault(m.group(1), float(m.group(2)))
        except ValueError:
            continue
    return out


def parameter_values(chain: Chain, overrides: dict[str, float] | None = None) -> dict[str, float]:
    """Every parameter the passes declare at its default, then the preset's and the caller's values."""
    values: dict[str, float] = {}
    for p in chain.passes:
        try:
            with open(p.path, encoding="utf-8", errors="replace") as f:
                text = f.read()
        except OSError:
            continue
        for k, v in pragma_parameters(text).items():
            values.setdefault(k, v)
    for src in (chain.parameters, overrides or {}):
        for k, v in src.items():
            values[k] = float(v)
    return values


# ----------------------------------------------------------------------------- from the preset model

def chain_from_preset(preset, path: str) -> Chain:
    """The render plan of a parsed preset (cg2glsl.preset's ``Preset``)."""
    passes = []
    for p in preset.passes:
        scaled = bool(p.scale_valid)
        passes.append(PassSpec(
            path=os.path.normpath(p.path), filter_linear=p.filter_linear, wrap_mode=p.wrap_mode,
            mipmap_input=bool(p.mipmap_input), alias=p.alias or "",
            float_framebuffer=bool(p.float_framebuffer), srgb_framebuffer=bool(p.srgb_framebuffer),
            scale_type_x=p.scale_type_x if scaled else None, scale_type_y=p.scale_type_y if scaled else None,
            scale_x=float(p.scale_x), scale_y=float(p.scale_y), frame_count_mod=int(p.frame_count_mod or 0)))
    luts = [LutSpec(t.name, os.path.normpath(t.path), t.linear is not False, t.wrap_mode, bool(t.mipmap))
            for t in preset.textures]
    params = {k: float(v) for k, v in preset.parameters.items()}
    return Chain(os.path.abspath(path), passes, luts, params, preset.feedback_pass)
