"""The writer's comment scan (glsl/printer.py, Printer.comments_before) skips what it has written already
and remembers where it has nothing left to write: the GLSL must be what the plain scan gives, which walks
every comment from the item's start each time. Checked against that plain scan, kept here, on every test
input and a sample of the libretro corpus (big headers, comments in dropped functions)."""
from __future__ import annotations

from bisect import bisect_left, bisect_right
from pathlib import Path

import pytest

from cg2glsl.check.discover import entry_points
from cg2glsl.compiler import Source
from cg2glsl.diagnostics import Sink
from cg2glsl.glsl import printer
from cg2glsl.preprocess import read_text

HERE = Path(__file__).resolve().parents[1]
LIBRETRO = HERE.parent.parent / "shared" / "corpora" / "libretro-dev"
TARGETS = ["330", "100es", "110"]


def plain_comments_before(self, offset: int, lo: int = -1):
    first = self._first_undone()
    if first == self.n_comments or self.comment_pos[first] > offset:
        return
    k = bisect_left(self.item_ends, offset)
    if k:
        if self.opening_end >= 0:
            opening, self.opening_end = self.opening_end, -1
            self.comments_before(opening, lo)
        lo = max(lo, self.item_ends[k - 1])
    first = self._first_undone()
    if first == self.n_comments or self.comment_pos[first] > offset:
        return
    own_line = self.line_start(offset)
    comments = self.comments
    for i in range(max(first, bisect_right(self.comment_pos, lo)), len(comments)):
        c = comments[i]
        pos, text = c[0], c[1]
        if pos > offset:
            break
        if pos == own_line and len(c) > 2 and c[2] and "\n" not in text:
            continue
        if pos > lo and not self.comment_done[i]:
            self.comment_done[i] = True
            for line in printer.comment_lines(text, self.target.has("utf8_comments")):
                self.emit(line)


def _inputs():
    files = sorted((HERE / "in").glob("*.cg"))
    if LIBRETRO.is_dir():
        files += sorted(LIBRETRO.rglob("*.cg"))[::25]
    return files


def _glsl(path):
    text = read_text(path.read_bytes())
    src = Source(text, str(path))
    module = src.parse(Sink())
    entries = (entry_points(module) if module is not None else []) or [("main", None)]
    return [r.glsl for entry, stage in entries for r in src.translate_targets(entry, TARGETS, stage=stage)]


@pytest.mark.parametrize("path", _inputs(), ids=lambda p: p.name)
def test_the_comment_scan_writes_what_the_plain_scan_writes(path, monkeypatch):
    got = _glsl(path)
    monkeypatch.setattr(printer.Printer, "comments_before", plain_comments_before)
    assert got == _glsl(path)
