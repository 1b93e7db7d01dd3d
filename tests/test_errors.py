"""Diagnostics as users see them: tests/errors/<name>.cg -> <name>.stderr (whole text, caret included).

Each .cg starts with a comment line `// entry: NAME [stage]` when the entry is not
`main`. `pytest --update-snapshots` rewrites the .stderr files.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render

HERE = Path(__file__).parent
ERRORS = HERE / "errors"


@pytest.mark.parametrize("cg", sorted(ERRORS.glob("*.cg")), ids=lambda p: p.stem)
def test_error(cg, update_snapshots):
    text = cg.read_text()
    entry, stage = "main", None
    first = text.split("\n", 1)[0]
    if first.startswith("// entry:"):
        parts = first.split(":", 1)[1].split()
        entry = parts[0]
        stage = parts[1] if len(parts) > 1 else None
    rel = f"errors/{cg.name}"
    r = Source(text, rel).translate(entry, stage=stage, target="330")
    assert not r.ok, f"{cg.name} translated without error"
    got = "\n".join(render(d, r.line_map) for d in r.diagnostics) + "\n"
    expected = cg.with_suffix(".stderr")
    if update_snapshots or not expected.exists():
        expected.write_text(got)
    assert got == expected.read_text()
    assert "Traceback" not in got and "internal" not in got
