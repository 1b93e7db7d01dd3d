"""RetroArch shader presets (`.cgp`, `.glslp`): parse, model, write back.

A preset is RetroArch's config-file format: `key = value` lines, values
quoted or not, `#` comments (outside quotes), `#reference "other.cgp"` lines
that load another preset first. Every key of the format has a row in KEYS
below; the parsed `Preset` keeps both the resolved settings (per pass, per
look-up texture, parameter overrides) and the original lines, so writing a
`.glslp` changes the pass paths and nothing else. Unknown keys are kept and
warned about. Malformed presets raise `PresetError` with file and line.

How values are read follows RetroArch's config_file.c / video_shader_parse.c:
a quoted value runs to the next quote, an unquoted one is its first
whitespace-separated word; `scaleN` wins over `scale_xN`/`scale_yN` and
`scale_typeN` over `scale_type_xN`/`scale_type_yN`; a pass without any scale
type has no explicit framebuffer scale (`scale_valid` False).
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, Severity

MAX_PRESET_BYTES = 1_000_000
MAX_REFERENCE_DEPTH = 16
MAX_PASSES = 64               # RetroArch's GFX_MAX_SHADERS is 64 (26 in older versions)

SCALE_TYPES = ("source", "viewport", "absolute")
WRAP_MODES = ("clamp_to_border", "clamp_to_edge", "repeat", "mirrored_repeat")
BOOLS = {"true": True, "1": True, "false": False, "0": False}

# Per-pass keys: name -> kind of value. `shaderN` is the pass program.
PASS_KEYS = {
    "shader": "path",
    "filter_linear": "bool",
    "wrap_mode": "wrap",
    "mipmap_input": "bool",
    "alias": "ident",
    "float_framebuffer": "bool",
    "srgb_framebuffer": "bool",
    "scale_type": "scale_type",
    "scale_type_x": "scale_type",
    "scale_type_y": "scale_type",
    "scale": "number",
    "scale_x": "number",
    "scale_y": "number",
    "frame_count_mod": "uint",
}
GLOBAL_KEYS = {"shaders": "uint", "textures": "list", "parameters": "list", "feedback_pass": "int"}
TEXTURE_SUFFIXES = {"": "path", "_linear": "bool", "_wrap_mode": "wrap", "_mipmap": "bool"}

_PASS_KEY = re.compile(r"^(" + "|".join(sorted(PASS_KEYS, key=len, reverse=True)) + r")(\d+)$")
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")


class PresetError(Exception):
    """A malformed preset: carries a compiler-style diagnostic (file and line)."""

    def __init__(self, diag: Diagnostic):
        super().__init__(f"{diag.file}:{diag.line}: {diag.message}" if diag.line else f"{diag.file}: {diag.message}")
        self.diagnostic = diag


@dataclass
class Line:
    """One line of a preset file as written, and what it says."""
    number: int
    text: str
    key: str | None = None
    value: str | None = None
    quoted: bool = False
    reference: str | None = None        # `#reference "path"`


@dataclass
class Pass:
    index: int
    shader: str                  # the path as written (backslashes turned to '/')
    path: str                    # resolved, absolute
    line: int = 0
    file: str = ""
    filter_linear: bool | None = None   # None: unspecified (the frontend's default)
    wrap_mode: str = "clamp_to_border"
    mipmap_input: bool = False
    alias: str | None = None
    float_framebuffer: bool = False
    srgb_framebuffer: bool = False
    scale_valid: bool = False           # any scale type given: the pass has an explicit framebuffer size
    scale_type_x: str = "source"
    scale_type_y: str = "source"
    scale_x: float = 1.0                # a factor, or pixels for "absolute"
    scale_y: float = 1.0
    frame_count_mod: int = 0

    def settings(self) -> dict:
        d = {k: getattr(self, k) for k in ("filter_linear", "wrap_mode", "mipmap_input", "alias",
                                           "float_framebuffer", "srgb_framebuffer", "scale_valid",
                                           "scale_type_x", "scale_type_y", "scale_x", "scale_y",
                                           "frame_count_mod")}
        return d


@dataclass
class Texture:
    name: str
    value: str                   # the path as written
    path: str                    # resolved, absolute
    line: int = 0
    file: str = ""
    linear: bool | None = None
    wrap_mode: str = "clamp_to_border"
    mipmap: bool = False

    def settings(self) -> dict:
        return {"name": self.name, "linear": self.linear, "wrap_mode": self.wrap_mode, "mipmap": self.mipmap}


@dataclass
class Preset:
    path: str
    passes: list[Pass] = field(default_factory=list)
    textures: list[Texture] = field(default_factory=list)
    parameters: dict[str, float] = field(default_factory=dict)   # overrides of #pragma parameter defaults
    feedback_pass: int | None = None
    references: list[str] = field(default_factory=list)         # resolved paths of #reference lines
    lines: list[Line] = field(default_factory=list)             # this file's lines, as written
    unknown: dict[str, str] = field(default_factory=dict)       # keys RetroArch would ignore, kept
    warnings: list[Diagnostic] = field(default_factory=list)

    @property
    def aliases(self) -> list[str]:
        return [p.alias for p in self.passes if p.alias]

    def settings(self) -> dict:
        """Everything a frontend reads, paths relative to the preset (for round-trip checks)."""
        base = os.path.dirname(self.path)
        return {
            "passes": [dict(p.settings(), shader=os.path.relpath(p.path, base)) for p in self.passes],
            "textures": [dict(t.settings(), path=os.path.relpath(t.path, base)) for t in self.textures],
            "parameters": dict(self.parameters),
            "feedback_pass": self.feedback_pass,
            "unknown": dict(self.unknown),
        }


# ---- reading

def _error(file: str, line: int | None, message: str, code: str = "preset") -> PresetError:
    return PresetError(Diagnostic(Severity.ERROR, message, code=code, file=file, line=line))


def _strip_comment(text: str) -> str:
    """Cut a `#` comment that is outside quotes (config_file.c keeps `#` inside string literals)."""
    inside = False
    for i, c in enumerate(text):
        if c == '"':
            inside = not inside
        elif c == "#" and not inside:
            return text[:i]
    return text


def read_lines(path: str) -> list[Line]:
    try:
        size = os.path.getsize(path)
        if size > MAX_PRESET_BYTES:
            raise _error(path, None, f"preset is larger than {MAX_PRESET_BYTES} bytes", "limit")
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as e:
        raise _error(path, None, f"cannot read preset: {e.strerror or e}", "io")
    text = data.decode("utf-8", errors="replace")
    if text.startswith("\ufeff"):
        text = text[1:]
    out = []
    for n, raw in enumerate(text.splitlines(), 1):
        ln = Line(n, raw)
        s = raw.strip()
        m = re.match(r'^#\s*reference\s+"?([^"]*)"?\s*$', s)
        if m:
            ln.reference = m.group(1).strip()
            out.append(ln)
            continue
        body = _strip_comment(raw).strip()
        if not body:
            out.append(ln)
            continue
        key, eq, rest = body.partition("=")
        key = key.strip()
        if not eq or not key:
            ln.key = ""            # a line that says nothing RetroArch reads
            ln.value = body
            out.append(ln)
            continue
        rest = rest.strip()
        if rest.startswith('"'):
            end = rest.find('"', 1)
            ln.value = rest[1:] if end < 0 else rest[1:end]
            ln.quoted = True
        else:
            ln.value = rest.split()[0] if rest.split() else ""
        ln.key = key
        out.append(ln)
    return out


class _Reader:
    """Collects `key -> (value, file, line)` over a preset and the presets it references."""

    def __init__(self, root: str | None):
        self.root = os.path.realpath(root) if root else None
        self.values: dict[str, tuple[str, str, int]] = {}
        self.warnings: list[Diagnostic] = []
        self.references: list[str] = []
        self.stack: list[str] = []

    def load(self, path: str, depth: int = 0) -> list[Line]:
        real = os.path.realpath(path)
        if real in self.stack:
            raise _error(path, None, "#reference cycle: " + " -> ".join(self.stack + [real]), "preset")
        if depth > MAX_REFERENCE_DEPTH:
            raise _error(path, None, f"#reference nesting deeper than {MAX_REFERENCE_DEPTH}", "limit")
        self.stack.append(real)
        lines = read_lines(path)
        for ln in lines:
            if ln.reference is not None:
                ref = resolve_path(path, ln.reference, ln.number, self.root)
                if not os.path.isfile(ref):
                    raise _error(path, ln.number, f"referenced preset '{ln.reference}' not found", "missing")
                self.references.append(ref)
                self.load(ref, depth + 1)
            elif ln.key:
                if not _KEY.match(ln.key):
                    self.warnings.append(Diagnostic(Severity.WARNING, f"'{ln.key}' is not a valid key; line "
                                                    "ignored", file=path, line=ln.number, code="preset"))
                    continue
                if ln.key in self.values and self.values[ln.key][1] == path:
                    self.warnings.append(Diagnostic(Severity.WARNING, f"'{ln.key}' set again (line "
                                                    f"{self.values[ln.key][2]}); the last one counts",
                                                    file=path, line=ln.number, code="preset"))
                self.values[ln.key] = (ln.value, path, ln.number)
            elif ln.key == "":
                self.warnings.append(Diagnostic(Severity.WARNING, "line without 'key = value' ignored",
                                                file=path, line=ln.number, code="preset"))
        self.stack.pop()
        return lines

    def get(self, key):
        return self.values.get(key)


def resolve_path(preset: str, value: str, line: int, root: str | None) -> str:
    """A path in a preset, relative to the preset's folder (Windows backslashes accepted)."""
    v = value.replace("\\", "/")
    if not v:
        raise _error(preset, line, "empty path", "preset")
    full = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(preset)), v))
    if root is not None:
        real = os.path.realpath(full)
        if os.path.commonpath([real, root]) != root:
            raise _error(preset, line, f"path '{value}' escapes the preset folder {root}", "escape")
    return full


