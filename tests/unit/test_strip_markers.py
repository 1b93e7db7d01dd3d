"""preprocess._strip_markers: pcpp's output without its #line markers and #pragma lines, and where each
line kept came from, line for line as the text's "\\n"-separated lines are (its last one too, empty or
not), whatever the markers and pragmas are next to (the text's first or last line, one another)."""
from __future__ import annotations

import pytest

from cg2glsl.preprocess import _strip_markers

EVENTS = [("/r/a.h", (("m.cg", 3),)), ("/r/b.h", (("m.cg", 3), ("a.h", 2)))]
M = "m.cg"


def _strip(text):
    return _strip_markers(text, M, lambda f: f.split("/")[-1] if f else M, EVENTS, lambda f: "/r/" + f.split("/")[-1])


@pytest.mark.parametrize("text, want", [
    ("a\n#line 5\nb\n", ("a\nb\n", [(M, 1), (M, 5), (M, 6)], [(), (), ()], [])),
    ("a\n#pragma x", ("a\n", [(M, 1), (M, 2)], [(), ()], [(M, 2, "x")])),       # the last line a #pragma
    ("a\n#line 5", ("a", [(M, 1)], [()], [])),                                     # ... a marker
    ("#line 5", ("", [], [], [])),
    ("", ("", [(M, 1)], [()], [])),
    # lines that begin with '#' but are neither: kept as any other line
    ("x\n  #  define Y\n#\n#linex 3\n", ("x\n  #  define Y\n#\n#linex 3\n", [(M, k) for k in range(1, 6)],
                                         [()] * 5, [])),
    # a marker after blanks str.lstrip() drops (a no-break space); a file entered and left
    ('\xa0#line 3 "b.h"\nq\n#line 7 "m.cg"\nr\n',
     ("q\nr\n", [("b.h", 3), (M, 7), (M, 8)], [((M, 3), ("a.h", 2)), (), ()], [])),
    ("a\n\n#pragma once\n\x0c#pragma  p q \nb",
     ("a\n\n\n\nb", [(M, k) for k in range(1, 6)], [()] * 5, [(M, 3, "once"), (M, 4, "p q")])),
])
def test_strip_markers(text, want):
    assert _strip(text) == want
