"""A process-wide memo of parsed top-level declarations: headers many files include are parsed once.

libretro's shaders pull in the same few thousand lines of header code each (a blur file expands to
~115k characters, ~29k tokens, nearly all of them the same as its neighbours'), and a process that
translates many files (`check` over a library, a multi-file `translate`, benchmarks/batch.py,
preset conversion) would lex and parse that code again for every file. Here the text is split at
top-level declaration boundaries (a `;` at brace depth 0, or a function body's `}` followed by a
word that starts a declaration: not `struct S {...} s;`), found by one regular expression that
skips comments and strings as the lexer does. Each region is lexed and parsed alone where it lies
(tokenize's start/stop) and stored as parsed. A region of text seen before is neither lexed nor
parsed: its declarations (and comments) are handed out as stored where it lies at the same offset,
else as a copy with every offset moved, which then serves that offset in turn (Entry.at). Hand-outs
are read-only: a tree built here is checked through a working copy by every translation, the last
one too (parse_shared tells compiler.Source so; sema annotates the trees it checks). Files that
include the same headers after the same lines share their nodes. A moved function body is handed out
as the stored one with the move still to make (ast.Shifted), and copied moved only when sema checks
it (tree_copy.WorkingCopy.own_body): most bodies of a big shared header are reached by no entry, and
copying them all was ~17 % of a full-corpus batch. A region is stored the first time it is seen (a
per-region parse costs about what the whole text's does, and a header's second sighting is then no
parse): regions not reused yet are kept apart and let go first (_TRIAL), so a file's own code does
not push out the headers others share.

Why a region can be lexed and parsed alone: the grammar is `start: external*` (LALR(1), no
conflicts) and a region that parses holds whole declarations, so its brackets balance and the
lexer is at brace and parenthesis depth 0 with no typedef open where it starts, as it would be in
the whole text. What the lexer carries over is the set of struct and typedef names (a name lexes as
TYPE_NAME once declared): a stored region keeps the names it contains, which of them were types
when it was lexed, and the types it declared; a hit needs the same answer now. The one other state,
a struct name declared as a variable or prototype parameter at the top level (`S S;`, the lexer's
`shadowed` left over at a boundary), sends the file to the ordinary parse.

Anything unusual sends the whole text to the ordinary parse (parser.parse), so diagnostics stay
exactly as they are: a region that does not parse alone (an annotation's `<... ; ...>` split in
two), a syntax or lexical error (its recovery reports several), the words that make the parser
rewrite tokens (CgFX state, `unsigned`, `precise`, `interface`), a tree too deep to copy.

It is off unless a process turns it on (`enable()`, or `CG2GLSL_DECL_MEMO=1`; `CG2GLSL_NO_DECL_MEMO=1`
turns it off whatever a process asked): for a single cold `translate` it would only cost. Memory is
bounded by the tokens of the stored regions (MAX_TOKENS: regions not reused yet out first, the
oldest first, then the least recently used).
"""
from __future__ import annotations

import os
import re

from ..records import fields
from ..source import Span
from . import ast
from .lexer import BUILTIN_TYPES, QUALIFIERS, Token, tokenize
from . import parser
from .parser import _REWRITE_WORDS, get_parser
from .tokens import EFFECT_TEXTURE_TYPES
from .tree_copy import _SHARED_CLASSES, _SHARED_LISTS, _copied_fields, _list_memo, generate

MAX_TOKENS = 200_000        # tokens of the regions whose trees are held (a libretro blur file: ~29k;
                            # ~200 bytes a token held, tracemalloc: ~40 MiB at most; the whole libretro
                            # corpus in one process: ~100k)
MAX_STATES = 4              # lexer states (which of its names are types) kept for one region text
MAX_OUTS = 4                # offsets whose moved copy of a region's declarations is kept (Entry.at)
MIN_CHARS = 4096            # a shorter text is parsed as without the memo: it could gain a millisecond at
                            # most, and the split and a hash a region cost it ~5 % when nothing is reused

_on = [os.environ.get("CG2GLSL_DECL_MEMO") == "1"]
_MEMO: dict = {}            # region text -> [Entry] of regions reused; insertion order is use order (a hit moves it last)
_TRIAL: dict = {}           # the same for regions not reused yet, the oldest first: they go first (at most
                            # half of MAX_TOKENS), so a file's own code never pushes out a header others share
_held = [0, 0]              # tokens of the regions in _MEMO, in _TRIAL
stats = {"hits": 0, "stored": 0, "fallbacks": 0}


def enable(on: bool = True) -> None:
    """Turn the memo on for this process (for work that parses many files with shared headers)."""
    _on[0] = on


