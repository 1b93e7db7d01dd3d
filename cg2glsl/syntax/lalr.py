"""A small LALR(1) driver for the tables lark builds from cg.lark (syntax/gen_tables.py).

Why not lark at run time: importing lark and loading its cached tables cost
~35 ms of every cold start; this driver and the generated syntax/cg_tables.py
load in a few. It calls the transformer's methods exactly as lark's
`Lark(transformer=...)` would (children filtered and inlined per rule, `?rule`
with one child passed through, a `Tree` for rules without a method), so
syntax/parser.py's builder works unchanged with either.

Tables are used only if they were built from the current cg.lark (the text is
stored in them); otherwise they are rebuilt with lark and cached, so a grammar
edit can never run against stale tables.
"""
from __future__ import annotations

import os

_new = object.__new__

GRAMMAR = os.path.join(os.path.dirname(__file__), "cg.lark")     # os.path: pathlib costs ~3 ms to import


class Tree:
    """What a rule without a builder method yields (lark's `Tree`: `data`, `children`)."""
    __slots__ = ("data", "children")

    def __init__(self, data, children):
        self.data = data
        self.children = children

    def __repr__(self):
        return f"Tree({self.data!r}, {self.children!r})"


class ParseError(Exception):
    """The token at `index` (len(tokens) at the end of input) does not fit; `expected`: terminal names."""

    def __init__(self, index: int, token, expected: set[str]):
        super().__init__(f"unexpected {token!r}")
        self.index = index
        self.token = token
        self.expected = expected


class Parser:
    def __init__(self, tables: dict, transformer):
        self.states = tables["states"]
        self.start = tables["start"]
        self.end = tables["end"]
        # a goto marked ~k (gen_tables.mark_unit_runs): FOLDS[k] = (state below, symbol, target);
        # runs[k]: lookahead -> the state where the unit rules after it end, filled as met
        self.folds = tables.get("folds", ())
        self.runs: list[dict] = [{} for _ in self.folds]
        # A `?rule` reduced from one kept child passes that child through unchanged (most of
        # the precedence cascade: unary -> multiplicative -> ... -> expr): no call, callback None.
        # A run of them after a marked goto is taken in one step (runs); elsewhere (after a
        # shift: never in cg.lark) through `chains`.
        self.rules = [(origin, size, None if expand1 and size == 1 and include in (None, ((0, False),))
                       else _callback(transformer, name, expand1, include))
                      for origin, size, name, expand1, include in tables["rules"]]
        # A run the tables did not fold (one after a shift; none in cg.lark): (state below, top
        # state, lookahead) -> top state where it ends, remembered as met
        self.chains: dict[tuple, int] = {}

    def parse(self, tokens, eof):
        """Feed `tokens` (any iterable) then `eof` (the `$END` token); the start rule's value, or ParseError."""
        states = self.states
        rules = self.rules
        chains = self.chains
        runs = self.runs
        state = self.start
        stack = [state]            # states; values[i] is the value that led into stack[i + 1]
        values = []
        actions = states[state]
        index = -1
        for index, tok in enumerate(tokens):
            ttype = tok.type
            while True:
                try:
                    action = actions[ttype]       # a subscript, not .get(): the loop's hottest line
                except KeyError:
                    raise ParseError(index, tok, _expected(actions)) from None
                if action >= 0:
                    stack.append(action)
                    values.append(tok)
                    actions = states[action]
                    break
                origin, size, callback = rules[~action]
                if size == 1 and callback is not None:   # the commonest reduction: the top replaced
                    values[-1] = callback([values[-1]])
                    state = states[stack[-2]][origin]
                    if state < 0:                         # unit rules may follow: where they end
                        state = runs[~state].get(ttype) or self._run(~state, ttype)
                    stack[-1] = state
                elif callback is not None:
                    if size:
                        children = values[-size:]
                        del stack[-size:]
                        del values[-size:]
                    else:
                        children = []
                    values.append(callback(children))
                    state = states[stack[-1]][origin]
                    if state < 0:
                        state = runs[~state].get(ttype) or self._run(~state, ttype)
                    stack.append(state)
                else:                             # an unfolded run of unit passthroughs
                    key = (stack[-2], stack[-1], ttype)
                    state = chains.get(key)
                    if state is None:
                        state = chains[key] = self._chain(stack[-2], origin, ttype)
                    stack[-1] = state
                actions = states[state]
        end = self.end
        while True:                   # at the end, one step at a time (the goto to `end` accepts)
            action = actions.get("$END")
            if action is None or action >= 0:     # lark never shifts $END
                raise ParseError(index + 1, eof, _expected(actions))
            origin, size, callback = rules[~action]
            if callback is None:
                state = self._target(states[stack[-2]][origin])
                stack[-1] = state
            else:
                if size:
                    children = values[-size:]
                    del stack[-size:]
                    del values[-size:]
                else:
                    children = []
                values.append(callback(children))
                state = self._target(states[stack[-1]][origin])
                stack.append(state)
            if state == end:
                return values[-1]
            actions = states[state]

    def _target(self, goto: int) -> int:
        """A goto's target state, marked (~k) or not."""
        return self.folds[~goto][2] if goto < 0 else goto

    def _run(self, k: int, ttype: str) -> int:
        """Where the unit rules after marked goto k end on lookahead `ttype` (the target if none
        follows), remembered in runs[k]."""
        below, origin, _target = self.folds[k]
        state = self.runs[k][ttype] = self._chain(below, origin, ttype)
        return state

    def _chain(self, below, origin, ttype):
        """The top state after a run of unit passthroughs that starts by reducing to `origin` over `below`.

        Each step only replaces the top state (goto from `below`), so where the run ends depends on
        `below`, the state it starts in and the lookahead alone: parse() keeps it in `chains`."""
        states = self.states
        rules = self.rules
        while True:
            state = self._target(states[below][origin])
            action = states[state].get(ttype)
            if action is None or action >= 0:
                return state
            origin, _size, callback = rules[~action]
            if callback is not None:
                return state


