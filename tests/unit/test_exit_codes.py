"""One exit-status table for every subcommand (exits.py, README "Exit codes"): each code of each command.

0 success, 1 the input has errors, 2 usage (bad option, missing/unreadable input, impossible output
path), 3 environment (a tool missing or failing, no OpenGL, the system refused to write).
"""
from __future__ import annotations

import errno
import os
import shutil

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from cg2glsl import exits, outputs
from cg2glsl.cli import main

GOOD = "float4 main(float2 uv : TEXCOORD0, uniform float4 tint) : COLOR { return float4(uv, 0, 1) * tint; }\n"
BROKEN = "float4 main() : COLOR { return undefinedThing; }\n"
GLSL_OK = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
GLSL_BAD = "#version 330 core\nout vec4 c;\nvoid main() { c = nope; }\n"
PASS = ("void main_vertex(float4 p : POSITION, float2 t : TEXCOORD0, uniform float4x4 modelViewProj,\n"
        "                 out float4 oP : POSITION, out float2 oT : TEXCOORD0) { oP = mul(modelViewProj, p); oT = t; }\n"
        "float4 main_fragment(float2 t : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0) : COLOR "
        "{ return tex2D(s0, t); }\n")
PASS_BAD = PASS.replace("tex2D(s0, t)", "undefinedThing")

needs = {
    "glslang": pytest.mark.skipif(shutil.which("glslangValidator") is None, reason="glslangValidator not installed"),
    "cgc": pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) not installed"),
}


def _no_validator(mp, tmp):
    mp.setenv("CG2GLSL_GLSLANG", str(tmp / "missing-glslangValidator"))


def _crashing_validator(mp, tmp):
    tool = tmp / "glslangValidator"
    tool.write_text("#!/bin/sh\nexit 139\n")
    tool.chmod(0o755)
    mp.setenv("CG2GLSL_GLSLANG", str(tool))


def _no_gl(mp, tmp):
    from cg2glsl.render import harness

    def refuse(*a, **k):
        raise harness.RenderUnavailable("no EGL display (test)")
    mp.setattr(harness, "get_context", refuse)


def _no_cgc(mp, tmp):
    import cg2glsl.compare.cgc as cgc
    import cg2glsl.compare.command as cmd
    mp.setattr(cmd, "cgc_path", lambda: None)
    mp.setattr(cgc, "cgc_path", lambda: None)           # where the preset commands ask


def _disk_full(mp, tmp):
    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    mp.setattr(outputs, "_write_all", full)


def _disk_full_for_png(mp, tmp):
    real = outputs._write_all

    def full(fd, data):                   # the PNG only: the converted preset's temporary files still fit
        if data.startswith(b"\x89PNG"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd, data)
    mp.setattr(outputs, "_write_all", full)


def _gl_ok():
    try:
        from cg2glsl.render import harness
        harness.get_context()
        return True
    except Exception:
        return False