def enabled() -> bool:
    return _on[0] and not os.environ.get("CG2GLSL_NO_DECL_MEMO")


def clear() -> None:
    _MEMO.clear()
    _TRIAL.clear()
    _held[0] = _held[1] = 0


def held_tokens() -> int:
    return _held[0] + _held[1]


class Entry:
    __slots__ = ("items", "comments", "names", "types", "declared", "ntokens", "outs", "base", "next")

    def __init__(self, items, comments, names, types, declared, ntokens, base):
        self.items = items           # the declarations as parsed, where the region lay (`base`)
        self.comments = comments     # (offset, text), the same
        self.names = names           # frozenset: every IDENT or TYPE_NAME spelling in the region
        self.types = types           # frozenset: those of them that were struct or typedef names before it
        self.declared = declared     # frozenset: the struct and typedef names it declares
        self.ntokens = ntokens
        self.base = base
        # offset -> (declarations, comments) handed out there (read-only, shared); the parsed ones too
        self.outs: dict = {base: (items, comments)}
        self.next: str | None = None  # the region text that followed it last time (a key of the memo's)

    def at(self, p: int):
        """The declarations and comments moved to offset p: the ones handed out there before, if any.

        Hand-outs are read-only (every translation checks a working copy: compiler.Source uses
        parse_shared's answer), so one copy serves every file that has the region at the same offset:
        most do (the same includes after the same lines), and moving every function head again
        was most of a hit's cost."""
        out = self.outs.get(p)
        if out is None:
            d = p - self.base
            out = (shifted(self.items, d), [(a + d, c) for a, c in self.comments])
            if len(self.outs) >= MAX_OUTS:
                del self.outs[next(iter(self.outs))]      # the oldest offset
            self.outs[p] = out
        return out


# ---- splitting ----------------------------------------------------------------------------------

# Comments as the lexer reads them. Every pattern here matches one way only (no backtracking that
# grows with the text): a line comment runs to the end of its line, a block comment left open to the
# end of the text (the lexer then reports it: the ordinary parse), the scan's runs of ordinary
# characters are followed by something that always matches (a lone `"` or `/`, the end of the text).
_COMMENT = r"//[^\n]*(?![^\n])|/\*(?:[^*]|\*(?!/))*(?:\*/|\Z)"
# each match: the characters that matter to no one (in C, at once), then a brace or `;` (group 1), a
# comment, a string, a lone `"` or `/`, or the end of the text; inside braces `;` matters to no one
_TOP = re.compile(r'[^{};/"]*(?:([{};])|' + _COMMENT + r'|"(?:\\.|[^"\\\n])*"|["/]|\Z)').match
_INNER = re.compile(r'[^{}/"]*(?:([{}])|' + _COMMENT + r'|"(?:\\.|[^"\\\n])*"|["/]|\Z)').match
_NEXT_WORD = re.compile(r"(?:[ \t\r\n\f\v]+(?![ \t\r\n\f\v])|" + _COMMENT + r")*([A-Za-z_][A-Za-z0-9_]*)")
# A `}` at depth 0 ends a declaration (a function body) only where one can start next; after a
# struct body its declarators follow (`struct S {...} s;`, `} s : BUFFER;`, `};`). A user type name
# there is not looked at: that region just goes on to the next boundary.
_STARTS = frozenset(BUILTIN_TYPES | QUALIFIERS | {"struct", "typedef"})


def split(text: str) -> list[int] | None:
    """The end offset of each top-level region, the last one len(text); None where braces do not balance."""
    ends = []
    pos, n = 0, len(text)
    while pos < n:
        pos = next_end(text, pos, n)
        if pos < 0:
            return None
        ends.append(pos)
    return ends or [n]


def next_end(text: str, pos: int, n: int) -> int:
    """The end of the region that starts at `pos` (at brace depth 0): after its `;` or closing `}`, or n;
    -1 where a `}` closes more than was opened."""
    depth = 0
    word = _NEXT_WORD.match
    top, inner = _TOP, _INNER
    while pos < n:
        m = top(text, pos) if depth == 0 else inner(text, pos)
        pos = m.end()
        c = m.group(1)
        if c is None:                   # a comment, a string, a lone character, the end
            continue
        if c == ";":
            return pos
        if c == "{":
            depth += 1
        else:
            depth -= 1
            if depth == 0:
                w = word(text, pos)
                if w is not None and w.group(1) in _STARTS:
                    return pos
            elif depth < 0:
                return -1
    return n


def _ends_here(text: str, q: int, n: int, region: str) -> bool:
    """Whether a region spelt `region` that starts at a boundary of `text` ends at q, as next_end would
    find: next_end reads nothing beyond a region's last character but the word after a closing `}`."""
    if q == n:
        return True
    last = region[-1]
    if last == ";":
        return True
    if last == "}":
        w = _NEXT_WORD.match(text, q)
        return w is not None and w.group(1) in _STARTS
    return False                        # the old text's end


