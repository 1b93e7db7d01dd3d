"""Memoised #include processing: a header seen before in the same state is replayed, not re-preprocessed.

pcpp spends nearly all of its time on headers (libretro's shaders pull in
the same few hundred lines each), so `check` over a shader library and the
fuzzer gain most from not lexing and expanding them again. A header's
processing is a pure function of its text, the include depth and search
folder, the name it is shown by, the macros and `#pragma once` entries it
looks up before it sets them itself (each one's definition, or its absence), and
the files its own #includes open. The key holds the first few; the names it
looked up are compared on every hit, and so are the files it opened (their
stat: size, mtime, inode). Every header is a key of its own, at any depth (the
main file's, and the ones those include), so a file seen once still reuses the
deep headers it shares with files before it. A hit replays what the header did:
the text pcpp's write() made of its tokens, written at once (pcpp_fast.Capture
says when that text is the same wherever the header comes; elsewhere it is
processed afresh), the macros it defined or removed, the `#pragma once` entries
it added, the files it opened (for the line map and the "In file included from"
chains), and its share of the macro-expansion budget. Recording keeps the text
write() produced anyway, and logs the macro look-ups.

Only clean runs are stored: no diagnostic, no include that failed, no
__COUNTER__, __DATE__ or __TIME__ in the text, not cut short. Anything else
is processed afresh every time.

It is off unless a process turns it on (`enable()`, or `CG2GLSL_INCLUDE_CACHE=1`);
the commands that handle many files in one process do (check, translate of several
files, benchmarks.batch, the fuzzer). Measured over libretro-dev's 356 files, each
once in one process (`Source(text, path)`, CPU time, three interleaved runs each,
medians): 16.4 s without the cache, 3.5 s with it, the same results. A single file
with nothing to reuse pays ~9 % more for the recording (the 45-file sample with the
cache cleared before each file: 1.96 s off, 2.17 s on), so a one-file run leaves it
off. `CG2GLSL_NO_INCLUDE_CACHE=1` turns it off whatever a process asked (tests
compare both ways).
"""
from __future__ import annotations

import os
import sys
from .records import dataclass, field

MAX_KEYS = 256
MAX_PER_KEY = 8                  # states a header is kept for (different macros looked up)
MAX_CHARS = 16_000_000          # characters held in all (text, and the files its #includes opened)
_CACHE: dict = {}
_held = [0]
_VOLATILE = ("__COUNTER__", "__DATE__", "__TIME__")


_on = [os.environ.get("CG2GLSL_INCLUDE_CACHE") == "1"]


def enable(on: bool = True) -> None:
    """Turn the cache on for this process (for work that preprocesses the same files many times)."""
    _on[0] = on


def enabled() -> bool:
    return _on[0] and not os.environ.get("CG2GLSL_NO_INCLUDE_CACHE")


def clear() -> None:
    _CACHE.clear()
    _held[0] = 0
    lexed = sys.modules.get(__package__ + ".lex_store")   # headers' tokens, kept while this cache is on
    if lexed is not None:
        lexed.LEXED.clear()


def pack(tok) -> tuple:
    """A token's attributes, (names, values), for keeping it apart from pcpp (a header's last directive):
    its lexer is left out (nothing reads it once lexed) and its macro-expansion history kept as a tuple."""
    names = tuple(n for n in tok.__dict__ if n != "lexer")
    return names, tuple(tuple(v) if type(v) is list else v for n, v in tok.__dict__.items() if n != "lexer")


def unpack(proto, packed):
    t = object.__new__(proto)
    t.__dict__.update(zip(*packed))
    return t


def _macro_sig(m):
    if m is None:
        return None
    sig = getattr(m, "_cg2glsl_sig", None)
    if sig is None:
        sig = (tuple((t.type, t.value, t.lineno, t.source) for t in m.value), tuple(m.arglist or ()),
               bool(m.variadic))
        m._cg2glsl_sig = sig          # pcpp never changes a macro once defined
    return sig


def key(cpp, text: str, source, abssource, shown: str, config) -> tuple:
    # only the first search folder reaches the header's own quoted #includes (preprocess.include)
    return (text, source, abssource, shown, config, cpp.include_depth, tuple(cpp.temp_path[:1]), tuple(cpp.path))


