"""Cg source text -> `ast.Module`.

lark LALR(1) with the hand-written lexer (syntax/lexer.py) and the AST built
during the parse (`transformer=`), so no lark.Tree is ever materialised. The
grammar tables are cached on disk (lark `cache=`), which keeps a cold start
fast. Syntax errors become diagnostics that say what was expected; the parser
drops the statement around an error and parses again, so one run reports
several errors. CgFX render state (techniques, passes, `sampler_state`,
`texture` declarations) is set aside before parsing: see drop_effect_state.
"""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedInput, UnexpectedToken

from ..diagnostics import Sink
from ..source import Span
from . import ast
from .lexer import CgLexer, LexError, tokenize

GRAMMAR = Path(__file__).with_name("cg.lark")


def _span(tok: Token) -> Span:
    return Span(tok.start_pos, tok.end_pos)


def _span_of(node) -> Span | None:
    if isinstance(node, Token):
        return _span(node)
    return getattr(node, "span", None)


def _join(*nodes) -> Span:
    spans = [s for s in (_span_of(n) for n in nodes) if s is not None]
    if not spans:
        return Span(0, 0)
    return Span(min(s.start for s in spans), max(s.end for s in spans))


_FLOAT_SUFFIX = "fFhHxX"


class _Build(Transformer):
    """One method per grammar rule or alias: children in, AST node out."""

    # ---- top level
    def start(self, items):
        return ast.Module([i for i in items if i is not None])

    def empty_external(self, _):
        return None

    def struct_only(self, c):
        return c[0]

    def qualifiers(self, toks):
        return _Quals(str(t) for t in toks)

    def named_type(self, c):
        tok = c[0]
        return ast.TypeRef(str(tok), _span(tok))

    def template_type(self, c):
        outer, _lt, inner, _gt = c
        return ast.TypeRef(f"{outer}<{inner.name}>", _join(outer, _gt))

    def struct_def(self, c):
        close = c[-1]
        c = [x for x in c if not (isinstance(x, Token) and x.type in ("LBRACE", "RBRACE"))]
        kw = c[0]
        name_tok = c[1] if len(c) > 1 and isinstance(c[1], Token) else None
        fields = [f for group in c[2 if name_tok else 1:] for f in group]
        sd = ast.StructDef(str(name_tok) if name_tok else None, fields, _join(kw, name_tok or kw))
        sd.end = close.end_pos if isinstance(close, Token) else sd.span.end
        return ast.TypeRef(sd.name or "<anonymous>", sd.span, struct=sd)

    struct_redef = struct_def

    def struct_ref(self, c):
        return ast.TypeRef(str(c[1]), _span(c[1]))

    def field(self, c):
        _quals, (tref, *decls) = _split_quals(c)
        return [ast.Field(tref, name, span, dims, sem) for (name, span, dims, sem) in decls]

    def field_declarator(self, c):
        name = c[0]
        dims = [d for d in c[1:] if isinstance(d, _Dim)]
        sem = next((d for d in c[1:] if isinstance(d, ast.Semantic)), None)
        return (str(name), _span(name), [d.expr for d in dims], sem)

    def array_suffix(self, c):
        return _Dim(c[0] if c else None)

    def semantic(self, c):
        return ast.Semantic(str(c[0]).upper(), _span(c[0]))

    def semantic_call(self, c):
        return ast.Semantic(str(c[0]).upper(), _join(c[0], c[1]), str(c[1]))

    def semantic_dotted(self, c):
        return ast.Semantic(f"{c[0]}.{c[1]}".upper(), _join(c[0], c[1]))

    def semantic_indexed(self, c):
        return ast.Semantic(str(c[0]).upper(), _join(c[0], c[1]), str(c[1]))

    def initializer(self, c):
        return _Init(c[1])

    def init_list(self, c):
        items = [i for i in c if i is not None and not isinstance(i, Token)]
        return ast.InitList(_join(*items) if items else Span(0, 0), items)

    def annotation(self, c):
        return ast.Annotation([i for i in c[1:-1]], _join(c[0], c[-1]))

    def annotation_item(self, c):
        return (str(c[0]), str(c[1]), c[3])

    def string_value(self, c):
        return "".join(str(t)[1:-1] for t in c)

    def signed_value(self, c):
        lit = c[1]
        return -lit.value if str(c[0]) == "-" else lit.value

    def annotation_list(self, c):
        return [v.value if isinstance(v, ast.Literal) else v for v in c
                if v is not None and not (isinstance(v, Token) and v.type in ("LBRACE", "RBRACE"))]

    annotation_ctor = annotation_list

    def declarator(self, c):
        name = c[0]
        dims = [d.expr for d in c[1:] if isinstance(d, _Dim)]
        sem = next((d for d in c[1:] if isinstance(d, ast.Semantic)), None)
        ann = next((d for d in c[1:] if isinstance(d, ast.Annotation)), None)
        init = next((d.value for d in c[1:] if isinstance(d, _Init)), None)
        return ast.VarDecl(span=_span(name), qualifiers=[], type=None, name=str(name), name_span=_span(name),
                           dims=dims, semantic=sem, annotation=ann, init=init)

    def _decls(self, c):
        quals, (tref, *decls) = _split_quals(c)
        for d in decls:
            d.qualifiers = quals
            d.type = tref
            d.span = _join(tref, d.name_span, d.init)
        return quals, tref, decls

    def global_decl(self, c):
        _q, tref, decls = self._decls(c)
        return ast.GlobalDecl(decls, _join(tref, *decls), tref.struct)

    def local_decl(self, c):
        _q, tref, decls = self._decls(c)
        return ast.DeclStmt(_join(tref, *decls), decls, tref.struct)

    def local_struct(self, c):
        tref = c[0]
        return ast.DeclStmt(tref.span, [], tref.struct)

    def typedef(self, c):
        kw = c[0]
        _quals, (tref, name, *dims) = _split_quals(c[1:])
        return ast.Typedef(tref, str(name), [d.expr for d in dims], _join(kw, name))

    def function(self, c):
        quals, (ret, name, params, *rest) = _split_quals(c)
        sem = next((d for d in rest if isinstance(d, ast.Semantic)), None)
        body = rest[-1] if rest and isinstance(rest[-1], ast.Block) else None
        return ast.Function(quals, ret, str(name), _span(name), params, sem, body, _join(ret, name))

    prototype = function

    def params(self, c):
        return [p for p in c if p is not None and not isinstance(p, _VoidParam)]

    def param(self, c):
        quals, (tref, name, *rest) = _split_quals(c)
        dims = [d.expr for d in rest if isinstance(d, _Dim)]
        sem = next((d for d in rest if isinstance(d, ast.Semantic)), None)
        default = next((d.value for d in rest if isinstance(d, _Init)), None)
        return ast.Param(quals, tref, str(name), _span(name), dims, sem, default)

    def void_param(self, c):
        return _VoidParam()

    # ---- statements
    def block(self, c):
        open_, *body, close = c
        body = [s for s in body if s is not None]
        return ast.Block(_join(open_, close), body)

    def expr_stmt(self, c):
        return ast.ExprStmt(c[0].span, c[0])

    def if_stmt(self, c):
        return ast.If(_join(c[0], c[1]), c[1], c[2], None)

    def if_else_stmt(self, c):
        return ast.If(_join(c[0], c[1]), c[1], c[2], c[4])

    def for_stmt(self, c):
        return ast.For(_span(c[0]), c[1], c[2], c[3], c[4])

    def for_init_expr(self, c):
        return ast.ExprStmt(c[0].span, c[0])

    def for_init_empty(self, c):
        return None

    def for_init(self, c):
        return c[0]

    def for_cond(self, c):
        return c[0] if c else None

    for_step = for_cond

    def while_stmt(self, c):
        return ast.While(_span(c[0]), c[1], c[2])

    def do_stmt(self, c):
        return ast.DoWhile(_span(c[0]), c[1], c[3])

    def break_stmt(self, c):
        return ast.Jump(_span(c[0]), "break")

    def continue_stmt(self, c):
        return ast.Jump(_span(c[0]), "continue")

    def discard_stmt(self, c):
        return ast.Jump(_span(c[0]), "discard")

    def return_stmt(self, c):
        value = c[1] if len(c) > 1 else None
        return ast.Return(_join(c[0], value), value)

    def empty_stmt(self, c):
        return None

    # ---- expressions
    def comma(self, c):
        left, right = c
        items = (left.items if isinstance(left, ast.Comma) else [left]) + [right]
        return ast.Comma(_join(left, right), items)

    def assign(self, c):
        target, op, value = c
        return ast.Assign(_join(target, value), str(op), target, value)

    def ternary(self, c):
        cond, _q, a, b = c
        return ast.Ternary(_join(cond, b), cond, a, b)

    def binary(self, c):
        left, op, right = c
        return ast.Binary(_join(left, right), str(op), left, right, op_span=_span(op))

    def unary(self, c):
        op, operand = c
        return ast.Unary(_join(op, operand), str(op), operand)

    def pre_incdec(self, c):
        op, operand = c
        return ast.Unary(_join(op, operand), str(op) + "pre", operand)

    def post_incdec(self, c):
        operand, op = c
        return ast.Unary(_join(operand, op), str(op) + "post", operand)

    def cast(self, c):
        tref, *dims, operand = c
        return ast.Cast(_join(tref, operand), tref, [d.expr for d in dims], operand)

    def index(self, c):
        return ast.Index(_join(c[0], c[1]), c[0], c[1])

    def member(self, c):
        base, name = c
        return ast.Member(_join(base, name), base, str(name), _span(name))

    def call(self, c):
        name, args = c
        return ast.Call(_join(name, *args), str(name), args, _span(name))

    def method_call(self, c):
        base, name, args = c
        return ast.Call(_join(base, name, *args), str(name), args, _span(name), method_of=base)

    def construct(self, c):
        name, args = c
        tref = ast.TypeRef(str(name), _span(name))
        return ast.Construct(_join(name, *args), tref, args)

    def bound_arg(self, c):
        return c[0]

    def args(self, c):
        return [a for a in c if a is not None]

    def name(self, c):
        return ast.Name(_span(c[0]), str(c[0]))

    def paren(self, c):
        return c[0]

    def float_lit(self, c):
        text = str(c[0])
        body = text.rstrip(_FLOAT_SUFFIX)
        return ast.Literal(_span(c[0]), "float", float(body), text)

    def int_lit(self, c):
        text = str(c[0])
        body = text.rstrip("uU")
        if body.lower().startswith("0x"):
            value = int(body, 16)
        elif len(body) > 1 and body.startswith("0") and body.isdigit() and all(ch in "01234567" for ch in body):
            value = int(body, 8)
        else:
            value = int(body)
        return ast.Literal(_span(c[0]), "int", value, text)

    def bool_lit(self, c):
        return ast.Literal(_span(c[0]), "bool", str(c[0]) == "true", str(c[0]))


