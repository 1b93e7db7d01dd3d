"""The harness's GL context: creation (headless EGL), a shared one, which targets it runs; errors."""
from __future__ import annotations

import os
import weakref
from typing import Any

# ----------------------------------------------------------------------------- errors

class RenderError(Exception):
    """Base class of everything the harness raises on purpose."""


class RenderUnavailable(RenderError):
    """No usable OpenGL / EGL context on this machine (tests should skip)."""


class ShaderError(RenderError):
    """A GLSL program failed to compile or link; the message has the driver's log."""


class BindingError(RenderError, ValueError):
    """Inputs do not fit the programs: missing uniform, semantic, texture, varying ..."""


# ----------------------------------------------------------------------------- context

def create_context(require: int = 330, *, backend: str = "egl", device_index: int | None = None,
                   **kwargs: Any):
    """A new standalone (headless) moderngl context, GL >= ``require`` (core profile).

    ``device_index`` picks the EGL device (default: env ``CG2GLSL_EGL_DEVICE`` or 0).
    Raises :class:`RenderUnavailable` when moderngl, EGL or a GL driver is missing.
    """
    try:
        import moderngl
    except Exception as exc:  # pragma: no cover - depends on the machine
        raise RenderUnavailable(f"moderngl is not importable: {exc}") from exc
    if device_index is None and os.environ.get("CG2GLSL_EGL_DEVICE"):
        device_index = int(os.environ["CG2GLSL_EGL_DEVICE"])
    if device_index is not None and backend == "egl":
        kwargs["device_index"] = device_index
    try:
        ctx = moderngl.create_standalone_context(require=require, backend=backend, **kwargs)
    except Exception as exc:
        raise RenderUnavailable(
            f"cannot create a standalone OpenGL {require // 100}.{require % 100 // 10} context "
            f"with backend {backend!r}: {type(exc).__name__}: {exc}") from exc
    return ctx


_shared_ctx = None


def get_context(require: int = 330):
    """A process-wide shared context (created on first use, then reused)."""
    global _shared_ctx
    if _shared_ctx is None or _shared_ctx.version_code < require:
        _shared_ctx = create_context(require=require)
    return _shared_ctx


_targets_cache: "weakref.WeakKeyDictionary[Any, frozenset]" = weakref.WeakKeyDictionary()


def probe_sources(target: str) -> tuple[str, str]:
    """A minimal vertex/fragment pair written for one target (its #version line, in/out or
    attribute/varying, precision): the programs supported_targets links."""
    from ..glsl.targets import TARGETS
    tg = TARGETS[target]
    head = tg.version_line() + "\n" + ("precision highp float;\n" if tg.precision else "")
    if tg.in_out:
        loc = "layout(location = 0) " if tg.layout_locations else ""
        vs = f"{head}{loc}in vec4 p;\nout vec4 cg_Color0;\nvoid main() {{ cg_Color0 = p; gl_Position = p; }}\n"
        fs = f"{head}in vec4 cg_Color0;\n{loc}out vec4 o;\nvoid main() {{ o = cg_Color0; }}\n"
    else:
        vs = f"{head}attribute vec4 p;\nvarying vec4 cg_Color0;\nvoid main() {{ cg_Color0 = p; gl_Position = p; }}\n"
        fs = f"{head}varying vec4 cg_Color0;\nvoid main() {{ gl_FragColor = cg_Color0; }}\n"
    return vs, fs


def supported_targets(ctx) -> frozenset:
    """Which targets of glsl/targets.py this context compiles and links (probed once, cached).
    Mesa's desktop core context takes the ES versions too (GL_ARB_ES3_2_compatibility)."""
    try:
        return _targets_cache[ctx]
    except KeyError:
        pass
    from ..glsl.targets import TARGETS
    ok = set()
    for target in TARGETS:
        vs, fs = probe_sources(target)
        try:
            prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        except Exception:
            continue
        prog.release()
        ok.add(target)
    result = frozenset(ok)
    _targets_cache[ctx] = result
    return result

