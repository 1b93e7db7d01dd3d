"""The multi-pass renderer against RetroArch's rules, on tiny hand-written RetroArch GLSL passes.

Each test writes a .glslp next to copies of the passes it names (tests/data/presets/) and
checks what RetroArch's GL driver would produce: sizes, orientation, frame counters,
history, feedback, framebuffer formats, look-up textures, parameters, aliases, wrap modes.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from cg2glsl.multipass.chain import Chain, ChainError, PassSpec
from cg2glsl.multipass.presetfile import load_chain
from cg2glsl.multipass.command import render_preset, render_preset_command
from cg2glsl.multipass.render import pass_sizes

DATA = Path(__file__).resolve().parents[1] / "data"
PASSES = DATA / "presets"
PIXELART = DATA / "pixelart.png"

pytestmark = pytest.mark.render


def preset(tmp_path, text: str, name="p.glslp") -> str:
    for f in PASSES.iterdir():
        shutil.copy(f, tmp_path / f.name)
    shutil.copy(PIXELART, tmp_path / "stripes.png")
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def input_image():
    from cg2glsl.multipass.render import load_frames
    return load_frames(str(PIXELART))[0].astype(np.float32) / 255.0


def test_pass_sizes_follow_the_scale_rules():
    ch = Chain("x", [PassSpec("a", scale_type_x="source", scale_type_y="source", scale_x=2.0, scale_y=1.5),
                     PassSpec("b", scale_type_x="viewport", scale_type_y="absolute", scale_x=0.5, scale_y=37),
                     PassSpec("c"),
                     PassSpec("d")])
    # 2x / 1.5x the 10x7 source (truncated), half the viewport's width by 37 px, unscaled: 1x, last: viewport
    assert pass_sizes(ch, (10, 7), (300, 200)) == [(20, 10), (150, 37), (150, 37), (300, 200)]


def test_one_copy_pass_reproduces_the_input_upright(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 1\nshader0 = copy.glsl\nfilter_linear0 = false\n")
    img = input_image()
    res = render_preset(p, str(PIXELART), viewport=(img.shape[1], img.shape[0]), ctx=ctx)
    assert np.array_equal(res.image, img)
    exact = render_preset(p, str(PIXELART), viewport=(img.shape[1], img.shape[0]), ctx=ctx, texture_size="exact")
    assert np.array_equal(exact.image, img)


def test_scaled_passes_and_the_sizes_each_pass_sees(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 3\n"
               "shader0 = copy.glsl\nfilter_linear0 = false\nscale_type0 = source\nscale0 = 2.0\n"
               "shader1 = sizes.glsl\nfilter_linear1 = false\nscale_type_x1 = absolute\nscale_x1 = 100\n"
               "scale_type_y1 = viewport\nscale_y1 = 0.5\nfloat_framebuffer1 = true\n"
               "shader2 = copy.glsl\nfilter_linear2 = false\n")
    res = render_preset(p, str(PIXELART), viewport=(256, 200), ctx=ctx)
    assert res.passes == [(128, 96), (100, 100), (256, 200)]
    # pass 1 sees its 128-px input in a 128-px texture, writes a 100x100 output
    got = np.rint(res.pass_images[1][0, 0] * 1024)
    assert got.tolist() == [128, 128, 100, 100]
    assert res.image.shape == (200, 256, 4)


def test_power_of_two_textures_make_texture_size_exceed_input_size(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 2\nshader0 = sizes.glsl\nfilter_linear0 = false\n"
               "float_framebuffer0 = true\nscale_type0 = source\nscale0 = 1.0\n"
               "shader1 = copy.glsl\nfilter_linear1 = false\n")
    res = render_preset(p, str(PIXELART), viewport=(64, 48), ctx=ctx)
    # the 64x48 frame lives in a 64x64 texture; x sizes: input 64, texture 64, output 64x48
    assert np.rint(res.pass_images[0][0, 0] * 1024).tolist() == [64, 64, 64, 48]
    p2 = preset(tmp_path, "shaders = 2\nshader0 = sizes.glsl\nfilter_linear0 = false\n"
                "float_framebuffer0 = true\nscale_type0 = absolute\nscale_x0 = 40\nscale_y0 = 10\n"
                "shader1 = sizes.glsl\nfilter_linear1 = false\nfloat_framebuffer1 = true\n"
                "scale_type1 = source\nscale1 = 1.0\nshader2 = copy.glsl\n".replace("shaders = 2", "shaders = 3"),
                "p2.glslp")
    res = render_preset(p2, str(PIXELART), viewport=(64, 48), ctx=ctx)
    assert np.rint(res.pass_images[1][0, 0] * 1024).tolist() == [40, 64, 40, 10]


def test_frame_count_counts_frames_modulo_frame_count_mod(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 2\nshader0 = framecount.glsl\nframe_count_mod0 = 3\n"
               "scale_type0 = source\nshader1 = framecount.glsl\n")
    res = render_preset(p, str(PIXELART), frames=5, viewport=(8, 8), ctx=ctx)
    assert [round(f[0, 0, 0] * 255) for f in res.frames] == [0, 1, 2, 3, 4]
    assert round(res.pass_images[0][0, 0, 0] * 255) == 4 % 3
    assert round(res.image[0, 0, 1] * 255) == 1          # FrameDirection


def test_prev_is_the_last_frame_and_black_before_it(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 1\nshader0 = history.glsl\nfilter_linear0 = false\n")
    img = input_image()
    h, w = img.shape[:2]
    res = render_preset(p, str(PIXELART), frames=8, viewport=(w, h), scroll=(1, 0), ctx=ctx)
    left = slice(0, w // 2)
    assert not res.frames[0].any() or np.allclose(res.frames[0][:, left, :3], 0)
    for k in range(1, 8):
        prev = np.roll(img, k - 1, 1)
        assert np.array_equal(res.frames[k][:, left], prev[:, left]), k
    # PREV6 is seven frames back: black until frame 7
    assert np.allclose(res.frames[6][:, w // 2:, :3], 0)
    assert np.array_equal(res.frames[7][:, w // 2:], img[:, w // 2:])


def test_feedback_pass_reads_its_own_last_output(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 2\nfeedback_pass = 0\nshader0 = accumulate.glsl\n"
               "scale_type0 = source\nshader1 = copy.glsl\n")
    res = render_preset(p, str(PIXELART), frames=4, viewport=(8, 8), ctx=ctx)
    assert [round(f[0, 0, 0] * 255) for f in res.frames] == [1, 2, 3, 4]
    assert [round(f[0, 0, 1] * 255) for f in res.frames] == [2, 4, 6, 8]


@pytest.mark.parametrize("fmt,expected", [("", 0.25), ("float_framebuffer0 = true\n", 0.5)])
def test_float_framebuffers_keep_values_over_one(ctx, tmp_path, fmt, expected):
    p = preset(tmp_path, "shaders = 2\nshader0 = overbright.glsl\nscale_type0 = source\n" + fmt +
               "shader1 = quarter.glsl\n")
    res = render_preset(p, str(PIXELART), viewport=(8, 8), ctx=ctx)
    assert abs(res.image[0, 0, 0] - expected) <= 1.0 / 255


def test_srgb_framebuffers_store_encoded_and_read_back_linear(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 2\nshader0 = overbright.glsl\nscale_type0 = source\n"
               "srgb_framebuffer0 = true\nshader1 = copy.glsl\n")
    res = render_preset(p, str(PIXELART), viewport=(8, 8), ctx=ctx)
    g_lin = 0.5
    g_srgb = 1.055 * g_lin ** (1 / 2.4) - 0.055           # what the sRGB framebuffer stores
    assert abs(res.pass_images[0][0, 0, 1] - g_srgb) <= 1.0 / 255
    assert abs(res.image[0, 0, 1] - g_lin) <= 1.5 / 255    # decoded when the next pass samples it


def test_look_up_texture_and_parameters(ctx, tmp_path):
    text = ("shaders = 1\nshader0 = lut_param.glsl\nfilter_linear0 = false\n"
            "textures = Stripes\nStripes = stripes.png\nStripes_linear = false\n")
    img = input_image()
    h, w = img.shape[:2]
    p = preset(tmp_path, text)
    res = render_preset(p, str(PIXELART), viewport=(w, h), ctx=ctx)
    assert np.abs(res.image[..., :3] - img[..., :3] * 0.5).max() <= 1 / 255     # #pragma default
    p = preset(tmp_path, text + "parameters = \"GAIN\"\nGAIN = 0.25\n", "q.glslp")
    res = render_preset(p, str(PIXELART), viewport=(w, h), ctx=ctx)
    assert np.abs(res.image[..., :3] - img[..., :3] * 0.25).max() <= 1 / 255    # the preset's value
    res = render_preset(p, str(PIXELART), viewport=(w, h), ctx=ctx, params={"GAIN": 1.0, "OFFSET": 0.0})
    assert np.abs(res.image[..., :3] - img[..., :3]).max() <= 1 / 255           # --param wins


def test_aliases_pass_numbers_and_relative_passes(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 3\n"
               "shader0 = overbright.glsl\nalias0 = FIRST\nscale_type0 = absolute\nscale0 = 17\n"
               "shader1 = quarter.glsl\nscale_type1 = source\n"
               "shader2 = passes.glsl\n")
    res = render_preset(p, str(PIXELART), viewport=(8, 8), ctx=ctx)
    r, g, b, a = (round(x * 255) for x in res.image[0, 0])
    assert r == 255                          # FIRST = pass 0 (clamped 2.0), FIRST_ALIAS defined
    assert g == 32                           # PassPrev1 from pass 2 = pass 1: 0.5 / 4
    assert b == 48                           # OrigInputSize: the input frame is 64x48
    assert a == 17                           # FIRSTInputSize: pass 0's output size


@pytest.mark.parametrize("wrap,black", [("clamp_to_border", True), ("repeat", False)])
def test_wrap_mode_of_the_input(ctx, tmp_path, wrap, black):
    p = preset(tmp_path, f"shaders = 1\nshader0 = outside.glsl\nfilter_linear0 = false\nwrap_mode0 = {wrap}\n")
    img = input_image()
    h, w = img.shape[:2]
    res = render_preset(p, str(PIXELART), viewport=(w, h), ctx=ctx, texture_size="exact")
    right = res.image[:, w // 2 + 1:]
    if black:
        assert not right.any()
    else:
        assert np.array_equal(right, img[:, 1:w // 2])


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_cg_passes_through_cgc(ctx, tmp_path):
    p = preset(tmp_path, "shaders = 2\nshader0 = copy.cg\nfilter_linear0 = false\nscale_type0 = source\n"
               "shader1 = framecount.cg\nfilter_linear1 = false\n", "c.cgp")
    img = input_image()
    h, w = img.shape[:2]
    res = render_preset(p, str(PIXELART), frames=3, viewport=(w, h), via="cgc", ctx=ctx, scroll=(1, 0))
    assert [round(f[0, 0, 0] * 255) for f in res.frames] == [0, 1, 2]
    assert np.array_equal(res.frames[2][:, :, 1], np.roll(img, 1, 1)[:, :, 1])      # PREV: frame 1


def test_errors_are_reported_not_raised(tmp_path):
    p = preset(tmp_path, "shaders = 1\nshader0 = missing.glsl\n")
    code, msgs = render_preset_command(p, str(PIXELART), str(tmp_path / "o.png"))
    assert code == 1 and "missing.glsl" in msgs[0]
    assert not (tmp_path / "o.png").exists()
    p = preset(tmp_path, "shaders = 1\nshader0 = copy.glsl\nscale_type0 = sideways\n", "b.glslp")
    code, msgs = render_preset_command(p, str(PIXELART), str(tmp_path / "o.png"))
    assert code == 1 and "sideways" in msgs[0] and "b.glslp" in msgs[0]
    code, msgs = render_preset_command(str(tmp_path / "nope.glslp"), str(PIXELART), str(tmp_path / "o.png"))
    assert code == 2
    with pytest.raises(ChainError):
        load_chain(str(tmp_path / "nope.glslp"))


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_compare_a_cg_preset_both_ways(tmp_path):
    from cg2glsl.multipass.report import compare_preset_command
    p = preset(tmp_path, "shaders = 2\nshader0 = copy.cg\nfilter_linear0 = true\nscale_type0 = source\n"
               "scale0 = 1.5\nshader1 = framecount.cg\nfilter_linear1 = false\n", "c.cgp")
    heat, rep = tmp_path / "h.png", tmp_path / "rep"
    code, text = compare_preset_command(p, str(PIXELART), frames=3, viewport=(96, 72), heatmap_path=str(heat),
                                        report_dir=str(rep))
    assert code == 0 and "agrees with cgc" in text and "3 frames" in text, text
    assert heat.stat().st_size > 0 and (rep / "index.html").exists()


def test_render_preset_cli(tmp_path):
    from click.testing import CliRunner
    from cg2glsl.cli import main
    p = preset(tmp_path, "shaders = 1\nshader0 = lut_param.glsl\n"
               "textures = Stripes\nStripes = stripes.png\nStripes_linear = false\n")
    out = tmp_path / "o.png"
    r = CliRunner().invoke(main, ["render-preset", p, "--input", str(PIXELART), "--viewport", "64x48",
                                  "--param", "GAIN=1", "--frames", "2", "-o", str(out)])
    assert r.exit_code == 0, r.output
    from cg2glsl.render.imgdiff import diff_images, load_image
    assert diff_images(load_image(out)[..., :3], input_image()[..., :3], tolerance=1, max_fraction=0).passed
    r = CliRunner().invoke(main, ["render-preset", p, "--input", str(PIXELART), "--param", "GAIN", "-o", str(out)])
    assert r.exit_code == 2


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_prev_tex_coord_without_a_semantic_through_cgc(ctx, tmp_path):
    """PREV.tex_coord, fed per vertex by name: cgc's GLSL turns it into a uniform struct member, which the
    renderer makes an attribute again, so cgc's passes and cg2glsl's .glslp both show the previous frame."""
    p = preset(tmp_path, "shaders = 1\nshader0 = prevcoord.cg\nfilter_linear0 = false\n", "h.cgp")
    img = input_image()
    h, w = img.shape[:2]
    got = {via: render_preset(p, str(PIXELART), frames=3, viewport=(w, h), via=via, ctx=ctx, scroll=(1, 0))
           for via in ("cgc", "glsl")}
    for via, res in got.items():
        assert np.array_equal(res.frames[2][:, :, 0], np.roll(img, 2, 1)[:, :, 0]), via      # this frame
        assert np.array_equal(res.frames[2][:, :, 1], np.roll(img, 1, 1)[:, :, 1]), via      # PREV: frame 1


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_initialized_uniforms_have_their_values_both_ways(ctx, tmp_path):
    """cgc's GLSL drops a uniform's initializer (the Cg runtime uploads it), so the cgc side uploads it;
    cg2glsl's pass makes it a constant (ES 1.00 has no uniform initializers, RetroArch sets none)."""
    p = preset(tmp_path, "shaders = 1\nshader0 = initialized.cg\nfilter_linear0 = false\n", "i.cgp")
    for via in ("cgc", "glsl"):
        res = render_preset(p, str(PIXELART), viewport=(8, 8), via=via, ctx=ctx)
        assert np.allclose(res.image[0, 0], [0.1875, 0.375, 0.5625, 0.75], atol=1 / 255), via
