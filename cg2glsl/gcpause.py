"""`with gc_paused():` the cyclic garbage collector off for a stage whose objects all live to its end.

Preprocessing, a parse, a translation, a `check` of one file: each allocates hundreds of thousands of
small objects that stay alive until it is done, which the collector would only walk again and again
(compiler._GC_NOTE). The collector is restored as it was found, so nested pauses and a caller that
had it off keep their state. A class, not contextlib (~0.5 ms of a cold start to import).
"""
from __future__ import annotations

import gc


class gc_paused:
    __slots__ = ("_was_on",)

    def __enter__(self):
        self._was_on = gc.isenabled()
        gc.disable()
        return self

    def __exit__(self, *exc):
        if self._was_on:
            gc.enable()
        return False