class _Quals(list):
    pass


def _split_quals(children):
    if children and isinstance(children[0], _Quals):
        return list(children[0]), children[1:]
    return [], children


class _Dim:
    __slots__ = ("expr",)

    def __init__(self, expr):
        self.expr = expr


class _Init:
    __slots__ = ("value",)

    def __init__(self, value):
        self.value = value


class _VoidParam:
    __slots__ = ()


def _cache_path() -> str:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "cg2glsl")
    try:
        os.makedirs(folder, exist_ok=True)
        if os.access(folder, os.W_OK):
            return os.path.join(folder, f"grammar-{_grammar_stamp()}.lark-cache")
    except OSError:
        pass
    return os.path.join(tempfile.gettempdir(), f"cg2glsl-grammar-{_grammar_stamp()}.lark-cache")


def _grammar_stamp() -> str:
    import hashlib
    import lark
    h = hashlib.sha1(GRAMMAR.read_bytes())
    h.update(lark.__version__.encode())
    h.update(sys.version.encode())
    return h.hexdigest()[:12]


_PARSER: Lark | None = None


def get_parser() -> Lark:
    global _PARSER
    if _PARSER is None:
        _PARSER = Lark(
            GRAMMAR.read_text(), parser="lalr", lexer=CgLexer, transformer=_Build(),
            cache=_cache_path(), maybe_placeholders=False,
        )
    return _PARSER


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


