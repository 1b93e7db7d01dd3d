"""`cg2glsl render`, `diff` and `compare` through the command line."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from cg2glsl.cli import main

ROOT = Path(__file__).resolve().parents[2]
KILL = str(ROOT / "original_cg/grate_kill.cg")
VERTEX = str(ROOT / "original_cg/grate_vertex.cg")
LIGHT = ["-u", "s=0.6", "-u", "h=0.5", "-u", "lightDirection=0,0,1", "-u", "lightColor=1,1,1",
         "-u", "slatColor=0.8,0.6,0.4", "-u", "ambientColor=0.1,0.1,0.1"]


@pytest.mark.render
def test_render_writes_a_png_of_the_requested_size(ctx, tmp_path):
    out = tmp_path / "kill.png"
    r = CliRunner().invoke(main, ["render", KILL, "--size", "64x48", *LIGHT, "-o", str(out)])
    assert r.exit_code == 0, r.output
    img = np.asarray(Image.open(out))
    assert img.shape == (48, 64, 4)
    # full-screen varyings: TEXCOORD0 = (u, v), TEXCOORD1 = (u, v, 0, 1) as the eye vector: where
    # u >= s the beam hits a slat's top (lit by the light straight above), elsewhere a side (ambient only)
    top = img[:, -1, :3].astype(int)      # u close to 1
    side = img[:, 1, :3].astype(int)      # u close to 0
    assert (top > side).all()
    assert np.array_equal(side[0], [20, 15, 10])         # 0.8,0.6,0.4 * ambient 0.1, in 8 bits


@pytest.mark.render
def test_render_with_a_vertex_program(ctx, tmp_path):
    out = tmp_path / "pair.png"
    mvp = ",".join(str(x) for x in np.eye(4).reshape(-1))
    r = CliRunner().invoke(main, ["render", KILL, "--vertex", VERTEX, "--size", "32x32", *LIGHT,
                                  "-u", f"modelViewProj={mvp}", "-u", "uvScale=4,4", "-u", "eyePosition=0,0,5",
                                  "-u", "uAxis=1,0,0", "-u", "vAxis=0,1,0", "-u", "nAxis=0,0,1", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.exists()


def test_render_rejects_unknown_uniforms_and_bad_sizes(tmp_path):
    r = CliRunner().invoke(main, ["render", KILL, "--size", "12", "-o", str(tmp_path / "x.png")])
    assert r.exit_code == 2 and "WIDTHxHEIGHT" in r.output
    r = CliRunner().invoke(main, ["render", KILL, "-u", "nosuch=1", "-o", str(tmp_path / "x.png")])
    if "no OpenGL context" not in r.output:
        assert r.exit_code == 2 and "no uniform named nosuch" in r.output
    assert not (tmp_path / "x.png").exists()


def test_diff_exit_codes_and_heatmap(tmp_path):
    a = np.zeros((8, 8, 4), np.uint8)
    a[..., 3] = 255
    b = a.copy()
    b[0, 0, 0] = 200
    Image.fromarray(a).save(tmp_path / "a.png")
    Image.fromarray(b).save(tmp_path / "b.png")
    same = CliRunner().invoke(main, ["diff", str(tmp_path / "a.png"), str(tmp_path / "a.png")])
    assert same.exit_code == 0, same.output
    differ = CliRunner().invoke(main, ["diff", str(tmp_path / "a.png"), str(tmp_path / "b.png"),
                                       "--max-fraction", "0", "--heatmap", str(tmp_path / "h.png")])
    assert differ.exit_code == 1 and (tmp_path / "h.png").exists()
    missing = CliRunner().invoke(main, ["diff", str(tmp_path / "a.png"), str(tmp_path / "nope.png")])
    assert missing.exit_code == 2


@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) not installed")
def test_compare_command_agrees_on_the_demo(ctx, tmp_path):
    r = CliRunner().invoke(main, ["compare", KILL, "--entry", "main", "--heatmap", str(tmp_path / "h.png")])
    assert r.exit_code == 0, r.output
    assert "agrees with cgc" in r.output and (tmp_path / "h.png").exists()
    r = CliRunner().invoke(main, ["compare", VERTEX, "--entry", "main"])
    assert r.exit_code == 0 and "agrees with cgc" in r.output, r.output
