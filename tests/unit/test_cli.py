"""The command line: exit codes, atomic outputs, --out-dir naming, --reflect, -D/-I, validate."""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from click.testing import CliRunner

from cg2glsl.cli import main

from conftest import needs_glslang

FRAG = """uniform sampler2D image : TEXUNIT1;
uniform float4 tint;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
  return tex2D(image, uv) * tint;
}
"""
VERT = """float4 main(float4 p : POSITION, float3 n : NORMAL, out float3 oN : TEXCOORD0,
            uniform float4x4 mvp) : POSITION
{
  oN = n;
  return mul(mvp, p);
}
"""
BROKEN = "float4 main() : COLOR { return undefinedThing; }\n"


@pytest.fixture
def run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()

    def invoke(*args):
        return runner.invoke(main, [str(a) for a in args], catch_exceptions=False)
    return invoke


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# ---- exit codes ------------------------------------------------------------------------------------

def test_translate_ok_prints_glsl(run, tmp_path):
    r = run("translate", write(tmp_path / "f.cg", FRAG), "--no-validate")
    assert r.exit_code == 0
    assert r.stdout.startswith("#version 330 core\n")


def test_translate_error_exit_1(run, tmp_path):
    r = run("translate", write(tmp_path / "bad.cg", BROKEN), "--no-validate")
    assert r.exit_code == 1
    assert "bad.cg:1:32: error: undeclared identifier 'undefinedThing'" in r.stderr
    assert r.stdout == ""


@pytest.mark.parametrize("args", [
    ["--target", "999"],
    ["--stage", "hull"],
    ["-D", "1BAD"],
    ["--bogus-option"],
])
def test_usage_errors_exit_2(run, tmp_path, args):
    r = run("translate", write(tmp_path / "f.cg", FRAG), *args)
    assert r.exit_code == 2


def test_usage_several_targets_need_out_dir(run, tmp_path):
    r = run("translate", write(tmp_path / "f.cg", FRAG), "-t", "110,330")
    assert r.exit_code == 2 and "--out-dir" in r.stderr


def test_missing_input_file(run):
    r = run("translate", "nope.cg")
    assert r.exit_code == 2 and "Traceback" not in r.output
    assert "nope.cg: error: cannot read: No such file or directory" in r.stderr


# ---- -o is atomic ------------------------------------------------------------------------------------

def test_output_written(run, tmp_path):
    out = tmp_path / "f.frag"
    r = run("translate", write(tmp_path / "f.cg", FRAG), "-o", out, "--no-validate")
    assert r.exit_code == 0 and r.stdout == ""
    assert out.read_text().startswith("#version 330 core")


def test_output_not_created_on_error(run, tmp_path):
    out = tmp_path / "bad.frag"
    r = run("translate", write(tmp_path / "bad.cg", BROKEN), "-o", out)
    assert r.exit_code == 1
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.cg"]     # no temporary left behind


def test_existing_output_untouched_on_error(run, tmp_path):
    out = write(tmp_path / "keep.frag", "previous contents\n")
    before = out.stat().st_mtime_ns
    r = run("translate", write(tmp_path / "bad.cg", BROKEN), "-o", out)
    assert r.exit_code == 1
    assert out.read_text() == "previous contents\n" and out.stat().st_mtime_ns == before


# ---- --out-dir naming --------------------------------------------------------------------------------

def test_out_dir_one_target(run, tmp_path):
    a = write(tmp_path / "src/shade.cg", FRAG)
    v = write(tmp_path / "src/move.cg", VERT)
    r = run("translate", a, v, "--out-dir", tmp_path / "build", "--no-validate")
    assert r.exit_code == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "build").iterdir()) == ["move.main.vert", "shade.main.frag"]


def test_out_dir_several_targets_subfolders(run, tmp_path):
    a = write(tmp_path / "shade.cg", FRAG)
    r = run("translate", a, "-t", "110,330", "-t", "300es", "--out-dir", tmp_path / "o", "--reflect-all",
            "--no-validate")
    assert r.exit_code == 0, r.stderr
    files = sorted(str(p.relative_to(tmp_path / "o")) for p in (tmp_path / "o").rglob("*") if p.is_file())
    assert files == [f"{t}/shade.main.frag{ext}" for t in ("110", "300es", "330") for ext in ("", ".json")]
    assert (tmp_path / "o/300es/shade.main.frag").read_text().startswith("#version 300 es")


