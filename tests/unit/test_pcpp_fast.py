"""cg2glsl/pcpp_fast.py's stand-ins for pcpp internals give exactly what pcpp's own code gives,
and the pcpp installed is the one they were written against."""
from __future__ import annotations

import hashlib
import re
import inspect
import io
from importlib.metadata import version
from pathlib import Path

import pytest

pcpp = pytest.importorskip("pcpp")
from pcpp import Preprocessor                      # noqa: E402
import pcpp.parser as rules                         # noqa: E402
from pcpp.evaluator import Evaluator                # noqa: E402

from cg2glsl import pcpp_text                      # noqa: E402
from cg2glsl import preprocess as pp                # noqa: E402
from cg2glsl.pcpp_fast import MARK, Fast, Mark, install  # noqa: E402

EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")

# The source of every pcpp/ply function pcpp_fast replaces or imitates, as written in pcpp 1.30.
# A change here means pcpp changed under us: compare its new code with pcpp_fast.py before updating.
KNOWN = {
    "Preprocessor.group_lines": (Preprocessor.group_lines, "50e78c510a5cf3cf"),
    "Preprocessor.write": (Preprocessor.write, "5a23ab84fbc5e5d5"),
    "Preprocessor.expand_macros": (Preprocessor.expand_macros, "6115f15523af5c73"),
    "Preprocessor.macro_expand_args": (Preprocessor.macro_expand_args, "28086ee6485159e9"),
    "Preprocessor.macro_prescan": (Preprocessor.macro_prescan, "e6096eacf76b72eb"),
    "Lexer.token": (rules.lex.Lexer.token, "6cd08a5fff33895c"),
    "Lexer.clone": (rules.lex.Lexer.clone, "160caa35ceae752d"),
    "t_CPP_WS": (rules.t_CPP_WS, "15e0ea870062e456"),
    "t_CPP_LINECONT": (rules.t_CPP_LINECONT, "a2c33084624d9bc7"),
    "CPP_INTEGER": (rules.CPP_INTEGER, "0648a69a941e331f"),
    "t_CPP_COMMENT2": (rules.t_CPP_COMMENT2, "0636bca8ba5fde1d"),
    "Preprocessor.__init__": (Preprocessor.__init__, "f86429f84e8d95bb"),
    "Evaluator.__init__": (Evaluator.__init__, "a562fb8a1206c80e"),
    "Evaluator.__call__": (Evaluator.__call__, "986a1d981df4c3c2"),
    "default_lexer": (rules.default_lexer, "0caf9eca746583bb"),
}


def test_pcpp_version_is_the_one_pcpp_fast_was_written_for():
    assert version("pcpp").startswith("1.30"), version("pcpp")


@pytest.mark.parametrize("name", sorted(KNOWN))
def test_pcpp_internals_unchanged(name):
    fn, digest = KNOWN[name]
    assert hashlib.sha1(inspect.getsource(fn).encode()).hexdigest()[:16] == digest, name


def test_lexer_shape_and_token_class():
    lexer = Preprocessor().lexer
    assert len(lexer.lexre) == 1 and lexer.lexignore == "" and lexer.lexstate == "INITIAL"
    lexer.input("x")
    tok = lexer.token()
    install()
    # the class pcpp's lexer makes is the one install() patched (pcpp imports ply as `ply.lex`)
    assert type(tok) is rules.LexToken and type(tok).__copy__ is not None


TRICKY = [
    "a\\  \nb", "\"str\\\ning\" x", "'c' L'\\n' '", "@ $ ` \u00e9 \t x", "/* a\n b */ c // d\n",
    "1.5e3f 0x1FUL 07 .5 1e5 3.f", "x", "", "\n\n", "\"unterminated\n", "/* unterminated", "a ?? b ??= c", "\\",
    "a\\\n", "x;\r\ny\t \n\n\n\n\n\n\n\n\nz", "->-=--<<=>>=||&&!=^=*=/=+=++%=##",
]

MACROS = """#define STR(x) #x
#define CAT(a, b) a ## b
#define V(...) f(__VA_ARGS__)
#define W(a, ...) g(a, ## __VA_ARGS__)
#define L __LINE__
#define SELF SELF + 1
#define F(x) (x * 2)
#define G F
#define E()
STR(a  "b"  \\n) CAT(x, 1) CAT(1, .5) V() V(1, 2) W(1) W(1, 2, 3) L SELF G(3) G F (4) F E() __COUNTER__ __COUNTER__
F(F(1)) F((1, 2)) F(1, 2) W() CAT(+, +) STR() __LINE__ /* c */ F /* c */ (5) F
(6)
#if defined(F) && L > 3 || UNDEFINED
yes __FILE__
#elif 1
no
#else
no
#endif
#undef F
F(1)



a  b   c



d
"""