# ---- parsing --------------------------------------------------------------------------------------

_EOF = Token("$END", "", 0, None, None, None, None, 0)
_NAME_TYPES = ("IDENT", "TYPE_NAME")


class _Fallback(Exception):
    pass


def parse(text: str, sink) -> ast.Module | None:
    """parser.parse(text, sink), with the declarations seen before taken from the memo (read-only: see
    parse_shared)."""
    return parse_shared(text, sink)[0]


def parse_shared(text: str, sink) -> tuple[ast.Module | None, bool]:
    """(parse(text, sink), whether the tree shares nodes with other hand-outs): such a tree is to be
    read, never annotated (a translation checks a tree_copy.WorkingCopy of it, the last one too)."""
    from ..gcpause import gc_paused
    with gc_paused():
        try:
            module = _parse(text)
        except Exception:                # a syntax error, a tree too deep to copy, anything unusual
            module = None
        if module is None:
            stats["fallbacks"] += len(text) >= MIN_CHARS
            return parser.parse(text, sink), False     # looked up here: whoever wraps it sees the call
        return module, True


class _State:
    __slots__ = ("text", "items", "comments", "types", "shadowed")

    def __init__(self, text):
        self.text = text
        self.items: list = []
        self.comments: list = []
        self.types: set = set()          # the lexer's struct and typedef names so far
        self.shadowed: dict = {}         # and the names it reads as identifiers where they are declared


def _parse(text: str) -> ast.Module | None:
    if len(text) < MIN_CHARS:
        return None
    # (the words that make the parser rewrite tokens are looked for in the regions parsed here,
    # _store: a region reused was stored, so it has none of them, and is not searched again)
    st = _State(text)
    memo, trial = _MEMO, _TRIAL
    n = len(text)
    p = 0
    prev = None                          # the entry of the region before
    while p < n:
        # the region that followed the previous one last time, if the text goes on with it: no scan
        # for its end, no slice, and its hash is the key's own
        region = None if prev is None else prev.next
        if region is not None:
            q = p + len(region)
            if not (text.startswith(region, p) and _ends_here(text, q, n, region)):
                region = None
        if region is None:
            q = next_end(text, p, n)
            if q < 0:
                return None
            region = text[p:q]
        entries = memo.get(region)
        if entries is None:
            entries = trial.get(region)
        e = None
        if entries is not None:
            types = st.types
            for e in entries:
                if e.names & types == e.types:
                    _used(region)
                    items, comments = e.at(p)
                    st.items += items
                    st.comments += comments
                    types |= e.declared
                    stats["hits"] += 1
                    break
            else:
                e = _store(st, region, p)
        else:
            e = _store(st, region, p)
        if prev is not None:
            prev.next = region
        prev = e
        p = q
    return ast.Module(st.items, st.comments)


def _used(region: str) -> None:
    """A region reused: the most recently used of _MEMO (from _TRIAL the first time)."""
    entries = _MEMO.pop(region, None)
    if entries is None:
        entries = _TRIAL.pop(region)
        n = sum(e.ntokens for e in entries)
        _held[1] -= n
        _held[0] += n
    _MEMO[region] = entries


def _lex(st: _State, start: int, stop: int, comments: list):
    """The tokens of st.text[start:stop], at their offsets in st.text."""
    # shared punctuation (no positions): an error is reported by the ordinary parse, from real tokens
    return tokenize(st.text, type_names=st.types, comments=comments, texture_words=EFFECT_TEXTURE_TYPES,
                    shared_punctuation=True, shadowed=st.shadowed, start=start, stop=stop)


def _check_shadows(st: _State) -> None:
    """A struct or typedef name declared at the top level as a variable or prototype parameter (`S S;`)
    lexes as an identifier from then on (the lexer's `shadowed`): a state no stored region records."""
    if st.shadowed:
        raise _Fallback()