def _expected(actions) -> set[str]:
    return {s for s in actions if s.isupper()}


def _callback(transformer, name, expand1, include):
    """lark's wrapper chain for one rule: ChildFilter(ExpandSingleChild(method)).

    The commonest filters (one to three children kept, a left-recursive list extended by one)
    get closures of their own: one call a reduction instead of a filter loop and a method call."""
    method = getattr(transformer, name, None)
    tree = method is None                    # lark makes a Tree (the rule's a `__x_star` list, inlined)
    if tree:
        def method(children, _name=name):    # Tree(name, children), without the class call
            t = _new(Tree)
            t.data = _name
            t.children = children
            return t
    if expand1:
        inner = method

        def method(children, _inner=inner):
            return children[0] if len(children) == 1 else _inner(children)
    if include is None:
        return method
    picks = [i for i, _ in include]
    if not any(x for _, x in include):
        if len(picks) == 1:
            i, = picks
            return lambda c, _m=method: _m([c[i]])
        if len(picks) == 2:
            i, j = picks
            return lambda c, _m=method: _m([c[i], c[j]])
        if len(picks) == 3:
            i, j, k = picks
            return lambda c, _m=method: _m([c[i], c[j], c[k]])
        return lambda c, _m=method: _m([c[i] for i in picks])
    if include == ((0, True),):
        return lambda c, _m=method: _m(c[0].children)
    if include in (((0, True), (1, False)), ((0, True), (2, False))):
        i = include[1][0]
        if tree and not expand1:
            def grown(c, _m=method):
                t = c[0]
                if t.__class__ is Tree and t.data == name:   # a list rule's tree, one longer: the tree
                    t.children.append(c[i])                   # itself grows (no one else holds it)
                    return t
                out = t.children
                out.append(c[i])
                return _m(out)
            return grown

        def extended(c, _m=method):
            out = c[0].children      # lark reuses the inlined rule's list (left recursion stays linear)
            out.append(c[i])
            return _m(out)
        return extended
    if include == ((0, False), (1, True)):
        return lambda c, _m=method: _m([c[0], *c[1].children])

    def filtered(children, _m=method):
        out = []
        for i, expand in include:
            if expand:
                if out:
                    out += children[i].children
                else:      # lark reuses the inlined rule's list (left recursion stays linear)
                    out = children[i].children
            else:
                out.append(children[i])
        return _m(out)
    return filtered


# ---- the tables -------------------------------------------------------------

def load_tables() -> dict:
    """The generated tables if they match cg.lark, else tables rebuilt from it (and cached)."""
    with open(GRAMMAR, encoding="utf-8") as fh:
        grammar = fh.read()
    try:
        from . import cg_tables as t
        if t.GRAMMAR == grammar:
            return {"start": t.START, "end": t.END, "rules": t.RULES, "states": t.STATES, "folds": t.FOLDS}
    except ImportError:          # pragma: no cover - only while the file is being regenerated
        pass
    return _rebuilt(grammar)


def _rebuilt(grammar: str) -> dict:
    """cg.lark changed since cg_tables.py was generated: build with lark, keep a cached copy."""
    import marshal
    import zlib
    path = _cache_dir() / f"cg-tables-{zlib.crc32(grammar.encode()):08x}-{len(grammar)}.marshal"
    try:
        t = marshal.loads(path.read_bytes())
        if t.get("grammar") == grammar:
            return t
    except (OSError, ValueError, EOFError, TypeError, AttributeError):
        pass
    from .gen_tables import build
    t = build(grammar)
    try:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_bytes(marshal.dumps(t))
        os.replace(tmp, path)
    except OSError:
        pass
    return t


def _cache_dir():
    """A pathlib.Path (imported here: only a rebuild needs it)."""
    import tempfile
    from pathlib import Path
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(base) / "cg2glsl"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if os.access(folder, os.W_OK):
            return folder
    except OSError:
        pass
    return Path(tempfile.gettempdir())
