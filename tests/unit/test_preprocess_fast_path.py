"""preprocess() leaves pcpp out only where pcpp could not change what later stages see
(preprocess._needs_pcpp): the fast path and pcpp give the same lines, comments, GLSL and diagnostics."""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render
from cg2glsl.preprocess import _needs_pcpp, preprocess

FORCE = {"CG2GLSL_TEST_FORCE_PCPP": "1"}     # a -D name no text uses: pcpp runs, nothing else changes


def _pre_sig(r):
    return ([line.rstrip() for line in r.text.split("\n")], r.line_map.origins, r.comments, r.header_comments,
            r.pragmas, r.parameters, [str(d) for d in r.diagnostics])


def _result_sig(src, entry):
    r = src.translate(entry)
    return r.glsl, [render(d, r.line_map, default_file="t.cg") for d in r.diagnostics]


SNIPPETS = [
    "float4 main(float4 c : COLOR) : COLOR { return c; }\n",
    "// header\n\n/* multi\n   line */ float4 main() : COLOR { float a = /* c */  bad; return a  +  oops; }   \n",
    "float4 main(uniform float k) : COLOR {\n\n\n\n\n\n\n\n\n  return k  /* q */ * ; }\n",
    "float4 main() : COLOR { return SCALE; }\n",
]


@pytest.mark.parametrize("text", SNIPPETS)
def test_snippets_same_both_ways(text):
    assert not _needs_pcpp(text, {}) and not _needs_pcpp(text, {"OTHER": "1"})
    assert _pre_sig(preprocess(text, "t.cg")) == _pre_sig(preprocess(text, "t.cg", defines=FORCE))
    assert _result_sig(Source(text, "t.cg"), "main") == _result_sig(Source(text, "t.cg", defines=FORCE), "main")


@pytest.mark.parametrize("text, defines", [
    ("#define X 1\n", {}), ("float a = \\\n 1;\n", {}), ("float a ??= 1;\n", {}), ("int l = __LINE__;\n", {}),
    ("float4 main() : COLOR { return SCALE; }\n", {"SCALE": "2"}),
])
def test_what_pcpp_could_change_goes_to_pcpp(text, defines):
    assert _needs_pcpp(text, defines)


def test_a_define_named_in_the_text_is_expanded():
    text = "float4 main() : COLOR { return SCALE; }\n"
    r = Source(text, "t.cg", defines={"SCALE": "float4(2)"}).translate("main")
    assert r.ok and "vec4(2" in r.glsl


def _nvidia_programs():
    try:
        from benchmarks.corpus import programs
    except ImportError:      # pragma: no cover
        return []
    return programs()


@pytest.mark.skipif(not _nvidia_programs(), reason="NVIDIA's Cg examples (nvidia-cg-doc) are not installed")
def test_nvidia_examples_same_both_ways():
    fast = 0
    for path, entry, stage in _nvidia_programs():
        text = Path(path).read_text(encoding="utf-8", errors="replace")
        if _needs_pcpp(text, {}):
            continue
        fast += 1
        assert _pre_sig(preprocess(text, path)) == _pre_sig(preprocess(text, path, defines=FORCE)), path
        a = Source(text, path).translate(entry, stage=stage)
        b = Source(text, path, defines=FORCE).translate(entry, stage=stage)
        assert (a.glsl, [render(d, a.line_map) for d in a.diagnostics]) == \
               (b.glsl, [render(d, b.line_map) for d in b.diagnostics]), path
    assert fast >= 50