def _convert(kind: str, value: str, key: str, file: str, line: int):
    v = value.strip()
    if kind == "bool":
        if v.lower() not in BOOLS:
            raise _error(file, line, f"{key}: expected true or false, got '{value}'", "value")
        return BOOLS[v.lower()]
    if kind in ("uint", "int"):
        if not re.fullmatch(r"[+-]?\d+", v) or (kind == "uint" and v.startswith("-")):
            raise _error(file, line, f"{key}: expected {'a non-negative ' if kind == 'uint' else 'an '}integer, "
                         f"got '{value}'", "value")
        return int(v)
    if kind == "number":
        try:
            f = float(v)
        except ValueError:
            raise _error(file, line, f"{key}: expected a number, got '{value}'", "value") from None
        if f != f or f in (float("inf"), float("-inf")):
            raise _error(file, line, f"{key}: expected a finite number, got '{value}'", "value")
        return f
    if kind == "scale_type":
        if v not in SCALE_TYPES:
            raise _error(file, line, f"{key}: unknown scale type '{value}' (expected "
                         f"{', '.join(SCALE_TYPES)})", "value")
        return v
    if kind == "wrap":
        if v not in WRAP_MODES:
            raise _error(file, line, f"{key}: unknown wrap mode '{value}' (expected {', '.join(WRAP_MODES)})",
                         "value")
        return v
    if kind == "ident":
        return v
    if kind == "list":
        return [x.strip() for x in v.split(";") if x.strip()]
    return v


