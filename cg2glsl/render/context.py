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

_PROBE = {
    "110": ("#version 110\nattribute vec4 p;\nvarying vec4 cg_Color0;\n"
            "void main() { cg_Color0 = p; gl_Position = p; }\n",
            "#version 110\nvarying vec4 cg_Color0;\n"
            "void main() { gl_FragColor = cg_Color0; }\n"),
    "330": ("#version 330\nlayout(location = 0) in vec4 p;\nout vec4 cg_Color0;\n"
            "void main() { cg_Color0 = p; gl_Position = p; }\n",
            "#version 330\nin vec4 cg_Color0;\nlayout(location = 0) out vec4 o;\n"
            "void main() { o = cg_Color0; }\n"),
    "300es": ("#version 300 es\nlayout(location = 0) in vec4 p;\nout vec4 cg_Color0;\n"
              "void main() { cg_Color0 = p; gl_Position = p; }\n",
              "#version 300 es\nprecision highp float;\nin vec4 cg_Color0;\n"
              "layout(location = 0) out vec4 o;\nvoid main() { o = cg_Color0; }\n"),
}
# the others of the six: the same programs under their #version line
_PROBE["120"] = tuple(s.replace("#version 110", "#version 120") for s in _PROBE["110"])
_PROBE["450"] = tuple(s.replace("#version 330", "#version 450") for s in _PROBE["330"])
_PROBE["100es"] = tuple(s.replace("#version 110", "#version 100\nprecision highp float;") for s in _PROBE["110"])


def supported_targets(ctx) -> frozenset:
    """Which of the six targets ("110", "120", "330", "450", "300es", "100es") this context
    compiles and links (probed once, cached)."""
    try:
        return _targets_cache[ctx]
    except KeyError:
        pass
    ok = set()
    for target, (vs, fs) in _PROBE.items():
        try:
            prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        except Exception:
            continue
        prog.release()
        ok.add(target)
    result = frozenset(ok)
    _targets_cache[ctx] = result
    return result

