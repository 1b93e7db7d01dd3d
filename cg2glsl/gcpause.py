"""`with gc_paused():` the cyclic garbage collector off for a stage whose objects all live to its end.

Preprocessing, a parse, a translation, a `check` of one file: each allocates hundreds of thousands of
small objects that stay alive until it is done, which the collector would only walk again and again
(compiler._GC_NOTE). The collector is restored as it was found, so nested pauses and a caller that
had it off keep their state. A class, not contextlib (~0.5 ms of a cold start to import).
"""
from __future__ import annotations

import gc

# The young generation's threshold in a process that translates many files (compiler.for_files).
# A young collection is due when the tracked objects allocated since the last one, less those freed,
# pass the threshold; between the paused stages that count is what a stage left alive (the include
# cache's and the declaration memo's new entries, the Source's trees, the results), so CPython's
# default (700) walks nearly every stage's survivors at once, then again as they age: ~300 young and
# ~30 older collections, ~0.2 s of a 710-program batch. Nearly none of it is garbage (the whole
# corpus leaves ~29,000 objects in cycles, most of them pcpp's slow path's classes), so a high
# threshold loses little memory (at most this many tracked objects wait for a collection; peak
# RSS +1 MB over the corpus) while short-lived trees are freed by reference counting before any
# collection sees them. docs/performance.md, session 6.
MANY_FILES_YOUNG = 30_000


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


def many_files() -> None:
    """A process about to translate many files: young collections much rarer (MANY_FILES_YOUNG)."""
    young, *older = gc.get_threshold()
    if young < MANY_FILES_YOUNG:
        gc.set_threshold(MANY_FILES_YOUNG, *older)
