"""Headers' lines of tokens kept to be made again without lexing (pcpp_fast.Fast.group_lines uses it
while the include cache is on): a header entered again in another macro state misses the include
cache and is preprocessed afresh, but its text lexes as before."""
from __future__ import annotations

from pcpp.parser import LexToken

from .pcpp_text import TEXT, newline

_new = object.__new__


def copies(kept):
    """The lines of tokens of a header lexed before: tokens like the ones lexing made, new ones each
    time (pcpp changes tokens in place: comments into blanks, __LINE__ into its number, expanded_from),
    without the `lexer` lexing gives most (nothing after lexing reads it; include_cache.pack drops it too)."""
    for source, line in kept:
        if line[0][3] == TEXT:                 # a plain line and its newline
            (value, lineno, lexpos, typ), (nv, nlineno, nlexpos, ntyp) = line
            t = _new(LexToken)
            t.__dict__ = {"value": value, "lineno": lineno, "lexpos": lexpos, "type": typ, "source": source}
            yield [t, newline(value, {"value": nv, "lineno": nlineno, "lexpos": nlexpos, "type": ntyp,
                                      "source": source})]
            continue
        out = []
        for value, lineno, lexpos, typ in line:
            t = _new(LexToken)
            t.__dict__ = {"value": value, "lineno": lineno, "lexpos": lexpos, "type": typ, "source": source}
            out.append(t)
        yield out


def keeping(lines, store, key):
    """Lexing's lines passed on, their tokens' attributes kept as they were made, stored once all are
    (tuples of strings and numbers: 88 bytes a token, and the collector soon stops visiting them)."""
    kept = []
    for line in lines:
        kept.append((line[0].source, tuple([(t.value, t.lineno, t.lexpos, t.type) for t in line])))
        yield line
    store.put(key, tuple(kept))


class LexStore:
    """Headers' lines of tokens by (text, file), for texts lexed a second time (the first time only
    its hash is noted: a header lexed once costs nothing more), the most recently used last, up to
    MAX_TOKENS in all. Lexing a header costs ~3x making its tokens again from what is kept."""
    MAX_TOKENS = 250_000
    MAX_SEEN = 4096

    def __init__(self):
        self.lines: dict = {}
        self.sizes: dict = {}
        self.seen: set = set()
        self.held = 0

    def get(self, key):
        got = self.lines.pop(key, None)
        if got is not None:
            self.lines[key] = got
        return got

    def again(self, key) -> bool:
        """Whether `key` was asked for before (then it is worth keeping what its lexing makes)."""
        h = hash(key)
        if h in self.seen:
            return True
        if len(self.seen) >= self.MAX_SEEN:
            self.seen.clear()
        self.seen.add(h)
        return False

    def put(self, key, kept):
        n = sum(len(line) for _source, line in kept)
        if n > self.MAX_TOKENS or key in self.lines:
            return
        while self.lines and self.held + n > self.MAX_TOKENS:
            old = next(iter(self.lines))
            del self.lines[old]
            self.held -= self.sizes.pop(old)
        self.lines[key] = kept
        self.sizes[key] = n
        self.held += n

    def clear(self):
        self.lines.clear()
        self.sizes.clear()
        self.seen.clear()
        self.held = 0


LEXED = LexStore()
