"""Faster stand-ins for three pcpp internals, each producing exactly what pcpp's own code produces.

This is the ONE place that reaches into pcpp's internals (preprocess.py's hooks use only its
documented overridable methods). pcpp 1.30 spends most of its time per token in plain Python;
the stand-ins keep its algorithms and only cut that overhead:

- `LexToken.__copy__`: pcpp copies every token of every macro expansion with copy.copy, which
  for a class without __copy__ takes copy's generic reduce path (~3x slower than copying the
  attributes). The class patched is the one pcpp's lexer really makes: pcpp imports ply as the
  top-level module `ply.lex` (a sys.path trick in pcpp/parser.py), not `pcpp.ply.ply.lex`.
- `Fast.group_lines`: pcpp lexes each file with ply's Lexer.token(), one Python call per token
  plus a rule function call for most of them. This loop runs ply's own master regex (the lexer's
  single compiled `lexre`) and does what ply and pcpp's rule functions do, inline for the rules
  it knows (whitespace, line continuation, integer, // comment) and through the rule function
  itself for the others (string, char, block comment); a position no rule matches goes to ply's
  own token() (its literals and t_error). The tokens carry the same attributes, in the same order.
- `Fast.write`: pcpp's write() asks token() for every token (a method call and a try block each)
  and writes each token's text separately; this one iterates the token generator directly and
  hands each output line to `oh.writelines()` at once (the same strings in the same order).
  It also understands `Mark`s, pseudo-tokens the include cache sends down the token stream (their
  type is in `ignore`, so pcpp's own token() passes over them): a pair around a header being
  recorded, for which it keeps the text the header's lines were written as, and a replay mark,
  for which it writes a header's stored text at once where that is what the header's tokens would
  have been written as (see `Mark`). And it takes a header's tokens straight from the header's
  own generator (`Fast.parsegen` hands it over in a "pull" mark) rather than through each
  includer's parsegen and include(), which only pass them on.
- Plain lines (pcpp_text.py): a line that can hold no directive, comment or literal is lexed as one
  token, opened into its tokens only where a macro could change it (`Fast.expand_macros`).

tests/unit/test_pcpp_fast.py compares each stand-in with pcpp's own code on tricky inputs and
fails when the installed pcpp's versions of the replaced functions change (a hash of their
source), so an upgrade is checked before it is trusted; pyproject.toml pins pcpp to 1.30.x.
"""
from __future__ import annotations

import copy
import sys

import pcpp.parser as _rules
import pcpp.preprocessor as _pcpp
from pcpp import Preprocessor
from pcpp.evaluator import Evaluator
from pcpp.parser import LexToken, default_lexer

from . import pcpp_text
from .pcpp_text import PlainNewline
from .lex_store import LEXED, LexStore, copies as _copies, keeping as _keeping  # noqa: F401 (LEXED, LexStore: re-exported)

_new = object.__new__


def _from_macro(ex, t):
    """pcpp's marking of an expansion's tokens (in both of expand_macros' branches): the invocation's
    place, and the macro in each token's history."""
    for e in ex:
        e.source = t.source
        e.lineno = t.lineno
        if not hasattr(e, 'expanded_from'):
            e.expanded_from = []
        e.expanded_from.append(t.value)
    return ex


def _copy_token(tok):
    new = _new(type(tok))
    new.__dict__.update(tok.__dict__)
    return new


def install() -> None:
    """Give pcpp's LexToken a __copy__ (idempotent)."""
    if LexToken.__dict__.get("__copy__") is not _copy_token:
        LexToken.__copy__ = _copy_token


MARK = "CG2GLSL_MARK"


class Capture:
    """The text write() produced for a header's tokens, and what it needs to be valid elsewhere.

    write() keeps (lastlineno, lastsource, blanklines) between lines. A header's tokens start and end
    on a line boundary (pcpp flushes the includer's pending lines before an #include, and every line
    ends in a newline token); where its first non-blank line comes from another file than the line
    written before it, write() starts it with a `#line N "file"` marker whatever the state was, so its
    text and the state after it depend on the header alone. A header with no non-blank line writes
    nothing and adds its blank lines to `blanklines`."""
    __slots__ = ("start", "blank0", "first", "ok", "text", "state", "blanks")

    def __init__(self, start, blank0, ok):
        self.start, self.blank0, self.ok = start, blank0, ok
        self.first = _UNSET          # the source of the first non-blank line (then each line's text)
        self.text = None             # set when the capture is valid: the text, and the state after it
        self.state = None            # (lastlineno, lastsource, 0) after it, or None: nothing written
        self.blanks = 0              # blank lines, where nothing was written