def test_out_dir_failure_writes_nothing(run, tmp_path):
    good = write(tmp_path / "good.cg", FRAG)
    bad = write(tmp_path / "bad.cg", BROKEN)
    r = run("translate", good, bad, "--out-dir", tmp_path / "o", "--no-validate")
    assert r.exit_code == 1
    assert not (tmp_path / "o").exists()
    assert "1 of 2 translations failed; nothing written" in r.stderr


def test_out_dir_mirrors_relative_paths(run, tmp_path):
    a = write(tmp_path / "src/a/shade.cg", FRAG)
    b = write(tmp_path / "src/b/shade.cg", FRAG)
    r = run("translate", a, b, "--out-dir", tmp_path / "o", "--no-validate")
    assert r.exit_code == 0, r.stderr
    files = sorted(str(p.relative_to(tmp_path / "o")) for p in (tmp_path / "o").rglob("*") if p.is_file())
    assert files == ["a/shade.main.frag", "b/shade.main.frag"]
    r = run("translate", a, "--out-dir", tmp_path / "o2", "--root", tmp_path, "--no-validate")
    assert r.exit_code == 0, r.stderr
    assert (tmp_path / "o2/src/a/shade.main.frag").is_file()
    r = run("translate", a, "--out-dir", tmp_path / "o3", "--root", tmp_path / "src/b", "--no-validate")
    assert r.exit_code == 2 and "is not under --root" in r.stderr
    assert not (tmp_path / "o3").exists()


def test_out_dir_collision_is_an_error_before_writing(run, tmp_path):
    a = write(tmp_path / "shade.cg", FRAG)
    b = write(tmp_path / "shade.cgfx", FRAG)
    r = run("translate", a, b, "--out-dir", tmp_path / "o", "--no-validate")
    assert r.exit_code == 2
    assert (f"{tmp_path / 'o' / 'shade.main.frag'}: error: two outputs of this command collide here "
            f"(from {a} and {b}); nothing written") in r.stderr
    assert not (tmp_path / "o").exists()


# ---- --reflect ------------------------------------------------------------------------------------------

def test_reflect_shape(run, tmp_path):
    j = tmp_path / "f.json"
    r = run("translate", write(tmp_path / "f.cg", FRAG), "-o", tmp_path / "f.frag", "--reflect", j,
            "--no-validate")
    assert r.exit_code == 0, r.stderr
    data = json.loads(j.read_text())
    assert list(data) == ["stage", "entry", "target", "inputs", "outputs", "uniforms", "parameters"]
    assert (data["stage"], data["entry"], data["target"]) == ("fragment", "main", "330")
    for item in data["inputs"] + data["outputs"]:
        assert set(item) == {"name", "semantic", "type", "glsl", "location", "glsl_type", "interpolation"}
    for item in data["uniforms"]:
        assert set(item) == {"name", "type", "glsl", "binding", "glsl_type"}
    assert [u["glsl_type"] for u in data["uniforms"]] == ["sampler2D", "vec4"]
    assert [(i["glsl_type"], i["interpolation"]) for i in data["inputs"]] == [("vec4", "smooth")]
    assert [(u["name"], u["type"]) for u in data["uniforms"]] == [("image", "sampler2D"), ("tint", "float4")]
    assert data["uniforms"][0]["binding"] == 1                 # TEXUNIT1
    assert [i["semantic"] for i in data["inputs"]] == ["TEXCOORD0"]
    assert [o["semantic"] for o in data["outputs"]] == ["COLOR"] or \
        [o["semantic"] for o in data["outputs"]] == ["COLOR0"]


def test_reflect_parameters(run, tmp_path):
    j = tmp_path / "p.json"
    src = ('#pragma parameter GLOW "Glow (0 = off)" 0.5 0.0 2.0 0.1\n#pragma parameter K "K" 1 0 4\n'
           '#pragma parameter GLOW "a second line for GLOW is ignored" 9 9 9 9\n#pragma parameter BAD "no numbers"\n'
           + FRAG)
    r = run("translate", write(tmp_path / "p.cg", src), "-o", tmp_path / "p.frag", "--reflect", j, "--no-validate")
    assert r.exit_code == 0, r.stderr
    assert json.loads(j.read_text())["parameters"] == [
        {"name": "GLOW", "label": "Glow (0 = off)", "default": 0.5, "min": 0.0, "max": 2.0, "step": 0.1},
        {"name": "K", "label": "K", "default": 1.0, "min": 0.0, "max": 4.0, "step": None}]
    out = (tmp_path / "p.frag").read_text()
    assert '#pragma parameter GLOW "Glow (0 = off)" 0.5 0.0 2.0 0.1\n#pragma parameter K "K" 1 0 4\n' in out
    assert "p.cg:4: warning: malformed #pragma parameter" in r.stderr


