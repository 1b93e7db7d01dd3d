"""Snapshot tests: tests/in/<name>.cg -> tests/out/<target>/<name>.<entry>.<vert|frag>.

Each input may have a <name>.toml beside it:
    entries = [["main", "fragment"], ["vmain", "vertex"]]   # default: [["main", <inferred>]]
    targets = ["110", "330", "300es"]                        # default: all six
    defines = {NAME = "1"}
    unsupported = {100es = "sampler3D"}   # targets that must refuse it, with a piece of the diagnostic
    options = ["Vertices=8"]                                 # cgc profile options (geometry, tessellation)
    uniform_defaults = "uniform"                             # --uniform-defaults (default: const)
    compare = ["110"]         # also drawn against cgc on these targets (tests/compare/test_snapshot_inputs.py)
Every snapshot is also run through glslangValidator, and its --reflect checked against what it declares. `pytest --update-snapshots`
rewrites them; CG2GLSL_SNAPSHOT=<substring> runs only matching inputs.
"""
from __future__ import annotations

import os
import tomllib
from pathlib import Path

import pytest

from cg2glsl.compiler import Source
from cg2glsl.diagnostics import render
from cg2glsl.preprocess import read_text
from cg2glsl.tools import glslang

from conftest import needs_glslang

HERE = Path(__file__).parent
IN = HERE / "in"
OUT = HERE / "out"
DEFAULT_TARGETS = ["110", "120", "330", "450", "300es", "100es"]
EXT = {"vertex": "vert", "fragment": "frag", "geometry": "geom", "tess_control": "tesc", "tess_eval": "tese"}


def cases():
    filt = os.environ.get("CG2GLSL_SNAPSHOT", "")
    for cg in sorted(IN.glob("*.cg")):
        if filt not in cg.stem:
            continue
        cfg_path = cg.with_suffix(".toml")
        cfg = tomllib.loads(cfg_path.read_text()) if cfg_path.exists() else {}
        refused = cfg.get("unsupported", {})
        for entry, stage in cfg.get("entries", [["main", None]]):
            for target in cfg.get("targets", DEFAULT_TARGETS):
                yield pytest.param(cg, entry, stage, target, cfg.get("defines", {}), refused.get(target),
                                   cfg.get("options", []), cfg.get("uniform_defaults", "const"),
                                   id=f"{cg.stem}.{entry}.{target}")


@needs_glslang
@pytest.mark.parametrize("cg,entry,stage,target,defines,refused,options,udefaults", list(cases()))
def test_snapshot(cg, entry, stage, target, defines, refused, options, udefaults, update_snapshots):
    src = Source(read_text(cg.read_bytes()), str(cg.relative_to(HERE.parent)), defines=defines)
    r = src.translate(entry, stage=stage, target=target, options=options, uniform_defaults=udefaults)
    messages = "\n".join(render(d, r.line_map) for d in r.diagnostics)
    if refused is not None:
        # a target that cannot express the program says so, at the construct
        assert not r.ok and r.glsl is None, r.glsl
        assert any(d.code == "unsupported" and refused in d.message for d in r.diagnostics), messages
        return
    assert r.ok, messages
    v = glslang.validate(r.stage, r.glsl)
    assert v.ok, "\n".join(f"{m.line}: {m.text}" for m in v.messages) + "\n" + r.glsl
    out = OUT / target / f"{cg.stem}.{entry}.{EXT[r.stage]}"
    if update_snapshots or not out.exists():
        if not update_snapshots and os.environ.get("CI"):
            pytest.fail(f"missing snapshot {out}; run `make update-snapshots` and commit it")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(r.glsl)
    assert r.glsl == out.read_text(), f"{out} differs; run `make update-snapshots` if the change is intended"
    assert_reflection_declared(r.glsl, r.reflection)


def assert_reflection_declared(glsl: str, refl: dict):
    """--reflect says what the GLSL declares: each attribute/varying and each whole uniform with its
    glsl_type (a tool reads the reflection, never our GLSL; this test reads both to hold them equal)."""
    import re
    prec = r"(?:(?:highp|mediump|lowp)\s+)?"
    for slot in refl["inputs"] + refl["outputs"]:
        g, t = slot["glsl"], slot["glsl_type"]
        if g.startswith("gl_") or not t:
            continue
        pat = rf"\b(?:in|out|attribute|varying)\s+{prec}{re.escape(t)}\s+{re.escape(g)}(?:\[\])?\s*;"
        assert re.search(pat, glsl), (slot, "not declared so")
    for u in refl["uniforms"]:
        g, t = u["glsl"], u["glsl_type"]
        if not re.fullmatch(r"\w+", g) or not t:
            continue                           # a member or element: its uniform is declared
        base, _, dims = t.partition("[")
        dims = f"[{dims}" if dims else ""
        pat = rf"\buniform\s+{prec}{re.escape(base)}\s+{re.escape(g)}{re.escape(dims)}\s*[;=]"
        assert re.search(pat, glsl) or re.search(rf"\}}\s*{re.escape(g)}\s*;", glsl), (u, "not declared so")
        for row in u.get("rows") or ():
            assert re.search(rf"\brow{row.rsplit('.row', 1)[1]};", glsl), row
