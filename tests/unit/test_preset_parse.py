"""The preset parser: every key of RetroArch's format, and malformed presets."""
from __future__ import annotations

import os

import pytest

from cg2glsl.preset import PresetError, parse_cgp, write_preset_text


def make(tmp_path, text, files=("a.cg", "b.cg", "lut.png")):
    for f in files:
        p = tmp_path / f
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("// pass\n")
    cgp = tmp_path / "p.cgp"
    cgp.write_text(text)
    return str(cgp)


def parse(tmp_path, text, **kw):
    return parse_cgp(make(tmp_path, text), root=str(tmp_path), **kw)


def test_pass_keys(tmp_path):
    pre = parse(tmp_path, """shaders = 2
shader0 = a.cg
filter_linear0 = true
wrap_mode0 = repeat
mipmap_input0 = true
alias0 = FIRST
float_framebuffer0 = true
srgb_framebuffer0 = false
frame_count_mod0 = 32
shader1 = "b.cg"
filter_linear1 = 0
""")
    p0, p1 = pre.passes
    assert (p0.shader, p0.filter_linear, p0.wrap_mode, p0.mipmap_input, p0.alias) == ("a.cg", True, "repeat", True,
                                                                                   "FIRST")
    assert (p0.float_framebuffer, p0.srgb_framebuffer, p0.frame_count_mod) == (True, False, 32)
    assert p0.path == str(tmp_path / "a.cg")
    assert (p1.shader, p1.filter_linear, p1.wrap_mode, p1.alias, p1.scale_valid) == ("b.cg", False,
                                                                                  "clamp_to_border", None, False)
    assert pre.aliases == ["FIRST"]


@pytest.mark.parametrize("lines, want", [
    # scale_typeN sets both axes; scaleN both factors
    ("scale_type0 = viewport\nscale0 = 2.0", ("viewport", "viewport", 2.0, 2.0)),
    # per-axis types and factors
    ("scale_type_x0 = absolute\nscale_x0 = 320\nscale_type_y0 = source\nscale_y0 = 3",
     ("absolute", "source", 320, 3.0)),
    # scale_typeN wins over the per-axis types, scaleN over scale_xN (RetroArch's order)
    ("scale_type0 = source\nscale_type_x0 = viewport\nscale0 = 4\nscale_x0 = 1.5", ("source", "source", 4.0, 4.0)),
    # one axis given: the other is source 1.0
    ("scale_type_x0 = viewport", ("viewport", "source", 1.0, 1.0)),
])
def test_scale(tmp_path, lines, want):
    p = parse(tmp_path, f"shaders = 1\nshader0 = a.cg\n{lines}\n").passes[0]
    assert p.scale_valid
    assert (p.scale_type_x, p.scale_type_y, p.scale_x, p.scale_y) == want


def test_textures_and_parameters(tmp_path):
    pre = parse(tmp_path, """shaders = 1
shader0 = a.cg
textures = "MASK;OTHER"
MASK = lut.png
MASK_linear = true
MASK_wrap_mode = mirrored_repeat
MASK_mipmap = true
OTHER = "lut.png"
parameters = "gamma;scan"
gamma = 2.2
scan = -0.5
""")
    m, o = pre.textures
    assert (m.name, m.value, m.linear, m.wrap_mode, m.mipmap) == ("MASK", "lut.png", True, "mirrored_repeat", True)
    assert (o.name, o.linear, o.wrap_mode, o.mipmap) == ("OTHER", None, "clamp_to_border", False)
    assert pre.parameters == {"gamma": 2.2, "scan": -0.5}


def test_comments_quotes_and_backslashes(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "c.cg").write_text("//\n")
    pre = parse(tmp_path, """# a comment line
shaders = "2"   # trailing comment
shader0 = sub\\c.cg
shader1 = "b.cg" # quoted, then a comment
filter_linear1 = "true"
alias1 = "has#hash"
""")
    assert [p.shader for p in pre.passes] == ["sub/c.cg", "b.cg"]
    assert pre.passes[0].path == str(tmp_path / "sub" / "c.cg")
    assert pre.passes[1].filter_linear is True
    assert pre.passes[1].alias == "has#hash"


def test_reference_lines(tmp_path):
    (tmp_path / "a.cg").write_text("//\n")
    (tmp_path / "b.cg").write_text("//\n")
    (tmp_path / "base.cgp").write_text("shaders = 1\nshader0 = a.cg\nfilter_linear0 = true\n")
    cgp = tmp_path / "top.cgp"
    cgp.write_text('#reference "base.cgp"\nfilter_linear0 = false\n')
    pre = parse_cgp(str(cgp), root=str(tmp_path))
    assert pre.references == [str(tmp_path / "base.cgp")]
    assert [p.shader for p in pre.passes] == ["a.cg"]
    assert pre.passes[0].filter_linear is False     # the referencing preset overrides


