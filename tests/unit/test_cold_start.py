"""What one cold `cg2glsl translate FILE` imports, and that the installed command is the fast one.

Speed goals live in `make bench` (benchmarks/, section 1); these tests hold the structure that
makes them reachable without timing anything: the modules a cold start loads (`python -X
importtime` lists every import, even in a process that ends with os._exit) and the console script.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import pytest

from conftest import needs_glslang

ROOT = Path(__file__).resolve().parents[2]
PLAIN = """uniform sampler2D image : TEXUNIT1;
float4 main(float2 uv : TEXCOORD0, uniform float4 tint) : COLOR
{
  return tex2D(image, uv) * tint;     // no preprocessor directive, no macro
}
"""
DIRECTIVES = "#define SCALE 2.0\n" + PLAIN.replace("* tint", "* tint * SCALE")

# never on the path of a clean single-file translation (each costs 1-50 ms to import)
NEVER = {"click", "lark", "numpy", "moderngl", "PIL", "pcpp", "dataclasses", "inspect", "typing", "pathlib",
         "threading", "ast", "tokenize", "urllib", "json", "logging", "argparse", "tomllib", "runpy",
         "contextlib", "unicodedata",
         "cg2glsl.cli", "cg2glsl.include_cache", "cg2glsl.pcpp_fast", "cg2glsl.syntax.decl_memo"}
# ... nor on the validated one: glslangValidator runs through os.posix_spawn (tools/glslang.validate_one)
NOT_FOR_VALIDATION = {"subprocess", "tempfile", "shutil", "selectors", "random", "bz2", "lzma"}
# what pcpp itself imports (its command-line module and ply): ~22 ms of CPU, only where a file has directives
PCPP_OWN = {"pcpp", "ply", "argparse", "ast", "inspect", "tokenize", "contextlib", "cg2glsl.include_cache",
            "cg2glsl.pcpp_fast"}


def _imports(args, cwd, *, python_m=False):
    """(exit status, stdout, the set of modules imported) of `cg2glsl ARGS` as the console script runs it."""
    prog = ["-m", "cg2glsl"] if python_m else ["-c", "import sys; from cg2glsl.quick import main; sys.exit(main())"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run([sys.executable, "-X", "importtime", *prog, *args], cwd=cwd, env=env,
                       capture_output=True, text=True)
    mods = {m.group(1) for m in re.finditer(r"^import time:\s*\d+ \|\s*\d+ \| *(\S+)$", p.stderr, re.M)}
    assert mods, p.stderr
    return p.returncode, p.stdout, mods


def _top(mods):
    return {m.split(".")[0] for m in mods} | mods


def test_translate_no_validate_imports_only_what_it_needs(tmp_path):
    (tmp_path / "f.cg").write_text(PLAIN)
    code, _, mods = _imports(["translate", "f.cg", "--no-validate", "-o", "f.frag"], tmp_path)
    assert code == 0 and (tmp_path / "f.frag").read_text().startswith("#version 330")
    assert not _top(mods) & (NEVER | NOT_FOR_VALIDATION), sorted(_top(mods) & (NEVER | NOT_FOR_VALIDATION))


def test_python_m_cg2glsl_takes_the_same_path(tmp_path):
    (tmp_path / "f.cg").write_text(PLAIN)
    code, _, mods = _imports(["translate", "f.cg", "--no-validate", "-o", "x.frag"], tmp_path, python_m=True)
    assert code == 0 and (tmp_path / "x.frag").read_text().startswith("#version 330")
    runpy = {"runpy", "contextlib"}          # -m's own (runpy imports importlib.util)
    assert not _top(mods) & (NEVER - runpy), sorted(_top(mods) & (NEVER - runpy))


def test_directives_bring_the_preprocessor_and_nothing_else(tmp_path):
    (tmp_path / "d.cg").write_text(DIRECTIVES)
    code, _, mods = _imports(["translate", "d.cg", "--no-validate", "-o", "d.frag"], tmp_path)
    assert code == 0 and "2.0" in (tmp_path / "d.frag").read_text()
    assert "pcpp" in mods
    assert not _top(mods) & (NEVER - PCPP_OWN), sorted(_top(mods) & (NEVER - PCPP_OWN))


@needs_glslang
def test_validated_translation_to_stdout(tmp_path):
    """Validated, output on a pipe: the process ends with os._exit, so the output must be flushed first."""
    (tmp_path / "f.cg").write_text(PLAIN)
    code, out, mods = _imports(["translate", "f.cg"], tmp_path)
    assert code == 0
    from cg2glsl.compiler import compile as compile_cg
    assert out == compile_cg(PLAIN, path="f.cg", validate=False).glsl
    assert not _top(mods) & (NEVER | NOT_FOR_VALIDATION), sorted(_top(mods) & (NEVER | NOT_FOR_VALIDATION))



def test_entry_auto_brings_check_discover_not_the_check_command(tmp_path):
    """--entry auto finds entry points with check/discover.py; the check command (its config, report and
    runner: ~15 ms in every --jobs worker's first file) stays unimported."""
    (tmp_path / "f.cg").write_text(PLAIN)
    code, _, mods = _imports(["translate", "f.cg", "--entry", "auto", "--no-validate", "--out-dir", "o"], tmp_path)
    assert code == 0 and "cg2glsl.check.discover" in mods
    assert not mods & {"cg2glsl.check.command", "cg2glsl.check.config", "cg2glsl.check.runner", "tomllib"}


def test_errors_still_go_through_click(tmp_path):
    (tmp_path / "bad.cg").write_text("float4 main() : COLOR { return nothing; }\n")
    code, _, mods = _imports(["translate", "bad.cg", "--no-validate"], tmp_path)
    assert code == 1 and "click" in mods


def test_the_installed_command_is_current_and_costs_nothing_at_start():
    """The venv's `cg2glsl` script runs pyproject's entry point (a stale script once ran the click
    command on every call), and no editable-install import hook runs at interpreter start
    (setuptools' default editable finder imports pathlib and urllib: ~18 ms; `make setup`
    installs with editable_mode=compat, a plain path entry)."""
    script = Path(sys.executable).with_name("cg2glsl")
    if not script.is_file():
        pytest.skip(f"no console script beside {sys.executable} (package not installed in this environment)")
    entry = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]["cg2glsl"]
    module, func = entry.split("#")[0].strip().split(":")
    assert f"from {module} import {func}" in script.read_text(), \
        f"{script} is stale (pyproject.toml says {entry}): run `make setup`"
    p = subprocess.run([sys.executable, "-X", "importtime", "-c", "pass"], capture_output=True, text=True)
    hooks = re.findall(r"\| *(__editable__\S*)$", p.stderr, re.M)
    assert not hooks, f"an editable-install finder runs at every start ({hooks}): run `make setup`"