def _lines(cpp, text, plain=None):
    """The tokens of each line lexing makes, a plain line (pcpp_text) opened into the tokens it
    stands for (counted in `plain`: how many, and how many tokens they held, as pcpp_text counts them)."""
    out = []
    lexre, index = cpp.lexer.lexre[0]
    for line in cpp.group_lines(text, "/x/y.cg"):
        toks = []
        for t in line:
            if t.type == pcpp_text.TEXT:
                opened = pcpp_text.tokens_of(t, lexre, index)
                assert type(line[-1]) is pcpp_text.PlainNewline and len(line) == 2
                assert pcpp_text.count(t, lexre) + line[-1].blanks == len(opened)
                assert line[-1].blanks == sum(o.type == "CPP_WS" for o in opened)
                if plain is not None:
                    plain[0] += 1
                    plain[1] += len(opened)
                toks.extend(opened)
            else:
                toks.append(t)
        out.append([tuple((k, "LEXER" if k == "lexer" else v) for k, v in t.__dict__.items()) for t in toks])
    return out


def _texts():
    yield from TRICKY
    yield MACROS
    for p in sorted(EXAMPLES.glob("**/*.cg"))[:40]:
        yield p.read_text(encoding="utf-8", errors="replace")


@pytest.mark.parametrize("text", list(_texts()))
def test_group_lines_same_tokens(text):
    install()
    assert _lines(Fast(), text) == _lines(Preprocessor(), text)


def test_plain_lines_stand_for_exactly_the_tokens_lexing_makes():
    """Every line without a directive, comment, quote, backslash or other odd character lexes as one
    plain-line token; opened, it is the tokens pcpp's lexer makes (operators as ply's rule order takes
    them, integers before identifiers, a '=' that starts a file's later line not XOREQUAL)."""
    install()
    text = "first line\n" + "\n".join([
        "  a<<=b<<c<=d<e ->x->>=y++ +=z ||w|=v|u &&t&=s&r ^=q^p !=o!n ==m=l",
        "=k %=j%i *=h*g /=f/e --d-=c-b ... ? : ; , . ( ) [ ] { } ~",
        "1e5f 0x1FUL 07 .5 1.5h 3.f 0xg 12abc _x9 x_ 9_",
        "\t float3 color = tex2D(s0, uv + float2(1.0, 0.5) * dx).rgb;",
        "/ a / b /", "not plain: /* c */", "not plain // c", "\"q\"", "#x", "é", "last"])
    plain = [0, 0]
    assert _lines(Fast(), text, plain) == _lines(Preprocessor(), text)
    assert plain[0] == 5 and plain[1] > 100, plain      # the first and last lines and the odd ones: not plain
    cpp = Fast()
    cpp.compress = 1                  # write() would change a plain line's blanks: no plain lines
    plain = [0, 0]
    _lines(cpp, text, plain)
    assert plain == [0, 0]


def _run(cls, text):
    cpp = cls()
    errors = []
    cpp.on_error = lambda file, line, msg: errors.append((file, line, msg))
    cpp.line_directive, cpp.compress = "#line", 0
    out = io.StringIO()
    cpp.parse(text, source="t.cg")
    cpp.write(out)
    return out.getvalue(), errors, cpp.countermacro


PASTES = """#define H a ## b
#define F(x) [x] x
#define D(x) x + x
#define P(x, y) x ## y
#define S(x) #x
#define V(x, ...) x, ## __VA_ARGS__
#define I(x) D(x) F(x)
F(H) F(a ## b) D(__COUNTER__) P(H, 1) S(H) V(1) V(1, 2) I(H) F(F(H)) D(F(1 ## 2)) F() F(,) I(
  S(x) ## 3)
"""


@pytest.mark.parametrize("text", [MACROS, *TRICKY, MACROS.replace("\n", "\\\n", 3), PASTES])
def test_expansion_and_output_same(text):
    install()
    assert _run(Fast, text) == _run(Preprocessor, text)


class _KeepLines(Fast):
    keep_lines = True


LINES = MACROS + """#define H(a, b) (a + b)
H(1,
  2) qa /* a
  b */ qb H
(3, 4) qc
#define M(a) a a /* c
 d */ + 1
M(/* e
 */ 4) qd /* f */ /* g
*/ qe
"""


