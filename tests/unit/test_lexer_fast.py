"""The lexer's shortcuts (syntax/lexer.py) give the tokens a plain reading of the text would.

The master regex splits punctuation and operators over several groups, PATCH_n comes from the word
table, tokens come in chunks, and `shared_punctuation` hands out one token per dropped spelling:
each is held here to a simple reference.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.syntax.lexer import _OPERATORS, OPERATOR_TYPES, LexError, tokenize

SPELLINGS = [op for op, _ in _OPERATORS]
TESTS = Path(__file__).resolve().parent.parent


def _munch(text: str) -> list[str]:
    """Longest-match split of a run of operator characters: the reference reading."""
    out = []
    i = 0
    while i < len(text):
        op = max((s for s in SPELLINGS if text.startswith(s, i)), key=len)
        out.append(op)
        i += len(op)
    return out


def test_every_operator_spelling_is_one_token_of_its_type():
    for op, ttype in _OPERATORS:
        toks = list(tokenize(f"a {op} b"))
        assert [(t.type, str(t)) for t in toks] == [("IDENT", "a"), (ttype, op), ("IDENT", "b")], op


@pytest.mark.parametrize("first", SPELLINGS)
def test_operator_pairs_split_longest_first(first):
    for second in SPELLINGS:
        text = first + second
        if "//" in text or "/*" in text or "*/" in text:
            continue                    # a comment, not operators
        toks = list(tokenize(text))
        assert [str(t) for t in toks] == _munch(text), text
        assert [t.type for t in toks] == [OPERATOR_TYPES[s] for s in _munch(text)]
        assert [(t.start_pos, t.end_pos) for t in toks] == _offsets(_munch(text))


def _offsets(parts):
    out, pos = [], 0
    for p in parts:
        out.append((pos, pos + len(p)))
        pos += len(p)
    return out


def test_patch_qualifiers_are_exactly_patch_1_to_32():
    words = {f"PATCH_{i}": t.type for i in range(0, 40)
             for t in tokenize(f"PATCH_{i}")}
    assert all(words[f"PATCH_{i}"] == "QUALIFIER" for i in range(1, 33))
    assert words["PATCH_0"] == words["PATCH_33"] == "IDENT"
    assert [t.type for t in tokenize("PATCH_01 PATCH_ PATCH_3x")] == ["IDENT"] * 3


def _program() -> str:
    """Many statements (several chunks), comments, `[precise]`, every literal kind and struct names."""
    body = "\n".join(f"  float4 v{i} = tex2D(s, uv.xy * {i}.5f) + float4(0x{i:x}, {i}u, 1e-3, .5); // c{i}"
                     for i in range(400))
    return ("struct S { float a; };\ntypedef S T;\n/* block */\n"
            "float4 main(float2 uv : TEXCOORD0, uniform sampler2D s) : COLOR {\n"
            f"  [precise] float p = 1.0;\n  T t; t.a = 2.0;\n{body}\n  return v0[0] > 1 ? v1 : v2;\n}}\n")


def test_tokens_cover_their_text_and_come_in_order():
    text = _program()
    comments = []
    toks = list(tokenize(text, comments=comments))
    assert len(toks) > 3 * 256 and len(comments) == 401
    assert all(a.end_pos <= b.start_pos for a, b in zip(toks, toks[1:]))
    precise = [t for t in toks if t.type == "QUALIFIER" and t == "precise"]
    assert [text[t.start_pos:t.end_pos] for t in precise] == ["[precise]"]
    assert all(text[t.start_pos:t.end_pos] == t for t in toks if t not in precise)
    assert [t.type for t in toks if t == "T"] == ["IDENT", "TYPE_NAME"]    # typedef'd, then a type


def test_a_stretch_lexes_as_its_slice_at_its_offsets():
    # tokenize(text, start=, stop=) (the declaration memo's regions, lexed in place)
    text = _program()
    cuts = [i + 1 for i, ch in enumerate(text) if ch in ";}"]
    for a, b in [(0, cuts[0]), (cuts[3], cuts[40]), (cuts[41], len(text)), (cuts[-2], cuts[-1])]:
        ca, cb = [], []
        whole = [(t.type, str(t), t.start_pos + a, t.end_pos + a) for t in tokenize(text[a:b], comments=ca)]
        part = [(t.type, str(t), t.start_pos, t.end_pos) for t in tokenize(text, comments=cb, start=a, stop=b)]
        assert part == whole and len(part) > 0
        assert cb == [(x + a, c) for x, c in ca]
    bad = "float a; @ float b;"                        # an error beyond `stop` is not met; one before it is
    assert [str(t) for t in tokenize(bad, stop=8)] == ["float", "a", ";"]
    assert [str(t) for t in tokenize(bad, start=10)] == ["float", "b", ";"]
    with pytest.raises(LexError) as e:
        list(tokenize(bad, stop=10))
    assert e.value.pos == 9
def test_shared_punctuation_changes_nothing_but_the_dropped_tokens():
    text = _program()
    real = list(tokenize(text))
    shared = list(tokenize(text, shared_punctuation=True))
    assert [t.type for t in real] == [t.type for t in shared]
    assert [str(t) for t in real] == [str(t) for t in shared]
    for a, b in zip(real, shared):
        if not a.type.startswith("_"):              # what the grammar keeps keeps its position
            assert (a.start_pos, a.end_pos) == (b.start_pos, b.end_pos)


@pytest.mark.parametrize("path", sorted((TESTS / "in").glob("*.cg"))[::5], ids=lambda p: p.stem)
def test_shared_punctuation_parses_to_the_same_tree(path):
    from cg2glsl.preprocess import preprocess
    from cg2glsl.syntax.parser import get_parser
    from cg2glsl.syntax.lexer import Token
    text = preprocess(path.read_text(encoding="utf-8", errors="replace"), path.name).text
    eof = Token("$END", "", 0, None, None, None, None, 0)
    try:
        real = get_parser().parse(tokenize(text), eof)
    except Exception as e:             # an error test: the shared tokens must fail alike
        with pytest.raises(type(e)):
            get_parser().parse(tokenize(text, shared_punctuation=True), eof)
        return
    assert repr(get_parser().parse(tokenize(text, shared_punctuation=True), eof)) == repr(real)


def test_lexical_errors_after_many_chunks():
    text = "float a;\n" * 1000 + "float b = 1 @ 2;"
    with pytest.raises(LexError) as e:
        list(tokenize(text))
    assert e.value.pos == text.index("@")
    with pytest.raises(LexError, match="unterminated"):
        list(tokenize("float a;\n" * 1000 + "/* open"))


PRECISE = [
    "void f() { [precise] float a = 1.0; }",                           # the lexer's one token
    "void f() { [ /* c */ precise ] float a = 1.0; }",                  # merge_precise's (a comment inside)
    "float g([precise] float x) { return x; }",                         # not where a statement starts
    "void f() { float a[2]; a[ [precise] 0 ] = 1.0; }",                 # a syntax error either way
    "precise float h(precise float x) { precise float y = x; return y; }",
]


@pytest.mark.parametrize("text", PRECISE)
def test_precise_straight_from_the_lexer_as_after_merge_precise(text):
    """parse() takes a text whose only rewrite word is `precise` straight from the lexer: the same
    tree and diagnostics as the token list after merge_precise (the way such texts went before)."""
    from cg2glsl.diagnostics import Sink
    from cg2glsl.syntax.parser import get_parser, parse
    from cg2glsl.syntax.recovery import parse_tokens
    from cg2glsl.syntax.tokens import merge_precise
    fast_sink, careful_sink = Sink(), Sink()
    fast = parse(text, fast_sink)
    comments = []
    careful = parse_tokens(get_parser(), merge_precise(list(tokenize(text, comments=comments))), text,
                           careful_sink)
    if careful is not None:
        careful.comments = comments
    assert repr(fast) == repr(careful)
    assert [(d.span, d.message) for d in fast_sink.items] == [(d.span, d.message) for d in careful_sink.items]


def test_bracketed_precise_sends_the_text_the_careful_way():
    from cg2glsl.syntax.lexer import Rewrite
    with pytest.raises(Rewrite):
        list(tokenize("float g([precise] float x);", texture_words=set()))
    assert len(list(tokenize("void f() { [precise] float a; }", texture_words=set()))) == 10