def _store(st: _State, region: str, p: int) -> Entry | None:
    """Lex and parse one region alone (where it lies: the declarations handed out are the ones kept), keep it
    (its Entry; None where it is too big to keep)."""
    for w in _REWRITE_WORDS:
        if w in region:
            raise _Fallback()            # CgFX state, `unsigned`, `precise`, `interface`: parser.parse's passes
    before = frozenset(st.types)
    comments: list = []
    tokens = list(_lex(st, p, p + len(region), comments))
    items = get_parser().parse(tokens, _EOF).items
    _check_shadows(st)
    st.items += items
    st.comments += comments
    n = len(tokens)
    if n > MAX_TOKENS // 4:
        return None
    names = frozenset([str(t) for t in tokens if t.type in _NAME_TYPES])
    e = Entry(items, comments, names, names & before, frozenset(st.types - before), n, p)
    tier = 0                               # a region reused before, stored again in another lexer state
    entries = _MEMO.pop(region, None)
    if entries is None:
        tier = 1
        entries = _TRIAL.pop(region, None) or []
    if len(entries) >= MAX_STATES:
        _held[tier] -= entries.pop(0).ntokens
    _make_room(n, tier)
    entries.append(e)
    (_TRIAL if tier else _MEMO)[region] = entries
    _held[tier] += n
    stats["stored"] += 1
    return e


def _make_room(n: int, tier: int) -> None:
    """Let go of the oldest regions not reused yet, then of the least recently used, till n more tokens fit."""
    if tier:
        while _TRIAL and _held[1] + n > MAX_TOKENS // 2:
            _held[1] -= sum(x.ntokens for x in _TRIAL.pop(next(iter(_TRIAL))))
    while _held[0] + _held[1] + n > MAX_TOKENS:
        if _TRIAL:
            _held[1] -= sum(x.ntokens for x in _TRIAL.pop(next(iter(_TRIAL))))
        elif _MEMO:
            _held[0] -= sum(x.ntokens for x in _MEMO.pop(next(iter(_MEMO))))
        else:
            break


# ---- copies with spans moved ----------------------------------------------------------------------

_SPANS = frozenset(("span", "name_span", "op_span"))
_new = object.__new__
_set_start = Span.start.__set__
_set_end = Span.end.__set__


def _sh(s, d):
    sp = _new(Span)
    _set_start(sp, s.start + d)
    _set_end(sp, s.end + d)
    return sp


def _source(cls) -> str:
    """`def shift_X(n, memo, d): return X(...)`: tree_copy's copier of X, with every span (and a struct's
    `end`) moved by d, a function's body left as it is stored with the move to make (ast.Shifted)."""
    defaults = cls.__record_defaults__
    args = []
    for i, n, k in _copied_fields(cls):
        v = f"n.{n}"
        if k == "sema":
            args.append(repr(defaults[n]))
        elif k == "atom":
            if n in _SPANS:
                # _sh(v, d) written out: no call frame a span (a libretro header has ~24k of them)
                args.append(f"(None if (v{i} := {v}) is None else "
                            f"(_ss(s{i} := _new(Span), v{i}.start + d), _se(s{i}, v{i}.end + d), s{i})[2])")
            elif n == "end":
                args.append(f"{v} + d")
            else:
                args.append(v)
        elif k == "atoms":
            args.append(f"_list_memo({v}, memo)" if n in _SHARED_LISTS else f"list({v})")
        elif k == "nodes":
            one = "_memo(x, memo, d)" if n in _SHARED_LISTS else "S[x.__class__](x, memo, d)"
            args.append(f"[None if x is None else {one} for x in {v}]")
        elif k == "lazy":                       # a function's body: moved when it is checked (ast.Shifted)
            args.append(f"(None if (v{i} := {v}) is None else _Shifted(v{i}, d))")
        else:
            args.append(f"(None if (v{i} := {v}) is None else S[v{i}.__class__](v{i}, memo, d))")
    body = f"    return {cls.__name__}({', '.join(args)})"
    if issubclass(cls, _SHARED_CLASSES):
        body = (f"    c = memo.get(id(n))\n    if c is None:\n        c = memo[id(n)] = {cls.__name__}("
                f"{', '.join(args)})\n    return c")
    return f"def shift_{cls.__name__}(n, memo, d):\n{body}\n"


def _memo(x, memo, d):
    c = memo.get(id(x))
    if c is None:
        c = memo[id(x)] = S[x.__class__](x, memo, d)
    return c


assert "end" in fields(ast.StructDef)       # the one offset outside a Span
S: dict = {}
S.update(generate("shift", _source, {"S": S, "_memo": _memo, "_list_memo": _list_memo, "_new": _new,
                                     "_ss": _set_start, "_se": _set_end, "Span": Span, "_Shifted": ast.Shifted},
                  "<cg2glsl.syntax.decl_memo>"))
_shift_block = S[ast.Block]
ast.Shifted.copy = lambda self, memo: _shift_block(self.block, memo, self.shift)


def shifted(items: list, d: int) -> list:
    """Fresh copies of top-level declarations, every offset moved by d (their shared nodes shared alike);
    a function's body is the stored one until it is checked (ast.Shifted)."""
    memo: dict = {}
    return [S[x.__class__](x, memo, d) for x in items]