_UNSET = object()


class Mark:
    """A pseudo-token for Fast.write: "start" and "end" around a header being recorded (write()
    hangs a Capture on the start mark, and completes it at the end mark), or
    "replay" with a completed Capture: write() writes its text at once and sets `used` where the
    conditions above hold (a line boundary, the previous line from another file than the header's
    first, the output's size budget), else leaves `used` False and the header must be processed;
    or "pull" with a header's token generator in `capture` (see Fast.parsegen)."""
    __slots__ = ("kind", "capture", "used")
    type = MARK

    def __init__(self, kind, capture=None):
        self.kind, self.capture, self.used = kind, capture, False


def _pull(gen):
    yield Mark("pull", gen)


def _directive(line, skip) -> bool:
    """Whether the tokens of a line so far begin a directive (a `#` first, after blanks and comments)."""
    for t in line:
        if t.type not in skip:
            return t.value == "#"
    return False


_LEXER: list = []


def _pristine_lexer():
    """One lexer as pcpp's default_lexer() makes it, never used itself: each Fast lexes with a clone."""
    if not _LEXER:
        _LEXER.append(default_lexer())
    return _LEXER[0]


class _SharedEvaluator(Evaluator):
    """pcpp's #if evaluator, with the LR parser ply's yacc() built for the first one."""
    parser_made = None

    def __init__(self, lexer=None):
        if _SharedEvaluator.parser_made is None:
            Evaluator.__init__(self, lexer)     # ply's yacc() finds pcpp's grammar from its caller's module
            _SharedEvaluator.parser_made = self.parser
            return
        self.lexer = lexer if lexer is not None else default_lexer()
        self.parser = _SharedEvaluator.parser_made


class _Replacement:
    """A macro's replacement with its arguments in, as pcpp's macro_expand_args() reads a macro with none."""
    __slots__ = ("value", "str_patch", "patch", "variadic")

    def __init__(self, value):
        self.value, self.str_patch, self.patch, self.variadic = value, [], [], False


