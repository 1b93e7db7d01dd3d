"""``cg2glsl compare FILE.cg --entry E [--stage S] [--vertex-entry V] [--target T] [-D ...] [-I ...]
[--heatmap PNG]`` as a function; the CLI wires it. With ``--vertex-entry`` the pair V + E is
linked and drawn (compare/pair.py).

Exit codes: 0 the two compilers agree, 1 they disagree or the program cannot be compared
(the text says precisely why), 2 usage errors, 3 cgc not installed or no OpenGL context (exits.py).
"""
from __future__ import annotations

import os

from ..preprocess import parse_defines
from .cgc import cgc_path
from .diff import AGREE, CANNOT, compare_source



def _defines(defines) -> dict:
    """-D values, parsed as translate parses them (`-D FOO` is FOO=1 for both compilers)."""
    if isinstance(defines, dict):
        return dict(defines)
    return parse_defines(defines or ())


def compare_command(path, entry, stage=None, target="330", defines=(), include_dirs=(),
                    heatmap_path=None, vertex_entry=None) -> tuple[int, str]:
    from ..exits import ENVIRONMENT
    if cgc_path() is None:
        return ENVIRONMENT, ("error: cgc (NVIDIA Cg Toolkit) is not installed, so there is nothing to compare with; "
                   "install nvidia-cg-toolkit (Debian non-free) and make sure `cgc` is on PATH")
    if not os.path.isfile(path):
        return 2, f"error: {path}: no such file"
    if stage not in (None, "vertex", "fragment"):
        return 2, f"error: --stage must be vertex or fragment, not {stage!r}"
    if vertex_entry and stage not in (None, "fragment"):
        return 2, "error: with --vertex-entry, --entry is the fragment program (--stage fragment or none)"
    target = str(target or "330")
    from ..glsl.targets import TARGETS
    if target not in TARGETS:
        return 2, f"error: --target must be one of {', '.join(TARGETS)}, not {target!r}"
    # cgc runs with -po version=330; ours is drawn for its own target, which the context must run
    # (Mesa's core context runs every one: the ES versions through GL_ARB_ES3_2_compatibility)
    try:
        from ..render.harness import get_context, supported_targets
        runs = target in supported_targets(get_context(330))
    except Exception as e:  # no GL context, driver trouble
        return ENVIRONMENT, f"{path}: {entry}: cannot compare: no OpenGL context: {e}"
    if not runs:
        return ENVIRONMENT, f"{path}: {entry}: cannot compare: this OpenGL context cannot run GLSL {target}"
    try:
        defs = _defines(defines)
    except ValueError as e:
        return 2, f"error: -D {e}"
    from ..inputs import read_source
    text = read_source(path)               # exits.CommandError (2) when unreadable
    if vertex_entry:
        return _pair(text, path, vertex_entry, entry, target, defs, tuple(include_dirs or ()), heatmap_path)
    try:
        c = compare_source(text, path, entry, stage, target, defs, tuple(include_dirs or ()))
    except Exception as e:  # no GL context, driver trouble
        from ..render.harness import RenderUnavailable
        if isinstance(e, RenderUnavailable):
            return ENVIRONMENT, f"{path}: {entry}: cannot compare: no OpenGL context: {e}"
        raise
    head = f"{path}: {entry} ({c.stage or 'unknown stage'}, target {target}): "
    if c.status == AGREE:
        lines = [head + "agrees with cgc: " + c.reason]
    elif c.status == CANNOT:
        lines = [head + "cannot compare: " + c.reason]
    else:
        lines = [head + "DISAGREES with cgc: " + c.reason]
    failed = _save_heatmap(lines, heatmap_path, c.heatmap, "only fragment comparisons that ran produce one")
    return failed or (0 if c.status == AGREE else 1), "\n".join(lines)


def _pair(text, path, vertex_entry, entry, target, defs, include_dirs, heatmap_path) -> tuple[int, str]:
    from ..exits import ENVIRONMENT
    from ..render.harness import RenderUnavailable
    from .pair import AGREE as PAIR_AGREE, CGC_FAULT, compare_pair
    try:
        c = compare_pair(text, path, vertex_entry, entry, target, defs, include_dirs)
    except RenderUnavailable as e:
        return ENVIRONMENT, f"{path}: {vertex_entry} + {entry}: cannot compare: no OpenGL context: {e}"
    head = f"{path}: {vertex_entry} + {entry} (vertex + fragment pair, target {target}): "
    link = {True: "cg2glsl's pair links; ", False: "", None: ""}[c.linked]
    if c.status == PAIR_AGREE:
        lines = [head + link + "agrees with cgc's pair: " + c.reason]
    elif c.status == CGC_FAULT:
        lines = [head + link + "cannot compare: cgc's pair is at fault: " + c.reason]
    elif c.status == "cannot compare":
        lines = [head + "cannot compare: " + c.reason]
    else:
        lines = [head + link + "DISAGREES with cgc's pair: " + c.reason]
    lines += [f"note: {n}" for n in c.notes]
    failed = _save_heatmap(lines, heatmap_path, c.heatmap, "only pairs that both drew produce one")
    return failed or (0 if c.status == PAIR_AGREE else 1), "\n".join(lines)


def _save_heatmap(lines: list, path, heatmap, why_none: str) -> int:
    """Write the heat map where one was asked for, saying so in `lines`; the exit code of a failed write."""
    if path and heatmap is not None:
        from ..outputs import OutputError
        from ..render.imgdiff import save_png
        try:
            save_png(path, heatmap)
        except OutputError as e:
            lines.append(str(e))
            return e.exit_code
        lines.append(f"heat map (cgc | cg2glsl | difference): {path}")
    elif path:
        lines.append(f"no heat map: {why_none}")
    return 0
