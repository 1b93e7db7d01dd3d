"""One RetroArch GLSL pass file from a Cg pass: both stages, one file.

RetroArch compiles a `.glsl` pass twice, each time prepending
`#version N` (its context's), then `#define VERTEX` or `#define FRAGMENT`,
`#define PARAMETER_UNIFORM` and `#define <ALIAS>_ALIAS` lines, after blanking
the `#pragma parameter` lines (shader_glsl.c). So the file holds

    #pragma parameter ...                (read by RetroArch's menu)
    #if defined(VERTEX)
      COMPAT_ macros for >= 1.30 / older, parameter uniforms, the vertex program
    #elif defined(FRAGMENT)
      COMPAT_ macros, ES precision, parameter uniforms, the fragment program
    #endif

The portable target (`retroarch`) writes each stage with GLSL ES 1.00's
feature set in legacy spelling; SPELLING turns the few version-dependent
words into the COMPAT_ macros RetroArch's converted shaders use. Words are
replaced in code only (never in comments); they cannot be user names, which
the writer renames away from GLSL's reserved words.
"""
from __future__ import annotations

import re

HEADER_MARK = "// Translated from Cg by cg2glsl:"

# legacy word -> (macro, GLSL >= 1.30 spelling, older desktop spelling, older ES spelling)
SPELLING = {
    "vertex": {
        "attribute": ("COMPAT_ATTRIBUTE", "in", "attribute", "attribute"),
        "varying": ("COMPAT_VARYING", "out", "varying", "varying"),
        "texture2D": ("COMPAT_TEXTURE", "texture", "texture2D", "texture2D"),
        "texture2DProj": ("COMPAT_TEXTURE_PROJ", "textureProj", "texture2DProj", "texture2DProj"),
        "texture2DLod": ("COMPAT_TEXTURE_LOD", "textureLod", "texture2DLod", "texture2DLod"),
        "textureCube": ("COMPAT_TEXTURE_CUBE", "texture", "textureCube", "textureCube"),
    },
    "fragment": {
        "varying": ("COMPAT_VARYING", "in", "varying", "varying"),
        "texture2D": ("COMPAT_TEXTURE", "texture", "texture2D", "texture2D"),
        "texture2DProj": ("COMPAT_TEXTURE_PROJ", "textureProj", "texture2DProj", "texture2DProj"),
        "textureCube": ("COMPAT_TEXTURE_CUBE", "texture", "textureCube", "textureCube"),
        "texture2DLodEXT": ("COMPAT_TEXTURE_LOD", "textureLod", "texture2DLod", "texture2DLodEXT"),
        "texture2DGradEXT": ("COMPAT_TEXTURE_GRAD", "textureGrad", "texture2DGradARB", "texture2DGradEXT"),
        "gl_FragColor": ("FragColor", None, "gl_FragColor", "gl_FragColor"),
    },
}
# what an older version needs for a macro: (desktop extension, ES extension)
EXTENSIONS = {
    "COMPAT_TEXTURE_LOD": ("GL_ARB_shader_texture_lod", "GL_EXT_shader_texture_lod"),
    "COMPAT_TEXTURE_GRAD": ("GL_ARB_shader_texture_lod", "GL_EXT_shader_texture_lod"),
}
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


def respell(text: str, stage: str) -> tuple[str, list[str]]:
    """Legacy words -> COMPAT_ macros in code (not comments); returns the text and the macros used."""
    table = SPELLING[stage]
    word = re.compile(r"\b(" + "|".join(sorted(table, key=len, reverse=True)) + r")\b")
    used: list[str] = []

    def sub(m):
        macro = table[m.group(1)][0]
        if macro not in used:
            used.append(macro)
        return macro

    out, at = [], 0
    for m in _COMMENT.finditer(text):
        out.append(word.sub(sub, text[at:m.start()]))
        out.append(m.group(0))
        at = m.end()
    out.append(word.sub(sub, text[at:]))
    return "".join(out), used


