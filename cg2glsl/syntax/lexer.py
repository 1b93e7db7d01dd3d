"""Hand-written lexer for the LALR parser: one master regex, keywords from a table.

Why not lark's own lexer: Cg needs identifiers reclassified as type names
(`float4`, struct and typedef names) as they are declared, and keywords such as
`in`/`out` must not split identifiers like `input`. One compiled regex with
named groups is also faster than lark's per-terminal matching.
"""
from __future__ import annotations

import re
from itertools import chain


from ..tables.glsl_spellings import GLSL_TYPE_ALIASES

# Built-in type names: scalars with vector (float4) and matrix (float4x3) forms.
_NUMERIC_BASES = ("float", "half", "fixed", "int", "uint", "bool", "double", "cint", "cfloat")
BUILTIN_TYPES = {"void", "string", "sampler", "sampler1D", "sampler2D", "sampler3D", "samplerCUBE",
                 "samplerRECT", "unsigned", "AttribArray",
                 "sampler1DARRAY", "sampler2DARRAY", "samplerCUBEARRAY", "samplerBUF"}
for _b in _NUMERIC_BASES:
    BUILTIN_TYPES.add(_b)
    for _n in "1234":
        BUILTIN_TYPES.add(f"{_b}{_n}")
        for _m in "1234":
            BUILTIN_TYPES.add(f"{_b}{_n}x{_m}")

BUILTIN_TYPES |= set(GLSL_TYPE_ALIASES)   # vec2, mat3...: cgc takes them

KEYWORDS = {
    "typedef": "TYPEDEF", "struct": "STRUCT", "if": "IF", "else": "ELSE", "for": "FOR",
    "while": "WHILE", "do": "DO", "break": "BREAK", "continue": "CONTINUE", "return": "RETURN",
    "discard": "DISCARD", "true": "TRUE", "false": "FALSE",
}
QUALIFIERS = {"const", "static", "uniform", "extern", "in", "out", "inout", "varying",
              "inline", "volatile", "shared", "packed", "noinline",
              "precise",            # Cg 3.x: no reassociation (GLSL 4.00 `precise`)
              # profile modifiers before an entry: geometry primitives (gp4gp) and
              # tessellation domain, spacing and winding (gp5tcp / gp5tep); PATCH_n below
              "POINT", "LINE", "LINE_ADJ", "TRIANGLE", "TRIANGLE_ADJ",
              "POINT_OUT", "LINE_OUT", "TRIANGLE_OUT",
              "gp4gp", "gp5gp", "gp5tcp", "gp5tep", "TRIANGLES", "QUADS", "ISOLINES", "POINT_MODE",
              "SPACE_EQUAL", "SPACE_FRACTIONAL_EVEN", "SPACE_FRACTIONAL_ODD", "ORDER_CW", "ORDER_CCW"}

# Longest operators first: the regex alternation takes the first that matches.
_OPERATORS = [
    ("<<=", "ASSIGN_OP"), (">>=", "ASSIGN_OP"),
    ("+=", "ASSIGN_OP"), ("-=", "ASSIGN_OP"), ("*=", "ASSIGN_OP"), ("/=", "ASSIGN_OP"),
    ("%=", "ASSIGN_OP"), ("&=", "ASSIGN_OP"), ("|=", "ASSIGN_OP"), ("^=", "ASSIGN_OP"),
    ("==", "EQ_OP"), ("!=", "EQ_OP"), ("<=", "REL_OP"), (">=", "REL_OP"),
    ("<<", "SHIFT_OP"), (">>", "SHIFT_OP"), ("&&", "ANDAND"), ("||", "OROR"),
    ("++", "INCDEC"), ("--", "INCDEC"),
    ("<", "LANGLE"), (">", "RANGLE"), ("=", "EQUALS"), ("+", "ADD_OP"), ("-", "ADD_OP"),
    ("*", "MUL_OP"), ("/", "MUL_OP"), ("%", "MUL_OP"), ("!", "BANG"), ("~", "TILDE"),
    ("&", "AMP"), ("|", "BAR"), ("^", "CARET"), ("?", "QUESTION"),
    (";", "_SEMI"), (",", "_COMMA"), (":", "_COLON"), (".", "_DOT"),
    ("[", "_LBRACKET"), ("]", "_RBRACKET"), ("(", "_LPAREN"), (")", "_RPAREN"),
    ("{", "LBRACE"), ("}", "RBRACE"),
]
OPERATOR_TYPES = dict(_OPERATORS)
_PUNCTUATION = {op: t for op, t in _OPERATORS if op in ",.:]()[;{}"}