@pytest.mark.parametrize("text", [LINES, MACROS, *TRICKY, MACROS.replace("\n", "\\\n", 3)])
def test_keep_lines_moves_only_newlines(text):
    """keep_lines: pcpp's tokens in pcpp's order, and every line's code that is not a macro's expansion
    on the output line numbered as its source line (a comment or invocation over lines ends its line)."""
    install()
    ours, errors, counter = _run(_KeepLines, text)
    theirs = _run(Preprocessor, text)
    assert (errors, counter) == theirs[1:]

    def words(out):
        return [w for ln in out.split("\n") if not ln.startswith("#line") for w in ln.split()]
    assert words(ours) == words(theirs[0])
    if text is not LINES:
        return
    line, where = 1, {}
    for ln in ours.split("\n"):
        if ln.startswith("#line"):
            line = int(ln.split()[1])
            continue
        for w in ln.split():
            where.setdefault(w, line)
        line += 1
    source = text.split("\n")
    for w in ("qa", "qb", "qc", "qd", "qe"):
        assert where[w] == next(k for k, ln in enumerate(source, 1) if w in ln.split()), w
    assert ours != theirs[0]


def test_lex_store_hands_out_a_headers_tokens_as_fresh_copies(monkeypatch):
    """A header lexed a third time (Fast.lex_store, on with the include cache; the second lexing keeps
    its tokens) gets the tokens lexing makes, without their `lexer`, new ones each time (pcpp changes
    tokens in place); the main file, and a lexing not run to its end, are not kept; the store holds
    up to MAX_TOKENS, the least recently used going first."""
    from cg2glsl.lex_store import LexStore
    install()
    store = LexStore()
    cpp = Fast()
    cpp.lex_store = store
    text = LINES + "/* a\n b */ x\n"

    def attrs(lines):      # a plain line's newline with the blanks it counts
        return [[({k: v for k, v in t.__dict__.items() if k != "lexer"}, type(t), getattr(t, "blanks", None))
                 for t in ln] for ln in lines]
    want = attrs(Fast().group_lines(text, "/x/y.cg"))
    assert any(t[1] is pcpp_text.PlainNewline and t[2] for ln in want for t in ln)
    for _ in range(3):                                              # include_depth 0: the main file
        assert attrs(cpp.group_lines(text, "/x/y.cg")) == want and not store.lines
    cpp.include_depth = 1
    list(cpp.group_lines(text, "/x/y.cg"))                          # seen once: noted, not kept
    assert not store.lines
    gen = cpp.group_lines(text, "/x/y.cg")
    next(gen)
    gen.close()
    assert not store.lines                                         # stopped before its end
    first = list(cpp.group_lines(text, "/x/y.cg"))
    assert len(store.lines) == 1 and attrs(first) == want
    for line in first:
        for t in line:
            t.value, t.lineno = "changed", -1
    again = list(cpp.group_lines(text, "/x/y.cg"))
    assert attrs(again) == want and all("lexer" not in t.__dict__ for ln in again for t in ln)
    assert not {id(t) for ln in again for t in ln} & {id(t) for ln in first for t in ln}
    monkeypatch.setattr(LexStore, "MAX_TOKENS", sum(map(len, first)) + 5)
    for _ in range(2):
        list(cpp.group_lines("y z\n", "/x/a.h"))
    assert len(store.lines) == 2
    for _ in range(2):
        list(cpp.group_lines("w " * 10 + "\n", "/x/b.h"))         # no room: the oldest goes
    assert ("y z\n", "/x/a.h") in store.lines and (text, "/x/y.cg") not in store.lines


def test_budgeted_writelines_stops_where_token_writes_stop(monkeypatch):
    monkeypatch.setattr(pp, "MAX_EXPANDED_CHARS", 10)
    for first in (["x"], ["x", "y"], []):
        a, b = pp._BudgetedOutput(), pp._BudgetedOutput()
        parts = ["abc", "", "defg", "hij", "k"]
        with pytest.raises(pp._TooLarge):
            for p in first + parts:
                a.write(p)
        with pytest.raises(pp._TooLarge):
            b.writelines(first)
            b.writelines(parts)
        assert a.getvalue() == b.getvalue() and len(a.getvalue()) >= 8


