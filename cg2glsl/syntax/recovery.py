"""Syntax errors: what the parser expected in words, and recovery by dropping the statement around one.

Split from syntax/parser.py (which builds the tree): only a text that fails to parse, or that the
token passes rewrite, comes here.
"""
from __future__ import annotations

from ..diagnostics import Sink
from ..source import Span
from . import ast
from .lalr import ParseError, Parser
from .lexer import Token


def _span(tok: Token) -> Span:
    return Span(tok.start_pos, tok.end_pos)


class _BlockError(Exception):
    """A uniform buffer form we do not translate; reported at `span`."""

    def __init__(self, span, message):
        super().__init__(message)
        self.span = span



# What a human calls the terminals the parser expected.
_TERMINAL_NAMES = {
    "_SEMI": "';'", "_COMMA": "','", "_COLON": "':'", "_DOT": "'.'", "_LBRACKET": "'['",
    "_RBRACKET": "']'", "_LPAREN": "'('", "_RPAREN": "')'", "LBRACE": "'{'", "RBRACE": "'}'",
    "IDENT": "identifier", "TYPE_NAME": "type name", "FLOAT_LIT": "number", "INT_LIT": "number",
    "EQUALS": "'='", "ASSIGN_OP": "assignment operator", "STRING": "string",
    "QUALIFIER": "qualifier", "$END": "end of input",
    "ADD_OP": "'+'", "MUL_OP": "'*'", "BANG": "'!'", "TILDE": "'~'", "INCDEC": "'++'", "QUESTION": "'?'",
    "OROR": "'||'", "ANDAND": "'&&'", "BAR": "'|'", "CARET": "'^'", "AMP": "'&'", "EQ_OP": "'=='",
    "REL_OP": "'<='", "LANGLE": "'<'", "RANGLE": "'>'", "SHIFT_OP": "'<<'", "TRUE": "'true'",
    "FALSE": "'false'", "IF": "'if'", "ELSE": "'else'", "FOR": "'for'", "WHILE": "'while'", "DO": "'do'",
    "BREAK": "'break'", "CONTINUE": "'continue'", "RETURN": "'return'", "DISCARD": "'discard'",
    "STRUCT": "'struct'", "TYPEDEF": "'typedef'",
}
# Tokens that say the most about what is missing, in the order people forget them.
_PREFERRED = ("')'", "';'", "']'", "'}'", "identifier", "type name", "number", "','", "':'", "'{'", "'('")


def _describe_expected(expected) -> str:
    names = sorted({_TERMINAL_NAMES.get(e, e.lower()) for e in expected})
    # Keep the message short: the few tokens people actually forget come first.
    if "')'" in names and "';'" in names:
        names = [n for n in names if n != "';'"]   # inside parentheses: ';' would be wrong anyway
    preferred = [n for n in _PREFERRED if n in names]
    rest = [n for n in names if n not in preferred]
    shown = preferred + rest
    if len(shown) > 6:
        shown = shown[:6] + ["..."]
    return ", ".join(shown)


def _describe_token(tok: Token) -> str:
    if tok.type == "$END":
        return "end of input"
    return f"'{tok}'"


MAX_SYNTAX_ERRORS = 10


def parse_tokens(parser: Parser, tokens: list[Token], text: str, sink: Sink) -> ast.Module | None:
    """Parse; on a syntax error, report it, drop the statement around it and parse again.

    Re-parsing from the start after each error (at most MAX_SYNTAX_ERRORS
    times) keeps recovery simple and exact: the parser never sees a state
    that the grammar could not produce.
    """
    dropped = [False] * len(tokens)
    errors = 0
    while True:
        if errors:
            live = [i for i, d in enumerate(dropped) if not d]
            toks = [tokens[i] for i in live]
        else:                  # the first try: every token (no copies)
            live = range(len(tokens))
            toks = tokens
        failed_at = None
        try:
            result = parser.parse(toks, Token("$END", "", 0, None, None, None, None, 0))
            return None if errors else result
        except _BlockError as e:
            sink.error(e.span, str(e), code="unsupported")
            return None
        except ParseError as e:
            tok = e.token
            k = e.index
            at_end = tok.type == "$END"
            if not at_end:
                failed_at = live[k]
            expected = e.expected
            prev = tokens[live[k - 1]] if not at_end and k > 0 else (tokens[live[-1]] if live and at_end else None)
            errors += 1
            unknown = None if at_end else _unknown_type(toks, k, expected)
            if unknown is not None:
                sink.error(_span(unknown), _unknown_type_message(unknown, tokens), code="syntax")
            else:
                _report(sink, tok, prev, expected, text, at_end)
            if at_end:
                opened = _unclosed_braces(toks, text)
                if opened:
                    from ..diagnostics import Diagnostic, Severity
                    sink.add(Diagnostic(Severity.NOTE, "this '{' is never closed", _span(opened[-1]), code="syntax"))
            if at_end or errors >= MAX_SYNTAX_ERRORS:
                if errors >= MAX_SYNTAX_ERRORS and not at_end:
                    sink.error(_span(tok), f"too many syntax errors ({errors}); giving up", code="syntax")
                return None
        start, end = _statement_around(tokens, dropped, failed_at)
        for j in range(start, end + 1):
            dropped[j] = True