def parse_cgp(path: str, *, root: str | None = None, check_files: bool = True) -> Preset:
    """Parse a `.cgp` (or `.glslp`) preset. Raises PresetError on a malformed one.

    `root`: where every referenced file must lie (a library being converted);
    None allows any path. `check_files`: pass and texture files must exist.
    """
    rd = _Reader(root)
    lines = rd.load(path)
    pre = Preset(os.path.abspath(path), lines=lines, references=rd.references, warnings=rd.warnings)
    used: set[str] = set()

    def take(key, kind):
        got = rd.get(key)
        if got is None:
            return None
        used.add(key)
        value, file, line = got
        return _convert(kind, value, key, file, line), file, line

    got = take("shaders", "uint")
    if got is None:
        raise _error(path, None, "no 'shaders = N' line: not a shader preset", "preset")
    n, nfile, nline = got
    if n > MAX_PASSES:
        raise _error(nfile, nline, f"shaders = {n}: more than {MAX_PASSES} passes", "limit")
    for i in range(n):
        got = take(f"shader{i}", "path")
        if got is None:
            raise _error(nfile, nline, f"shaders = {n} but there is no 'shader{i}' line", "missing")
        value, file, line = got
        full = resolve_path(file, value, line, rd.root)
        if check_files and not os.path.isfile(full):
            raise _error(file, line, f"pass {i}: shader file '{value}' not found", "missing")
        p = Pass(i, value.replace("\\", "/"), full, line, file)
        for key, attr in (("filter_linear", "filter_linear"), ("wrap_mode", "wrap_mode"),
                          ("mipmap_input", "mipmap_input"), ("alias", "alias"),
                          ("float_framebuffer", "float_framebuffer"), ("srgb_framebuffer", "srgb_framebuffer"),
                          ("frame_count_mod", "frame_count_mod")):
            got = take(f"{key}{i}", PASS_KEYS[key])
            if got is not None:
                setattr(p, attr, got[0] if got[0] != "" or key != "alias" else None)
        st = take(f"scale_type{i}", "scale_type")
        stx = take(f"scale_type_x{i}", "scale_type")
        sty = take(f"scale_type_y{i}", "scale_type")
        sc, scx, scy = (take(f"{k}{i}", "number") for k in ("scale", "scale_x", "scale_y"))
        if st is not None or stx is not None or sty is not None:
            p.scale_valid = True
            p.scale_type_x = (st or stx or ("source",))[0]
            p.scale_type_y = (st or sty or ("source",))[0]
            for axis, own in (("x", scx), ("y", scy)):
                v = sc if sc is not None else own
                if v is not None:
                    kind = p.scale_type_x if axis == "x" else p.scale_type_y
                    if kind == "absolute" and v[0] != int(v[0]):
                        raise _error(v[1], v[2], f"absolute scale must be a whole number of pixels, got {v[0]}",
                                     "value")
                    setattr(p, f"scale_{axis}", v[0])
        pre.passes.append(p)

    got = take("textures", "list")
    for name in (got[0] if got else []):
        tv = take(name, "path")
        if tv is None:
            raise _error(got[1], got[2], f"texture '{name}' is listed but has no '{name} = path' line", "missing")
        value, file, line = tv
        full = resolve_path(file, value, line, rd.root)
        if check_files and not os.path.isfile(full):
            raise _error(file, line, f"texture '{name}': file '{value}' not found", "missing")
        t = Texture(name, value.replace("\\", "/"), full, line, file)
        for suffix, attr in (("_linear", "linear"), ("_wrap_mode", "wrap_mode"), ("_mipmap", "mipmap")):
            v = take(name + suffix, TEXTURE_SUFFIXES[suffix])
            if v is not None:
                setattr(t, attr, v[0])
        pre.textures.append(t)

    got = take("parameters", "list")
    for name in (got[0] if got else []):
        v = take(name, "number")
        if v is None:
            pre.warnings.append(Diagnostic(Severity.WARNING, f"parameter '{name}' is listed but not set; its "
                                           "#pragma parameter default applies", file=got[1], line=got[2],
                                           code="preset"))
            continue
        pre.parameters[name] = v[0]

    got = take("feedback_pass", "int")
    if got is not None:
        if not 0 <= got[0] < n:
            raise _error(got[1], got[2], f"feedback_pass = {got[0]}: the preset has {n} pass{'es' if n != 1 else ''}", "value")
        pre.feedback_pass = got[0]

    for key, (value, file, line) in rd.values.items():
        if key in used:
            continue
        m = _PASS_KEY.match(key)
        if m and int(m.group(2)) >= n:
            why = f"'{key}' is for pass {m.group(2)}, but shaders = {n}; kept, ignored by RetroArch"
        else:
            why = f"unknown key '{key}' kept; RetroArch ignores it"
        pre.unknown[key] = value
        pre.warnings.append(Diagnostic(Severity.WARNING, why, file=file, line=line, code="preset-key"))
    return pre


# ---- writing

def quote(value: str) -> str:
    return '"' + value + '"'


def write_preset_text(pre: Preset, pass_paths: dict[int, str], reference_paths: dict[str, str] | None = None,
                      header: str | None = None) -> str:
    """The preset's own lines with pass paths (and #reference paths) replaced; all else as written.

    `pass_paths`: pass index -> new value (relative to the new preset, '/' separators)."""
    by_key = {f"shader{i}": v for i, v in pass_paths.items()}
    out = [header] if header else []
    for ln in pre.lines:
        if ln.reference is not None and reference_paths is not None and ln.reference in reference_paths:
            out.append(f'#reference "{reference_paths[ln.reference]}"')
        elif ln.key and ln.key in by_key:
            indent = ln.text[:len(ln.text) - len(ln.text.lstrip())]
            tail = ""
            body = _strip_comment(ln.text)
            if len(body) < len(ln.text):
                tail = " " + ln.text[len(body):].strip()
            out.append(f"{indent}{ln.key} = {quote(by_key[ln.key])}{tail}")
        else:
            out.append(ln.text)
    return "\n".join(out) + "\n"
