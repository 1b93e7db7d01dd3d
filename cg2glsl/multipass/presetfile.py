"""Read a preset file for the renderer.

The preset format belongs to :mod:`cg2glsl.preset`; until that parser is importable this
module reads the subset the renderer needs (``key = value`` lines, quotes, ``#`` comments,
backslash paths), with the same attribute names.
"""
from __future__ import annotations

import os
import re
from types import SimpleNamespace

from .chain import Chain, ChainError, SCALE_TYPES, WRAP_MODES, chain_from_preset

_LINE = re.compile(r'^\s*([A-Za-z_][\w.]*)\s*=\s*(?:"([^"]*)"|([^#]*?))\s*(?:#.*)?$')


def load_chain(path: str) -> Chain:
    """Parse a .cgp / .glslp and plan its rendering (ChainError: file, line and reason)."""
    try:
        preset = parse(path)
    except ChainError:
        raise
    except Exception as e:  # the parser's PresetError: file:line: message
        raise ChainError(str(e)) from None
    return chain_from_preset(preset, path)


def parse(path: str):
    try:
        from ..preset import parse_cgp  # the full parser, where it exists
    except ImportError:
        return _parse_minimal(path)
    return parse_cgp(path)


def _read_conf(path: str) -> dict:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise ChainError(f"{path}: cannot read the preset: {e.strerror or e}") from None
    conf = {}
    for n, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        m = _LINE.match(line)
        if not m:
            raise ChainError(f"{path}:{n}: expected 'key = value'")
        conf[m.group(1)] = (m.group(2) if m.group(2) is not None else m.group(3), n)
    return conf


def _bool(v):
    return None if v is None else v[0].strip().lower() in ("true", "1", "yes", "on")


def _parse_minimal(path: str):
    conf = _read_conf(path)

    def get(key):
        return conf.get(key)

    def num(key, kind=float, default=None):
        v = get(key)
        if v is None:
            return default
        try:
            return kind(float(v[0])) if kind is int else kind(v[0])
        except ValueError:
            raise ChainError(f"{path}:{v[1]}: {key}: not a number: {v[0]!r}") from None

    n = num("shaders", int)
    if n is None:
        raise ChainError(f"{path}: no 'shaders' key")
    passes = []
    for i in range(n):
        src = get(f"shader{i}")
        if src is None:
            raise ChainError(f"{path}: shader{i} is missing")
        st = get(f"scale_type{i}")
        stx, sty = get(f"scale_type_x{i}") or st, get(f"scale_type_y{i}") or st
        for s in (stx, sty):
            if s is not None and s[0] not in SCALE_TYPES:
                raise ChainError(f"{path}:{s[1]}: unknown scale type {s[0]!r}")
        scale = num(f"scale{i}")
        wrap = get(f"wrap_mode{i}")
        if wrap is not None and wrap[0] not in WRAP_MODES:
            raise ChainError(f"{path}:{wrap[1]}: unknown wrap mode {wrap[0]!r}")
        scaled = stx is not None or sty is not None
        passes.append(SimpleNamespace(
            path=src[0].replace("\\", "/"),
            filter_linear=_bool(get(f"filter_linear{i}")),
            wrap_mode=wrap[0] if wrap else "clamp_to_border",
            mipmap_input=bool(_bool(get(f"mipmap_input{i}"))),
            alias=(get(f"alias{i}") or ("", 0))[0],
            float_framebuffer=bool(_bool(get(f"float_framebuffer{i}"))),
            srgb_framebuffer=bool(_bool(get(f"srgb_framebuffer{i}"))),
            scale_valid=scaled,
            scale_type_x=stx[0] if stx else "source",
            scale_type_y=sty[0] if sty else "source",
            scale_x=num(f"scale_x{i}", default=scale if scale is not None else 1.0),
            scale_y=num(f"scale_y{i}", default=scale if scale is not None else 1.0),
            frame_count_mod=num(f"frame_count_mod{i}", int, 0)))
    textures = []
    names = get("textures")
    for name in (names[0].split(";") if names else []):
        name = name.strip()
        if not name:
            continue
        p = get(name)
        if p is None:
            raise ChainError(f"{path}: texture {name!r} has no path")
        wrap = get(f"{name}_wrap_mode")
        textures.append(SimpleNamespace(
            name=name, path=p[0].replace("\\", "/"),
            linear=_bool(get(f"{name}_linear")),
            wrap_mode=wrap[0] if wrap and wrap[0] in WRAP_MODES else "clamp_to_border",
            mipmap=bool(_bool(get(f"{name}_mipmap")))))
    params = {}
    pnames = get("parameters")
    for name in (pnames[0].split(";") if pnames else []):
        name = name.strip()
        if name and get(name) is not None:
            params[name] = num(name)
    fb = get("feedback_pass")
    base = os.path.dirname(os.path.abspath(path))
    for x in passes + textures:
        x.path = os.path.normpath(os.path.join(base, x.path))
    for p in passes:
        if not os.path.isfile(p.path):
            raise ChainError(f"{path}: pass program {p.path} does not exist")
    return SimpleNamespace(passes=passes, textures=textures, parameters=params,
                           feedback_pass=int(fb[0]) if fb else None)
