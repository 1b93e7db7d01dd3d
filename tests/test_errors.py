"""Diagnostics as users see them: tests/errors/<name>.cg -> <name>.stderr (whole text, caret included).

Each .cg may start with header comment lines (first and second line):
    // entry: NAME [stage]     when the entry is not `main`
    // target: TARGET          when the target is not 330 (110, 120, 330, 450, 300es)
`pytest --update-snapshots` rewrites the .stderr files.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render

HERE = Path(__file__).parent
ERRORS = HERE / "errors"


@pytest.mark.parametrize("cg", sorted(ERRORS.glob("*.cg")), ids=lambda p: p.stem)
def test_error(cg, update_snapshots, monkeypatch):
    monkeypatch.chdir(HERE)         # the path shown is errors/NAME.cg, and its includes resolve from there
    data = cg.read_bytes()
    try:  # as the CLI reads files
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")
    entry, stage, target = "main", None, "330"
    for line in text.split("\n")[:2]:
        if line.startswith("// entry:"):
            parts = line.split(":", 1)[1].split()
            entry = parts[0]
            stage = parts[1] if len(parts) > 1 else None
        elif line.startswith("// target:"):
            target = line.split(":", 1)[1].strip()
    rel = f"errors/{cg.name}"
    r = Source(text, rel).translate(entry, stage=stage, target=target)
    assert not r.ok, f"{cg.name} translated without error"
    got = "\n".join(render(d, r.line_map, default_file=rel) for d in r.diagnostics) + "\n"
    expected = cg.with_suffix(".stderr")
    if update_snapshots or not expected.exists():
        expected.write_text(got)
    assert got == expected.read_text()
    assert "Traceback" not in got and "internal" not in got
