"""The fast path of `translate` (cg2glsl/quick.py) does exactly what the click command does, or nothing."""
from __future__ import annotations

import click
import pytest
from click.testing import CliRunner

from cg2glsl import quick
from cg2glsl.cli import main as click_main

from conftest import needs_glslang

FRAG = """uniform sampler2D image : TEXUNIT1;
uniform float4 tint;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
  return tex2D(image, uv) * tint;     // tinted
}
"""
VERT = """#define SCALE 2.0
float4 shade(float4 p : POSITION, uniform float4x4 mvp) : POSITION { return mul(mvp, p) * SCALE; }
"""
WARNS = "float4 main(float4 uv : TEXCOORD0) : COLOR { float2 x = uv; return x.xyxy; }\n"   # truncation warning
BROKEN = "float4 main() : COLOR { return undefinedThing; }\n"


@pytest.fixture
def project(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f.cg").write_text(FRAG)
    (tmp_path / "v.cg").write_text(VERT)
    (tmp_path / "w.cg").write_text(WARNS)
    (tmp_path / "bad.cg").write_text(BROKEN)
    (tmp_path / "inc").mkdir()
    return tmp_path


def _fast(args, capsys):
    code = quick.fast_translate(args)
    out = capsys.readouterr()
    return code, out.out, out.err


CLEAN = [
    ["f.cg", "--no-validate"],
    ["f.cg", "-t", "100es", "--no-validate", "-o", "out.frag"],
    ["v.cg", "--entry=shade", "-s", "vertex", "-t300es", "-I", "inc", "-DSCALE=3.0", "--no-validate", "-o",
     "v.vert"],
    ["-q", "--no-validate", "--target", "450", "f.cg", "--output", "o.glsl"],
]


@pytest.mark.parametrize("args", CLEAN, ids=lambda a: " ".join(a))
def test_clean_translations_match_the_click_command(args, project, capsys):
    code, out, err = _fast(args, capsys)
    assert code == 0 and err == ""
    written = {p.name: p.read_text() for p in project.iterdir() if p.suffix in (".frag", ".vert", ".glsl")}
    for p in project.iterdir():
        if p.name in written:
            p.unlink()
    r = CliRunner().invoke(click_main, ["translate", *args], catch_exceptions=False)
    assert r.exit_code == 0
    assert out == r.stdout
    assert written == {p.name: p.read_text() for p in project.iterdir() if p.suffix in (".frag", ".vert", ".glsl")}


@needs_glslang
def test_validated_translation_matches(project, capsys):
    code, out, err = _fast(["f.cg"], capsys)
    r = CliRunner().invoke(click_main, ["translate", "f.cg"], catch_exceptions=False)
    assert (code, out, err) == (0, r.stdout, "") and r.exit_code == 0


@pytest.mark.parametrize("args", [
    ["--help"], ["f.cg", "-h"], ["w.cg", "--no-validate"], ["bad.cg", "--no-validate"], ["missing.cg"],
    ["f.cg", "v.cg"], ["f.cg", "-t", "330,450"], ["f.cg", "--entry", "auto"], ["f.cg", "--out-dir", "o"],
    ["f.cg", "--stage", "geometry"], ["f.cg", "-t", "999"], ["-", "--no-validate"], ["f.cg", "-e"],
    ["f.cg", "--no-validate=1"], ["f.cg", "-qe", "main"], ["f.cg", "-o", "inc"], ["inc"], ["f.cg", "-I", "f.cg"],
    ["f.cg", "--jobs", "2"], ["f.cg", "--", "x"], ["f.cg", "-D", "=1"],
], ids=lambda a: " ".join(a))
def test_anything_else_is_left_to_click_untouched(args, project, capsys):
    before = sorted(p.name for p in project.iterdir())
    assert _fast(args, capsys) == (None, "", "")
    assert sorted(p.name for p in project.iterdir()) == before


def test_the_fast_options_are_translate_options_of_the_same_kind():
    cmd = click_main.get_command(click.Context(click_main), "translate")
    by_flag = {o: p for p in cmd.params if isinstance(p, click.Option) for o in p.opts + p.secondary_opts}
    for flag, (dest, takes_value, repeatable) in quick._OPTIONS.items():
        p = by_flag[flag]
        assert p.name == dest, flag
        assert p.is_flag != takes_value and bool(p.multiple) == repeatable, flag
