"""``cg2glsl render-preset PRESET --input IMAGE [--frames N] [--viewport WxH] [--param N=V]
[--via cgc] -o OUT.png`` as a function; the CLI wires it.

A ``.glslp`` renders as RetroArch's GL driver would. A ``.cgp`` is first converted by
cg2glsl (``cg2glsl preset``) into a temporary ``.glslp`` and rendered from that; with
``via="cgc"`` its passes are compiled by NVIDIA's cgc instead (the oracle of the tests).

Exit codes (exits.py): 0 written, 1 the preset cannot be rendered (the reason is printed: a pass
that does not translate or compile, a pass file or look-up texture missing ...), 2 usage (the preset
or the input image missing or unreadable, an impossible output path), 3 environment (no OpenGL
context, cgc missing for ``--via cgc``, the system refused to write).
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager

from .chain import Chain, ChainError
from .presetfile import load_chain
from .programs import CannotRender

DEFAULT_SCALE = 4          # viewport = input size x 4 unless given


@contextmanager
def converted(cgp_path: str, cache: dict | None = None):
    """The .cgp converted by cg2glsl (``cg2glsl preset``) into a temporary .glslp: yields its Chain.

    ``cache`` is the converter's translation cache (shared across presets that reuse passes)."""
    from ..outputs import OutputError
    from ..preset import convert, parse_cgp
    with tempfile.TemporaryDirectory(prefix="cg2glsl-preset-") as tmp:
        try:
            preset = parse_cgp(cgp_path)
            conv = convert(preset, tmp, validate=False, cache=cache)
        except (ChainError, OutputError):
            raise                # the temporary folder could not be written: the system's refusal (exit 3)
        except Exception as e:   # PresetError: file:line: message
            raise ChainError(str(e)) from None
        if not conv.ok:
            raise CannotRender("cg2glsl cannot convert the preset: " + conversion_error(conv))
        yield load_chain(conv.glslp)


def conversion_error(conv) -> str:
    """The first error of a failed conversion, as the compiler prints it (file:line:col: error: ...)."""
    from ..diagnostics import render
    for pfile in conv.passes:
        for d in pfile.diagnostics:
            if d.is_error:
                text = render(d, pfile.line_map, default_file=pfile.source).strip().splitlines()
                return text[0] if text else d.message
    for d in conv.diagnostics:
        if d.is_error:
            return d.message
    return "no .glslp written"


@contextmanager
def open_chain(path: str, via: str = "glsl", convert_cache: dict | None = None):
    """The Chain to render for ``path``: a .glslp as is, a .cgp through cgc or through cg2glsl."""
    ext = os.path.splitext(path)[1].lower()
    if ext == ".cgp" and via != "cgc":
        with converted(path, convert_cache) as chain:
            yield chain, "glsl"
        return
    chain = load_chain(path)
    if via == "cgc" and chain.kind != "cg":
        raise ChainError(f"{path}: --via cgc needs a preset of Cg passes (.cgp)")
    yield chain, ("cgc" if chain.kind == "cg" else "glsl")


def render_preset(path: str, input_path: str, *, frames: int = 1, viewport=None, params=None,
                  via: str = "glsl", scroll=(0, 0), texture_size: str = "pot", ctx=None,
                  program_cache=None, convert_cache=None):
    """Render ``path`` over ``frames`` frames of ``input_path``: a ChainResult."""
    from .render import ChainRenderer, load_frames
    imgs = load_frames(input_path, frames, scroll)
    if viewport is None:
        viewport = (imgs[0].shape[1] * DEFAULT_SCALE, imgs[0].shape[0] * DEFAULT_SCALE)
    if ctx is None:
        from ..render.harness import get_context
        ctx = get_context(330)
    with open_chain(path, via, convert_cache) as (chain, kind):
        r = ChainRenderer(ctx, chain, via=kind, params=params, texture_size=texture_size,
                          program_cache=program_cache)
        return r.run(imgs, tuple(viewport))


def render_preset_command(path, input_path, output, *, frames=1, viewport=None, params=None,
                          via="glsl", scroll=(0, 0), texture_size="pot") -> tuple[int, list[str]]:
    """(exit status, messages): 0 written, 1 the preset cannot be rendered, 2 usage (a missing or unreadable
    preset or input image), 3 environment (no OpenGL, cgc missing). The PNG is written through outputs.py
    (an OutputError propagates: the CLI prints it with its status); on any error nothing is written."""
    from ..exits import ENVIRONMENT, FAILED, OK, USAGE
    from ..outputs import Outputs
    from ..render.harness import RenderUnavailable
    from ..render.imgdiff import png_bytes
    from .render import load_frames
    if not os.path.isfile(path):
        return USAGE, [f"{path}: error: cannot read: no such file"]
    if os.path.splitext(path)[1].lower() not in (".cgp", ".glslp"):
        return USAGE, [f"{path}: error: not a preset (.cgp or .glslp)"]
    try:
        load_frames(input_path, 1)
    except ChainError as e:
        return USAGE, [f"error: {e}"]
    if via == "cgc":
        from ..compare.cgc import cgc_path
        if cgc_path() is None:
            return ENVIRONMENT, ["error: --via cgc: cgc (NVIDIA Cg Toolkit) is not installed; "
                                 "install nvidia-cg-toolkit (Debian non-free)"]
    try:
        res = render_preset(path, input_path, frames=frames, viewport=viewport, params=params, via=via,
                            scroll=scroll, texture_size=texture_size)
    except ChainError as e:
        return FAILED, [f"error: {e}"]
    except CannotRender as e:
        return (ENVIRONMENT if e.environment else FAILED), [f"{path}: cannot render: {e}"]
    except RenderUnavailable as e:
        return ENVIRONMENT, [f"{path}: cannot render: no OpenGL context: {e}"]
    with Outputs() as out:            # a missing folder is an error, as for every -o (README "Writing files")
        out.add(output, png_bytes(res.image))
    sizes = " -> ".join(f"{w}x{h}" for w, h in res.passes)
    h, w = res.image.shape[:2]
    return OK, [f"{output}: {w}x{h}, {len(res.frames)} frame(s), {len(res.passes)} pass(es) ({sizes})"] + \
        [f"note: {n}" for n in res.notes]


def parse_params(values) -> dict:
    out = {}
    for v in values or ():
        name, eq, num = v.partition("=")
        if not eq or not name.strip():
            raise ValueError(f"'{v}' is not NAME=VALUE")
        try:
            out[name.strip()] = float(num)
        except ValueError:
            raise ValueError(f"'{v}': {num!r} is not a number") from None
    return out


__all__ = ["Chain", "open_chain", "render_preset", "render_preset_command", "parse_params"]
