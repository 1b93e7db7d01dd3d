"""Corpus: every vertex and fragment program of NVIDIA's OpenGL examples.

Read from the installed Debian package nvidia-cg-doc (never copied into this
repository); the manifest nvidia_examples.toml lists file, entry and stage
of each program. Each translates for 110, 330 and 300es and the output
passes glslangValidator. Known, diagnosed exceptions are listed in
EXPECTED_UNSUPPORTED with their reason: they must fail with exactly a clear
"unsupported" diagnostic, never silently.
"""
from __future__ import annotations

import os
import tomllib
from pathlib import Path

import pytest

from cg2glsl.compiler import Source, attach_validation
from cg2glsl.diagnostics import render
from cg2glsl.tools import glslang

from conftest import needs_glslang

EXAMPLES = Path(os.environ.get("CG2GLSL_CG_EXAMPLES", "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"))
MANIFEST = tomllib.loads((Path(__file__).parent / "nvidia_examples.toml").read_text())
TARGETS = ["110", "120", "330", "450", "300es", "100es"]

# (file, entry, target): why GLSL of that target cannot express the program
EXPECTED_UNSUPPORTED = {
    **{("advanced/texture_array/texture_array.cg", "choose_decal", t):
       "texture arrays need GLSL 1.30 / ES 3.00 (EXT_texture_array is unknown to glslang)"
       for t in ("110", "120", "100es")},
}


def programs():
    for p in MANIFEST["program"]:
        if p["kind"] == "cg" and p["stage"] in ("vertex", "fragment"):
            yield pytest.param(p, id=f"{p['file']}:{p['entry']}")


def translate_validated(program, targets):
    """One manifest program for each target, every success checked by glslangValidator."""
    path = EXAMPLES / program["file"]
    src = Source(path.read_text(errors="replace"), str(path))
    results = src.translate_targets(program["entry"], targets, stage=program["stage"])
    ok = [r for r in results if r.ok]
    for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
        attach_validation(r, v)
    return results


pytestmark = [pytest.mark.corpus,
              pytest.mark.skipif(not EXAMPLES.is_dir(), reason=f"NVIDIA examples not installed at {EXAMPLES} "
                                 "(Debian non-free: nvidia-cg-doc)")]


@needs_glslang
@pytest.mark.parametrize("program", list(programs()))
def test_translates_and_validates(program):
    results = translate_validated(program, TARGETS)
    for r in results:
        key = (program["file"], program["entry"], r.target)
        text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
        if key in EXPECTED_UNSUPPORTED:
            assert not r.ok and any(d.code == "unsupported" for d in r.diagnostics), text
            continue
        assert r.ok, f"GLSL {r.target}:\n{text}"
        assert r.stage == program["stage"]


def test_manifest_covers_every_cg_file():
    if not EXAMPLES.is_dir():
        pytest.skip("examples not installed")
    listed = {p["file"] for p in MANIFEST["program"]}
    on_disk = {str(f.relative_to(EXAMPLES)) for sub in ("basic", "advanced") for f in (EXAMPLES / sub).rglob("*.cg")}
    assert on_disk <= listed, sorted(on_disk - listed)


# ---- CgFX effects: the programs inside .cgfx files (techniques, passes, sampler_state
# blocks and texture declarations are render state and are set aside before parsing)

CGFX_TARGETS = ["110", "330", "300es"]


def cgfx_programs():
    for p in MANIFEST["program"]:
        if p["kind"] == "cgfx" and p["stage"] in ("vertex", "fragment"):
            yield pytest.param(p, id=f"{p['file']}:{p['entry']}")


@needs_glslang
@pytest.mark.parametrize("program", list(cgfx_programs()))
def test_cgfx_program_translates_or_is_clearly_unsupported(program):
    results = translate_validated(program, CGFX_TARGETS)
    for r in results:
        text = "\n".join(render(d, r.line_map) for d in r.diagnostics)
        # what GLSL cannot say (Cg interfaces, texture arrays or interpolation modifiers on
        # old targets) is an "unsupported" diagnostic; anything else is a bug
        assert r.ok or [d.code for d in r.diagnostics if d.is_error] == ["unsupported"], text