_DECL_START = {"_SEMI", "LBRACE", "RBRACE", "QUALIFIER"}


def _unknown_type(toks: list[Token], k: int, expected) -> Token | None:
    """The name in `Name name ...` where a declaration starts and Name is no type, else None.

    Either the parser wanted a type and got a name followed by another name
    (`vec5 thing;`, a parameter `mytype q`), or it read Name as an expression
    at the start of a statement and then met the declared name (`colour3 t = ...`).
    """
    tok = toks[k]
    if tok.type != "IDENT":
        return None
    nxt = toks[k + 1] if k + 1 < len(toks) else None
    if "TYPE_NAME" in expected and "IDENT" not in expected and nxt is not None and nxt.type == "IDENT":
        return tok
    prev = toks[k - 1] if k > 0 else None
    if prev is None or prev.type != "IDENT":
        return None
    before = toks[k - 2] if k > 1 else None
    if before is None or before.type in _DECL_START:
        return prev
    if before.type == "_LPAREN" and k > 2 and toks[k - 3].type == "FOR":
        return prev                                       # for (Name i = 0; ...)
    return None


def _unknown_type_message(tok: Token, tokens: list[Token]) -> str:
    import difflib
    from .lexer import BUILTIN_TYPES
    known = BUILTIN_TYPES | {str(t) for t in tokens if t.type == "TYPE_NAME"}
    close = [k for k in sorted(known) if k.lower() == str(tok).lower()][:1]
    close = close or difflib.get_close_matches(str(tok), sorted(known), n=1, cutoff=0.75)
    return f"unknown type '{tok}'" + (f" (did you mean '{close[0]}'?)" if close else "")


def _report(sink, tok, prev, expected, text, at_end):
    if at_end:
        end = len(text.rstrip())
        exp = _describe_expected(expected)
        sink.error(Span(max(0, end - 1), end), f"unexpected end of input; expected {exp}", code="syntax")
        return
    # The classic: a missing ';' at the end of a line. Point after the previous token.
    if "_SEMI" in expected and prev is not None and "\n" in text[prev.end_pos:tok.start_pos]:
        sink.error(Span(prev.end_pos, prev.end_pos + 1), f"expected ';' after {_describe_token(prev)}",
                   code="syntax")
        return
    sink.error(_span(tok), f"syntax error: unexpected {_describe_token(tok)}; expected "
               f"{_describe_expected(expected)}", code="syntax")


def _statement_around(tokens, dropped, i):
    """[start, end] token indexes of the statement or declaration holding tokens[i]."""
    live = [j for j in range(len(tokens)) if not dropped[j]]
    pos = live.index(i)
    # start: just after the previous ';', '{' or '}'
    k = pos - 1
    while k >= 0 and tokens[live[k]].type not in ("_SEMI", "LBRACE", "RBRACE"):
        k -= 1
    start_k = k + 1
    # end: the ';' that closes it at the same depth, a '}' that closes a block it
    # opened, or just before a '}' that closes the enclosing block
    depth = 0
    parens = 0
    # a `for (...;...;...)` header's semicolons do not end the statement
    in_for = start_k < len(live) and tokens[live[start_k]].type == "FOR"
    end_k = None
    for k in range(start_k, len(live)):
        t = tokens[live[k]].type
        if in_for and t in ("_LPAREN", "_RPAREN"):
            parens += 1 if t == "_LPAREN" else -1
        if t == "LBRACE":
            depth += 1
        elif t == "RBRACE":
            depth -= 1
            if depth == 0:
                end_k = k
                break
            if depth < 0:
                end_k = k - 1
                break
        elif t == "_SEMI" and depth == 0 and parens <= 0:
            end_k = k
            break
    if end_k is None:
        end_k = len(live) - 1
    if end_k < start_k or live[end_k] < i and start_k > pos:
        return i, i
    if end_k < pos and start_k <= end_k:
        return live[start_k], live[end_k]
    if end_k < start_k:
        return i, i
    return live[start_k], live[end_k]


def _indent_of(text: str, pos: int) -> int:
    start = text.rfind("\n", 0, pos) + 1
    line = text[start:pos]
    return len(line) - len(line.lstrip())


def _unclosed_braces(toks: list[Token], text: str) -> list[Token]:
    """The '{' left open, matching each '}' by indentation first (the brace people
    forget is usually the inner one, and the final '}' lines up with the outer)."""
    stack: list[Token] = []
    lost: list[Token] = []
    for t in toks:
        if t.type == "LBRACE":
            stack.append(t)
        elif t.type == "RBRACE" and stack:
            ind = _indent_of(text, t.start_pos)
            k = len(stack) - 1
            while k >= 0 and _indent_of(text, stack[k].start_pos) != ind:
                k -= 1
            if k < 0:
                stack.pop()
            else:
                lost += stack[k + 1:]
                del stack[k:]
    return sorted(stack + lost, key=lambda t: t.start_pos)