def test_reflect_vertex_locations(run, tmp_path):
    j = tmp_path / "v.json"
    r = run("translate", write(tmp_path / "v.cg", VERT), "-o", tmp_path / "v.vert", "--reflect", j,
            "--no-validate")
    assert r.exit_code == 0, r.stderr
    data = json.loads(j.read_text())
    assert data["stage"] == "vertex"
    assert {i["semantic"]: i["location"] for i in data["inputs"]} == {"POSITION": 0, "NORMAL": 2}


def test_reflect_not_written_on_error(run, tmp_path):
    j = tmp_path / "bad.json"
    r = run("translate", write(tmp_path / "bad.cg", BROKEN), "-o", tmp_path / "bad.frag", "--reflect", j)
    assert r.exit_code == 1 and not j.exists()


# ---- -D, -I, --stage -------------------------------------------------------------------------------------

DEFS = """#include "lib/scale.cgh"
float4 main(float2 uv : TEXCOORD0) : COLOR
{
#ifdef BRIGHT
  return SCALE(float4(uv, 0, 1)) * LEVEL;
#else
  return 0;
#endif
}
"""


def test_defines_and_include_dirs(run, tmp_path):
    write(tmp_path / "inc/lib/scale.cgh", "#define SCALE(x) ((x) * 2.0)\n")
    src = write(tmp_path / "src/d.cg", DEFS)
    r = run("translate", src, "-D", "BRIGHT", "-D", "LEVEL=3", "-I", tmp_path / "inc", "--no-validate")
    assert r.exit_code == 0, r.stderr
    assert "vec4(uv, 0.0, 1.0) * 2.0 * 3.0" in r.stdout


def test_include_outside_search_path_fails(run, tmp_path):
    write(tmp_path / "inc/lib/scale.cgh", "#define SCALE(x) ((x) * 2.0)\n")
    r = run("translate", write(tmp_path / "src/d.cg", DEFS), "--no-validate")
    assert r.exit_code == 1 and "lib/scale.cgh" in r.stderr


def test_stage_inferred(run, tmp_path):
    v = run("translate", write(tmp_path / "v.cg", VERT), "--no-validate")
    f = run("translate", write(tmp_path / "f.cg", FRAG), "--no-validate")
    assert "gl_Position" in v.stdout and "// Translated from Cg by cg2glsl: vertex program" in v.stdout
    assert "fragment program" in f.stdout


def test_stage_forced(run, tmp_path):
    r = run("translate", write(tmp_path / "f.cg", FRAG), "--stage", "vertex", "--no-validate")
    assert "vertex program" in r.stdout or r.exit_code == 1


def test_entry_option(run, tmp_path):
    src = write(tmp_path / "two.cg", FRAG.replace("main", "shade"))
    assert run("translate", src, "--entry", "shade", "--no-validate").exit_code == 0
    r = run("translate", src, "--no-validate")
    assert r.exit_code == 1 and "entry function 'main' not found" in r.stderr


# ---- validate -------------------------------------------------------------------------------------------

