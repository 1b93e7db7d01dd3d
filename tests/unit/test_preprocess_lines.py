"""Positions through pcpp's path (files with directives) are the source's, as cgc's are: code after a
block comment over several lines, after a macro invocation over several lines, in a file with CRLF
line ends, is reported at its own line and column (pcpp_fast.Fast.keep_lines, LineMap's comment tails).

Each case names the undeclared identifiers it holds and, for one inside a macro's arguments, the text
its diagnostic points at instead (the macro's name); the expected place is found in the source text.
cgc gives the same lines (`cgc -profile glslf -entry main`), except that it puts everything from a
macro's expansion on the line of the invocation's `)`, where we (as gcc) name the macro's line."""
from __future__ import annotations

import pytest

from cg2glsl.compiler import Source
from cg2glsl.preprocess import _needs_pcpp, preprocess

CASES = {
    "comment opening its line": (
        "#define K 1\nfloat4 main() : COLOR {\n   /* a\n      b */  float x = bad1;   float y = /* c */  bad2;\n"
        "  return K; }\n", ["bad1", "bad2"]),
    "several comments on a line": (
        "#define K 1\nfloat4 main() : COLOR {\n  float a = 1; /* c\n d */ /* e\n f */ float b = bad1; /* g\n"
        " h */ float c = bad2; /* i */ float d = bad3;\n  return K; }\n", ["bad1", "bad2", "bad3"]),
    "a macro's expansion after the comment": (
        "#define LONGER (1.0 + 2.0)\nfloat4 main() : COLOR {\n  float a = 1; /* c\n d */ float b = LONGER + bad1;"
        "\n  return a; }\n", ["bad1"]),
    "a comment inside a macro's arguments": (
        "#define F(a, b) (a + b)\nfloat4 main() : COLOR {\n  float w = F(1, /* in\n args */ bad1);"
        " float z = bad2;\n  float v = bad3;\n  float u = F(2,\n    bad4) + 1; float s = F(bad5, 3); float t = bad6;\n"
        "  return w; }\n", [("bad1", "F(1"), "bad2", "bad3", ("bad4", "F(2"), ("bad5", "F(bad5"), "bad6"]),
    "a comment in a directive line": (
        "#define X 1 /* a\n b */ + bad1\n#define Y 2 \\\n  /* c\n */ + 1\nfloat4 main() : COLOR {\n"
        "  float y = X;\n  float z = bad2; /* d\n */ float v = Y + bad3;\n  return y; }\n",
        [("bad1", "X;"), "bad2", "bad3"]),
    "// comments with a line continuation": (
        "#define K 1\nfloat4 main() : COLOR {\n  float a = 1; // note \\\n  float b = bad1;\n"
        "  float c = bad2; /* x \\\n y */ float d = bad3;\n  return K; }\n", ["bad1", "bad2", "bad3"]),
    "a comment over more lines than a #line marker spares": (
        "#define K 1\nfloat4 main() : COLOR {\n  /*\n\n\n\n\n\n\n\n\n  */ float a = bad1;\n  float b = bad2;\n"
        "  return K; }\n", ["bad1", "bad2"]),
    "a macro expanding to nothing after an invocation over lines": (
        "#define E()\n#define F(a, b) b\n#define G(a) a\nfloat4 main() : COLOR {\n  float q = F(E(),\n 1)E() + bad1;\n"
        "  float r = F(1,\n 2)E() + G(bad2);\n  float t = bad3; float s = F(G(1),\n G(2))E(\n) + bad4;\n  return q; }\n",
        ["bad1", ("bad2", "G(bad2"), "bad3", "bad4"]),
    "comments in an inactive branch": (
        "#if 0\n/* a\n b */ float q;\n#endif\nfloat4 main() : COLOR {\n  float a = 1; /* c\n */ float b = bad1;\n"
        "  return a; }\n", ["bad1"]),
}


def _where(text, needle):
    start = text.index(needle)
    assert text.count(needle) == 1, needle
    line = text.count("\n", 0, start) + 1
    return line, start - (text.rfind("\n", 0, start) + 1) + 1


def _reported(text):
    r = Source(text, "t.cg").translate("main")
    out = {}
    for d in r.diagnostics:
        if d.message.startswith("undeclared identifier") and d.span is not None:
            loc = r.line_map.locate(d.span.start)
            out[d.message.split("'")[1]] = (loc.line, loc.column)
    return out


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("newline", ["\n", "\r\n"])
def test_positions_are_the_sources(name, newline):
    text, names = CASES[name]
    assert _needs_pcpp(text, {})
    want = {}
    for n in names:
        n, anchor = n if isinstance(n, tuple) else (n, n)
        want[n] = _where(text, anchor)
    assert _reported(text.replace("\n", newline)) == want


def test_the_same_tokens_on_the_same_lines():
    """What keep_lines changes is only where newlines go: the tokens are pcpp's, and each source line's
    code that is not a macro's expansion is on the output line numbered as that source line."""
    text, _names = CASES["a comment inside a macro's arguments"]
    pp = preprocess(text, "t.cg")
    origin = {}
    for idx, line in enumerate(pp.text.split("\n")):
        for word in line.split():
            origin.setdefault(word, pp.line_map.origins[idx][1])
    for word in ("bad2;", "bad3;", "bad6;", "return"):
        assert origin[word] == _where(text, word)[0], word
    assert "".join(pp.text.split()) == "".join(
        "float4main():COLOR{floatw=(1+bad1);floatz=bad2;floatv=bad3;floatu=(2+bad4)+1;floats=(bad5+3);floatt=bad6;"
        "returnw;}".split())


def test_a_define_inside_a_block_comment_names_no_macro():
    """A source line that differs from its preprocessed line is explained by the macros the file
    #defines (the LineMap's note "in expansion of macro"): a `#define` on a line a block comment continues
    on defines nothing, so a name it spells gets no such note."""
    from cg2glsl.diagnostics import render
    text = "#define W 3\n/* old:\n#define Z 2\n*/ float4 main() : COLOR {\n  return W + Z; }\n"
    r = Source(text, "t.cg").translate("main")
    shown = "\n".join(render(d, r.line_map) for d in r.diagnostics)
    assert "t.cg:5:14: error: undeclared identifier 'Z'" in shown and "macro 'Z'" not in shown, shown
    assert preprocess(text, "t.cg").line_map.macros == {"W"}
