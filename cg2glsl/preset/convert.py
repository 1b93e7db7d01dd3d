"""Convert a parsed `.cgp` preset into a `.glslp` and one RetroArch `.glsl` per distinct pass.

    conv = convert(parse_cgp("crt/crt-geom.cgp"), "out")
    conv.ok, conv.files          # {output path: text or bytes}, written unless an error

Each pass program is translated once per distinct (file, alias set), its two
entries `main_vertex` / `main_fragment` with RetroArch's naming profile
(glsl/retroarch.py) and assembled into one file (passfile.py); every stage is
then checked with glslangValidator under each header RetroArch may prepend.
Look-up textures are copied so the layout (and every relative path in the
preset) stays valid. On any error nothing of that preset is written.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, Severity
from . import passfile as pf
from .model import Preset, write_preset_text

ENTRIES = (("main_vertex", "vertex"), ("main_fragment", "fragment"))
PORTABLE = "retroarch"
# the #version lines RetroArch prepends (shader_glsl.c: the context's version; GLES 2 / GLES 3)
HEADERS = {PORTABLE: ("#version 110", "#version 130", "#version 100", "#version 300 es"),
           "110": ("#version 110",), "120": ("#version 120",), "330": ("#version 330",),
           "450": ("#version 450",), "100es": ("#version 100",), "300es": ("#version 300 es",)}
TARGETS = tuple(HEADERS)
_PRAGMA_PARAMETER = re.compile(r'^\s*parameter\s+(\w+)\s+"([^"]*)"\s+(\S+)(.*)$')


@dataclass
class PassFile:
    source: str                          # the .cg file
    target: str
    aliases: tuple = ()
    text: str | None = None
    diagnostics: list = field(default_factory=list)
    line_map: object = None
    validated: bool = False
    stage_texts: dict = field(default_factory=dict)   # stage -> (start line of the stage's code, text)

    @property
    def ok(self) -> bool:
        return self.text is not None and not any(d.is_error for d in self.diagnostics)


@dataclass
class Conversion:
    preset: Preset
    glslp: str                           # output path of the .glslp
    files: dict = field(default_factory=dict)          # output path -> str | bytes
    passes: list = field(default_factory=list)         # PassFile per pass, in pass order
    diagnostics: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics) and all(p.ok for p in self.passes)


def glsl_name(path: str) -> str:
    root, _ = os.path.splitext(path)
    return root + ".glsl"


def pass_key(path, target, aliases, luts) -> tuple:
    """What a pass's translation depends on: the program, the target, the preset's aliases and LUT ids."""
    return (os.path.realpath(path), target, tuple(aliases), tuple(luts))


def translate_pass(path: str, *, target: str = PORTABLE, aliases=(), luts=()) -> PassFile:
    """One Cg pass program -> the text of its RetroArch .glsl (not validated, not written).

    `aliases`: the preset's pass aliases (each defines NAME_ALIAS, as RetroArch does); `luts`: its
    look-up texture ids (samplers of those names stay themselves, never the pass input)."""
    from ..compiler import Source
    from ..glsl.retroarch import RetroArchNaming
    from ..preprocess import MAX_SOURCE_BYTES
    from ..glsl.printer import comment_lines
    pfile = PassFile(path, target, tuple(aliases))
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_SOURCE_BYTES + 1)
    except OSError as e:
        pfile.diagnostics.append(Diagnostic(Severity.ERROR, f"cannot read pass program: {e.strerror or e}",
                                            file=path, code="io"))
        return pfile
    text = data.decode("utf-8", errors="replace")
    defines = {"PARAMETER_UNIFORM": "1", **{f"{a}_ALIAS": "1" for a in aliases}}
    src = Source(text, path, defines=defines)
    pfile.line_map = src.line_map
    stages = {}
    for entry, stage in ENTRIES:
        r = src.translate(entry, stage=stage, target=target, naming=RetroArchNaming(luts))
        pfile.diagnostics += [d for d in r.diagnostics if d not in pfile.diagnostics]
        if not r.ok:
            return pfile
        stages[stage] = r
    header = src.pre.header_comments if src.pre else []
    header_lines = [ln for t in header for ln in comment_lines(t)]
    pragmas = src.pre.pragmas if src.pre else []
    params, defaults, pragma_lines = [], {}, []
    for _file, _line, ptext in pragmas:
        m = _PRAGMA_PARAMETER.match(ptext)
        if m and m.group(1) not in defaults:
            params.append(m.group(1))
            defaults[m.group(1)] = m.group(3)
            pragma_lines.append(f"#pragma {ptext.strip()}")
    # a parameter becomes a uniform where the program declares it one (its PARAMETER_UNIFORM branch)
    uniform_params = [p for p in params if any(_declares_uniform(r.glsl, p) for r in stages.values())]
    out = list(header_lines)
    if out:
        out.append("")
    entries = ", ".join(e for e, _ in ENTRIES)
    out.append(f"// Translated from Cg by cg2glsl for RetroArch: {os.path.basename(path)} ({entries}).")
    out.append("// RetroArch prepends #version, then #define VERTEX or FRAGMENT, and PARAMETER_UNIFORM.")
    if pragma_lines:
        out += ["", *pragma_lines]
    parts = {}
    for _entry, stage in ENTRIES:
        head, body, exts = pf.split_stage(stages[stage].glsl, len(header_lines))
        parts[stage] = head, pf.take_parameter_uniforms(body, set(uniform_params)), exts
    if target == PORTABLE:
        # a uniform both stages declare must have one precision in both (ES links check it)
        shared = set.intersection(*(pf.uniform_names(b) for _h, b, _e in parts.values()))
        for stage, (head, body, exts) in parts.items():
            parts[stage] = head, pf.qualify_uniforms(body, shared), exts
    for k, (entry, stage) in enumerate(ENTRIES):
        head, body, exts = parts[stage]
        out += ["", "#if defined(VERTEX)" if k == 0 else "#elif defined(FRAGMENT)", ""]
        if target == PORTABLE:
            code, macros = pf.respell("\n".join(body), stage)
            derivs = any("standard_derivatives" in e for e in exts)
            out += pf.preamble(stage, macros, derivs)
        else:
            code = "\n".join(body)
            out += exts + head
            out += ["#ifdef GL_ES", "#define COMPAT_PRECISION mediump", "#else", "#define COMPAT_PRECISION",
                    "#endif"]
        block = pf.parameter_block(uniform_params, defaults)
        if block:
            out += ["", *block]
        out += [""]
        pfile.stage_texts[stage] = len(out) + 1
        out += code.split("\n")
    out += ["", "#endif"]
    pfile.text = "\n".join(out) + "\n"
    return pfile


def _declares_uniform(glsl: str, name: str) -> bool:
    return re.search(rf"^uniform (?:\w+ )?float {re.escape(name)};", glsl, re.M) is not None


def compile_units(pfile: PassFile) -> list[tuple[str, str, int]]:
    """(stage, text, lines prepended) for each stage and header RetroArch may compile the pass with."""
    units = []
    # RetroArch blanks `#pragma parameter` lines before compiling (their quotes are not GLSL)
    body = re.sub(r"(?m)^[ \t]*#pragma parameter[^\n]*", "", pfile.text)
    defines = "".join(f"#define {a}_ALIAS\n" for a in pfile.aliases)
    for header in HEADERS[pfile.target]:
        for _entry, stage in ENTRIES:
            pre = f"{header}\n#define {stage.upper()}\n#define PARAMETER_UNIFORM\n{defines}"
            units.append((stage, pre + body, pre.count("\n"), header))
    return units


def validate_pass_files(pfiles: list[PassFile]) -> None:
    """glslangValidator over every stage x header of every pass file, in one process."""
    from ..tools import glslang
    todo = [p for p in pfiles if p.ok and not p.validated]
    items, owners = [], []
    for p in todo:
        for stage, text, offset, header in compile_units(p):
            items.append((stage, text))
            owners.append((p, stage, offset, header))
    results = glslang.validate_many(items) if items else []
    for (p, stage, offset, header), v in zip(owners, results):
        p.validated = True
        if v.failure:
            p.diagnostics.append(Diagnostic(Severity.ERROR, v.failure, file=p.source, code="validator"))
            continue
        for m in v.messages:
            if m.severity != "error":
                continue
            line = (m.line - offset) if m.line else None
            text_line = p.text.split("\n")[line - 1].strip() if line and 0 < line <= p.text.count("\n") else ""
            p.diagnostics.append(Diagnostic(
                Severity.ERROR, f"internal error: the {stage} stage does not compile under '{header}': {m.text}",
                notes=[f"generated GLSL line {line}: {text_line}",
                       "cg2glsl produced GLSL that glslangValidator rejects: this is a cg2glsl bug, please "
                       "report it with this input"], file=p.source, code="internal"))
    # ES links: a uniform both stages declare must have one precision (desktop GLSL ignores precision)
    for p in todo:
        if any(d.is_error for d in p.diagnostics):
            continue
        units = compile_units(p)
        for header in HEADERS[p.target]:
            if not header.startswith("#version 100") and not header.endswith(" es"):
                continue
            vs, fs = ([t for st, t, _o, h in units if h == header and st == stage][0] for stage in ("vertex", "fragment"))
            v = glslang.link(vs, fs)
            if v.failure or not v.ok:
                why = v.failure or "; ".join(m.text for m in v.messages if m.severity == "error")
                p.diagnostics.append(Diagnostic(
                    Severity.ERROR, f"internal error: the stages do not link under '{header}': {why[:500]}",
                    notes=["cg2glsl produced GLSL that glslangValidator rejects: this is a cg2glsl bug, please "
                           "report it with this input"], file=p.source, code="validator" if v.failure else "internal"))
                break
    for p in todo:
        if any(d.is_error for d in p.diagnostics):
            p.text = None


def layout_base(pre: Preset) -> str:
    """The folder whose layout the output keeps: the one holding the preset and everything it names."""
    paths = [os.path.dirname(pre.path)] + [os.path.dirname(p.path) for p in pre.passes] + \
            [os.path.dirname(t.path) for t in pre.textures] + [os.path.dirname(r) for r in pre.references]
    return os.path.commonpath([os.path.abspath(p) for p in paths])


def convert(pre: Preset, out_dir: str, *, target: str = PORTABLE, base: str | None = None,
            validate: bool = True, write: bool = True, cache: dict | None = None,
            references: bool = True) -> Conversion:
    """Translate a preset's passes, build its .glslp; write everything under out_dir unless an error.

    The presets it names in `#reference` lines are converted with it (their .glslp beside the
    .glsl passes), so the written `#reference "x.glslp"` lines name files that exist."""
    if target not in HEADERS:
        raise ValueError(f"unknown target '{target}' (choose from {', '.join(TARGETS)})")
    referenced = []
    if references:
        from .model import PresetError, parse_cgp
        for ref in dict.fromkeys(pre.references):          # nested ones included, each once
            try:
                referenced.append(parse_cgp(ref))
            except PresetError as e:
                conv = Conversion(pre, "")
                conv.diagnostics += [e.diagnostic, Diagnostic(
                    Severity.ERROR, f"preset not converted: the preset it references ({ref}) does not parse on "
                    "its own", file=pre.path, code="preset")]
                return conv
    base = os.path.abspath(base or os.path.commonpath([layout_base(q) for q in [pre, *referenced]]))
    out_dir = os.path.abspath(out_dir)

    def out_path(p):
        return os.path.join(out_dir, os.path.relpath(os.path.abspath(p), base))

    glslp = os.path.splitext(out_path(pre.path))[0] + ".glslp"
    conv = Conversion(pre, glslp)
    cache = {} if cache is None else cache
    aliases = tuple(pre.aliases)
    luts = tuple(sorted(t.name for t in pre.textures))
    from ..compiler import for_files
    for_files(len({os.path.realpath(p.path) for p in pre.passes}))    # passes share headers
    for p in pre.passes:
        key = pass_key(p.path, target, aliases, luts)
        if key not in cache:
            cache[key] = translate_pass(p.path, target=target, aliases=aliases, luts=luts)
        conv.passes.append(cache[key])
    if validate:
        validate_pass_files(conv.passes)
    for p, pf_ in zip(pre.passes, conv.passes):
        if not pf_.ok and not any(d.is_error for d in pf_.diagnostics):
            pf_.diagnostics.append(Diagnostic(Severity.ERROR, "pass did not translate", file=p.path))
    if not conv.ok:
        conv.diagnostics.append(Diagnostic(Severity.ERROR, "preset not converted: a pass did not translate",
                                           file=pre.path, code="preset"))
        return conv
    pass_values = {}
    for p, pf_ in zip(pre.passes, conv.passes):
        dest = glsl_name(out_path(p.path))
        conv.files[dest] = pf_.text
        pass_values[p.index] = os.path.relpath(dest, os.path.dirname(glslp)).replace(os.sep, "/")
    for t in pre.textures:
        with open(t.path, "rb") as fh:
            conv.files[out_path(t.path)] = fh.read()
    refs = {}
    for ln in pre.lines:
        if ln.reference is not None:
            ref = os.path.normpath(os.path.join(os.path.dirname(pre.path), ln.reference.replace("\\", "/")))
            new = os.path.splitext(out_path(ref))[0] + ".glslp"
            refs[ln.reference] = os.path.relpath(new, os.path.dirname(glslp)).replace(os.sep, "/")
    header = f"# Converted from {os.path.basename(pre.path)} by cg2glsl"
    conv.files[glslp] = write_preset_text(pre, pass_values, refs, header=header)
    for r in referenced:
        sub = convert(r, out_dir, target=target, base=base, validate=validate, write=False, cache=cache,
                      references=False)
        if not sub.ok:
            conv.passes += [p for p in sub.passes if p not in conv.passes]
            conv.diagnostics += sub.diagnostics + [Diagnostic(
                Severity.ERROR, f"preset not converted: the preset it references ({r.path}) does not convert",
                file=pre.path, code="preset")]
            return conv
        for dest, data in sub.files.items():
            if conv.files.setdefault(dest, data) != data:
                conv.diagnostics.append(Diagnostic(
                    Severity.ERROR, f"{dest} would be written differently for the referenced preset {r.path} "
                    "(its pass is compiled with other aliases or look-up textures)", file=pre.path, code="preset"))
                return conv
    for dest in conv.files:
        if os.path.commonpath([dest, out_dir]) != out_dir:      # the layout base guarantees it; stay sure
            conv.diagnostics.append(Diagnostic(Severity.ERROR, f"output {dest} would lie outside {out_dir}",
                                               file=pre.path, code="escape"))
            return conv
    if write:
        from ..outputs import write_all
        write_all(conv.files, create_under=out_dir)     # all or nothing; raises outputs.OutputError
    return conv