# (command, expected code, arguments, environment change, requirement, text the output must contain)
CASES = [
    ("translate", 0, ["good.cg", "-o", "out.frag"], None, "glslang", ""),
    ("translate", 1, ["bad.cg"], None, "glslang", "undeclared identifier 'undefinedThing'"),
    ("translate", 2, ["nope.cg"], None, None, "nope.cg: error: cannot read: No such file or directory"),
    ("translate", 2, ["good.cg", "--target", "999"], None, None, "'999' is not one of"),
    ("translate", 3, ["good.cg"], _no_validator, None, "does not exist or is not executable"),
    ("translate", 3, ["good.cg"], _crashing_validator, None, "glslangValidator exited with status 139"),
    ("translate", 3, ["good.cg", "--no-validate", "-o", "out.frag"], _disk_full, None,
     "out.frag: error: cannot write: No space left on device (ENOSPC)"),
    ("validate", 0, ["ok.frag", "good.cg"], None, "glslang", "ok.frag: ok"),
    ("validate", 1, ["bad.frag"], None, "glslang", "bad.frag:3: error:"),
    ("validate", 2, ["nope.frag"], None, None, "does not exist"),
    ("validate", 2, ["shader.txt"], None, None, "cannot tell the stage"),
    ("validate", 3, ["ok.frag"], _no_validator, None, "does not exist or is not executable"),
    ("validate", 3, ["ok.frag"], _crashing_validator, None, "glslangValidator exited with status 139"),
    ("check", 0, ["good.cg"], None, "glslang", "cg2glsl check passed"),
    ("check", 1, ["bad.cg"], None, "glslang", "cg2glsl check FAILED"),
    ("check", 2, ["empty"], None, None, "no .cg files under empty"),
    ("check", 3, ["good.cg"], _no_validator, None, "does not exist or is not executable"),
    ("check", 3, ["good.cg", "--no-validate", "-o", "report.txt"], _disk_full, None,
     "report.txt: error: cannot write: No space left on device (ENOSPC)"),
    ("render", 0, ["good.cg", "-u", "tint=1,1,1,1", "-o", "out.png"], None, "gl", "wrote out.png"),
    ("render", 1, ["bad.cg", "-o", "out.png"], None, "glslang", "undeclared identifier"),
    ("render", 2, ["good.cg", "-u", "nosuch=1", "-o", "out.png"], None, "gl", "no uniform named nosuch"),
    ("render", 2, ["good.cg", "--texture", "img=missing.png", "-o", "out.png"], None, "gl", "missing.png"),
    ("render", 3, ["good.cg", "-o", "out.png"], _no_gl, "glslang", "no OpenGL context"),
    ("compare", 0, ["good.cg", "--entry", "main"], None, "cgc+gl", "agrees with cgc"),
    ("compare", 1, ["bad.cg", "--entry", "main"], None, "cgc", "cannot compare"),
    ("compare", 2, ["good.cg", "--entry", "main", "--target", "140"], None, None, "Invalid value for '--target'"),
    ("compare", 3, ["good.cg", "--entry", "main"], _no_cgc, None, "cgc (NVIDIA Cg Toolkit) is not installed"),
    ("preset", 0, ["good.cgp", "--out-dir", "out"], None, "glslang", "good.cgp -> "),
    ("preset", 1, ["bad.cgp", "--out-dir", "out"], None, "glslang", "undeclared identifier 'undefinedThing'"),
    ("preset", 1, ["badkey.cgp", "--out-dir", "out", "--no-validate"], None, None,
     "badkey.cgp:2: error: scale_type0: unknown scale type 'screen'"),
    ("preset", 2, ["nope.cgp", "--out-dir", "out"], None, None, "does not exist"),
    ("preset", 2, ["good.cgp", "--out-dir", "out", "--target", "999"], None, None, "'999' is not one of"),
    ("preset", 3, ["good.cgp", "--out-dir", "out"], _no_validator, None, "does not exist or is not executable"),
    ("preset", 3, ["good.cgp", "--out-dir", "out"], _crashing_validator, None,
     "glslangValidator exited with status 139"),
    ("preset", 3, ["good.cgp", "--out-dir", "out", "--no-validate"], _disk_full, None,
     "error: cannot write: No space left on device (ENOSPC)"),
    ("render-preset", 0, ["good.cgp", "--input", "a.png", "-o", "out.png"], None, "gl", "out.png: 16x16, 1 frame"),
    ("render-preset", 1, ["bad.cgp", "--input", "a.png", "-o", "out.png"], None, "gl", "undeclared identifier"),
    ("render-preset", 1, ["badkey.cgp", "--input", "a.png", "-o", "out.png"], None, None, "unknown scale type"),
    ("render-preset", 2, ["nope.cgp", "--input", "a.png", "-o", "out.png"], None, None,
     "nope.cgp: error: cannot read: no such file"),
    ("render-preset", 2, ["good.cgp", "--input", "missing.png", "-o", "out.png"], None, None, "missing.png"),
    ("render-preset", 2, ["good.cgp", "--input", "a.png", "-o", "nowhere/out.png"], None, "gl",
     "nowhere/out.png: error: cannot write: folder nowhere does not exist"),
    ("render-preset", 3, ["good.cgp", "--input", "a.png", "-o", "out.png"], _no_gl, None, "no OpenGL context"),
    ("render-preset", 3, ["good.cgp", "--input", "a.png", "--via", "cgc", "-o", "out.png"], _no_cgc, None,
     "cgc (NVIDIA Cg Toolkit) is not installed"),
    ("render-preset", 3, ["good.cgp", "--input", "a.png", "-o", "out.png"], _disk_full_for_png, "gl",
     "out.png: error: cannot write: No space left on device (ENOSPC)"),
    ("render-preset", 3, ["good.cgp", "--input", "a.png", "-o", "out.png"], _disk_full, None,
     "error: cannot write: No space left on device (ENOSPC)"),       # the temporary .glslp, already
    ("diff", 0, ["a.png", "a.png"], None, None, "PASS"),
    ("diff", 1, ["a.png", "b.png", "--max-fraction", "0"], None, None, "FAIL"),
    ("diff", 2, ["a.png", "nope.png"], None, None, "nope.png"),
    ("diff", 3, ["a.png", "b.png", "--heatmap", "h.png"], _disk_full, None,
     "h.png: error: cannot write: No space left on device (ENOSPC)"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "good.cg").write_text(GOOD)
    (tmp_path / "bad.cg").write_text(BROKEN)
    (tmp_path / "ok.frag").write_text(GLSL_OK)
    (tmp_path / "bad.frag").write_text(GLSL_BAD)
    (tmp_path / "shader.txt").write_text(GLSL_OK)
    (tmp_path / "empty").mkdir()
    (tmp_path / "pass.cg").write_text(PASS)
    (tmp_path / "pass_bad.cg").write_text(PASS_BAD)
    (tmp_path / "good.cgp").write_text("shaders = 1\nshader0 = pass.cg\nfilter_linear0 = false\n")
    (tmp_path / "bad.cgp").write_text("shaders = 1\nshader0 = pass_bad.cg\n")
    (tmp_path / "badkey.cgp").write_text("shaders = 1\nscale_type0 = screen\nshader0 = pass.cg\n")
    a = np.zeros((4, 4, 3), np.uint8)
    Image.fromarray(a).save(tmp_path / "a.png")
    a[0, 0] = 255
    Image.fromarray(a).save(tmp_path / "b.png")
    return tmp_path


@pytest.mark.parametrize("command, code, args, env, needs_what, text", CASES,
                         ids=[f"{c[0]}-{c[1]}-{i}" for i, c in enumerate(CASES)])
def test_exit_code(workdir, monkeypatch, command, code, args, env, needs_what, text):
    for req in (needs_what or "").split("+"):
        if req == "gl" and not _gl_ok():
            pytest.skip("no OpenGL context")
        if req in needs and needs[req].args[0]:
            pytest.skip(needs[req].kwargs["reason"])
    if env:
        env(monkeypatch, workdir)
    before = {p.name for p in workdir.iterdir()}
    r = CliRunner().invoke(main, [command, *args], catch_exceptions=False)
    assert r.exit_code == code, r.output
    assert text in r.output
    assert "Traceback" not in r.output
    if code:
        # a failing command writes nothing: the folder holds what it held
        assert {p.name for p in workdir.iterdir()} == before


def test_every_subcommand_has_each_code():
    table = {}
    for command, code, *_ in CASES:
        table.setdefault(command, set()).add(code)
    assert set(table) == set(main.list_commands(None))
    assert all(codes == {0, 1, 2, 3} for codes in table.values()), table


def test_help_shows_the_table():
    r = CliRunner().invoke(main, ["--help"])
    assert exits.TABLE.splitlines()[1].strip() in r.output
    assert "3  environment" in r.output
