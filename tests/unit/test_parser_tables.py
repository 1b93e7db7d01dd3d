"""The generated parser tables (syntax/cg_tables.py) are in step with cg.lark and parse as lark does.

After editing cg.lark: `make grammar` (python -m cg2glsl.syntax.gen_tables) and commit cg_tables.py.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.preprocess import preprocess
from cg2glsl.syntax import cg_tables, gen_tables, lalr, parser
from cg2glsl.syntax import tokens as passes
from cg2glsl.syntax.lexer import LexError, Token, tokenize

TESTS = Path(__file__).resolve().parent.parent
SOURCES = sorted((TESTS / "in").glob("*.cg")) + sorted((TESTS / "errors").glob("*.cg"))


def test_committed_tables_match_the_grammar():
    grammar = gen_tables.GRAMMAR.read_text(encoding="utf-8")
    assert cg_tables.GRAMMAR == grammar, "cg.lark changed: run `make grammar` and commit syntax/cg_tables.py"
    assert gen_tables.render(gen_tables.build(grammar)) == gen_tables.OUTPUT.read_text(encoding="utf-8"), \
        "syntax/cg_tables.py is not what gen_tables makes of cg.lark: run `make grammar`"


@pytest.fixture(scope="module")
def lark_parser():
    lark = pytest.importorskip("lark")
    from lark.lexer import Lexer

    class _NoLexer(Lexer):
        def __init__(self, conf):
            pass

        def lex(self, *_):
            return iter(())
    return lark.Lark(gen_tables.GRAMMAR.read_text(encoding="utf-8"), parser="lalr", lexer=_NoLexer,
                     transformer=parser._Build(), maybe_placeholders=False)


def _lark_parse(lark_parser, tokens):
    from lark.exceptions import UnexpectedToken
    ip = lark_parser.parse_interactive("")
    try:
        for k, t in enumerate(tokens):
            ip.feed_token(t)
        return ip.feed_eof()
    except UnexpectedToken as e:
        return ("error", len(tokens) if e.token.type == "$END" else k, sorted(e.expected))


def _ours(tokens):
    try:
        return parser.get_parser().parse(tokens, Token("$END", "", 0, None, None, None, None, 0))
    except lalr.ParseError as e:
        return ("error", e.index, sorted(e.expected))


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_same_tree_as_lark(path, lark_parser):
    text = preprocess(path.read_text(encoding="utf-8", errors="replace"), path.name).text
    try:
        tokens = passes.merge_precise(passes.merge_unsigned(passes.drop_effect_state(list(tokenize(text)))))
    except LexError:
        pytest.skip("lexical error: the parser never runs")
    assert repr(_ours(tokens)) == repr(_lark_parse(lark_parser, tokens))


def test_stale_tables_are_rebuilt_not_used(tmp_path, monkeypatch):
    grammar = gen_tables.GRAMMAR.read_text(encoding="utf-8")
    changed = tmp_path / "cg.lark"
    changed.write_text(grammar.replace("| DISCARD _SEMI ", "| DISCARD DISCARD _SEMI "), encoding="utf-8")
    monkeypatch.setattr(lalr, "GRAMMAR", changed)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    tables = lalr.load_tables()
    assert tables["states"] != cg_tables.STATES
    p = lalr.Parser(tables, parser._Build())
    toks = list(tokenize("void f() { discard discard; }"))
    assert p.parse(toks, Token("$END", "", 0, None, None, None, None, 0)) is not None
    assert list((tmp_path / "cache" / "cg2glsl").glob("cg-tables-*.marshal"))   # cached for the next start
    assert lalr.load_tables()["states"] == tables["states"]