@needs_glslang
def test_validate_glsl_files(run, tmp_path):
    good = write(tmp_path / "ok.frag", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
    bad = write(tmp_path / "bad.frag", "#version 330 core\nvoid main() { c = 1; }\n")
    assert run("validate", good).exit_code == 0
    r = run("validate", good, bad)
    assert r.exit_code == 1 and "bad.frag:2: error:" in r.stderr and "ok.frag: ok" in r.stdout


@needs_glslang
def test_validate_cg_file(run, tmp_path):
    src = write(tmp_path / "f.cg", FRAG)
    r = run("validate", src, "-t", "110,330,300es")
    assert r.exit_code == 0, r.stderr
    assert r.stdout.count(": ok") == 3 and "GLSL 300es" in r.stdout
    assert run("validate", write(tmp_path / "bad.cg", BROKEN)).exit_code == 1


def test_validate_unknown_extension_is_usage_error(run, tmp_path):
    r = run("validate", write(tmp_path / "x.txt", "void main() {}\n"))
    assert r.exit_code == 2


# ---- python -m, and no traceback on broken input ---------------------------------------------------------

def test_python_m_help():
    p = subprocess.run([sys.executable, "-m", "cg2glsl", "--help"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0
    for cmd in ("translate", "validate", "render", "diff"):
        assert cmd in p.stdout


BROKEN_INPUTS = {
    "empty": b"",
    "garbage": bytes(range(256)) * 4,
    "unclosed_comment": b"float4 main() : COLOR { /* return 0; }\n",
    "undefined_names": b"Foo main(Bar b : TEXCOORD0) : COLOR { return baz(b); }\n",
    "only_preprocessor": b"#define X 1\n#if X\n#endif\n",
}


@pytest.mark.parametrize("name", list(BROKEN_INPUTS))
def test_no_traceback_on_broken_input(run, tmp_path, name):
    src = tmp_path / f"{name}.cg"
    src.write_bytes(BROKEN_INPUTS[name])
    r = run("translate", src, "-o", tmp_path / "out.frag", "--no-validate")
    assert r.exit_code == 1
    assert "Traceback" not in r.output and "internal" not in r.output
    assert "error" in r.stderr
    assert not (tmp_path / "out.frag").exists()


@pytest.mark.parametrize("depth", [3000, 100000])
def test_deep_nesting_no_traceback(run, tmp_path, depth):
    src = tmp_path / "deep.cg"
    src.write_text("float4 main() : COLOR { return " + "(" * depth + "1" + ")" * depth + "; }\n")
    r = run("translate", src, "--no-validate")
    assert r.exit_code in (0, 1)
    assert "Traceback" not in r.output and "internal compiler error" not in r.output


def test_include_loop(run, tmp_path):
    write(tmp_path / "a.cgh", '#include "b.cgh"\n')
    write(tmp_path / "b.cgh", '#include "a.cgh"\n')
    src = write(tmp_path / "loop.cg", '#include "a.cgh"\nfloat4 main() : COLOR { return 0; }\n')
    r = run("translate", src, "--no-validate")
    assert r.exit_code == 1
    assert "Traceback" not in r.output and "include" in r.stderr


def test_stdin(tmp_path):
    p = subprocess.run([sys.executable, "-m", "cg2glsl", "translate", "-", "--no-validate"], input=FRAG,
                       capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.startswith("#version 330 core")


def test_a_warning_shared_by_several_targets_prints_once(tmp_path):
    src = tmp_path / "w.cg"
    src.write_text("float4 main(float4 a : TEXCOORD0) : COLOR { float3 b = a; return float4(b, 1); }\n")
    from click.testing import CliRunner
    from cg2glsl.cli import main
    r = CliRunner().invoke(main, ["translate", str(src), "-t", "110,330,300es", "--out-dir", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    assert r.output.count("implicit truncation from float4 to float3") == 1
    assert len(list((tmp_path / "o").rglob("*.frag"))) == 3


def test_uniform_defaults_option(tmp_path):
    """--uniform-defaults: a global with a default is a constant on 300es unless 'uniform' is asked;
    reflection lists only what stays a uniform, with its default."""
    src = tmp_path / "d.cg"
    src.write_text("float4 tint = { 1, 0.5, 0.25, 1 };\nfloat4 main(uniform float k) : COLOR { return tint * k; }\n")
    runner = CliRunner()
    out, refl = tmp_path / "d.frag", tmp_path / "d.json"
    base = ["translate", str(src), "-t", "300es", "--no-validate", "-o", str(out), "--reflect", str(refl)]
    r = runner.invoke(main, base)
    assert r.exit_code == 0 and "becomes a constant" in r.output, r.output
    assert "const vec4 tint = vec4(1.0, 0.5, 0.25, 1.0);" in out.read_text()
    assert [u["name"] for u in json.loads(refl.read_text())["uniforms"]] == ["k"]
    r = runner.invoke(main, base + ["--uniform-defaults", "uniform"])
    assert r.exit_code == 0 and "initializer of uniform 'tint' dropped" in r.output, r.output
    assert "uniform vec4 tint;" in out.read_text()
    assert [u.get("default") for u in json.loads(refl.read_text())["uniforms"]] == [None, [1, 0.5, 0.25, 1]]
    r = runner.invoke(main, base + ["--uniform-defaults", "zero"])
    assert r.exit_code == 2
    assert "--uniform-defaults" in runner.invoke(main, ["translate", "--help"]).output