# Leading whitespace is part of each match (one regex call a token, not two). The groups
# most tokens take come first. Punctuation has groups of its own, split by whether the lexer
# tracks it (brackets, ';', braces) or not, so neither needs its text looked up to be typed;
# the operators are the multi-character ones (longest first) and one class for the rest.
_MASTER = re.compile(r"""[ \t\r\n\f\v]*(?:
  (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
| (?P<float>(?:(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)[fFhHxX]?|\d+[fFhHxX](?![A-Za-z0-9_]))
| (?P<punct>[,.:])
| (?P<tracked>[()\[\];{}])
| (?P<comment>//[^\n]*|/\*(?:[^*]|\*(?!/))*\*/)
| (?P<unclosed>/\*)
| (?P<int>0[xX][0-9a-fA-F]+[uU]?|\d+[uU]?)
| (?P<string>"(?:\\.|[^"\\\n])*")
| (?P<op><<=?|>>=?|&&|\|\||\+\+|--|[-+*/%&|^<>=!]=?|[~?]))
""", re.VERBOSE)
_G = _MASTER.groupindex       # tokenize dispatches on m.lastindex (an int) rather than the group's name
# every operator or punctuation spelling is one of _OPERATORS (tests/unit/test_lexer_fast.py)
_STATEMENT_START = (None, "_SEMI", "LBRACE", "RBRACE")     # where `[precise]` may stand


_PRECISE_ATTR = re.compile(r"\[\s*precise\s*\]")


class Rewrite(Exception):
    """tokenize(..., texture_words=...) met `TEXTURE_WORD name` at brace depth 0: a token pass has work."""


class LexError(Exception):
    def __init__(self, message: str, pos: int, length: int = 1):
        super().__init__(message)
        self.pos = pos
        self.length = length


class Token(str):
    """A token: its text (the str itself), `type` (a grammar terminal) and offsets.

    lark's Token interface, as far as the parser uses it (lark's own class
    would import lark at every start).
    """
    __slots__ = ("type", "start_pos", "end_pos")

    def __new__(cls, type, value, start_pos=None, line=None, column=None, end_line=None, end_column=None,
                end_pos=None):
        self = str.__new__(cls, value)
        self.type = type
        self.start_pos = start_pos
        self.end_pos = end_pos
        return self

    @property
    def value(self) -> str:
        return str(self)

    def __repr__(self):
        return f"Token({self.type!r}, {str(self)!r})"

    def __reduce__(self):
        return (Token, (self.type, str(self), self.start_pos, None, None, None, None, self.end_pos))


# tokenize(..., shared_punctuation=True): the punctuation the grammar drops, one token each
_SHARED = {op: Token(t, op, 0, None, None, None, None, 0) for op, t in _PUNCTUATION.items() if t[0] == "_"}

# identifier text -> token type, for the words that are not IDENT
# (PATCH_1 ... PATCH_32, gp5 tessellation qualifiers, are listed too: no pattern match per identifier)
_WORDS = {**{t: "TYPE_NAME" for t in BUILTIN_TYPES}, **{q: "QUALIFIER" for q in QUALIFIERS},
          **{f"PATCH_{i}": "QUALIFIER" for i in range(1, 33)}, **KEYWORDS}
_SPACE = re.compile(r"[ \t\r\n\f\v]*")


def tokenize(text, type_names: set[str] | None = None, comments: list | None = None, texture_words=None,
             shared_punctuation: bool = False, shadowed: dict | None = None, start: int = 0, stop: int | None = None):
    """Tokens of `text` (an iterator); identifiers declared as struct/typedef names lex as TYPE_NAME after that.

    `texture_words` (for parsing straight from the lexer, no token pass run): raise Rewrite where a
    pass would have work: at an identifier that follows one of these words at brace depth 0, where
    drop_effect_state would set a declaration aside, and at a `[ precise ]` not read as one token
    (merge_precise's).
    `shared_punctuation`: the punctuation the grammar drops (`;` `,` `(` `)` `[` `]` `.` `:`, never a
    child of a rule) is one shared token per spelling, without positions: for a parse that only
    builds the tree (a syntax error there is reported by parsing again, from real tokens).
    `type_names` and `shadowed` (a dict) carry the lexer's state from one text to the next (decl_memo.py).
    `start`, `stop`: lex text[start:stop] only, every offset the one in `text` (no slice, no padding)."""
    # The tokens come in lists of a few hundred (cut at a `;` or brace), flattened in C: a
    # generator resumed once a token cost ~10 % of a parse.
    return chain.from_iterable(_chunks(text, type_names, comments, texture_words, shared_punctuation,
                                         {} if shadowed is None else shadowed, start,
                                         len(text) if stop is None else stop))


