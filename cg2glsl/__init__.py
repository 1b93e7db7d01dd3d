"""cg2glsl: NVIDIA Cg vertex and fragment programs to readable, validated GLSL.

    >>> import cg2glsl
    >>> r = cg2glsl.compile(src, path="shade.cg", entry="main", target="330")
    >>> r.ok, r.glsl, r.reflection

Pipeline (one module or folder per stage): preprocess.py -> syntax/ ->
sema/ -> glsl/ -> tools/glslang.py. See compiler.py.
"""
__version__ = "0.1.0"


def compile(text, **kwargs):
    """Translate one Cg entry point; see compiler.compile."""
    from .compiler import compile as _compile
    return _compile(text, **kwargs)
