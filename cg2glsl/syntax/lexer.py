"""Hand-written lexer for the LALR parser: one master regex, keywords from a table.

Why not lark's own lexer: Cg needs identifiers reclassified as type names
(`float4`, struct and typedef names) as they are declared, and keywords such as
`in`/`out` must not split identifiers like `input`. One compiled regex with
named groups is also faster than lark's per-terminal matching.
"""
from __future__ import annotations

import re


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
_PATCH = re.compile(r"PATCH_([1-9]|[12][0-9]|3[0-2])$")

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

# Leading whitespace is part of each match (one regex call a token, not two). The groups
# most tokens take come first; the operators are the multi-character ones (longest first) and
# one character class for the rest, which the regex engine tries at once.
_MASTER = re.compile(r"""[ \t\r\n\f\v]*(?:
  (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
| (?P<float>(?:(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)[fFhHxX]?|\d+[fFhHxX](?![A-Za-z0-9_]))
| (?P<comment>//[^\n]*|/\*(?:[^*]|\*(?!/))*\*/)
| (?P<unclosed>/\*)
| (?P<int>0[xX][0-9a-fA-F]+[uU]?|\d+[uU]?)
| (?P<string>"(?:\\.|[^"\\\n])*")
| (?P<op>""" + "|".join(re.escape(op) for op, _ in _OPERATORS if len(op) > 1)
                     + "|[" + "".join(re.escape(op) for op, _ in _OPERATORS if len(op) == 1) + r"""]))
""", re.VERBOSE)
_G = _MASTER.groupindex       # tokenize dispatches on m.lastindex (an int) rather than the group's name
# operators that need no more than their type (not brackets or ';', which the lexer tracks)
_PLAIN_OPERATORS = {op: t for op, t in _OPERATORS
                    if t not in ("LBRACE", "RBRACE", "_LPAREN", "_RPAREN", "_SEMI", "_LBRACKET")}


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


# identifier text -> token type, for the words that are not IDENT
_WORDS = {**{t: "TYPE_NAME" for t in BUILTIN_TYPES}, **{q: "QUALIFIER" for q in QUALIFIERS}, **KEYWORDS}
_SPACE = re.compile(r"[ \t\r\n\f\v]*")


def tokenize(text, type_names: set[str] | None = None, comments: list | None = None, texture_words=None):
    """Tokens of `text`; identifiers declared as struct/typedef names lex as TYPE_NAME after that.

    `texture_words` (for parsing straight from the lexer): raise Rewrite at an identifier that follows
    one of these words at brace depth 0, where drop_effect_state would set a declaration aside."""
    user_types = set() if type_names is None else type_names
    pos = 0
    n = len(text)
    scan = _MASTER.scanner(text).match      # each match starts where the last one ended
    words = _WORDS.get
    plain = _PLAIN_OPERATORS.get
    new = str.__new__
    g_ident, g_float, g_comment, g_int, g_string, g_op = (
        _G["ident"], _G["float"], _G["comment"], _G["int"], _G["string"], _G["op"])
    prev_type = None           # the previous significant token type, to spot `struct NAME`
    typedef_depth = None       # brace depth at which a `typedef` is open
    depth = 0
    last_ident = None
    parens = 0
    shadowed: dict[str, tuple[int, bool]] = {}   # struct name -> (brace depth, declared in parentheses)
    while pos < n:
        m = scan()
        if m is None:
            pos = _SPACE.match(text, pos).end()
            if pos == n:
                break
            ch = text[pos]
            shown = repr(ch) if ch.isprintable() else f"\\x{ord(ch):02x}"
            raise LexError(f"invalid character {shown} in program text", pos)
        kind = m.lastindex
        end = m.end()
        if kind == g_op:
            value = m.group(kind)
            pos = end - len(value)
            ttype = plain(value)
            if ttype is None:
                ttype = OPERATOR_TYPES[value]
                if ttype == "_LPAREN":
                    parens += 1
                elif ttype == "_RPAREN":
                    parens = max(0, parens - 1)
                elif ttype == "_SEMI":
                    if typedef_depth is not None and depth == typedef_depth:
                        if last_ident is not None:
                            user_types.add(last_ident[0])
                        typedef_depth = None
                elif ttype == "LBRACE":
                    depth += 1
                elif ttype == "RBRACE":
                    depth -= 1
                    for name, (d, param) in list(shadowed.items()):
                        if depth < d or (param and depth == d):   # its block (or function body) ended
                            del shadowed[name]
                elif prev_type in (None, "_SEMI", "LBRACE", "RBRACE") and _PRECISE_ATTR.match(text, pos):
                    # `[precise] float4 p = ...;` (cgc's attribute form) is the `precise` qualifier
                    end = _PRECISE_ATTR.match(text, pos).end()
                    ttype, value = "QUALIFIER", "precise"
                    scan = _MASTER.scanner(text, end).match
        elif kind == g_ident:
            value = m.group(kind)
            pos = end - len(value)
            ttype = words(value)
            if ttype is None:
                if value[:6] == "PATCH_" and _PATCH.match(value):
                    ttype = "QUALIFIER"             # PATCH_1 ... PATCH_32 (gp5 tessellation)
                elif value in user_types:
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
                            and last_ident[0] in texture_words:
                        raise Rewrite()
                    last_ident = (value, pos)
            elif ttype == "TYPEDEF":
                typedef_depth = depth
        elif kind == g_float:
            value = m.group(kind)
            pos = end - len(value)
            ttype = "FLOAT_LIT"
        elif kind == g_comment:
            if comments is not None:
                comments.append((m.start(kind), m.group(kind)))
            pos = end
            continue
        elif kind == g_int:
            value = m.group(kind)
            pos = end - len(value)
            ttype = "INT_LIT"
        elif kind == g_string:
            value = m.group(kind)
            pos = end - len(value)
            ttype = "STRING"
        else:  # unclosed comment
            raise LexError("unterminated /* comment", m.start(kind), 2)
        tok = new(Token, value)        # Token(ttype, value, pos, ..., end) without the call
        tok.type = ttype
        tok.start_pos = pos
        tok.end_pos = end
        yield tok
        prev_type = ttype
        pos = end