def _chunks(text, type_names, comments, texture_words, shared_punctuation, shadowed, start, n):
    user_types = set() if type_names is None else type_names
    words = _WORDS.get
    op_type = OPERATOR_TYPES.__getitem__
    new = str.__new__
    g_ident, g_float, g_punct, g_tracked, g_comment, g_int, g_string, g_op = (
        _G["ident"], _G["float"], _G["punct"], _G["tracked"], _G["comment"], _G["int"], _G["string"], _G["op"])
    prev_type = None           # the previous significant token type, to spot `struct NAME`
    typedef_depth = None       # brace depth at which a `typedef` is open
    depth = 0
    last_ident = None          # the text of the last IDENT
    parens = 0
    # shadowed: struct name -> (brace depth, declared in parentheses)
    shared = _SHARED if shared_punctuation else {}
    out: list[Token] = []
    put = out.append
    end = start
    scanner = _MASTER.scanner(text, start, n)
    while True:
        # iter(match, None): the loop runs in C until the text ends or nothing matches; it starts
        # again (a new scanner) only after `[precise]`, which the lexer reads as one token
        for m in iter(scanner.match, None):
            kind = m.lastindex
            end = m.end()
            if kind == g_ident:
                value = m[kind]                # m[kind], not m.group(kind): no method call
                pos = end - len(value)
                ttype = words(value)
                if ttype is None:
                    if value in user_types:
                        # a struct name is also a plain identifier where it cannot be a type,
                        # as cgc reads it: a member after `.`, a name being declared
                        # (`float2 prev;`, `blur_coords blur_coords`) and, in that scope, its uses
                        if prev_type in ("_DOT", "TYPE_NAME") or value in shadowed:
                            ttype = "IDENT"
                            if prev_type == "TYPE_NAME" and value not in shadowed:
                                shadowed[value] = (depth, parens > 0)
                        else:
                            ttype = "TYPE_NAME"
                    else:
                        ttype = "IDENT"
                    if ttype == "IDENT":
                        if prev_type == "STRUCT":
                            user_types.add(value)      # `struct Light {` declares a type for what follows
                        elif prev_type == "IDENT" and texture_words is not None and depth == 0 \
                                and last_ident in texture_words:
                            raise Rewrite()
                        last_ident = value
                elif ttype == "TYPEDEF":
                    typedef_depth = depth
            elif kind == g_punct:
                pos = end - 1
                value = text[pos]
                ttype = _PUNCTUATION[value]
                tok = shared.get(value)
                if tok is not None:
                    put(tok)
                    prev_type = ttype
                    continue
            elif kind == g_tracked:
                pos = end - 1
                value = text[pos]
                ttype = _PUNCTUATION[value]
                if value == "(":
                    parens += 1
                elif value == ")":
                    if parens:
                        parens -= 1
                elif value == ";":
                    if typedef_depth is not None and depth == typedef_depth:
                        if last_ident is not None:
                            user_types.add(last_ident)
                        typedef_depth = None
                    if len(out) > 256:
                        yield out
                        out = []
                        put = out.append
                elif value == "{":
                    depth += 1
                elif value == "}":
                    depth -= 1
                    for name, (d, param) in list(shadowed.items()):
                        if depth < d or (param and depth == d):   # its block (or function body) ended
                            del shadowed[name]
                    if len(out) > 256:
                        yield out
                        out = []
                        put = out.append
                elif value == "]":
                    if prev_type == "QUALIFIER" and texture_words is not None and out[-1] == "precise" \
                            and len(out) > 1 and out[-2].type == "_LBRACKET":
                        raise Rewrite()                 # `[ precise ]` where merge_precise would merge it
                elif prev_type in _STATEMENT_START:         # "["
                    attr = _PRECISE_ATTR.match(text, pos, n)
                    if attr is not None:
                        # `[precise] float4 p = ...;` (cgc's attribute form) is the `precise` qualifier
                        end = attr.end()
                        put(Token("QUALIFIER", "precise", pos, None, None, None, None, end))
                        prev_type = "QUALIFIER"
                        break                                # go on scanning after the `]`
                tok = shared.get(value)
                if tok is not None:
                    put(tok)
                    prev_type = ttype
                    continue
            elif kind == g_op:
                value = m[kind]
                pos = end - len(value)
                ttype = op_type(value)
            elif kind == g_float:
                value = m[kind]
                pos = end - len(value)
                ttype = "FLOAT_LIT"
            elif kind == g_comment:
                if comments is not None:
                    comments.append((m.start(kind), m[kind]))
                continue
            elif kind == g_int:
                value = m[kind]
                pos = end - len(value)
                ttype = "INT_LIT"
            elif kind == g_string:
                value = m[kind]
                pos = end - len(value)
                ttype = "STRING"
            else:  # unclosed comment
                raise LexError("unterminated /* comment", m.start(kind), 2)
            tok = new(Token, value)        # Token(ttype, value, pos, ..., end) without the call
            tok.type = ttype
            tok.start_pos = pos
            tok.end_pos = end
            put(tok)
            prev_type = ttype
        else:
            # no token at `end`: the end of the text (maybe after white space), or a character
            # that starts none
            pos = _SPACE.match(text, end, n).end()
            if pos == n:
                yield out
                return
            ch = text[pos]
            shown = repr(ch) if ch.isprintable() else f"\\x{ord(ch):02x}"
            raise LexError(f"invalid character {shown} in program text", pos)
        scanner = _MASTER.scanner(text, end, n)