# ---- tools/glslang.validate_one: the cold path's validator run (stdin, os.posix_spawn)

GOOD = "#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
BAD = "#version 330\nout vec4 c;\nvoid main() { c = undefined_thing; }\n"


@needs_glslang
@pytest.mark.parametrize("text", [GOOD, BAD, BAD.replace(";\n}", "\n}") + "garbage(", "x" * 300_000])
def test_validate_one_says_what_validate_says(text):
    from cg2glsl.tools import glslang
    assert glslang.validate_one("fragment", text) == glslang.validate("fragment", text)


def _tool(tmp_path, monkeypatch, body):
    script = tmp_path / "glslangValidator"
    script.write_text("#!/bin/sh\n" + body + "\n")
    script.chmod(0o755)
    monkeypatch.setenv("CG2GLSL_GLSLANG", str(script))


def test_validate_one_times_out_and_kills_the_group(tmp_path, monkeypatch):
    from cg2glsl.tools import glslang
    _tool(tmp_path, monkeypatch, f"sleep 30 & echo $! > {tmp_path}/child; exec sleep 30")
    t = time.monotonic()
    v = glslang.validate_one("fragment", GOOD, timeout=0.5)
    assert not v.ok and v.failure == "glslangValidator timed out after 0.5 s"
    assert time.monotonic() - t < 5
    child = int((tmp_path / "child").read_text())           # the wrapper's own child: killed with the group
    for _ in range(100):
        try:
            state = open(f"/proc/{child}/stat").read().rsplit(")", 1)[1].split()[0]
        except FileNotFoundError:
            break
        if state == "Z":
            break
        time.sleep(0.02)
    else:
        pytest.fail(f"the validator's child {child} outlived the timeout")


def test_validate_one_reports_a_crash(tmp_path, monkeypatch):
    from cg2glsl.tools import glslang
    _tool(tmp_path, monkeypatch, "cat >/dev/null; exit 139")
    v = glslang.validate_one("fragment", GOOD)
    assert not v.ok and v.failure == "glslangValidator exited with status 139"
    _tool(tmp_path, monkeypatch, "exit 0")             # never reads its input: no hang, no error of ours
    assert glslang.validate_one("fragment", "x" * 1_000_000).ok