def test_most_cgfx_programs_translate():
    if not EXAMPLES.is_dir():
        pytest.skip("examples not installed")
    total = ok = 0
    for p in MANIFEST["program"]:
        if p["kind"] != "cgfx" or p["stage"] not in ("vertex", "fragment"):
            continue
        src = Source((EXAMPLES / p["file"]).read_text(errors="replace"), str(EXAMPLES / p["file"]))
        for r in src.translate_targets(p["entry"], CGFX_TARGETS, stage=p["stage"]):
            total += 1
            ok += r.ok
    # measured: 157 of 171 (57 programs x 3 targets); the rest are Cg interfaces (cgfx_interfaces),
    # texture arrays on 110 and interpolation modifiers on targets without them
    assert ok / total >= 0.85, f"{ok}/{total}"


# ---- every vertex and fragment program of every .cg file of the OpenGL examples, found as
# `cg2glsl check` finds entry points (the manifest's basic/advanced/tessellation programs and
# buffers/, whose ubo_lighting uses named uniform buffers; files that also hold geometry or
# tessellation programs included): each translates and validates for 330, 450 and 300es.

VF_TARGETS = ["330", "450", "300es"]
# nvidia-cg-doc 3.1: the .cg files of examples/OpenGL that hold a vertex or fragment program (48 in
# basic/, 21 in advanced/, 7 in tessellation/, 2 in buffers/; issue 9's "78 programs")
OPENGL_VF_FILES = 78


def opengl_vertex_fragment_programs():
    """[(file relative to EXAMPLES, entry, stage)], stages as the translator infers them."""
    from cg2glsl.check.discover import entry_points
    from cg2glsl.diagnostics import Sink
    from cg2glsl.syntax.parser import parse
    found = []
    for f in sorted(EXAMPLES.rglob("*.cg")):
        src = Source(f.read_text(errors="replace"), str(f))
        module = parse(src.pre.text, Sink(20)) if src.pre is not None else None
        assert module is not None, f"{f} does not parse"
        for entry, stage in entry_points(module):
            if stage in (None, "vertex", "fragment"):
                r = src.translate(entry, target=VF_TARGETS[0], stage=stage)
                assert r.stage is not None, f"{f}:{entry}: stage not inferred"
                if r.stage in ("vertex", "fragment"):
                    found.append((str(f.relative_to(EXAMPLES)), entry, r.stage))
    return found


@needs_glslang
def test_every_opengl_vertex_fragment_program(record_property):
    if not EXAMPLES.is_dir():
        pytest.skip("examples not installed")
    found = opengl_vertex_fragment_programs()
    listed = {(p["file"], p["entry"], p["stage"]) for p in MANIFEST["program"]
              if p["kind"] == "cg" and p["stage"] in ("vertex", "fragment")}
    assert listed <= set(found), f"discovery misses manifest programs: {sorted(listed - set(found))}"
    results = []
    for file, entry, stage in found:
        src = Source((EXAMPLES / file).read_text(errors="replace"), str(EXAMPLES / file))
        results += [((file, entry), r) for r in src.translate_targets(entry, VF_TARGETS, stage=stage)]
    ok = [r for _k, r in results if r.ok]
    for r, v in zip(ok, glslang.validate_many([(r.stage, r.glsl) for r in ok])):
        attach_validation(r, v)
    failures = [f"{file}:{entry} [{r.target}]: " + next((render(d, r.line_map) for d in r.diagnostics if d.is_error), "?")
                for (file, entry), r in results if not r.ok]
    passed = {k for k, _r in results} - {k for k, r in results if not r.ok}
    files = {f for f, _e, _s in found}
    record_property("nvidia_opengl_counts", {"files": len(files), "vertex_fragment_programs": len(found),
                                             f"valid_on_{'_'.join(VF_TARGETS)}": len(passed)})
    print(f"NVIDIA OpenGL examples: {len(files)} .cg files hold {len(found)} vertex/fragment programs; "
          f"{len(passed)} translate and validate on {', '.join(VF_TARGETS)}")
    assert not failures, "\n".join(failures)
    assert len(passed) == len(found) == len(set(found))
    assert len(files) == OPENGL_VF_FILES, f"{len(files)} files hold vertex/fragment programs, not {OPENGL_VF_FILES}"
