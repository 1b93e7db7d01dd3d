"""preprocess() leaves pcpp out only where pcpp could not change what later stages see
(preprocess._needs_pcpp): the fast path and pcpp give the same GLSL and diagnostics.

pcpp's own text differs (it turns comments into blanks and numbers lines with #line markers), so the
comparison is of what later stages make of each: the translation and its rendered diagnostics. The
other side really runs pcpp: `_needs_pcpp` is patched to say yes (a -D name the text does not use would
not do: the fast path takes such a text too)."""
from __future__ import annotations

from pathlib import Path

import pytest

import cg2glsl.preprocess as preprocess_module
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render
from cg2glsl.preprocess import _needs_pcpp


def _result_sig(text, path, entry, stage=None):
    r = Source(text, path).translate(entry, stage=stage)
    return r.glsl, [render(d, r.line_map, default_file="t.cg") for d in r.diagnostics]


def _both_ways(monkeypatch, text, path="t.cg", entry="main", stage=None):
    fast = _result_sig(text, path, entry, stage)
    with monkeypatch.context() as m:
        m.setattr(preprocess_module, "_needs_pcpp", lambda _text, _defines: True)
        through_pcpp = _result_sig(text, path, entry, stage)
    return fast, through_pcpp


SNIPPETS = [
    "float4 main(float4 c : COLOR) : COLOR { return c; }\n",
    "// header\n\n/* multi-line */ float4 main() : COLOR { float a = /* c */  bad; return a  +  oops; }   \n",
    "// header\n\n/* multi\n   line */ float4 main() : COLOR { float a = /* c */  bad; return a  +  oops; }   \n",
    # a comment opening its line, several on a line, CRLF line ends
    "float4 main() : COLOR {\n   /* a\n      b */  float x = bad;\n  /* c\n */ /* d\n */ return x  + /* e */ oops; }\n",
    "float4 main() : COLOR {\r\n  float a; /* b\r\n c */ a = bad;\r\n  return a  + /* e */ oops; }\r\n",
    "float4 main(uniform float k) : COLOR {\n\n\n\n\n\n\n\n\n  return k  /* q */ * ; }\n",
    "float4 main() : COLOR { return SCALE; }\n",
]


@pytest.mark.parametrize("text", SNIPPETS)
def test_snippets_same_both_ways(monkeypatch, text):
    assert not _needs_pcpp(text, {}) and not _needs_pcpp(text, {"OTHER": "1"})
    fast, through_pcpp = _both_ways(monkeypatch, text)
    assert fast == through_pcpp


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
def test_nvidia_examples_same_both_ways(monkeypatch):
    fast = 0
    for path, entry, stage in _nvidia_programs():
        text = Path(path).read_text(encoding="utf-8", errors="replace")
        if _needs_pcpp(text, {}):
            continue
        fast += 1
        a, b = _both_ways(monkeypatch, text, path, entry, stage)
        assert a == b, path
    assert fast >= 50
