"""Plain lines: source lines pcpp would only copy, kept as one token until a macro could change them.

pcpp lexes every line into tokens and passes each token through parsegen, expand_macros and
write() (a few microseconds a token, in plain Python). Most lines of real headers name no macro,
and for them all that work writes the line's own text again. So pcpp_fast.Fast lexes such a line
as ONE token of type TEXT (the line's text; its newline token after it), where nothing in it can
begin a token that goes on over lines, a directive or a token pcpp's lexer does not know: only
ASCII letters, digits, blanks and the operators and punctuators of C (no `#`, quote, backslash,
comment or other character). Fast.expand_macros opens it (`open_line`: exactly the tokens lexing
would have made) where one of its identifiers names a macro or is __LINE__/__COUNTER__
(`names_macro`), or where a function-like macro's arguments reach into it (`open_args`); otherwise
it passes through whole and write() writes its text, which is what its tokens' texts joined are
(with `compress` 0). The expansion budget counts it as the tokens it holds (`count`, and the
blanks its PlainNewline holds).
"""
from __future__ import annotations

import re

import pcpp.parser as _rules
from pcpp.parser import LexToken

TEXT = "CG2GLSL_TEXT"

_CHAR = r"\w+\-*%=<>!&|^~?:;,.()\[\]{}"          # a plain line's characters besides blanks and '/'
_SLASH = r"/(?![/*])"                              # a '/' that begins no comment
# the whole line up to its newline (the last line, which lexing ends differently, is never plain)
PLAIN = re.compile(rf"[ \t]*(?:[{_CHAR}]|{_SLASH})(?:[{_CHAR} \t]|{_SLASH})*(?=\n)", re.ASCII)


def _uncaptured(rx: str) -> str:
    return re.sub(r"(?<!\\)\((?!\?)", "(?:", rx)


_INTEGER = _uncaptured(_rules.CPP_INTEGER.__doc__)
# a plain line's identifier tokens ('' for each integer token): pcpp's lexer tries its integer rule
# before its identifier rule, so an identifier begins at a letter or '_' no integer token has taken
_NAMES = re.compile(rf"(?:{_INTEGER})|({_rules.t_CPP_ID})")
_BLANKS = re.compile(r"[ \t]+")


class PlainNewline(LexToken):
    """The newline token after a plain line, holding how many blank tokens the line has (`blanks`): the
    expansion budget counts them with it, and the other tokens with the plain line (`count`), so a line
    counts as its tokens also where pcpp keeps only its blanks and newline (an inactive #if branch).
    A copy of it (pcpp copies tokens into macro arguments) counts as one token, as any other."""
    __slots__ = ("blanks",)


def newline(text: str, attrs: dict) -> PlainNewline:
    nl = object.__new__(PlainNewline)
    nl.__dict__ = attrs
    nl.blanks = len(_BLANKS.findall(text))
    return nl


_counters: dict = {}


def count(tok, lexer_re) -> int:
    """How many tokens but blanks lexing makes of a plain line's text (pcpp_fast.Fast.expanding counts
    them; its PlainNewline counts the blanks)."""
    pattern = _counters.get(lexer_re)
    if pattern is None:
        pattern = _counters[lexer_re] = _counter(lexer_re)
    return len(pattern.findall(tok.value))


def _counter(lexer_re):
    """A pattern with lexing's tokens but blanks as its matches on a plain line: identifiers and
    integers, then the operators in the order of the lexer's own master pattern (ply tries its
    rules in that order: `<<=` before `<<` before `<`; blanks end every token, so findall() passing
    over them takes the same tokens)."""
    order = sorted(lexer_re.groupindex.items(), key=lambda kv: kv[1])
    ops = []
    for name, _group in order:
        rx = getattr(_rules, name, None)
        if isinstance(rx, str) and name not in ("t_CPP_ID", "t_CPP_FLOAT", "t_CPP_XOREQUAL"):
            ops.append(rx)
    # t_CPP_XOREQUAL is r'^=': an anchor and '=', so '=' at the start of a file only; a plain line
    # never starts a file, and there it is the '^' and '=' rules that match
    return re.compile("|".join([r"[A-Za-z_]\w*", f"(?:{_INTEGER})", *map(_uncaptured, ops)]))


def tokens_of(tok, lexer_re, index, ws=_rules.t_CPP_WS, integer=_rules.CPP_INTEGER):
    """The tokens lexing makes of a plain line: the lexer's master pattern from the line's start,
    each token's attributes as pcpp_fast.Fast._lex gives them (a `lexer` where the rule is a
    function and the plain line has one: a line rebuilt by the LexStore has none, as its tokens)."""
    d = tok.__dict__
    text, pos, lineno, source, lexer = d["value"], d["lexpos"], d["lineno"], d["source"], d.get("lexer")
    new = object.__new__
    out = []
    # matched in the line's own string from index 1 (a newline before it), as lexing matches it
    # past the start of the file's text (see t_CPP_XOREQUAL above)
    data = "\n" + text
    at, end, base = 1, len(data), pos - 1
    match = lexer_re.match
    while at < end:
        m = match(data, at)
        func, typ = index[m.lastindex]
        t = new(LexToken)
        stop = m.end()
        if func is None or lexer is None:
            t.__dict__ = {"value": m.group(), "lineno": lineno, "lexpos": base + at, "type": typ, "source": source}
        else:
            assert func is ws or func is integer, func      # no other rule matches on a plain line
            t.__dict__ = {"value": m.group(), "lineno": lineno, "lexpos": base + at, "type": typ, "lexer": lexer,
                          "source": source}
        out.append(t)
        at = stop
    return out


def names_macro(macros, tok, known, special) -> bool:
    """Whether a plain line must be opened: an identifier of it names a macro, or __LINE__ or
    __COUNTER__. Its names are looked up (through `known` where the table logs look-ups) up to the
    first such one, as the scan over its tokens would have looked them up."""
    for v in _NAMES.findall(tok.value):
        if not v:
            continue
        if known is not None:
            found = known.get(v)
            if found is None:
                found = known[v] = v in macros
        else:
            found = v in macros
        if found or v in special:
            return True
    return False


def open_line(lexer, tokens, i):
    """The plain line tokens[i] replaced by the tokens lexing would have made of it."""
    lexre, index = lexer.lexre[0]
    new = tokens_of(tokens[i], lexre, index)
    for t in new:
        t.expanded_from = []
    tokens[i:i + 1] = new


def open_args(lexer, tokens, j):
    """The plain lines a function-like macro's arguments from tokens[j] (its `(`) reach into, opened
    (collect_args reads their tokens); up to the `)` that closes it, or to the end."""
    depth = 0
    k = j
    while k < len(tokens):
        t = tokens[k]
        if t.type == TEXT:
            open_line(lexer, tokens, k)
            continue
        v = t.value
        if v == '(':
            depth += 1
        elif v == ')':
            depth -= 1
            if depth == 0:
                return
        k += 1
