"""Sampler aliases and statically dead code: where cg2glsl refuses, and why (sema/aliases.py).

What resolves is pinned by the snapshots sampler_alias_global, sampler_alias_calls,
sampler_alias_local, sampler_struct_copy, sampler_struct_split and static_dead_code (tests/in),
which tests/compare/test_snapshot_inputs.py also renders against cgc (sampler_struct_split here,
against cgc's GLSL of the program written out by hand, since cgc's own does not compile).
"""
from __future__ import annotations

import shutil

import pytest

from cg2glsl.compiler import Source

needs_cgc = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")

HEAD = "float4 main(float2 uv : TEXCOORD0, uniform sampler2D a, uniform sampler2D b, uniform float k) : COLOR\n"

RUN_TIME = {
    "branch": "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD +
              "{\n  if (k > 0.5) g = a; else g = b;\n  return f(uv);\n}\n",
    "ternary": HEAD + "{\n  sampler2D s = k > 0.5 ? a : b;\n  return tex2D(s, uv);\n}\n",
    "loop": HEAD + "{\n  sampler2D s = a;\n  float4 c = 0;\n  for (int i = 0; i < 2; i++) { c += tex2D(s, uv); "
            "s = b; }\n  return c;\n}\n",
}


def _errors(src, target="330"):
    r = Source(src, "t.cg").translate("main", target=target)
    assert not r.ok and r.glsl is None
    return [d.message for d in r.diagnostics if d.is_error]


@pytest.mark.parametrize("name", sorted(RUN_TIME))
def test_a_sampler_chosen_at_run_time_is_refused(name):
    errs = _errors(RUN_TIME[name])
    assert any("chosen at run time" in m and "GLSL cannot choose a sampler" in m for m in errs), errs


@needs_cgc
def test_cgc_accepts_a_run_time_sampler_but_its_glsl_does_not_compile():
    # why cg2glsl refuses instead: cgc's GLSL assigns samplers, which GLSL has no way to do
    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.tools import glslang
    c = run_cgc_text(RUN_TIME["branch"], "main", "fragment")
    assert c.ok, c.messages
    assert not glslang.validate("fragment", c.glsl).ok


def test_a_constant_condition_decides_the_sampler():
    src = "static const bool big = false;\nsampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD + \
          "{\n  if (big) g = a; else g = b;\n  return f(uv);\n}\n"
    r = Source(src, "t.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "texture(b, uv)" in r.glsl and "sampler2D g" not in r.glsl, r.glsl


def test_a_sampler_read_before_it_is_assigned():
    errs = _errors(HEAD + "{\n  sampler2D s;\n  float4 c = tex2D(s, uv);\n  s = a;\n  return c;\n}\n")
    assert any("'s' is read before anything is assigned to it" in m for m in errs), errs


def test_one_use_with_two_samplers_becomes_a_parameter():
    src = "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD + \
          "{\n  g = a;\n  float4 c = f(uv);\n  g = b;\n  return c + f(uv);\n}\n"
    r = Source(src, "t.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "vec4 f(vec2 uv, sampler2D g)" in r.glsl and "f(uv, a)" in r.glsl and "f(uv, b)" in r.glsl, r.glsl
    assert "uniform sampler2D g;" not in r.glsl and "g = " not in r.glsl


def test_two_samplers_through_a_helper_that_assigns_the_global():
    # a parameter cannot carry what a helper assigns back out: refused, with the reason
    src = ("sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n"
           "uniform sampler2D c;\nfloat4 h(float2 uv) { float4 r = f(uv); g = c; return r + f(uv); }\n" + HEAD +
           "{\n  g = a;\n  return h(uv);\n}\n")
    errs = _errors(src)
    assert any("names 'a' on one call of 'f' and 'c' on another" in m for m in errs), errs


def test_a_global_used_before_its_assignment_stays_a_uniform():
    src = "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD + \
          "{\n  float4 c = f(uv);\n  g = a;\n  return c;\n}\n"
    r = Source(src, "t.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "uniform sampler2D g;" in r.glsl and "texture(g, uv)" in r.glsl


def test_a_split_struct_used_whole_is_refused():
    # its samplers are split off, so it cannot be passed on as the struct that holds them
    src = ("struct S { sampler2D t; float2 size; };\n"
           "float4 f(S s, float2 uv) { return tex2D(s.t, uv / s.size); }\n"
           "float4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR\n"
           "{\n  S loc = IN;\n  loc.size *= 2;\n  return f(loc, uv);\n}\n")
    errs = _errors(src)
    assert any("'loc' holds a sampler and has other members written, so it cannot be used as a whole" in m
               for m in errs), errs


# sampler_struct_split.cg as cgc would need it: cgc's own GLSL keeps the local struct with its
# sampler, which GLSL rejects ("opaque variables must be declared uniform"), so ours is drawn
# against cgc's GLSL of the same program with the copies written out by hand
SPLIT_BY_HAND = """struct lut { sampler2D texture; float gain; };
struct orig { float2 texture_size; sampler2D texture; lut look; };
float4 main(float2 uv : TEXCOORD0, uniform orig ORIG) : COLOR
{
    float2 copy_size = ORIG.texture_size * 2.0;
    float other_gain = ORIG.look.gain + 0.5;
    float2 other_size = float2(64.0, copy_size.y);
    float4 a = tex2D(ORIG.texture, uv * other_size / 64.0) * other_gain;
    float4 b = tex2D(ORIG.look.texture, uv * ORIG.texture_size / 64.0);
    return a * 0.5 + b * 0.5;
}
"""


@needs_cgc
@pytest.mark.render
@pytest.mark.parametrize("target", ["330", "110"])
def test_split_struct_draws_like_cgcs_program_written_by_hand(target):
    from pathlib import Path

    from cg2glsl.compare.cgc import run_cgc_text
    from cg2glsl.compare.diff import compare_source
    src = (Path(__file__).resolve().parents[1] / "in" / "sampler_struct_split.cg").read_text()
    c = compare_source(src, "<split>/sampler_struct_split.cg", "main", target=target,
                       cgc=run_cgc_text(SPLIT_BY_HAND, "main", "fragment"))
    assert c.agrees, f"{c.status}: {c.reason}\n--- cg2glsl:\n{c.ours_glsl}"


REFUSED_BY_BOTH = {
    # only literals and `static const` names decide a branch statically; a plain `const` does not
    "plain_const_branch": "float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  const bool c = false;\n"
                          "  float4 r = 0;\n  if (c) r = NOPE;\n  return r;\n}\n",
    "loop_not_folded": "float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  float4 r = 0;\n"
                       "  for (int i = 0; i < 0; i++) r = NOPE;\n  return r;\n}\n",
    "live_branch": "static const bool c = true;\nfloat4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  float4 r = 0;\n"
                   "  if (c) r = NOPE;\n  return r;\n}\n",
    "struct_defined_again_differently": "struct S { float2 a; float b; };\nstruct S { float2 a; float c; };\n"
                                        "float4 main(uniform S IN) : COLOR { return float4(IN.a, IN.c, 1); }\n",
    "plain_const_array_size": "float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  const int n = 2;\n"
                              "  float a[n];\n  a[0] = 1; a[1] = 2;\n  return a[1];\n}\n",
}


@needs_cgc
@pytest.mark.parametrize("name", sorted(REFUSED_BY_BOTH))
def test_refused_by_both(name):
    from cg2glsl.compare.cgc import run_cgc_text
    assert not run_cgc_text(REFUSED_BY_BOTH[name], "main", "fragment").ok
    assert _errors(REFUSED_BY_BOTH[name])