def _written(stream):
    """Fast.write() over a stream of lines of tokens and Marks."""
    cpp = Fast()
    cpp.line_directive, cpp.compress, cpp.ignore = "#line", 0, {MARK}
    cpp.parser = iter([t for part in stream for t in (part if isinstance(part, list) else [part])])
    out = io.StringIO()
    cpp.write(out)
    return out.getvalue()


def _toks(text, source):
    return [t for line in Fast().group_lines(text, source) for t in line]


HEADER = "float4 h(float4 x)\n{ return x; }\n\n\n"


def test_write_keeps_a_headers_text_and_replays_it_only_where_its_tokens_give_that_text():
    install()
    start = Mark("start")
    whole = _written([_toks("float a;\n", "/m.cg"), start, _toks(HEADER, "/h.h"), Mark("end"),
                      _toks("float b;\n", "/m.cg")])
    cap = start.capture
    assert cap.text == '#line 1 "/h.h"\nfloat4 h(float4 x)\n{ return x; }\n' and cap.state == (2, "/h.h", 1)
    for before, after in (("float a;\n", "float b;\n"), ("\n" * 9 + "float a;\n", ""), ("", "\n\nfloat b;\n")):
        marks = []

        def stream():
            marks.append(Mark("replay", cap))
            return [_toks(before, "/m.cg"), marks[-1], _toks(after, "/m.cg")]
        want = _written([_toks(before, "/m.cg"), _toks(HEADER, "/h.h"), _toks(after, "/m.cg")])
        assert _written(stream()) == want and marks[-1].used
    assert whole == _written([_toks("float a;\n", "/m.cg"), _toks(HEADER, "/h.h"), _toks("float b;\n", "/m.cg")])
    # after a line of the header's own file (no #line marker there), or in the middle of a line: not used
    for before in (_toks(HEADER, "/h.h"), _toks("float a;", "/m.cg")[:-1]):
        m = Mark("replay", cap)
        _written([before, m])
        assert not m.used
    # a capture that began in the middle of a line, or after a line of its own file, is not kept
    for before in (_toks("float a;", "/m.cg")[:-1], _toks(HEADER, "/h.h")):
        start = Mark("start")
        _written([before, start, _toks(HEADER, "/h.h"), Mark("end")])
        assert start.capture.text is None
    start = Mark("start")                     # ... or ended in the middle of one
    _written([_toks("float a;\n", "/m.cg"), start, _toks("float h;\n", "/h.h")[:-1], Mark("end")])
    assert start.capture.text is None


def test_headers_taken_straight_from_their_generator_give_pcpps_output(tmp_path):
    """Fast.write takes a header's tokens from the header's own generator (a "pull" mark) instead of
    through every includer: the same text and errors as pcpp's own code, with what the includers do
    after an #include (__FILE__ back, the search folder dropped) in its place."""
    install()
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "deep.h").write_text('#define DEEP __LINE__\nfloat deep = DEEP; const char* d = __FILE__;\n'
                                             '#include "missing.h"\n')
    (tmp_path / "sub" / "mid.h").write_text('#ifndef MID_H\n#define MID_H\n#include "deep.h"\n'
                                            'float mid = __LINE__; const char* m = __FILE__;\n#endif\n')
    (tmp_path / "top.h").write_text('#include "sub/mid.h"\nconst char* t = __FILE__;\n#include "sub/mid.h"\n'
                                    '#include "sub/deep.h"\n#define TOP(x) (x + DEEP)\n')
    main = ('float a;\n#include "top.h"\nconst char* f = __FILE__; float b = TOP(__LINE__);\n\n\n\n\n\n\n\n\n'
            '#include "sub/deep.h"\nfloat c = F(1,\n#include "top.h"\n2);\n')

    def run(cls):
        cpp = cls()
        errors = []
        cpp.on_error = lambda file, line, msg: errors.append((file, line, msg))
        cpp.line_directive, cpp.compress = "#line", 0
        out = io.StringIO()
        cpp.parse(main, source=str(tmp_path / "main.cg"))
        cpp.write(out)
        return out.getvalue(), errors

    got, want = run(Fast), run(Preprocessor)
    assert got == want
    assert got[0].count("deep.h") >= 3 and "top.h" in got[0] and got[1]


