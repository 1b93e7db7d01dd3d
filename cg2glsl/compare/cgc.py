"""Run NVIDIA's cgc and read what it says about a program's interface.

cgc heads its GLSL with one ``//var`` line per parameter::

    //var <cgtype> <cgname> : <binding semantic> : <glsl ref>[, <count>] : <param index> : <referenced>

e.g. ``//var float4x4 modelViewProj :  : _modelViewProj1[0], 4 : 4 : 1`` (a matrix is an
array of row vectors), ``//var float4 position : $vin.POSITION : POSITION : 0 : 1``,
``//var float3 lights[0].position :  : _lights1[0]._position2 : 7 : 1``,
``//var float4 color : $vout.COLOR : COLOR : 2 : 1``.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field

PROFILES = {"vertex": "glslv", "fragment": "glslf"}


class CgcMissing(RuntimeError):
    """cgc is not installed."""


@dataclass
class Var:
    cgtype: str
    name: str
    binding: str          # "" (uniform), "$vin.POSITION", "$vout.COLOR", ...
    glsl: str             # "_M1[0]", "POSITION", "_lights1[0]._position2", ""
    count: int            # rows of a matrix / elements (1 for most)
    index: int
    referenced: bool

    @property
    def direction(self) -> str:
        if self.binding.startswith("$vin."):
            return "in"
        if self.binding.startswith("$vout."):
            return "out"
        return "uniform"

    @property
    def semantic(self) -> str:
        return self.binding.split(".", 1)[1] if "." in self.binding else ""


@dataclass
class CgcResult:
    ok: bool
    glsl: str
    messages: str
    vars: list = field(default_factory=list)
    command: list = field(default_factory=list)


_VAR_RE = re.compile(r"^//var\s+(\S+)\s+(.+?)\s*:\s*(.*?)\s*:\s*(.*?)\s*:\s*(-?\d+)\s*:\s*(\d+)\s*$")


def parse_var_line(line: str) -> Var | None:
    """One ``//var`` line -> Var (None for lines that are not //var lines)."""
    m = _VAR_RE.match(line.strip())
    if not m:
        return None
    cgtype, name, binding, ref, index, used = m.groups()
    count = 1
    mc = re.match(r"^(.*?),\s*(\d+)$", ref)
    if mc:
        ref, count = mc.group(1).strip(), int(mc.group(2))
    # a sampler bound to a unit (`: TEXUNIT3`) reads `_base 3`: the GLSL name, then the unit
    mu = re.match(r"^(\S+)\s+(\d+)$", ref.strip())
    if mu and cgtype.lower().startswith("sampler"):
        ref = mu.group(1)
    return Var(cgtype, name.strip(), binding.strip(), ref.strip(), count, int(index), used == "1")


def parse_vars(glsl: str) -> list[Var]:
    out = []
    for line in glsl.splitlines():
        if line.startswith("//var"):
            v = parse_var_line(line)
            if v is not None:
                out.append(v)
        elif line.startswith("#version"):
            break
    return out


def cgc_path() -> str | None:
    return shutil.which("cgc")


def run_cgc(path: str, entry: str, stage: str, *, defines=(), include_dirs=(),
            version: str = "330", timeout: float = 60.0) -> CgcResult:
    """cgc -profile glslv|glslf -po version=330 -entry E [-DNAME] [-Idir] file, in the file's folder."""
    exe = cgc_path()
    if exe is None:
        raise CgcMissing("cgc (NVIDIA Cg Toolkit) is not installed; install nvidia-cg-toolkit")
    path = os.path.abspath(path)
    with tempfile.TemporaryDirectory(prefix="cg2glsl-cgc-") as tmp:
        out = os.path.join(tmp, "out.glsl")
        cmd = [exe, "-quiet", "-profile", PROFILES[stage]]
        if version:
            cmd += ["-po", f"version={version}"]
        cmd += ["-entry", entry, "-o", out]
        cmd += [f"-D{d}" for d in defines]
        cmd += [f"-I{os.path.abspath(i)}" for i in include_dirs]
        cmd.append(os.path.basename(path))
        try:
            p = subprocess.run(cmd, cwd=os.path.dirname(path), capture_output=True, text=True,
                               timeout=timeout)
        except subprocess.TimeoutExpired:
            return CgcResult(False, "", f"cgc timed out after {timeout:.0f} s", [], cmd)
        text = ""
        if os.path.exists(out):
            with open(out, encoding="utf-8", errors="replace") as f:
                text = f.read()
        msgs = (p.stdout + p.stderr).strip()
        ok = p.returncode == 0 and "#version" in text
        return CgcResult(ok, text, msgs, parse_vars(text) if ok else [], cmd)


def run_cgc_text(text: str, entry: str, stage: str, **kw) -> CgcResult:
    """cgc on a source string (written to a temporary file)."""
    with tempfile.TemporaryDirectory(prefix="cg2glsl-cgcsrc-") as tmp:
        p = os.path.join(tmp, "prog.cg")
        with open(p, "w") as f:
            f.write(text)
        return run_cgc(p, entry, stage, **kw)