def test_unknown_keys_kept_and_warned(tmp_path):
    pre = parse(tmp_path, "shaders = 1\nshader0 = a.cg\nmystery_key = 7\nshader3 = b.cg\n")
    assert pre.unknown == {"mystery_key": "7", "shader3": "b.cg"}
    msgs = [(d.line, d.message) for d in pre.warnings]
    assert (3, "unknown key 'mystery_key' kept; RetroArch ignores it") in msgs
    assert any(line == 4 and "pass 3, but shaders = 1" in m for line, m in msgs)


@pytest.mark.parametrize("text, line, message", [
    ("shaders = 1\nshader0 = missing.cg\n", 2, "pass 0: shader file 'missing.cg' not found"),
    ("shaders = 2\nshader0 = a.cg\n", 1, "shaders = 2 but there is no 'shader1' line"),
    ("shaders = two\nshader0 = a.cg\n", 1, "shaders: expected a non-negative integer, got 'two'"),
    ("shaders = 1\nshader0 = a.cg\nscale0 = big\nscale_type0 = source\n", 3, "scale0: expected a number, got 'big'"),
    ("shaders = 1\nshader0 = a.cg\nframe_count_mod0 = 1.5\n", 3,
     "frame_count_mod0: expected a non-negative integer, got '1.5'"),
    ("shaders = 1\nshader0 = a.cg\nfilter_linear0 = maybe\n", 3, "filter_linear0: expected true or false, got 'maybe'"),
    ("shaders = 1\nshader0 = a.cg\nscale_type0 = screen\n", 3,
     "scale_type0: unknown scale type 'screen' (expected source, viewport, absolute)"),
    ("shaders = 1\nshader0 = a.cg\nwrap_mode0 = clamp\n", 3, "wrap_mode0: unknown wrap mode 'clamp'"),
    ("shaders = 1\nshader0 = ../outside.cg\n", 2, "path '../outside.cg' escapes the preset folder"),
    ("shaders = 1\nshader0 = a.cg\ntextures = T\n", 3, "texture 'T' is listed but has no 'T = path' line"),
    ("shaders = 1\nshader0 = a.cg\ntextures = T\nT = nope.png\n", 4, "texture 'T': file 'nope.png' not found"),
    ("shaders = 1\nshader0 = a.cg\nparameters = g\ng = x\n", 4, "g: expected a number, got 'x'"),
    ("shader0 = a.cg\n", None, "no 'shaders = N' line"),
])
def test_malformed(tmp_path, text, line, message):
    (tmp_path / "lib").mkdir()
    (tmp_path / "outside.cg").write_text("//\n")
    lib = tmp_path / "lib"
    (lib / "a.cg").write_text("//\n")
    cgp = lib / "bad.cgp"
    cgp.write_text(text)
    with pytest.raises(PresetError) as ei:
        parse_cgp(str(cgp), root=str(lib))
    d = ei.value.diagnostic
    assert d.file == str(cgp) and d.line == line
    assert message in d.message


def test_rewrite_keeps_everything_but_pass_paths(tmp_path):
    text = "# header\nshaders = 1\nshader0 = \"a.cg\"  # the pass\nfilter_linear0 = false\nodd = 1\n"
    pre = parse(tmp_path, text)
    out = write_preset_text(pre, {0: "a.glsl"})
    assert out == "# header\nshaders = 1\nshader0 = \"a.glsl\" # the pass\nfilter_linear0 = false\nodd = 1\n"
    glslp = tmp_path / "p.glslp"
    (tmp_path / "a.glsl").write_text("//\n")
    glslp.write_text(out)
    back = parse_cgp(str(glslp), root=str(tmp_path))
    want = pre.settings()
    want["passes"][0]["shader"] = "a.glsl"
    assert back.settings() == want
    assert os.path.basename(back.passes[0].path) == "a.glsl"


def test_feedback_pass(tmp_path):
    pre = parse(tmp_path, "shaders = 2\nshader0 = a.cg\nshader1 = b.cg\nfeedback_pass = 1\n")
    assert pre.feedback_pass == 1
    with pytest.raises(PresetError) as ei:
        parse(tmp_path, "shaders = 1\nshader0 = a.cg\nfeedback_pass = 3\n")
    assert ei.value.diagnostic.line == 3 and "the preset has 1 pass" in ei.value.diagnostic.message


def test_absolute_scale_is_whole_pixels(tmp_path):
    with pytest.raises(PresetError) as ei:
        parse(tmp_path, "shaders = 1\nshader0 = a.cg\nscale_type0 = absolute\nscale0 = 2.5\n")
    assert ei.value.diagnostic.line == 4 and "whole number of pixels" in ei.value.diagnostic.message