@pytest.mark.parametrize("sep", ["\x0c", "\x0b", "\x1c", "\x1e", "\x85", "\u2028", "\u2029"])
def test_lines_end_at_lf_only_where_pcpp_parts(sep):
    """Where Fast parts from pcpp on purpose: pcpp ends a line at every separator str.splitlines() knows
    (form feed, vertical tab, \\x1c-\\x1e, \\x85, U+2028/9), numbering every later line one too far on;
    Fast ends lines at LF only, as cgc and the LineMap count them. Files with and without a directive
    (pcpp's path and the fast path) report the same first error at the same place: the undeclared name
    where the separator is a blank to Cg's lexer (form feed, vertical tab), else the separator as an
    invalid character, at a line's end too (cgc rejects all of them; pcpp's path used to drop what
    str.rstrip() sees as blank at a line's end, and compiled it)."""
    from cg2glsl.compiler import Source
    from cg2glsl.diagnostics import render
    seen = []
    for body in (f"{sep}\nfloat4 main() : COLOR {{\n  float q = err;\n  return q;\n}}\n",
                 f"float4 main() : COLOR {{{sep}\n  float q = err;\n  return q;\n}}\n"):
        for text in ("#define K 1\n" + body, "// no directive\n" + body):
            r = Source(text, "t.cg").translate("main")
            errors = [d for d in r.diagnostics if d.is_error]
            assert errors, r.diagnostics
            at = r.line_map.locate(errors[0].span.start)
            assert text.split("\n")[at.line - 1][at.column - 1:].startswith(("err;", sep)), \
                [render(d, r.line_map) for d in r.diagnostics]
            seen.append((errors[0].message, at.line, at.column))
        assert seen[-1] == seen[-2], seen
        assert (seen[-1][0] == "undeclared identifier 'err'") == (sep in "\x0c\x0b"), seen


class _Counting(_KeepLines):
    expanded = 0

    def expanding(self, n):
        self.expanded += n


LIBRETRO = Path(__file__).resolve().parents[2].parent / "shared" / "corpora" / "libretro-dev"
# real headers that use macros heavily (function-like ones, arguments over lines among them)
MACRO_HEAVY = ["include/blur-functions.h", "include/gamma-management.h", "crt/shaders/crt-royale/src/tex2Dantialias.h",
               "crt/shaders/crt-royale/src/bloom-functions.h", "crt/shaders/crt-royale/src/scanline-functions.h"]


def _plain_texts():
    yield from [LINES, MACROS, MACROS.replace("\n", "\\\n", 3), *list(_texts())[-6:]]
    for name in MACRO_HEAVY:
        if (LIBRETRO / name).is_file():
            yield (LIBRETRO / name).read_text(encoding="utf-8", errors="replace")


@pytest.mark.parametrize("text", list(_plain_texts()))
def test_plain_lines_give_the_output_and_expansion_count_of_their_tokens(text, monkeypatch):
    """With and without plain lines: the same output, errors, counter, and the same number of tokens
    counted into the expansion budget (a plain line counts as the tokens it stands for)."""
    install()
    # invocations whose arguments reach into plain lines, or whose '(' starts one
    text = ("\n" + text + "\n#define ADD(a, b) ((a) + (b))\nADD(1,\n 2) q\nADD\n(3,\n4) r\nADD(F(\n(1)),\n2) + E\n()"
            " + SELF\nend\n")

    def run():
        cpp = _Counting()
        got = _run(lambda: cpp, text)
        return got, cpp.expanded

    with_plain = run()
    monkeypatch.setattr(pcpp_text, "PLAIN", re.compile(r"(?!)"))
    assert with_plain == run()


def test_each_preprocessor_has_a_fresh_lexer_and_the_shared_if_parser():
    """Fast() clones a pristine lexer and reuses the first evaluator's LR parser instead of building
    both anew: each lexer starts as pcpp's own would (same attributes and values after pcpp's probing
    and predefined macros), is no other's, and #if still evaluates as pcpp evaluates it."""
    a, b, theirs = Fast(), Fast(), Preprocessor()
    assert a.lexer is not b.lexer and a.evaluator.lexer is a.lexer
    assert a.evaluator.parser is b.evaluator.parser
    assert type(theirs.evaluator) is Evaluator          # pcpp's own class is left as it was

    def state(lexer):
        return {k: (v.span(), v.group()) if k == "lexmatch" else v for k, v in vars(lexer).items()
                if not callable(v) and k not in ("lexre", "lexstatere", "lexstateinfo", "lexstatestack")}
    assert state(a.lexer) == state(theirs.lexer)
    text = "#define A 3\n#if A * 2 == 6 && defined(A) && !B\nyes\n#else\nno\n#endif\n"
    assert _run(Fast, text) == _run(Preprocessor, text)
