"""Sampler aliases and statically dead code: where cg2glsl refuses, and why (sema/aliases.py).

What resolves is pinned by the snapshots sampler_alias_global, sampler_alias_local,
sampler_struct_copy and static_dead_code (tests/in), which tests/compare/test_snapshot_inputs.py
also renders against cgc.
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


def test_one_use_with_two_samplers():
    src = "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD + \
          "{\n  g = a;\n  float4 c = f(uv);\n  g = b;\n  return c + f(uv);\n}\n"
    errs = _errors(src)
    assert any("names 'a' on one call of 'f' and 'b' on another" in m for m in errs), errs


def test_a_global_used_before_its_assignment_stays_a_uniform():
    src = "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n" + HEAD + \
          "{\n  float4 c = f(uv);\n  g = a;\n  return c;\n}\n"
    r = Source(src, "t.cg").translate("main", target="330")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "uniform sampler2D g;" in r.glsl and "texture(g, uv)" in r.glsl


def test_a_struct_copy_with_other_members_written_is_refused():
    src = ("struct S { sampler2D t; float2 size; };\n"
           "float4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR\n"
           "{\n  S loc = IN;\n  loc.size *= 2;\n  return tex2D(loc.t, uv / loc.size);\n}\n")
    errs = _errors(src)
    assert any("'loc' holds a sampler and has other parts written" in m for m in errs), errs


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
