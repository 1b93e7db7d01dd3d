"""Source text as editors write it: BOM, CRLF, Latin-1, non-ASCII comments, __LINE__/__FILE__."""
from __future__ import annotations

import pytest

from cg2glsl.compiler import Source
from cg2glsl.preprocess import read_text
from cg2glsl.tables.charset import ascii_text, utf8_text

FRAG = "// {comment}\nfloat4 main(float4 c : COLOR) : COLOR\n{{\n  return c; // {comment}\n}}\n"


@pytest.mark.parametrize("text,want", [
    ("© 2014 René", "(c) 2014 Rene"),
    ("naïve façade – “quoted” …", 'naive facade - "quoted" ...'),
    ("α + β ≤ π", "alpha + beta <= pi"),
    ("1½ × 2", "1 1/2 x 2"),
    ("Straße, Ærø, Łódź", "Strasse, AEro, Lodz"),
    ("日本", "??"),
    ("bell\x07", "bell?"),
])
def test_ascii_spelling(text, want):
    assert ascii_text(text) == want


def test_utf8_comments_keep_text_but_not_controls_or_bidi_overrides():
    assert utf8_text("© René 日本") == "© René 日本"
    assert utf8_text("a\u202eb\x07c\u00a0d") == "a?b?c d"


@pytest.mark.parametrize("target,want", [("330", "(c) Rene"), ("110", "(c) Rene"), ("100es", "(c) Rene"),
                                         ("450", "© René"), ("300es", "© René")])
def test_comment_text_per_target(target, want):
    r = Source(FRAG.format(comment="© René"), "c.cg").translate("main", target=target)
    assert r.ok and f"// {want}" in r.glsl and "?" not in r.glsl.split("void main()")[0].split("precision")[-1]


@pytest.mark.parametrize("target", ["110", "330", "100es", "450"])
def test_a_spelled_character_never_ends_a_block_comment(target):
    # `*÷` spells `*/` in ASCII: inside a block comment it would end the comment and leave its text as code
    src = "float4 main(float4 c : COLOR) : COLOR\n{\n  /* a *÷ b\n     x *⁄ y */\n  return c;\n}\n"
    r = Source(src, "c.cg").translate("main", target=target)
    assert r.ok, r.diagnostics
    comment = r.glsl[r.glsl.index("/*"):r.glsl.index("return")]
    assert comment.count("*/") == 1 and comment.rstrip().endswith("*/")


def test_bom_crlf_and_latin1_bytes():
    data = FRAG.format(comment="© é").replace("\n", "\r\n").encode("latin-1")
    text = read_text(data)                     # not UTF-8: every byte a Latin-1 character
    assert "© é" in text
    r = Source(text, "l.cg").translate("main", target="330")
    assert r.ok and "// (c) e\n" in r.glsl and "\r" not in r.glsl
    r = Source(read_text(b"\xef\xbb\xbf" + data.decode("latin-1").encode("utf-8")), "u.cg").translate("main")
    assert r.ok and "// (c) e\n" in r.glsl and "?" not in r.glsl


def test_crlf_diagnostic_lines_and_columns():
    text = "float4 main() : COLOR\r\n{\r\n  return oops;\r\n}\r\n"
    r = Source(text, "crlf.cg").translate("main")
    (d,) = r.errors
    loc = r.line_map.locate(d.span.start)
    assert (loc.line, loc.column, loc.text) == (3, 10, "  return oops;")


def test_line_and_file_macros(tmp_path):
    (tmp_path / "h.cgh").write_text("\nfloat header_line() { return __LINE__; }\n")
    main = tmp_path / "m.cg"
    main.write_text('#include "h.cgh"\nfloat4 main(uniform float4 s < string f = __FILE__; >) : COLOR\n'
                    "{\n  return s * __LINE__ + header_line();\n}\n")
    r = Source(main.read_text(), str(main)).translate("main")
    assert r.ok, [d.message for d in r.diagnostics]
    assert "return 2.0;" in r.glsl and "* 4.0 +" in r.glsl


def test_own_lines_stand_for_the_list_of_pairs():
    """LineMap.identity's origins (source.OwnLines) read, compare and pickle as the list they replace."""
    import pickle
    from cg2glsl.source import LineMap
    text = "a\nb\n\nc"
    lm = LineMap.identity(text, "f.cg")
    pairs = [("f.cg", i + 1) for i in range(4)]
    o = lm.origins
    assert o == pairs and pairs == o and not (o != pairs) and list(o) == pairs and len(o) == 4
    assert o[0] == ("f.cg", 1) and o[-1] == ("f.cg", 4) and o[1:3] == pairs[1:3]
    assert o != pairs[:3] and o != [("g.cg", i + 1) for i in range(4)]
    with pytest.raises(IndexError):
        o[4]
    assert pickle.loads(pickle.dumps(o)) == pairs
    assert lm.locate(text.index("c")).line == 4
