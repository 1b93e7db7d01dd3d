"""The parser's own Span maker (syntax/parser.py `_make_span`, `_span`) makes what Span(start, end) makes.

It sets Span's two slots directly instead of calling the record's __init__; these tests fail when Span
gains a field, loses its slots, or the two ways give different objects.
"""
from __future__ import annotations

import pytest

from cg2glsl.diagnostics import Sink
from cg2glsl.records import FrozenInstanceError, fields
from cg2glsl.source import Span
from cg2glsl.syntax import ast
from cg2glsl.syntax.lexer import Token
from cg2glsl.syntax.parser import _join, _join2, _make_span, _span, parse


def test_span_has_the_two_fields_the_maker_sets():
    assert fields(Span) == ("start", "end")
    assert Span.__slots__ == ("start", "end")


@pytest.mark.parametrize("start,end", [(0, 0), (3, 7), (120, 4096)])
def test_made_span_equals_a_constructed_one(start, end):
    made = _make_span(start, end)
    built = Span(start, end)
    assert type(made) is Span
    assert made == built and hash(made) == hash(built) and repr(made) == repr(built)
    assert made.to(Span(1, 9000)) == built.to(Span(1, 9000))
    with pytest.raises(FrozenInstanceError):
        made.start = 1


def test_token_and_join_spans():
    a = Token("IDENT", "ab", 4, None, None, None, None, 6)
    b = Token("IDENT", "c", 10, None, None, None, None, 11)
    assert _span(a) == Span(4, 6)
    assert _join(b, a) == Span(4, 11)
    assert _join() == Span(0, 0)


def test_join2_is_join_of_two():
    a = Token("IDENT", "ab", 4, None, None, None, None, 6)
    n = ast.Name(Span(8, 9), "x")
    wide = ast.Name(Span(2, 20), "y")
    no_span = ast.Name(None, "z")
    for x, y in [(n, wide), (wide, n), (a, n), (n, a), (no_span, n), (n, no_span), (no_span, no_span)]:
        assert _join2(x, y) == _join(x, y), (x, y)


def test_parsed_spans_cover_their_text():
    text = "float4 main(float2 uv : TEXCOORD0) : COLOR\n{\n  return uv.xyxy * 2.0 + f(uv, 1);\n}\n"
    module = parse(text, Sink())
    ret = module.items[0].body.body[0]
    add = ret.value
    assert isinstance(add, ast.Binary) and add.op == "+"
    assert add.span == Span(add.left.span.start, add.right.span.end)     # a call's span ends at its last argument
    assert text[add.op_span.start:add.op_span.end] == "+"
    assert text[add.left.span.start:add.left.span.end] == "uv.xyxy * 2.0"
    assert type(add.span) is Span and add.span == Span(add.span.start, add.span.end)
    call = add.right
    assert text[call.name_span.start:call.name_span.end] == "f" and text[call.args[1].span.start:call.span.end] == "1"