def preamble(stage: str, macros: list[str], derivatives: bool) -> list[str]:
    """The COMPAT_ definitions for >= 1.30 and older versions, ES precision, COMPAT_PRECISION."""
    rows = {v[0]: v for v in SPELLING[stage].values()}
    new = [f"#define {m} {rows[m][1]}" for m in macros if rows[m][1]]
    old_desktop, old_es, both = [], [], []
    for m in macros:
        _, _, desk, es = rows[m]
        ext = EXTENSIONS.get(m)
        if desk != es or ext:
            if ext:
                for lines, e in ((old_desktop, ext[0]), (old_es, ext[1])):
                    line = f"#extension {e} : require"
                    if line not in lines:
                        lines.insert(0, line)
            old_desktop.append(f"#define {m} {desk}")
            old_es.append(f"#define {m} {es}")
        else:
            both.append(f"#define {m} {desk}")
    out = ["#if __VERSION__ >= 130", *new, "#else"]
    if old_desktop or old_es:
        out += ["#ifdef GL_ES", *old_es, "#else", *old_desktop, "#endif"]
    out += [*both, "#endif"]
    if derivatives:
        out += ["#if defined(GL_ES) && __VERSION__ < 300", "#extension GL_OES_standard_derivatives : enable",
                "#endif"]
    # COMPAT_PRECISION: the precision of the uniforms both stages declare (and of the parameters), the
    # same in both stages: highp where the fragment stage has it (GL_FRAGMENT_PRECISION_HIGH is defined
    # in both stages' languages), else mediump, the fragment stage's default float precision too
    out += [""] + COMPAT_PRECISION[:6] + (["precision COMPAT_PRECISION float;"] if stage == "fragment" else []) + \
        COMPAT_PRECISION[6:]
    if stage == "fragment":
        if "FragColor" in macros:
            out += ["", "#if __VERSION__ >= 130", "out vec4 FragColor;", "#endif"]
    return out


COMPAT_PRECISION = ["#ifdef GL_ES", "#ifdef GL_FRAGMENT_PRECISION_HIGH", "#define COMPAT_PRECISION highp", "#else",
                    "#define COMPAT_PRECISION mediump", "#endif", "#else", "#define COMPAT_PRECISION", "#endif"]
# a global uniform declaration of a type that takes a precision (not a sampler, bool or struct)
_UNIFORM = re.compile(r"^uniform (?!(?:highp|mediump|lowp|COMPAT_PRECISION) )((?:[iu]?vec[234]|mat[234]|float|int)) (\w+)")


def uniform_names(body: list[str]) -> set[str]:
    return {m.group(2) for m in map(_UNIFORM.match, body) if m}


def qualify_uniforms(body: list[str], names: set[str]) -> list[str]:
    """`uniform vec2 InputSize;` -> `uniform COMPAT_PRECISION vec2 InputSize;` for the names given."""
    out = []
    for ln in body:
        m = _UNIFORM.match(ln)
        if m and m.group(2) in names:
            ln = f"uniform COMPAT_PRECISION {ln[len('uniform '):]}"
        out.append(ln)
    return out


def split_stage(text: str, header_lines: int) -> tuple[list[str], list[str], list[str]]:
    """A writer output -> (its directives before the body: #version/#extension/precision, the
    body, the extensions it asked for). `header_lines`: lines of the author's header comment
    the writer put after its mark, dropped here (the pass file prints it once)."""
    lines = text.rstrip("\n").split("\n")
    head, exts = [], []
    i = 0
    while i < len(lines) and not lines[i].startswith(HEADER_MARK):
        ln = lines[i]
        if ln.startswith("#extension"):
            exts.append(ln)
        elif ln.strip() and not ln.startswith("#version"):
            head.append(ln)
        i += 1
    body = lines[i + 1:]
    if header_lines and body and not body[0].strip():
        body = body[1 + header_lines:]
    # the writer keeps the #pragma parameter lines; the pass file prints them once, on top
    body = [ln for ln in body if not ln.startswith("#pragma parameter ")]
    while body and not body[0].strip():
        body.pop(0)
    return head, body, exts


def parameter_block(names: list[str], defaults: dict[str, str]) -> list[str]:
    if not names:
        return []
    out = ["#ifdef PARAMETER_UNIFORM"]
    out += [f"uniform COMPAT_PRECISION float {n};" for n in names]
    out += ["#else"]
    out += [f"#define {n} {defaults[n]}" for n in names]
    out += ["#endif"]
    return out


def take_parameter_uniforms(body: list[str], names: set[str]) -> list[str]:
    """Drop the stage's own `uniform float NAME;` lines of #pragma parameters (the block declares them)."""
    rx = re.compile(r"^uniform (?:highp |mediump |lowp )?float (\w+);")
    out = []
    for ln in body:
        m = rx.match(ln)
        if m and m.group(1) in names:
            continue
        out.append(ln)
    return out
