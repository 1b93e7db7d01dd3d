"""`.cgp` -> `.glslp` conversion of a small library (tests/preset/lib) and the `preset` command."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from cg2glsl.cli import main
from cg2glsl.preset import convert, parse_cgp, translate_pass, validate_pass_files
from cg2glsl.preset.convert import compile_units

from conftest import needs_glslang

LIB = Path(__file__).parent / "lib"
EXPECTED = Path(__file__).parent / "expected"


def same_settings(cgp: str, glslp: str) -> None:
    """The converted preset says what the original says, with each pass's .cg now a .glsl."""
    a, b = parse_cgp(cgp).settings(), parse_cgp(glslp).settings()
    for p in a["passes"]:
        p["shader"] = os.path.splitext(p["shader"])[0] + ".glsl"
    assert a == b


@needs_glslang
def test_pass_file_snapshot(update_snapshots):
    """The demo pass in RetroArch's format: names, COMPAT_ macros, parameters (a reviewed snapshot)."""
    p = translate_pass(str(LIB / "shaders" / "demo.cg"))
    validate_pass_files([p])
    assert p.ok, [d.message for d in p.diagnostics]
    want = EXPECTED / "demo.glsl"
    if update_snapshots:
        want.parent.mkdir(exist_ok=True)
        want.write_text(p.text)
    assert p.text == want.read_text()
    # RetroArch's names, and nothing of the Cg interface left over
    for name in ("uniform mat4 MVPMatrix;", "COMPAT_ATTRIBUTE vec4 VertexCoord;", "COMPAT_ATTRIBUTE vec2 TexCoord;",
                 "uniform sampler2D Texture;", "uniform sampler2D OrigTexture;", "uniform vec2 OrigTextureSize;",
                 "uniform int FrameCount;", "float(FrameCount)", "uniform sampler2D MASK;",
                 "uniform COMPAT_PRECISION float GAMMA;", "#define GAMMA 2.2",
                 '#pragma parameter GAMMA "Gamma" 2.2 1.0 3.0 0.1', "float luma(vec3 c)", "// brightness of a colour"):
        assert name in p.text
    for cg_name in ("modelViewProj", "IN.", "ORIG.", "struct input_"):
        assert cg_name not in p.text


@needs_glslang
def test_each_stage_compiles_under_each_header():
    p = translate_pass(str(LIB / "shaders" / "demo.cg"))
    units = compile_units(p)
    assert sorted({(u[0], u[3]) for u in units}) == sorted(
        (s, h) for s in ("vertex", "fragment")
        for h in ("#version 110", "#version 130", "#version 100", "#version 300 es"))
    validate_pass_files([p])
    assert p.ok and p.validated


@needs_glslang
@pytest.mark.parametrize("target", ["330", "100es"])
def test_fixed_targets(target):
    p = translate_pass(str(LIB / "shaders" / "demo.cg"), target=target)
    validate_pass_files([p])
    assert p.ok, [d.message for d in p.diagnostics]
    assert "COMPAT_TEXTURE" not in p.text and "uniform sampler2D Texture;" in p.text


@needs_glslang
def test_convert_keeps_layout_and_settings(tmp_path):
    pre = parse_cgp(str(LIB / "demo.cgp"), root=str(LIB))
    conv = convert(pre, str(tmp_path / "out"))
    assert conv.ok, [d.message for p in conv.passes for d in p.diagnostics]
    out = tmp_path / "out"
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) == [
        "demo.glslp", "mask.png", "shaders/demo.glsl"]
    text = (out / "demo.glslp").read_text()
    assert 'shader0 = "shaders/demo.glsl"' in text        # the backslash path, rewritten
    assert len(conv.passes) == 2 and conv.passes[0] is conv.passes[1]   # one .glsl per distinct pass
    same_settings(str(LIB / "demo.cgp"), str(out / "demo.glslp"))


def test_cli_directory_and_errors(tmp_path):
    lib = tmp_path / "lib"
    shutil.copytree(LIB, lib)
    (lib / "broken").mkdir()
    (lib / "broken" / "bad.cgp").write_text("shaders = 1\nshader0 = ../shaders/demo.cg\nscale_type0 = huge\n")
    out = tmp_path / "out"
    r = CliRunner().invoke(main, ["preset", str(lib), "--out-dir", str(out), "--no-validate"])
    assert r.exit_code == 1
    assert f"{lib / 'broken' / 'bad.cgp'}:3: error: scale_type0: unknown scale type 'huge'" in r.output
    assert (out / "demo.glslp").is_file() and not (out / "broken").exists()
    # a pass path that leaves the library: an error, nothing written for it
    (lib / "broken" / "bad.cgp").write_text("shaders = 1\nshader0 = ../../elsewhere.cg\n")
    (tmp_path / "elsewhere.cg").write_text("//\n")
    r = CliRunner().invoke(main, ["preset", str(lib / "broken"), "--out-dir", str(tmp_path / "o2"), "--no-validate"])
    assert r.exit_code == 1 and "escapes the preset folder" in r.output
    assert not (tmp_path / "o2").exists()


def test_cli_pass_that_does_not_translate(tmp_path):
    (tmp_path / "p.cg").write_text("float4 main_fragment() : COLOR { return undefined_thing; }\n")
    (tmp_path / "p.cgp").write_text("shaders = 1\nshader0 = p.cg\n")
    r = CliRunner().invoke(main, ["preset", str(tmp_path / "p.cgp"), "--out-dir", str(tmp_path / "out"),
                                  "--no-validate"])
    assert r.exit_code == 1
    assert "p.cg" in r.output and "error" in r.output
    assert not (tmp_path / "out").exists()


def test_reference_lines_in_single_file_mode(tmp_path):
    """One preset that #references another: the referenced one is converted with it, so the written
    `#reference "..glslp"` names a file that exists, and both parse back to the original settings."""
    lib = tmp_path / "lib"
    shutil.copytree(LIB, lib)
    (lib / "variants").mkdir()
    (lib / "variants" / "sharp.cgp").write_text('# a variant\n#reference "../demo.cgp"\nfilter_linear0 = false\n')
    r = CliRunner().invoke(main, ["preset", str(lib / "variants" / "sharp.cgp"), "--out-dir", str(tmp_path / "out"),
                                  "--no-validate"])
    assert r.exit_code == 0, r.output
    out = tmp_path / "out"
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) == [
        "demo.glslp", "mask.png", "shaders/demo.glsl", "variants/sharp.glslp"]
    assert '#reference "../demo.glslp"' in (out / "variants" / "sharp.glslp").read_text()
    same_settings(str(lib / "variants" / "sharp.cgp"), str(out / "variants" / "sharp.glslp"))
    same_settings(str(lib / "demo.cgp"), str(out / "demo.glslp"))
    # a referenced preset that does not parse on its own: an error, nothing written
    (lib / "demo.cgp").write_text((lib / "demo.cgp").read_text() + "scale_type0 = huge\n")
    r = CliRunner().invoke(main, ["preset", str(lib / "variants" / "sharp.cgp"), "--out-dir", str(tmp_path / "o2"),
                                  "--no-validate"])
    assert r.exit_code == 1 and "unknown scale type 'huge'" in r.output and not (tmp_path / "o2").exists()