def parse(text: str, sink: Sink) -> ast.Module | None:
    """Parse preprocessed Cg text. Reports syntax errors into `sink`; None if any."""
    parser = get_parser()
    # Lex up front: lexical errors get their own message, and the parser then
    # only sees well-formed tokens (interactive recovery needs that).
    comments: list[tuple[int, str]] = []
    try:
        tokens = list(tokenize(text, comments=comments))
    except LexError as e:
        sink.error(Span(e.pos, e.pos + e.length), str(e), code="syntax")
        return None
    tokens = _merge_unsigned(drop_effect_state(tokens))
    for t in tokens:
        if t.type == "IDENT" and t == "interface":
            sink.error(_span(t), "Cg interfaces are not supported (they have no GLSL equivalent; "
                       "rewrite the interface methods as ordinary functions)", code="unsupported")
            return None
    module = _parse_tokens(parser, tokens, text, sink)
    if module is not None:
        module.comments = comments
    return module


MAX_SYNTAX_ERRORS = 10


def _parse_tokens(parser: Lark, tokens: list[Token], text: str, sink: Sink) -> ast.Module | None:
    """Parse; on a syntax error, report it, drop the statement around it and parse again.

    Re-parsing from the start after each error (at most MAX_SYNTAX_ERRORS
    times) keeps recovery simple and exact: the parser never sees a state
    that the grammar could not produce.
    """
    dropped = [False] * len(tokens)
    errors = 0
    while True:
        live = [i for i, d in enumerate(dropped) if not d]
        interactive = parser.parse_interactive("")
        failed_at = None
        try:
            for k, i in enumerate(live):
                interactive.feed_token(tokens[i])
            result = interactive.feed_eof()
            return None if errors else result
        except UnexpectedToken as e:
            tok = e.token
            at_end = tok is None or tok.type == "$END"
            if not at_end:
                failed_at = live[k]
            expected = e.accepts or e.expected
            prev = tokens[live[k - 1]] if not at_end and k > 0 else (tokens[live[-1]] if live and at_end else None)
            errors += 1
            _report(sink, tok, prev, expected, text, at_end)
            if at_end:
                opened = _unclosed_braces([tokens[i] for i in live], text)
                if opened:
                    from ..diagnostics import Diagnostic, Severity
                    sink.add(Diagnostic(Severity.NOTE, "this '{' is never closed", _span(opened[-1]), code="syntax"))
            if at_end or errors >= MAX_SYNTAX_ERRORS:
                if errors >= MAX_SYNTAX_ERRORS and not at_end:
                    sink.error(_span(tok), f"too many syntax errors ({errors}); giving up", code="syntax")
                return None
        except UnexpectedInput as e:  # pragma: no cover - the lexer catches characters first
            sink.error(Span(0, 0), f"syntax error: {e}", code="syntax")
            return None
        start, end = _statement_around(tokens, dropped, failed_at)
        for j in range(start, end + 1):
            dropped[j] = True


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
    end_k = None
    for k in range(start_k, len(live)):
        t = tokens[live[k]].type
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
        elif t == "_SEMI" and depth == 0:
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