class Fast(Preprocessor):
    """pcpp's Preprocessor with group_lines() and write() done in fewer Python operations.

    With `keep_lines` (preprocess.py sets it), two things pcpp does that move code off its source line
    are done differently, so that each output line holds only code of the source line it is numbered as:
    a block comment over several lines outside a directive ends its line (pcpp makes it one blank in
    the line, and the code after it on its last line took its first line's number), the code after it
    beginning the next line as far in as in the source (group_lines); and the newlines inside a macro
    invocation's arguments become blanks (pcpp copies them into the expansion once per use of the
    argument, so every later line was numbered too far on), the code after the invocation's `)`
    beginning the next line as far in as in the source (expand_macros). Either way the tokens are
    the same, with newlines where C has blanks between them (C's translation phase 3 makes a comment
    one blank; a macro's arguments are tokens, newlines among them are blanks)."""

    keep_lines = False

    def __init__(self, lexer=None):
        # pcpp's __init__ builds a lexer (ply's lex(), ~0.13 ms) and an #if evaluator (ply's yacc(), ~0.11 ms)
        # for every preprocessor, the same each time: a pristine lexer's clone and one shared LR parser
        # serve instead (ply's parse() keeps no state between calls; the evaluator is given tokens, so its
        # lexer goes unused, but it is this preprocessor's own as pcpp's would be)
        saved = _pcpp.Evaluator
        _pcpp.Evaluator = _SharedEvaluator
        try:
            super().__init__(lexer if lexer is not None else _pristine_lexer().clone())
        finally:
            _pcpp.Evaluator = saved

    lex_store = None      # a LexStore: a header's lines of tokens, kept to be handed out again as copies

    def group_lines(self, input, abssource):
        store = self.lex_store
        if store is None or self.include_depth == 0:      # the main file (parsegen counts it in after)
            return self._lex(input, abssource)
        key = (input, abssource)
        kept = store.get(key)
        if kept is not None:
            return _copies(kept)
        if store.again(key):
            return _keeping(self._lex(input, abssource), store, key)
        return self._lex(input, abssource)

    def _lex(self, input, abssource):
        lexer = self.lexer
        if lexer.lexignore or len(lexer.lexre) != 1 or lexer.lexstate != "INITIAL":
            yield from Preprocessor.group_lines(self, input, abssource)   # a lexer this loop was not written for
            return
        lex = lexer.clone()
        # plain lines as one token each (pcpp_text); not where write() would change their blanks
        plain = pcpp_text.PLAIN.match if self.compress == 0 else None
        # lines end at LF only (preprocess._normalize made every line end one), as cgc and the LineMap count
        # them: splitlines() would also end one at a form feed, vertical tab, \x1c-\x1e, \x85 or U+2028,
        # numbering every later line one too far on; blanks of Cg's (space, tab, CR, FF, VT) are left out at a
        # line's end, not what else str.rstrip() drops (\x1c-\x1f, \x85, NBSP, U+2028...): cgc rejects those
        lines = [x.rstrip(" \t\r\f\v") for x in input.split("\n")]
        if lines[-1] == "" and input.endswith("\n"):
            lines.pop()                 # no line after the last LF, as splitlines()
        data = "\n".join(lines)
        lex.input(data)
        lex.lineno = 1
        lexre, index = lex.lexre[0]
        match = lexre.match
        t_WS = self.t_WS
        keep_lines = self.keep_lines
        t_COMMENT1, t_NEWLINE, t_SPACE = self.t_COMMENT1, self.t_NEWLINE, self.t_SPACE
        skip = (*t_WS, *self.t_COMMENT)
        ws, linecont, integer, comment2 = _rules.t_CPP_WS, _rules.t_CPP_LINECONT, _rules.CPP_INTEGER, _rules.t_CPP_COMMENT2
        ws_type = next(e[1] for e in index if e and e[0] is ws)
        TEXT = pcpp_text.TEXT
        n = len(data)
        pos = 0
        lineno = 1
        current_line = []
        append = current_line.append
        while pos < n:
            # a line's start; not the text's first line, where ply's r'^=' rule could take a '='
            if plain is not None and not current_line and pos:
                p = plain(data, pos)
                if p is not None:
                    end = p.end()
                    tok = _new(LexToken)
                    v = data[pos:end]
                    tok.__dict__ = {"value": v, "lineno": lineno, "lexpos": pos, "type": TEXT, "lexer": lex,
                                    "source": abssource}
                    nl = pcpp_text.newline(v, {"value": "\n", "lineno": lineno, "lexpos": end, "type": ws_type,
                                               "lexer": lex, "source": abssource})
                    pos = end + 1
                    lineno += 1
                    yield [tok, nl]
                    continue
            m = match(data, pos)
            if m is None:
                # no rule matches: ply's own token() (literals, then t_error) from here
                lex.lexpos, lex.lineno = pos, lineno
                tok = lex.token()
                pos, lineno = lex.lexpos, lex.lineno
                if tok is None:
                    break
                tok.source = abssource
            else:
                func, typ = index[m.lastindex]
                v = m.group()
                end = m.end()
                tok = _new(LexToken)
                if func is None:
                    if not typ:            # an ignored token (pcpp's lexer has none)
                        pos = end
                        continue
                    tok.__dict__ = {"value": v, "lineno": lineno, "lexpos": pos, "type": typ, "source": abssource}
                    pos = end
                elif func is ws:
                    tok.__dict__ = {"value": v, "lineno": lineno, "lexpos": pos, "type": typ, "lexer": lex,
                                    "source": abssource}
                    pos = end
                    if v == "\n":
                        lineno += 1
                        append(tok)
                        yield current_line
                        current_line = []
                        append = current_line.append
                        continue
                elif func is integer or func is comment2:
                    tok.__dict__ = {"value": v, "lineno": lineno, "lexpos": pos, "type": typ, "lexer": lex,
                                    "source": abssource}
                    pos = end
                elif func is linecont:
                    tok.__dict__ = {"value": v[1:-1], "lineno": lineno, "lexpos": pos, "type": typ, "lexer": lex,
                                    "source": abssource}
                    pos = end
                    lineno += 1
                else:
                    # any other rule function, called as ply calls it
                    tok.__dict__ = {"value": v, "lineno": lineno, "lexpos": pos, "type": typ, "lexer": lex}
                    lex.lineno, lex.lexmatch, lex.lexpos = lineno, m, end
                    tok = func(tok)
                    pos, lineno = lex.lexpos, lex.lineno
                    if not tok:
                        continue
                    tok.source = abssource
                    if keep_lines and lineno != tok.lineno and tok.type == t_COMMENT1 and not _directive(current_line, skip):
                        # a block comment over lines, outside a directive: the line ends where it
                        # does, and the code after it starts its own line, at its own column
                        append(tok)
                        k = v.rfind("\n")
                        nl = _new(LexToken)
                        nl.__dict__ = {"value": "\n", "lineno": lineno - 1, "lexpos": tok.lexpos + k,
                                       "type": t_NEWLINE, "lexer": lex, "source": abssource}
                        append(nl)
                        yield current_line
                        pad = _new(LexToken)
                        pad.__dict__ = {"value": " " * (len(v) - k - 1), "lineno": lineno,
                                        "lexpos": tok.lexpos + k + 1, "type": t_SPACE, "lexer": lex,
                                        "source": abssource}
                        current_line = [pad]
                        append = current_line.append
                        continue
            append(tok)
            if tok.type in t_WS and tok.value == "\n":
                yield current_line
                current_line = []
                append = current_line.append
        lex.lexpos, lex.lineno = pos, lineno
        if current_line:
            nltok = copy.copy(current_line[-1])
            nltok.type = self.t_NEWLINE
            nltok.value = "\n"
            current_line.append(nltok)
            yield current_line

    def expand_macros(self, tokens, expanding_from=[]):
        """pcpp's expand_macros(), with the tokens that cannot start an expansion (not an identifier,
        or one that names no macro, __LINE__ or __COUNTER__) passed over in a tight loop: for them
        pcpp's loop body only sets self.linemacro and resets it, which nothing reads in between.
        Token copies call _copy_token directly (what copy.copy calls once install() ran). Where the
        macro table logs look-ups (include_cache.ReadLog, while headers are recorded), a name passed
        over is looked up through it once a call: no #define runs during an expansion, so what the
        first look-up noted stands for the others."""
        TEXT = pcpp_text.TEXT
        size = len(tokens)
        for tok in tokens:
            if not hasattr(tok, 'expanded_from'):
                tok.expanded_from = []
            if tok.type == TEXT:
                size += pcpp_text.count(tok, self.lexer.lexre[0][0]) - 1
            elif type(tok) is PlainNewline:
                size += getattr(tok, "blanks", 0)
        self.expanding(size)
        macros = self.macros
        logged = type(macros) is not dict
        known = {}
        t_ID = self.t_ID
        special = (('__LINE__',) if self.expand_linemacro else ()) + (('__COUNTER__',) if self.expand_countermacro else ())
        i = 0
        while i < len(tokens):
            t = tokens[i]
            if t.type != t_ID:
                if t.type == TEXT and pcpp_text.names_macro(macros, t, known if logged else None, special):
                    pcpp_text.open_line(self.lexer, tokens, i)    # its tokens scanned from its first on
                else:
                    i += 1
                continue
            v = t.value
            if logged:
                found = known.get(v)
                if found is None:
                    found = known[v] = v in macros
            else:
                found = v in macros
            if not found and v not in special:
                i += 1
                continue
            if self.linemacrodepth == 0:
                self.linemacro = t.lineno
            self.linemacrodepth = self.linemacrodepth + 1
            if t.value in self.macros and t.value not in t.expanded_from and t.value not in expanding_from:
                # Yes, we found a macro match
                m = self.macros[t.value]
                if m.arglist is None:
                    # A simple macro
                    rep = [_copy_token(_x) for _x in m.value]
                    ex = _from_macro(self.expand_macros(rep, expanding_from + [t.value]), t)
                    tokens[i:i+1] = ex
                else:
                    # A macro with arguments
                    j = i + 1
                    while j < len(tokens) and (tokens[j].type in self.t_WS or tokens[j].type in self.t_COMMENT
                                               or tokens[j].type == TEXT):
                        if tokens[j].type == TEXT:
                            pcpp_text.open_line(self.lexer, tokens, j)
                        else:
                            j += 1
                    # A function like macro without an invocation list is to be ignored
                    if j == len(tokens) or tokens[j].value != '(':
                        i = j
                    else:
                        pcpp_text.open_args(self.lexer, tokens, j)
                        tokcount, args, positions = self.collect_args(tokens[j:], True)
                        if tokcount == 0:
                            # Unclosed parameter list, just bail out
                            break
                        after = None
                        if self.keep_lines:
                            after = self._join_lines(tokens, i + 1, j + tokcount)
                            if after is not None:
                                tokcount, args, positions = self.collect_args(tokens[j:], True)
                        if (not m.variadic
                            # A no arg or single arg consuming macro is permitted to be expanded with nothing
                            and (args != [[]] or len(m.arglist) > 1)
                            and len(args) != len(m.arglist)):
                            self.on_error(t.source, t.lineno, "Macro %s requires %d arguments but was passed %d" % (t.value, len(m.arglist), len(args)))
                            i = j + tokcount
                        elif m.variadic and len(args) < len(m.arglist)-1:
                            if len(m.arglist) > 2:
                                self.on_error(t.source, t.lineno, "Macro %s must have at least %d arguments" % (t.value, len(m.arglist)-1))
                            else:
                                self.on_error(t.source, t.lineno, "Macro %s must have at least %d argument" % (t.value, len(m.arglist)-1))
                            i = j + tokcount
                        else:
                            if m.variadic:
                                if len(args) == len(m.arglist)-1:
                                    args.append([])
                                else:
                                    args[len(m.arglist)-1] = tokens[j+positions[len(m.arglist)-1]:j+tokcount-1]
                                    del args[len(m.arglist):]
                            else:
                                # If we called a single arg macro with empty, fake extend args
                                while len(args) < len(m.arglist):
                                    args.append([])
                            # Get macro replacement text
                            rep = self.macro_expand_args(m, args)
                            ex = _from_macro(self.expand_macros(rep, expanding_from + [t.value]), t)
                            if after:
                                ex.extend(after)
                            # GCC's and clang's space between an expansion with arguments and an identifier
                            elif len(tokens) > j+tokcount and tokens[j+tokcount].type in self.t_ID:
                                newtok = _copy_token(tokens[j+tokcount])
                                newtok.type = self.t_SPACE
                                newtok.value = ' '
                                ex.append(newtok)
                            tokens[i:j+tokcount] = ex
                self.linemacrodepth = self.linemacrodepth - 1
                if self.linemacrodepth == 0:
                    self.linemacro = 0
                continue
            elif self.expand_linemacro and t.value == '__LINE__':
                t.type = self.t_INTEGER
                t.value = self.t_INTEGER_TYPE(self.linemacro)
            elif self.expand_countermacro and t.value == '__COUNTER__':
                t.type = self.t_INTEGER
                t.value = self.t_INTEGER_TYPE(self.countermacro)
                self.countermacro += 1
            i += 1
            self.linemacrodepth = self.linemacrodepth - 1
            if self.linemacrodepth == 0:
                self.linemacro = 0
        return tokens

    def macro_expand_args(self, macro, args):
        """pcpp's macro_expand_args() for a macro whose parameters are only ever replaced by their
        expanded arguments (no `#`, `##` or variadic comma): the same steps, with token copies made by
        _copy_token directly instead of copy.copy's dispatch; any other macro goes to pcpp's own."""
        simple = macro.__dict__.get("cg2glsl_simple")
        if simple is None:
            simple = macro.cg2glsl_simple = (not macro.str_patch and not macro.var_comma_patch
                                             and all(p[0] == 'e' for p in macro.patch)
                                             and all(t.type != self.t_DPOUND for t in macro.value))
        if not simple:
            return Preprocessor.macro_expand_args(self, macro, args)
        rep = [_copy_token(x) for x in macro.value]
        expanded = {}
        for _ptype, argnum, i in macro.patch:       # sorted last first: each replacement leaves the others' places
            got = expanded.get(argnum)
            if got is None:
                got = expanded[argnum] = self.expand_macros(list(args[argnum]))
            rep[i:i + 1] = got
        if any(t.type == self.t_DPOUND for t in rep):
            # a `##` an argument's expansion brought in (#define H a ## b, then F(H)): pcpp pastes it
            # too, which is its own function's last step, on these tokens (copied again: the same values)
            return Preprocessor.macro_expand_args(self, _Replacement(rep), [])
        return rep

    def expanding(self, n):
        """Called as an expansion begins, with how many tokens it starts from (a plain line counted as
        the tokens it holds): preprocess.py keeps its budget here."""

    def _join_lines(self, tokens, start, end):
        """keep_lines: the newlines of an invocation's arguments `tokens[start:end]` as blanks, in place;
        -> the tokens that take the code after its `)` to the `)`'s line and column (a newline and a
        blank as wide as the line up to the `)`), or None where it has no newline."""
        last = None
        for k in range(start, end):
            t = tokens[k]
            if t.value == "\n" and t.type in self.t_WS:
                blank = tokens[k] = _copy_token(t)
                blank.type, blank.value = self.t_SPACE, " "
                last = t
        if last is None:
            return None
        close = tokens[end - 1]
        if (getattr(close, "expanded_from", None) or getattr(last, "expanded_from", None)
                or close.source != last.source or close.lexpos <= last.lexpos):
            return []                # not both from the text of one file: the newlines only go
        nl, pad = _copy_token(last), _copy_token(close)
        pad.type, pad.value = self.t_SPACE, " " * (close.lexpos - last.lexpos)
        nl.expanded_from, pad.expanded_from = [], []
        return [nl, pad]

    def write(self, oh=sys.stdout):
        """pcpp's write(), line for line, with the token loop inlined and one writelines() per line
        (and the include cache's Marks: see Capture)."""
        t_WS, t_SPACE, t_LINECONT, t_COMMENT1 = self.t_WS, self.t_SPACE, self.t_LINECONT, self.t_COMMENT1
        ignore = self.ignore
        if MARK not in ignore:
            ignore = self.ignore = {*ignore, MARK}
        state = [0, None, 0]           # lastlineno, lastsource, blanklines
        writelines = oh.writelines
        room = getattr(oh, "room", None)
        captures = []                  # the header captures open, outermost first
        pending = []                   # those without a non-blank line yet
        captured = []                  # what was written since the outermost one began

        def line(toks, all_ws):
            lastlineno, lastsource, blanklines = state
            if all_ws:
                # Remove preceding whitespace so it becomes just a LF
                if len(toks) > 1:
                    toks = [toks[-1]]
                state[2] = blanklines + toks[0].value.count('\n')
                return
            # Filter out line continuations, collapsing before and after if needs be
            for n in range(len(toks) - 1, -1, -1):
                if toks[n].type in t_LINECONT:
                    if n > 0 and n < len(toks) - 2 and toks[n-1].type in t_WS and toks[n+1].type in t_WS:
                        if toks[n-1].type not in t_LINECONT:
                            toks[n-1].value = toks[n-1].value[0]
                            del toks[n:n+2]
                    else:
                        del toks[n]
            emitlinedirective = (blanklines > 6) and self.line_directive is not None
            if pending:
                # a capture's first line: valid elsewhere only if a change of file starts it
                src = getattr(toks[0], 'source', _UNSET)
                for c in pending:
                    c.first = src
                    if src is _UNSET or lastsource == src or self.line_directive is None:
                        c.ok = False
                pending.clear()
            if hasattr(toks[0], 'source'):
                if lastsource is None:
                    if toks[0].source is not None:
                        emitlinedirective = True
                    lastsource = toks[0].source
                elif lastsource != toks[0].source:
                    emitlinedirective = True
                    lastsource = toks[0].source
            # Replace consecutive whitespace in output with a single space except at any indent
            first_ws = None
            for n in range(len(toks) - 1, -1, -1):
                tok = toks[n]
                if first_ws is None:
                    if tok.type in t_SPACE or len(tok.value) == 0:
                        first_ws = n
                else:
                    if tok.type not in t_SPACE and len(tok.value) > 0:
                        m = n + 1
                        while m != first_ws:
                            del toks[m]
                            first_ws -= 1
                        first_ws = None
                        if self.compress > 0:
                            if toks[m].value and toks[m].value[0] == ' ':
                                toks[m].value = ' '
            parts = []
            if not self.compress > 1 and not emitlinedirective:
                newlinesneeded = toks[0].lineno - lastlineno - 1
                if newlinesneeded > 6 and self.line_directive is not None:
                    emitlinedirective = True
                elif newlinesneeded > 0:
                    parts.extend(['\n'] * newlinesneeded)
            lastlineno = toks[0].lineno
            if emitlinedirective and self.line_directive is not None:
                parts.append(self.line_directive + ' ' + str(lastlineno)
                             + ('' if lastsource is None else (' "' + lastsource + '"')) + '\n')
            for tok in toks:
                if tok.type == t_COMMENT1:
                    lastlineno += tok.value.count('\n')
            state[:] = lastlineno, lastsource, 0
            parts.extend([tok.value for tok in toks])
            writelines(parts)
            if captures:
                captured.extend(parts)

        def mark(m, boundary):
            kind = m.kind
            if kind == "start":
                m.capture = c = Capture(len(captured), state[2], boundary)
                captures.append(c)
                pending.append(c)
            elif kind == "end":
                if not captures:
                    return
                m.capture = c = captures.pop()          # headers nest: the innermost one ends
                if c in pending:
                    pending.remove(c)
                if c.ok and boundary:
                    c.text = "".join(captured[c.start:])
                    if c.first is _UNSET:
                        c.blanks = state[2] - c.blank0
                    else:
                        c.state = tuple(state)
                if not captures:
                    captured.clear()
            else:
                c = m.capture
                if not boundary or (c.first is not _UNSET and state[1] == c.first):
                    return
                if c.text and room is not None and room() < len(c.text):
                    return                       # past the size limit: the tokens stop where it is
                m.used = True
                if c.first is _UNSET:
                    state[2] += c.blanks
                    return
                for p in pending:
                    p.first = c.first
                pending.clear()
                writelines([c.text])
                if captures:
                    captured.append(c.text)
                state[:] = c.state

        toks = []
        all_ws = True
        # the generators tokens come from: the main file's, then each header's being taken directly
        # (a "pull" mark: see parsegen), the innermost last
        stack = [self.parser]
        self.pulling = True
        try:
            while stack:
                for tok in stack[-1]:
                    if tok.type in ignore:
                        if tok.type == MARK:
                            if tok.kind == "pull":
                                stack.append(tok.capture)
                                break
                            mark(tok, not toks)
                        continue
                    toks.append(tok)
                    value = tok.value
                    if value and value[0] == '\n':
                        line(toks, all_ws)
                        toks = []
                        all_ws = True
                    elif all_ws and tok.type not in t_WS:
                        all_ws = False
                else:
                    stack.pop()
        except BaseException:
            for gen in reversed(stack):      # as the exception would have closed them on its way out
                gen.close()
            raise
        finally:
            self.pulling = False
        self.parser = None
        if toks:
            line(toks, all_ws)

    pulling = False

    def parsegen(self, input, source=None, abssource=None):
        """pcpp's parsegen(); for a header while write() runs, a generator of one "pull" mark that
        hands write() the header's own generator. pcpp passes a header's tokens up through the
        includer's parsegen and include() (`for tok in ...: yield tok`, each include level once a
        token); write() takes them straight from it instead, in the same order, and the includers
        go on when it is done, as they would after its last token."""
        gen = self.file_tokens(input, source, abssource)
        if self.include_depth and self.pulling and self.passthru_includes is None:
            return _pull(gen)
        return gen

    def file_tokens(self, input, source=None, abssource=None):
        """A file's tokens (pcpp's parsegen): what subclasses override instead of parsegen."""
        return Preprocessor.parsegen(self, input, source, abssource)