class ReadLog(dict):
    """The macro table (or #pragma once set) while headers are recorded: every name looked up is noted."""
    __slots__ = ("recs", "kind")

    def __contains__(self, name):
        for r in self.recs:
            r.read(self.kind, name, self)
        return dict.__contains__(self, name)

    def __getitem__(self, name):
        for r in self.recs:
            r.read(self.kind, name, self)
        return dict.__getitem__(self, name)

    def get(self, name, default=None):
        for r in self.recs:
            r.read(self.kind, name, self)
        return dict.get(self, name, default)

    def __setitem__(self, name, value):
        for r in self.recs:
            r.wrote(self.kind, name)
        dict.__setitem__(self, name, value)

    def __delitem__(self, name):
        for r in self.recs:
            r.wrote(self.kind, name)
        dict.__delitem__(self, name)

    def pop(self, name, *default):
        for r in self.recs:
            r.wrote(self.kind, name)
        return dict.pop(self, name, *default)


def logged(table: dict, recs: list, kind: str) -> ReadLog:
    d = ReadLog(table)
    d.recs, d.kind = recs, kind
    return d


def _stat(path: str):
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_size, st.st_mtime_ns, st.st_ino)


@dataclass
class Opened:
    """A file the header's own #includes opened (or tried to: data None), as on_file_open saw it."""
    includepath: str
    stat: tuple | None
    data: str | None = None
    real: str = ""
    display: str | None = None
    chain: tuple = ()                 # the include chain below the header's own


@dataclass
class Entry:
    macro_deps: dict                   # name -> _macro_sig when first looked up (None: not defined)
    once_deps: dict                    # path -> (listed, guard) when first looked up
    capture: object                    # pcpp_fast.Capture: the text write() made of its tokens
    defined: dict                      # macro name -> Macro the header left (defined or redefined)
    removed: list
    once: dict                         # #pragma once entries added
    opened: list                       # Opened, in order
    expanded: int                      # tokens it pushed through macro expansion
    lastdirective: tuple | None


@dataclass
class Recorder:
    chain_len: int
    clean: bool = True
    opened: list = field(default_factory=list)
    macro_deps: dict = field(default_factory=dict)
    once_deps: dict = field(default_factory=dict)
    written: set = field(default_factory=set)      # (kind, name): what it reads from then on is its own

    def wrote(self, kind: str, name) -> None:
        self.written.add((kind, name))

    def read(self, kind: str, name, table: dict) -> None:
        if (kind, name) in self.written:
            return
        if kind == "macros":
            # __FILE__ is the header's own from its first line on (pcpp's include timing reads the old one)
            if name not in self.macro_deps and name != "__FILE__":
                self.macro_deps[name] = _macro_sig(dict.get(table, name))
        elif name not in self.once_deps:
            self.once_deps[name] = (dict.__contains__(table, name), dict.get(table, name))

    def took(self, e: Entry) -> None:
        """A header it includes was replayed: what that one looked up first (and this one has not set
        itself) this one depends on too, and what that one set is this one's own from then on."""
        written = self.written
        for n, sig in e.macro_deps.items():
            if ("macros", n) not in written:
                self.macro_deps.setdefault(n, sig)
        for n, dep in e.once_deps.items():
            if ("once", n) not in written:
                self.once_deps.setdefault(n, dep)
        written.update(("macros", n) for n in e.defined)
        written.update(("macros", n) for n in e.removed)
        written.update(("once", n) for n in e.once)


def _matches(e: Entry, macros: dict, once: dict) -> bool:
    mget, oget = dict.get, dict.get
    for name, sig in e.macro_deps.items():
        if _macro_sig(mget(macros, name)) != sig:
            return False
    for name, (listed, guard) in e.once_deps.items():
        if dict.__contains__(once, name) != listed or oget(once, name) != guard:
            return False
    return True


def lookup(k, macros: dict, once: dict):
    entries = _CACHE.get(k)
    if not entries:
        return None
    for e in entries:
        if _matches(e, macros, once):
            if any(_stat(o.includepath) != o.stat for o in e.opened):
                entries.remove(e)      # a file it opened has changed (or appeared, or gone)
                _held[0] -= _size(e)
                return None
            return e
    return None


def _size(e: Entry) -> int:
    """Characters it holds: its text and the files its #includes opened."""
    return len(e.capture.text) + sum(len(o.data) for o in e.opened if o.data is not None)


def store(k, e: Entry) -> None:
    if _size(e) > MAX_CHARS // 4:
        return
    while _CACHE and (len(_CACHE) >= MAX_KEYS or _held[0] + _size(e) > MAX_CHARS):
        _held[0] -= sum(_size(x) for x in _CACHE.pop(next(iter(_CACHE))))     # the oldest header goes
    entries = _CACHE.setdefault(k, [])
    if len(entries) >= MAX_PER_KEY:
        _held[0] -= _size(entries.pop(0))
    entries.append(e)
    _held[0] += _size(e)


def volatile(text: str) -> bool:
    return any(v in text for v in _VOLATILE)