# CgFX effect files (.cgfx) wrap ordinary Cg functions in render state: techniques and
# passes (`VertexProgram = compile vp40 main_v(...)`), `sampler_state { ... }` initializers
# and `texture` declarations. None of it is GLSL's business, so the tokens are set aside
# before parsing and the programs inside translate like any other.
EFFECT_BLOCKS = {"technique", "technique10", "technique11"}
EFFECT_TEXTURE_TYPES = {"texture", "texture1D", "texture2D", "texture3D", "textureCUBE", "textureRECT",
                        # shader arrays: `vertexshader Torus[6] = { compile vp40 f(...), ... };`
                        "vertexshader", "pixelshader", "geometryshader", "fragmentshader",
                        "VertexShader", "PixelShader", "GeometryShader"}


def drop_effect_state(tokens: list[Token]) -> list[Token]:
    if not any(t.type == "IDENT" and (t in EFFECT_BLOCKS or t == "sampler_state" or t in EFFECT_TEXTURE_TYPES)
               for t in tokens):
        return tokens
    out: list[Token] = []
    depth = 0
    i = 0
    n = len(tokens)
    while i < n:
        t = tokens[i]
        at_top = depth == 0
        if at_top and t.type == "IDENT" and t in EFFECT_BLOCKS:
            i = _after_block(tokens, i)                 # technique NAME <...> { pass ... }
            continue
        if at_top and t.type == "IDENT" and t in EFFECT_TEXTURE_TYPES and i + 1 < n and tokens[i + 1].type == "IDENT":
            inner = 0                                    # texture decalTex <...> = ...;
            while i < n and not (tokens[i].type == "_SEMI" and inner == 0):
                inner += {"LBRACE": 1, "RBRACE": -1}.get(tokens[i].type, 0)
                i += 1
            i += 1
            continue
        if t.type == "EQUALS" and i + 1 < n and tokens[i + 1].type == "IDENT" and tokens[i + 1] == "sampler_state":
            i = _after_block(tokens, i + 1)              # sampler2D s = sampler_state { ... };
            continue
        if t.type == "LBRACE":
            depth += 1
        elif t.type == "RBRACE":
            depth -= 1
        out.append(t)
        i += 1
    return out


def _after_block(tokens: list[Token], i: int) -> int:
    """Index just past the brace block that starts at or after tokens[i]."""
    n = len(tokens)
    while i < n and tokens[i].type != "LBRACE":
        if tokens[i].type == "_SEMI":
            return i + 1
        i += 1
    depth = 0
    while i < n:
        if tokens[i].type == "LBRACE":
            depth += 1
        elif tokens[i].type == "RBRACE":
            depth -= 1
            if depth == 0:
                return i + 1
        i += 1
    return n


def _merge_unsigned(tokens: list[Token]) -> list[Token]:
    """`unsigned int4` is one type: uint4."""
    out: list[Token] = []
    for t in tokens:
        prev = out[-1] if out else None
        if prev is not None and prev.type == "TYPE_NAME" and prev == "unsigned" and t.type == "TYPE_NAME" \
                and str(t).startswith("int"):
            out[-1] = Token("TYPE_NAME", "u" + str(t), prev.start_pos, None, None, None, None, t.end_pos)
            continue
        out.append(t)
    return out
